"""The cost of a controller written in Python: a 50 s paper-road run (layer mr) of the linear
damper as the built-in C++ law, as the example plug-in and as the Python class of
linear_damper.py, timed by the harness itself (Run.wall_s: the simulation loop), median of N.

    ./dev.sh python examples/python/benchmark_python_law.py [--plugin build/examples/plugin/linear_damper_plugin.so] [-n 7]
"""
import argparse
import statistics

import seatbench
import linear_damper  # noqa: F401  (registers py_linear_damper)

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--plugin", help="the example plug-in, to time plugin_linear_damper too")
parser.add_argument("-n", type=int, default=7, help="runs per law (the median is printed)")
args = parser.parse_args()
laws = ["linear_damper", "py_linear_damper"]
if args.plugin:
    seatbench.load_plugin(args.plugin)
    laws.insert(1, "plugin_linear_damper")
times = {}
for law in laws:
    runs = [seatbench.run(law, duration_s=50.0, series=False) for _ in range(args.n)]
    assert all(r.metrics == runs[0].metrics for r in runs)
    times[law] = statistics.median(r.wall_s for r in runs)
base = times["linear_damper"]
for law in laws:
    print(f"{law:22s} {times[law] * 1e3:8.1f} ms  {times[law] / base:5.2f}x the C++ law")
