"""A linear viscous damper F_d = c (zs_dot - zv_dot) as a Python controller: the same law as the
built-in linear_damper and the example plug-in (examples/plugin), and the same runs bit for bit.

    PYTHONPATH=build/python python3 examples/python/linear_damper.py run \\
        --add-controllers py_linear_damper --controllers passive,linear_damper --scenarios paper_road

runs the seatbench command line with the class registered (any command and option)."""
import sys

import seatbench


class LinearDamper:
    """linear viscous damper force c xdot, tracked (Python example)"""

    name = "py_linear_damper"
    params = {"c_n_s_per_m": {"value": 1500.0, "unit": "N*s/m", "min": 0.0, "max": 1e6,
                              "doc": "viscous damping coefficient"}}
    tunable = [{"key": "c_n_s_per_m", "min": 100.0, "max": 20000.0, "scale": "log"}]
    eq22_gate = False  # c xdot^2 >= 0: always dissipative, no skyhook gate

    def __init__(self, c_n_s_per_m):
        self.c = c_n_s_per_m

    def step(self, obs):
        return self.c * obs.stroke_vel_m_per_s


seatbench.register_controller(LinearDamper, replace=True)

if __name__ == "__main__":
    sys.exit(seatbench.cli(sys.argv[1:]))
