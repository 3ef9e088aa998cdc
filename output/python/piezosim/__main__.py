"""`python3 -m piezosim RUN.h5`: the summary of a run (as `python3 -m piezosim.report --text`)."""
import sys

from .report import main

sys.exit(main(["--text-only", *sys.argv[1:]]))
