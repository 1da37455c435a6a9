"""seatbench's Python module: the registry and a run from Python, results as Python objects."""
import json
import os

import numpy as np
import pytest

import seatbench


def test_lists_controllers_dampers_scenarios_parameters_presets():
    names = [c["name"] for c in seatbench.controllers()]
    for law in ("passive", "smc", "fuzzy_smc", "skyhook_backstepping", "backstepping_smc", "linear_damper"):
        assert law in names
    passive = next(c for c in seatbench.controllers() if c["name"] == "passive")
    assert passive["origin"] == "built-in"
    assert passive["parameters"]["voltage_v"]["unit"] == "V"
    assert passive["tunable"] == [{"key": "voltage_v", "min": 0.0, "max": 2.5, "scale": "linear"}]
    assert {"tanh", "bouc_wen"} <= {d["name"] for d in seatbench.dampers()}
    scenarios = {s["name"]: s for s in seatbench.scenarios()}
    assert {"paper_road", "hil_sine", "iso_C_20", "em6", "chirp", "bump"} <= set(scenarios)
    assert scenarios["hil_sine"]["generator"] == "sine"
    params = seatbench.parameters({"plant": {"m_s_kg": 90.0}})
    assert params["plant"]["m_s_kg"]["value"] == 90.0
    assert "seat" in seatbench.presets()


def test_a_run_has_metrics_and_series_arrays_without_copies():
    run = seatbench.run("passive", scenario="hil_sine", duration_s=2.0)
    assert run.status == "ok" and run.controller == "passive" and run.layer == "mr"
    assert run.metrics["seat_accel_rms_m_per_s2"] > 0.0
    a, b = run.series["seat_accel_m_per_s2"], run.series["seat_accel_m_per_s2"]
    assert isinstance(a, np.ndarray) and a.dtype == np.float64 and len(a) == 2000
    assert np.shares_memory(a, b)  # both views of the run's own buffer
    assert not a.flags.writeable
    with pytest.raises(ValueError):
        a[0] = 1.0
    del run  # the arrays keep the run's memory alive
    assert np.isfinite(a).all()


def test_run_matrix_builds_from_the_cli_json_and_filters():
    matrix = {"name": "small", "duration_s": 2.5, "blocks": [
        {"name": "b", "controllers": ["passive", "skyhook_onoff"], "scenarios": ["hil_sine", "bump"],
         "layers": ["mr", "ideal_semiactive"]}]}
    seen = []
    results = seatbench.run_matrix(matrix=matrix, params={"controllers": {"skyhook_onoff": {"on_voltage_v": 2.0}}},
                                   progress=lambda done, total, label: seen.append((done, total)))
    assert len(results) == 8 and seen[-1] == (8, 8)
    frame = results.to_pandas()
    assert list(frame.columns[:7]) == ["controller", "scenario", "layer", "repetition", "block", "seed", "status"]
    assert len(frame) == 8 and (frame["status"] == "ok").all()
    assert (frame["block"] == "b").all()  # the block's name, as metrics.csv has it
    assert "seat_accel_rms_m_per_s2" in frame.columns and "stroke_rms_m" in frame.columns
    assert results.find("skyhook_onoff", "bump", "mr").metrics == results[results.index(
        results.find("skyhook_onoff", "bump", "mr"))].metrics
    only = seatbench.run_matrix(matrix=matrix, controllers="passive", scenarios=["bump"], layers="mr")
    assert [(r.controller, r.scenario, r.layer) for r in only] == [("passive", "bump", "mr")]


def test_bad_input_raises_naming_what_is_wrong():
    with pytest.raises(ValueError, match=r"\$\.plant\.m_s_kg"):
        seatbench.run("passive", params={"plant": {"m_s_kg": -1}})
    with pytest.raises(ValueError, match="unknown controller 'nope'"):
        seatbench.run("nope")
    with pytest.raises(ValueError, match="unknown actuation layer"):
        seatbench.run("passive", layer="magic")
    with pytest.raises(ValueError, match="duration_s"):
        seatbench.run("passive", duration_s=0.5)
    with pytest.raises(TypeError, match="JSON"):
        seatbench.run("passive", params={"plant": {"m_s_kg": object()}})


def _without_latency(text):
    """the headline without its control-cycle latency line (a measured time, different every run)"""
    return "\n".join(line for line in text.splitlines() if not line.startswith("Control cycle"))


def test_the_python_headline_is_the_command_lines_and_the_references_are_its_rows(tmp_path, capfd):
    matrix = {"name": "small", "duration_s": 2.0, "blocks": [
        {"name": "road", "controllers": ["passive", "skyhook_onoff"], "scenarios": ["paper_road"], "layers": ["mr"],
         "repetitions": 2},
        {"name": "seat", "preset": "seat", "controllers": ["passive", "skyhook_onoff", "groundhook"],
         "scenarios": ["em1", "em3"], "layers": ["mr"], "repetitions": 2, "frontier": 3}]}
    path = tmp_path / "small.json"
    path.write_text(json.dumps(matrix))
    capfd.readouterr()
    assert seatbench.cli(["run", "--matrix", str(path), "--jobs", "2", "--out", str(tmp_path / "out")]) == 0
    printed = capfd.readouterr().out
    results = seatbench.run_matrix(matrix=str(path), jobs=2, progress=False)
    assert capfd.readouterr().out == ""  # no bar when stdout is not a terminal
    assert "Control cycle" in results.headline
    assert _without_latency(results.headline) == _without_latency(printed)
    assert results.headline.startswith("Headline (")
    # the references: per headline table, per input, as its reference rows
    by_title = {g["title"]: g for g in results.references}
    seat = next(g for title, g in by_title.items() if title.startswith("seat"))
    assert seat["blocks"] == ["seat"]
    em1 = next(c for c in seat["columns"] if c["scenario"] == "em1")
    assert em1["roads"] == 2 and em1["layer"] == "mr"
    zero_v = np.mean([r.metrics["seat_a_w_m_per_s2"] for r in results
                      if r.controller == "passive" and r.scenario == "em1"])
    assert em1["zero_v_passive_a_w_m_per_s2"] == pytest.approx(zero_v, rel=1e-12)
    assert em1["passive_seat"]["setting"].startswith("passive")
    assert 0.0 <= em1["passive_seat"]["voltage_v"] <= 2.5
    assert em1["frontier_best"]["setting"].startswith("passive")
    road = next(g for title, g in by_title.items() if title.startswith("road"))
    assert "passive_seat" not in road["columns"][0]  # no frontier: 0 V passive alone


def test_run_matrix_defaults_to_every_core_and_draws_a_bar_when_asked(capfd):
    seen = []
    original = seatbench._run_matrix
    try:
        def spy(*args):
            seen.append(args[10])  # jobs
            return original(*args)
        seatbench._run_matrix = spy
        results = seatbench.run_matrix(controllers="passive", scenarios="hil_sine", layers="mr", duration_s=2.0,
                                       progress=True)
    finally:
        seatbench._run_matrix = original
    assert seen == [os.cpu_count()]
    assert len(results) == 1
    err = capfd.readouterr().err
    assert "seatbench: [" in err and "1/1 runs" in err and err.endswith("\n")


def test_params_takes_a_list_of_files_applied_in_order_as_repeated_params(tmp_path):
    first = tmp_path / "first.json"
    first.write_text(json.dumps({"plant": {"m_s_kg": 95.0, "c_s_n_s_per_m": 300.0}}))
    second = tmp_path / "second.json"
    second.write_text(json.dumps({"plant": {"m_s_kg": 88.0}}))
    params = seatbench.parameters([str(first), str(second)], preset="seat")
    assert params["plant"]["m_s_kg"]["value"] == 88.0
    assert params["plant"]["c_s_n_s_per_m"]["value"] == 300.0
    assert params["plant"]["m_s_kg"]["source"] == f"params file {second}"
