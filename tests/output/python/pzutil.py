"""Shared helpers of the Python post-processing tests (not a test itself: no test_ prefix).

ctest runs each tests/output/python/test_*.py as `/usr/bin/python3 FILE` with PYTHONPATH=<repo>/output/
python, PIEZOSIM=<built CLI>, PZ_SOURCE_DIR=<repo> and MPLBACKEND=Agg. Run by hand, the same
defaults are derived from this file's location (the CLI from build/release)."""

import os
import struct
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.environ.get("PZ_SOURCE_DIR") or os.path.dirname(os.path.dirname(os.path.dirname(HERE)))
PYDIR = os.path.join(SOURCE, "output", "python")
if PYDIR not in sys.path:
    sys.path.insert(0, PYDIR)
os.environ.setdefault("MPLBACKEND", "Agg")
CLI = os.environ.get("PIEZOSIM") or os.path.join(SOURCE, "build", "release", "piezosim")
QUICKSTART = os.path.join(SOURCE, "scenarios", "quickstart.toml")
PYTHON = sys.executable or "/usr/bin/python3"


def env():
    """The environment for a `python3 -m piezosim.…` subprocess."""
    e = dict(os.environ)
    e["PYTHONPATH"] = PYDIR + (os.pathsep + e["PYTHONPATH"] if e.get("PYTHONPATH") else "")
    e["MPLBACKEND"] = "Agg"
    return e


def need_cli(test):
    if not os.access(CLI, os.X_OK):
        if "PIEZOSIM" in os.environ:          # under ctest the CLI must be there
            test.fail(f"PIEZOSIM={CLI} is not an executable")
        test.skipTest(f"no piezosim CLI at {CLI} (set PIEZOSIM)")


def run_cli(test, scenario, out, *args, text=None, check=True):
    """Run `piezosim run SCENARIO -o OUT ARGS --quiet`; with text= the scenario is written to
    the path `scenario` first. Returns the CompletedProcess."""
    need_cli(test)
    if text is not None:
        with open(scenario, "w") as f:
            f.write(text)
    p = subprocess.run([CLI, "run", scenario, "-o", out, "--quiet", *args],
                       capture_output=True, text=True, cwd=os.path.dirname(out) or ".")
    if check and p.returncode != 0:
        test.fail(f"piezosim run {scenario} failed ({p.returncode}):\n{p.stdout}\n{p.stderr}")
    return p


def module(test, name, *args, check=True, cwd=None):
    """Run `python3 -m NAME ARGS` (e.g. piezosim.plot) and return the CompletedProcess."""
    p = subprocess.run([PYTHON, "-m", name, *args], capture_output=True, text=True, env=env(),
                       cwd=cwd)
    if check and p.returncode != 0:
        test.fail(f"python3 -m {name} {' '.join(args)} failed ({p.returncode}):\n"
                  f"{p.stdout}\n{p.stderr}")
    return p


def expect_plots(test, path, plots):
    """The figures the blocks of a CLI run file ask for, {block: kind} (attribute plot of
    /signals/<block>): where the file has the attribute it must be the expected kind; where it
    has not, it is written here.

    The CLI writes the attribute from each block type's BlockDescription::plot, for the blocks
    with a logged output; the descriptions of the built-in blocks gain their plot kinds in
    another branch, and a block none of whose outputs is logged (the quickstart's err) has no
    group until the engine declares it. Until both are in, the tests that need the figures
    of real runs get the attribute from here."""
    import h5py
    with h5py.File(path, "r+") as f:
        for block, kind in plots.items():
            g = f.require_group(f"signals/{block}")
            if "plot" in g.attrs:
                got = g.attrs["plot"]
                test.assertEqual(got.decode() if isinstance(got, bytes) else got, kind,
                                 f"{path}: /signals/{block} attribute plot")
            else:
                g.attrs["plot"] = kind


def png_size(path_or_bytes):
    """(width, height) from a PNG's IHDR chunk; fails on anything that is not a PNG."""
    if isinstance(path_or_bytes, (bytes, bytearray)):
        head = bytes(path_or_bytes[:24])
    else:
        with open(path_or_bytes, "rb") as f:
            head = f.read(24)
    if len(head) < 24 or head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        raise AssertionError(f"not a PNG: {head[:16]!r}")
    return struct.unpack(">II", head[16:24])


class TempDirTest(unittest.TestCase):
    """A test case with a fresh temporary folder self.tmp (removed afterwards)."""

    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="pz-py-")
        self.tmp = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()

    def path(self, name):
        return os.path.join(self.tmp, name)


# ----------------------------------------------------------------------------------------------
# writing run-file layout with h5py (for the sweep tests: the sweep command is written elsewhere)

def write_run_group(g, t, signals, metrics=None, meta=None, scenario=None, axis="log",
                    plots=None):
    """Lay out a run in HDF5 group g as the CLI does: /time/<axis> (a dimension scale),
    /signals/<block>/<port> [rows x width] with units, long_name, block_type, sample_period, the
    axis linked into the block group and attached to dim 0, /signals/width_<n> attached to dim 1;
    /metrics/<block>/<name> scalars with units; /meta attributes; /scenario;
    the attribute plot of /signals/<block> for the blocks in plots.

    signals: {'block.port': (values, unit, block_type)}; metrics: {'block.name': (value, unit)};
    plots: {block: kind} (a block with no logged signal still gets its group)."""
    import h5py
    import numpy as np
    tg = g.require_group("time")
    ts = tg.create_dataset(axis, data=np.asarray(t, float), maxshape=(None,))
    ts.attrs["units"] = "s"
    ts.attrs["axis"] = "T"
    ts.make_scale(axis)
    sg = g.require_group("signals")
    for name, (values, unit, btype) in signals.items():
        block, port = name.split(".")
        v = np.asarray(values, float)
        if v.ndim == 1:
            v = v[:, None]
        bg = sg.require_group(block)
        ds = bg.create_dataset(port, data=v, maxshape=(None, v.shape[1]))
        ds.attrs["units"] = unit
        ds.attrs["long_name"] = f"{name} ({btype})"
        ds.attrs["block_type"] = btype
        ds.attrs["sample_period"] = float(t[1] - t[0]) if len(t) > 1 else 0.0
        if axis not in bg:                       # the netCDF view: the axis in the block group
            bg[axis] = ts
        width = f"width_{v.shape[1]}"
        if width not in sg:
            wd = sg.create_dataset(width, shape=(v.shape[1],), dtype="f4")
            wd.make_scale("This is a netCDF dimension but not a netCDF variable. "
                          f"{v.shape[1]:10d}")
        ds.dims[0].attach_scale(ts)
        ds.dims[1].attach_scale(sg[width])
        ds.dims[0].label = "time"
        ds.dims[1].label = "component"
    for block, kind in (plots or {}).items():
        sg.require_group(block).attrs["plot"] = kind
    mg = g.require_group("metrics")
    for name, (value, unit) in (metrics or {}).items():
        block, m = name.split(".")
        ds = mg.require_group(block).create_dataset(m, data=float(value))
        ds.attrs["units"] = unit
    mt = g.require_group("meta")
    for k, v in (meta or {"status": "completed"}).items():
        mt.attrs[k] = v
    if scenario is not None:
        g.create_dataset("scenario", data=scenario, dtype=h5py.string_dtype())
    return g


def main():
    unittest.main(verbosity=2)
