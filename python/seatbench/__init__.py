"""seatbench from Python: the registry, the scenario matrix and the command line of the C++
harness, with controllers written as Python classes.

    import seatbench

    class LinearDamper:
        name = "py_linear_damper"
        params = {"c_n_s_per_m": {"value": 1500.0, "unit": "N*s/m", "min": 0.0}}
        eq22_gate = False               # c*xdot*xdot >= 0: always dissipative
        def __init__(self, c_n_s_per_m):
            self.c = c_n_s_per_m
        def step(self, obs):            # -> the damper force in N (output = "voltage": in V)
            return self.c * obs.stroke_vel_m_per_s

    seatbench.register_controller(LinearDamper)
    results = seatbench.run_matrix(controllers=["passive"], add_controllers=["py_linear_damper"],
                                   scenarios=["paper_road"], duration_s=10)
    print(results.headline)             # the verdict, as `seatbench run` prints it
    print(results.to_pandas()[["controller", "seat_accel_rms_m_per_s2"]])

A controller class: `step(self, obs)` returns a float (a force in N, or a voltage in V with
`output = "voltage"`), `reset(self)` (optional) returns it to its state after `__init__`, which
takes the parameters declared in `params` as keyword arguments (plus `model`, the plant
parameters as a dict, when the class sets `wants_model = True`). Optional class attributes:
`name`, `description`, `params` (name -> default, or name -> {"value", "unit", "doc",
"provenance", "min", "max"}), `tunable` (a list of {"key", "min", "max", "scale"} for `tune`),
`output` ("force" or "voltage"), `eq22_gate` (default True: the paper's skyhook gate applies to
the force). Each run gets its own instance, so results do not depend on `jobs`.

The GIL: a job releases it. A run of a Python law holds it from the start of its run to the end
(not step by step); where that run is batched (runs on one time grid go in lockstep), it is held
for the whole batch, which holds Python laws' runs only. Runs and batches of C++ laws go on on the
other threads meanwhile; runs of Python laws take turns (isolated, in child processes of their
own, they run side by side).
"""
import os
import sys
import time

from ._seatbench import (  # noqa: F401  (the public API)
    ControllerError,
    Observation,
    Run,
    cli,
    controllers,
    dampers,
    load_plugin,
    parameters,
    presets,
    register_controller,
    scenarios,
)
from ._seatbench import run as _run
from ._seatbench import run_matrix as _run_matrix

__all__ = [
    "ControllerError", "Observation", "Results", "Run", "cli", "controllers", "dampers", "load_plugin",
    "parameters", "presets", "register_controller", "run", "run_matrix", "scenarios", "to_pandas",
]


def _names(value):
    """a list of names from None, one name or a comma-separated string, or a list"""
    if value is None:
        return []
    if isinstance(value, str):
        return [v for v in value.split(",") if v]
    return list(value)


def to_pandas(runs):
    """one row per run: controller, scenario, layer, repetition, block (the block's name, as in
    metrics.csv), seed, status, then every metric as a column (needs pandas)"""
    import pandas as pd

    rows = []
    for r in runs:
        row = {"controller": r.controller, "scenario": r.scenario, "layer": r.layer,
               "repetition": r.repetition, "block": r.block_name, "seed": r.seed, "status": r.status}
        row.update(r.metrics)
        rows.append(row)
    return pd.DataFrame(rows)


class Results(list):
    """the runs of a job, in the job's order (a list of Run), with its verdict:

    headline: the text `seatbench run` prints for the same job (a table per scenario group, its
    notes, the control-cycle latency line); references: per headline table (a block, or the
    blocks under the same parameters) its title, block names and, per (scenario, layer), the
    roads, 0 V passive's a_w and, on a passive frontier, the passive seat (setting, voltage_v,
    a_w) and the per-input best passive setting (frontier_best), each a_w the mean over roads"""

    def __init__(self, runs=(), headline="", references=None):
        super().__init__(runs)
        self.headline = headline
        self.references = references if references is not None else []

    def to_pandas(self):
        return to_pandas(self)

    def find(self, controller, scenario=None, layer=None, repetition=0):
        """the one run of that controller (and scenario, layer, repetition when given)"""
        hits = [r for r in self if r.controller == controller and (scenario is None or r.scenario == scenario)
                and (layer is None or r.layer == layer) and r.repetition == repetition]
        if len(hits) != 1:
            raise KeyError(f"{len(hits)} runs match {controller}/{scenario}/{layer}/rep{repetition}")
        return hits[0]


def _interactive():
    """stdout is a terminal, or the program is a notebook's kernel"""
    if "ipykernel" in sys.modules:
        return True
    try:
        return sys.stdout.isatty()
    except (AttributeError, ValueError):
        return False


class _ProgressBar:
    """one line on stderr, redrawn after each run: a bar, runs done of all, elapsed seconds"""

    def __init__(self, stream=None, width=30):
        self.stream = stream or sys.stderr
        self.width = width
        self.start = time.monotonic()

    def __call__(self, done, total, label):
        filled = self.width * done // max(total, 1)
        line = (f"\rseatbench: [{'#' * filled}{'.' * (self.width - filled)}] {done}/{total} runs, "
                f"{time.monotonic() - self.start:.1f} s")
        self.stream.write(line + ("\n" if done == total else ""))
        self.stream.flush()


def run_matrix(matrix=None, params=None, preset="", controllers=None, add_controllers=None, scenarios=None,
               layers=None, duration_s=None, repetitions=None, seed=None, jobs=None, series=False, progress=None,
               isolate=False):
    """Runs a scenario matrix as `seatbench run` does and returns its Results (runs, headline,
    references).

    matrix: None (the embedded default matrix), a matrix file's path, or the same JSON as a dict.
    params: None, a --params file's path, a list of them (applied in order, as repeated --params),
    or the same JSON as a dict; preset: an embedded preset or a preset file.
    controllers / scenarios: keep only these of the matrix; add_controllers: run these registered
    laws too, in every block; layers: replace every block's layers. jobs: runs in parallel
    (default: the number of cores; results do not depend on it). series=True keeps every run's
    signals (Run.series). progress: None draws a progress bar on stderr when stdout is a terminal
    or a notebook, and nothing otherwise; True always, False never; or a function called
    progress(done, total, label) after each run. isolate=True runs each run of a plug-in or Python
    law in a child process of its own (`seatbench run --isolate`): a law that crashes fails only its
    runs (status "diverged", the message naming the signal); "all" isolates every run."""
    if progress is None:
        progress = _interactive()
    if progress is True:
        progress = _ProgressBar()
    elif progress is False:
        progress = None
    if jobs is None:
        jobs = os.cpu_count() or 1
    job = _run_matrix(matrix, params, preset, _names(controllers), _names(add_controllers), _names(scenarios),
                      _names(layers), duration_s, repetitions, seed, jobs, series, progress, isolate)
    return Results(job["runs"], job["headline"], job["references"])


def run(controller, scenario="paper_road", layer="mr", params=None, preset="", duration_s=None, seed=None,
        series=True):
    """One run of one controller (no passive reference), its signals kept by default."""
    return _run(controller, scenario, layer, params, preset, duration_s, seed, series)
