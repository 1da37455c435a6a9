"""A skyhook variant as a Python controller: on-off skyhook with a dead band, a two-state voltage
law with state (the last state is held inside the band, so it does not chatter at zs_dot = 0).

    PYTHONPATH=build/python python3 examples/python/skyhook_variant.py

compares it with the built-in on-off skyhook on the paper road and prints a table (pandas)."""
import sys

import seatbench


class SkyhookDeadBand:
    """on-off skyhook with a dead band on zs_dot * xdot (Python example)"""

    name = "py_skyhook_deadband"
    output = "voltage"
    params = {
        "on_voltage_v": {"value": 2.5, "unit": "V", "min": 0.0, "max": 2.5, "doc": "high-damping state"},
        "off_voltage_v": {"value": 0.0, "unit": "V", "min": 0.0, "max": 2.5, "doc": "low-damping state"},
        "band_m2_per_s2": {"value": 1e-4, "unit": "m^2/s^2", "min": 0.0,
                           "doc": "|zs_dot xdot| below it holds the last state"},
    }
    tunable = [{"key": "band_m2_per_s2", "min": 0.0, "max": 1e-2, "scale": "linear"}]

    def __init__(self, on_voltage_v, off_voltage_v, band_m2_per_s2):
        self.on, self.off, self.band = on_voltage_v, off_voltage_v, band_m2_per_s2
        self.reset()

    def reset(self):
        self.state = self.off

    def step(self, obs):
        condition = obs.seat_vel_m_per_s * obs.stroke_vel_m_per_s
        if condition > self.band:
            self.state = self.on
        elif condition < -self.band:
            self.state = self.off
        return self.state


seatbench.register_controller(SkyhookDeadBand, replace=True)

if __name__ == "__main__":
    if len(sys.argv) > 1:
        sys.exit(seatbench.cli(sys.argv[1:]))
    results = seatbench.run_matrix(controllers=["passive", "skyhook_onoff"], add_controllers=["py_skyhook_deadband"],
                                   scenarios=["paper_road"], repetitions=2, duration_s=20, jobs=2)
    print(results.headline)  # the verdict, as `seatbench run` prints it
    table = results.to_pandas().groupby("controller")[["seat_accel_rms_m_per_s2", "stroke_rms_m"]].mean()
    print(table.to_string())
