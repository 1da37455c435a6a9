"""The Python module's tests: PYTHONPATH holds build/python (CTest sets it, with the example
plug-in's path and the examples folder)."""
import os
import sys

EXAMPLES = os.environ.get("SEATBENCH_EXAMPLES", os.path.join(os.path.dirname(__file__), "..", "..", "examples",
                                                             "python"))
sys.path.insert(0, EXAMPLES)
