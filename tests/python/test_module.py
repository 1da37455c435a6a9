"""seatbench's Python module: the registry and a run from Python, results as Python objects."""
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
