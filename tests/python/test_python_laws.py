"""Controllers written in Python: registered like any law, run through the same actuation path,
the same runs bit for bit as the same law in C++ and as a plug-in, for any jobs; errors inside
a Python law stop the run with its traceback."""
import csv
import json
import math
import os
import subprocess
import sys

import pytest

import seatbench
import linear_damper  # noqa: F401  (examples/python: registers py_linear_damper)
import skyhook_variant  # noqa: F401  (registers py_skyhook_deadband)

SHORT = {"name": "short", "duration_s": 2.5, "repetitions": 1, "blocks": [
    {"name": "b", "controllers": ["passive"], "scenarios": ["paper_road", "hil_sine"],
     "layers": ["ideal_semiactive", "mr", "hil"]}]}


def metrics_of(results, controller):
    return [(r.scenario, r.layer, r.metrics) for r in results if r.controller == controller]


def test_python_law_equals_the_plugin_and_the_built_in_law_bitwise_for_any_jobs():
    seatbench.load_plugin(os.environ["SEATBENCH_EXAMPLE_PLUGIN"])
    laws = ["linear_damper", "plugin_linear_damper", "py_linear_damper"]
    one = seatbench.run_matrix(matrix=SHORT, add_controllers=laws, jobs=1)
    two = seatbench.run_matrix(matrix=SHORT, add_controllers=laws, jobs=2)
    reference = metrics_of(one, "linear_damper")
    assert len(reference) == 6
    for results in (one, two):
        for law in laws:
            got = metrics_of(results, law)
            assert [(s, l) for s, l, _ in got] == [(s, l) for s, l, _ in reference]
            for (_, _, a), (_, _, b) in zip(got, reference):
                assert a.keys() == b.keys()
                # bit for bit (NaN metrics of a layer compare equal to themselves)
                assert all(a[k] == b[k] or (math.isnan(a[k]) and math.isnan(b[k])) for k in a)


def test_a_stateful_voltage_law_runs_and_resets():
    r1 = seatbench.run("py_skyhook_deadband", scenario="hil_sine", duration_s=2.0)
    r2 = seatbench.run("py_skyhook_deadband", scenario="hil_sine", duration_s=2.0)
    assert r1.metrics == r2.metrics
    volts = r1.series["voltage_v"]
    assert set(volts[100:]) <= {0.0, 2.5} and 2.5 in set(volts)
    off = seatbench.run("py_skyhook_deadband", scenario="hil_sine", duration_s=2.0,
                        params={"controllers": {"py_skyhook_deadband": {"on_voltage_v": 0.0}}})
    assert set(off.series["voltage_v"]) == {0.0}


def test_registered_laws_are_listed_with_parameters_and_tunable_gains():
    entry = next(c for c in seatbench.controllers() if c["name"] == "py_linear_damper")
    assert entry["origin"] == "python linear_damper.LinearDamper"
    assert entry["description"].startswith("linear viscous damper")
    assert entry["parameters"]["c_n_s_per_m"] == {"value": 1500.0, "unit": "N*s/m", "provenance": "Assumed",
                                                  "range": "[0, 1e+06]", "doc": "viscous damping coefficient"}
    assert entry["tunable"][0]["scale"] == "log"


def test_registration_checks_the_class():
    class NoStep:
        name = "no_step"

    with pytest.raises(TypeError, match="step"):
        seatbench.register_controller(NoStep)

    class Law:
        def step(self, obs):
            return 0.0

    with pytest.raises(ValueError, match="name"):
        seatbench.register_controller(Law)
    with pytest.raises(ValueError, match="built-in"):
        seatbench.register_controller(Law, name="passive")
    with pytest.raises(ValueError, match="snake_case"):
        seatbench.register_controller(Law, name="My Law")
    with pytest.raises(TypeError, match="class"):
        seatbench.register_controller(Law(), name="instance_law")
    Law.output = "current"
    with pytest.raises(ValueError, match="output"):
        seatbench.register_controller(Law, name="bad_output")
    Law.output = "force"
    Law.params = {"gain": {"value": 5.0, "max": 1.0}}
    with pytest.raises(ValueError, match="outside"):
        seatbench.register_controller(Law, name="bad_default")
    Law.params = {"gain": 0.5}
    assert seatbench.register_controller(Law, name="zero_law") == "zero_law"
    with pytest.raises(ValueError, match="already registered"):
        seatbench.register_controller(Law, name="zero_law")
    assert seatbench.register_controller(Law, name="zero_law", replace=True) == "zero_law"
    # the parameters are checked like a built-in law's, naming the JSON path
    with pytest.raises(ValueError, match=r"\$\.controllers\.zero_law\.gian.*unknown parameter; known: gain"):
        seatbench.run("zero_law", params={"controllers": {"zero_law": {"gian": 1.0}}})
    with pytest.raises(ValueError, match=r"zero_law\.gain.*expected a number"):
        seatbench.run("zero_law", params={"controllers": {"zero_law": {"gain": "high"}}})


def test_a_wrong_return_type_stops_the_run_naming_it():
    class Wrong:
        def step(self, obs):
            return "soft"

    seatbench.register_controller(Wrong, name="wrong_type", replace=True)
    with pytest.raises(seatbench.ControllerError, match=r"wrong_type\.step\(\) returned str; it must return a float"):
        seatbench.run("wrong_type", scenario="hil_sine", duration_s=2.0)

    class NotFinite:
        def step(self, obs):
            return float("nan")

    seatbench.register_controller(NotFinite, name="nan_law", replace=True)
    with pytest.raises(seatbench.ControllerError, match="nan_law' failed at t = .* returned the force -?nan N; a law's command must be a finite number"):
        seatbench.run("nan_law", scenario="hil_sine", duration_s=2.0)


class Failing:
    name = "failing_law"

    def step(self, obs):
        if obs.time_s >= 0.5:
            return self.helper(obs)
        return 0.0

    def helper(self, obs):
        return 1.0 / 0.0


def test_an_exception_in_step_raises_with_the_python_traceback():
    seatbench.register_controller(Failing, replace=True)
    with pytest.raises(seatbench.ControllerError) as caught:
        seatbench.run_matrix(matrix=SHORT, add_controllers="failing_law", jobs=2)
    message = str(caught.value)
    assert "controller 'failing_law' failed at t = 0.5 s" in message
    assert "Traceback (most recent call last)" in message
    assert "in helper" in message and "ZeroDivisionError: float division by zero" in message


SCRIPT = """
import sys
import seatbench
class Failing:
    name = "failing_law"
    def step(self, obs):
        if obs.time_s >= 0.25:
            raise RuntimeError("the law gave up")
        return 0.0
seatbench.register_controller(Failing)
sys.exit(seatbench.cli(sys.argv[1:]))
"""


def test_the_command_line_exits_2_with_the_traceback_and_keeps_the_runs_done(tmp_path):
    script = tmp_path / "laws.py"
    script.write_text(SCRIPT)
    out = tmp_path / "out"
    env = dict(os.environ)
    done = subprocess.run([sys.executable, str(script), "run", "--controllers", "passive", "--add-controllers",
                           "failing_law", "--scenarios", "hil_sine", "--duration", "2", "--out", str(out)],
                          capture_output=True, text=True, env=env)
    assert done.returncode == 2
    assert "controller 'failing_law' failed at t = 0.25 s" in done.stderr
    assert "RuntimeError: the law gave up" in done.stderr and 'laws.py", line' in done.stderr
    # passive, done before the law failed, stays in a folder that --resume finishes
    assert "keeps the 1 of 2 runs that completed" in done.stderr and "--resume " + str(out) in done.stderr
    assert json.loads((out / "summary.json").read_text())["complete"] is False
    assert len((out / "runs.journal").read_text().splitlines()) == 1


def test_the_command_line_runs_a_python_law_beside_built_in_ones(tmp_path):
    example = os.path.join(os.environ.get("SEATBENCH_EXAMPLES", ""), "linear_damper.py")
    listed = subprocess.run([sys.executable, example, "list", "controllers"], capture_output=True, text=True)
    assert listed.returncode == 0 and "py_linear_damper" in listed.stdout
    out = tmp_path / "run"
    done = subprocess.run([sys.executable, example, "run", "--controllers", "passive,linear_damper",
                           "--add-controllers", "py_linear_damper", "--scenarios", "hil_sine", "--duration", "2.5",
                           "--jobs", "2", "--out", str(out)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    with open(out / "metrics.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    values = {law: [(r["scenario"], r["layer"], r["metric"], r["value"]) for r in rows if r["controller"] == law]
              for law in ("linear_damper", "py_linear_damper")}
    assert values["py_linear_damper"] and values["py_linear_damper"] == values["linear_damper"]
    tuned = subprocess.run([sys.executable, example, "tune", "--controllers", "py_linear_damper", "--scenarios",
                            "hil_sine", "--duration", "2", "--budget", "4", "--swarm", "2", "--training-seeds", "1",
                            "--holdout-seeds", "2", "--out", str(tmp_path / "tune")], capture_output=True, text=True)
    assert tuned.returncode == 0, tuned.stderr
    assert "py_linear_damper" in tuned.stdout


CRASHING = """
import ctypes
import os
import sys
import seatbench
import linear_damper  # noqa: F401  (registers py_linear_damper)
class Crashing:
    name = "crashing_law"
    def step(self, obs):
        if obs.time_s >= 0.25:
            if "{how}" == "segfault":
                ctypes.string_at(0)
            os.abort()
        return 0.0
seatbench.register_controller(Crashing)
sys.exit(seatbench.cli(sys.argv[1:]))
"""


@pytest.mark.parametrize("how,signal", [("segfault", 11), ("abort", 6)])
def test_isolate_runs_python_laws_in_child_processes_so_a_crash_fails_only_its_run(tmp_path, how, signal):
    script = tmp_path / "laws.py"
    script.write_text(CRASHING.replace("{how}", how))
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([os.environ.get("SEATBENCH_EXAMPLES", ""),
                                                       os.environ.get("PYTHONPATH", "")]))
    out = tmp_path / "out"
    # two threads, so that the fork of one Python law's run meets the other thread's runs
    done = subprocess.run([sys.executable, str(script), "run", "--controllers", "passive,linear_damper",
                           "--add-controllers", "py_linear_damper,crashing_law", "--scenarios",
                           "hil_sine,paper_road", "--duration", "2", "--jobs", "2", "--isolate", "--out", str(out)],
                          capture_output=True, text=True, env=env, timeout=300)
    assert done.returncode == 1, done.stderr
    runs = json.loads((out / "summary.json").read_text())["runs"]
    crashed = [r for r in runs if r["controller"] == "crashing_law"]
    # every run of the law failed alone, as many as passive has, on both roads
    assert len(crashed) == len([r for r in runs if r["controller"] == "passive"]) >= 2
    assert {r["scenario"] for r in crashed} == {"hil_sine", "paper_road"}
    for r in crashed:
        assert r["status"] == "diverged"
        assert r["message"].startswith("crashed: the process of controller 'crashing_law' (isolated) was killed by "
                                       "signal %d" % signal)
    # the Python law that works, isolated, gives the built-in law's metrics bit for bit
    with open(out / "metrics.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    values = {law: [(r["scenario"], r["layer"], r["metric"], r["value"]) for r in rows if r["controller"] == law]
              for law in ("linear_damper", "py_linear_damper")}
    assert values["py_linear_damper"] and values["py_linear_damper"] == values["linear_damper"]


def test_an_isolated_python_law_that_raises_stops_the_job_with_its_traceback(tmp_path):
    script = tmp_path / "laws.py"
    script.write_text(SCRIPT)
    done = subprocess.run([sys.executable, str(script), "run", "--controllers", "passive", "--add-controllers",
                           "failing_law", "--scenarios", "hil_sine", "--duration", "2", "--isolate",
                           "--out", str(tmp_path / "out")], capture_output=True, text=True, timeout=300)
    assert done.returncode == 2
    assert "controller 'failing_law' failed at t = 0.25 s" in done.stderr
    assert "RuntimeError: the law gave up" in done.stderr and 'laws.py", line' in done.stderr


API_CRASH = """
import os
import sys
import seatbench
import linear_damper  # noqa: F401  (registers py_linear_damper)
class Aborting:
    name = "aborting_law"
    def step(self, obs):
        if obs.time_s >= 0.25:
            os.abort()
        return 0.0
seatbench.register_controller(Aborting)
matrix = {"name": "m", "duration_s": 2, "repetitions": 1, "blocks": [
    {"name": "b", "controllers": ["passive", "linear_damper"], "scenarios": ["hil_sine"], "layers": ["mr"]}]}
res = seatbench.run_matrix(matrix=matrix, add_controllers=["py_linear_damper", "aborting_law"], jobs=2,
                           isolate=True, progress=False)
for r in res:
    print(r.controller, r.status, repr(r.metrics.get("seat_accel_rms_m_per_s2", float("nan"))), r.message.split(" before")[0])
"""


def test_run_matrix_isolates_python_laws_when_asked(tmp_path):
    script = tmp_path / "api.py"
    script.write_text(API_CRASH)
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([os.environ.get("SEATBENCH_EXAMPLES", ""),
                                                       os.environ.get("PYTHONPATH", "")]))
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, env=env, timeout=300)
    assert done.returncode == 0, done.stderr
    rows = {line.split(" ", 1)[0]: line.split(" ", 3)[1:] for line in done.stdout.splitlines()}
    assert rows["aborting_law"][0] == "diverged"
    assert rows["aborting_law"][2].startswith("crashed: the process of controller 'aborting_law' (isolated) was "
                                              "killed by signal 6")
    assert rows["py_linear_damper"][0] == "ok" and rows["py_linear_damper"][1] == rows["linear_damper"][1]
    with pytest.raises(ValueError, match="isolate must be"):
        seatbench.run_matrix(matrix={"name": "m", "blocks": [{"controllers": ["passive"]}]}, isolate="some")
