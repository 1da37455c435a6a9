"""python3 -m seatbench ARGS: the seatbench command line, with the controllers this process has
registered (a script that registers its classes can end with sys.exit(seatbench.cli(sys.argv[1:])))."""
import sys

from . import cli

sys.exit(cli(sys.argv[1:]))
