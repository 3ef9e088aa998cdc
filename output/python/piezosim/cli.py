"""What the commands (python3 -m piezosim.plot, python3 -m piezosim.report) share: the parser
with its run-file argument and the --signals option, opening the run (or one run of a sweep), the
folder the files go into, and how a command reports: `PROG: warning: …` for a skipped figure,
`PROG: error: …` and exit status 2 for a missing file, an unknown signal or a bad value."""

from __future__ import annotations

import argparse
import os
import sys
import warnings

from .run import open as open_run

USER_ERROR = 2      # the exit status of a user error (argparse's own, for a bad option)


def program(command):
    """How the user started the command: `piezosim-plot` (the installed console script, see
    output/python/pyproject.toml) or `python3 -m piezosim.plot`."""
    started = os.path.basename(sys.argv[0]) if sys.argv and sys.argv[0] else ""
    return started if started == f"piezosim-{command}" else f"python3 -m piezosim.{command}"


def parser(command, description):
    """An ArgumentParser for the command, with the positional run file."""
    p = argparse.ArgumentParser(prog=program(command), description=description)
    p.add_argument("run", help="the run file (.h5) or a sweep file")
    return p


def add_signals(p, help):  # noqa: A002 - argparse's own keyword
    p.add_argument("--signals", nargs="+", metavar="BLOCK.PORT", help=help)


def main(command, p, argv, body):
    """Parse argv with p and call body(args); returns body's exit status (0 when it returns
    None), or USER_ERROR after printing `piezosim.<command>: error: …` for an OSError, KeyError
    or ValueError (the message of a KeyError without its quotes)."""
    args = p.parse_args(argv)
    prog = f"piezosim.{command}"
    warnings.formatwarning = lambda msg, *_a, **_k: f"{prog}: warning: {msg}\n"
    try:
        return body(args) or 0
    except (OSError, KeyError, ValueError) as e:
        msg = e.args[0] if isinstance(e, KeyError) and e.args else e
        print(f"{prog}: error: {msg}", file=sys.stderr)
        return USER_ERROR


def open_run_file(path, run_index=None):
    """The Run of a run file, or run `/runs/<run_index>` of a sweep file."""
    run = open_run(path)
    if run_index is None:
        return run
    match = [r for r in run.runs if r.index == run_index]
    if not match:
        raise ValueError(f"{path} has no run {run_index}")
    return match[0]


def folder(path):
    """Create the folder `path` (and its parents) if needed; returns path."""
    os.makedirs(path, exist_ok=True)
    return path
