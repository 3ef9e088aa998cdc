"""docs/postprocessing.md, "The HDF5 layout", is the one statement of the files' layout: the
groups, datasets and attributes it lists (and the /meta and /sweep keys) are exactly those that
`piezosim run` (the quickstart) and `piezosim sweep` (a grid and a Monte-Carlo sweep) write —
nothing written is undocumented, nothing documented is never written."""

import os
import re
import subprocess

import pzutil
from pzutil import CLI, QUICKSTART, SOURCE, TempDirTest, need_cli, run_cli

import h5py

DOC = os.path.join(SOURCE, "docs", "postprocessing.md")

# Documented attributes that these runs may leave out: `plot` is written only for a block
# whose description asks for a figure (tests/output/hdf5_log_test.cpp checks it is written);
# /scenario's included_* only for a scenario with subsystems (tests/scenarios/
# two_axis_subsystem_test.cpp checks they are written).
MAY_BE_ABSENT = {("/signals/<block>", "plot"), ("/scenario", "included_files"),
                 ("/scenario", "included_texts")}

# A run with an image (/images/<block>, which the quickstart does not write): a raster over a
# grating into an afm.image block.
AFM = """
[simulation]
t_end = 0.05

[[block]]
name = "ref"
type = "trajectory.raster"
line_rate = 40.0
x_range = [0.0, 10e-6]
y_range = [0.0, 4e-6]
lines = 2

[[block]]
name = "surface"
type = "afm.topography"
pitch = 5e-6

[[block]]
name = "img"
type = "afm.image"
pixels = [8, 2]
x_range = [0.0, 10e-6]
y_range = [0.0, 4e-6]
period = 1e-4

[connections]
surface.x = "ref.x"
surface.y = "ref.y"
img.x = "ref.x"
img.y = "ref.y"
img.z = "surface.z"

[log]
period = 1e-3
signals = ["ref.x"]
"""

GRID = """
[sweep]
mode = "grid"
"pid.kp" = [1e5, 2e5]
"""
MONTE_CARLO = """
[sweep]
mode = "monte_carlo"
runs = 2
seed = 7
"pid.kp" = { normal = [2e5, 1e4] }
"""


def section(text, heading, level):
    """The text under `heading` up to the next heading of the same or a higher level."""
    start = text.index(heading + "\n")
    end = re.compile(rf"^#{{1,{level}}} ", re.M).search(text, start + len(heading) + 1)
    return text[start:end.start() if end else len(text)]


def table(text, first_header):
    """The rows (lists of cells) of the markdown table in text whose header starts with
    `| first_header |`."""
    lines = text.splitlines()
    for i, ln in enumerate(lines):
        if ln.startswith(f"| {first_header} |"):
            rows = []
            for row in lines[i + 2:]:
                if not row.startswith("|"):
                    break
                rows.append([c.strip() for c in row.strip("|").split("|")])
            return rows
    raise AssertionError(f"no table with header {first_header!r} in docs/postprocessing.md")


def names(cell):
    """The `name`s in a cell, apart from paths (`/meta` in "the `/meta` keys below")."""
    return [n for n in re.findall(r"`([^`]+)`", cell) if not n.startswith("/")]


def documented(part):
    """{path pattern: set of attribute names} of the path table of `part`, with the keys of
    its `/meta` or `/sweep` table as that group's attributes."""
    out = {}
    for path, _holds, attrs in table(part, "path"):
        out[path.strip("`")] = set(names(attrs))
    for group in ("/meta", "/sweep"):
        heading = f"#### `{group}`"
        if heading in part:
            out[group] |= {row[0].strip("`") for row in table(section(part, heading, 4), "key")}
    return out


# Placeholders that name dimension scales (the time axes, the width dimensions); every other
# placeholder names an object that is not one, so /signals/<block>/<port> does not match the
# time axis linked into a block group, which /signals/<block>/<axis> documents.
SCALE_PLACEHOLDERS = ("<axis>", "<n>")


def part_matches(pattern_part, name, last, is_scale):
    """Whether one documented path part (a name, `<…>`, or a name with a `<…>` in it such as
    `width_<n>`) matches one name of an object's path."""
    if "<" not in pattern_part:
        return pattern_part == name
    if last and any(p in pattern_part for p in SCALE_PLACEHOLDERS) != is_scale:
        return False
    return re.fullmatch(re.sub(r"<[^>]+>", "[^/]+", re.escape(pattern_part).replace(
        r"\<", "<").replace(r"\>", ">")), name) is not None


def pattern_of(path, patterns, is_scale=False):
    """The documented pattern that matches an object's path (<…> matches one name), or None."""
    parts = path.strip("/").split("/") if path != "/" else []
    for p in patterns:
        pp = p.strip("/").split("/") if p != "/" else []
        if len(pp) == len(parts) and all(part_matches(a, b, i == len(pp) - 1, is_scale)
                                         for i, (a, b) in enumerate(zip(pp, parts))):
            return p
    return None


def written(path, skip_attrs, skip_root=()):
    """{object path: set of attribute names} of every object in the file (external links are
    recorded, not followed), and the set of the paths that are dimension scales. skip_attrs:
    HDF5's own; skip_root: attributes of / to leave out (the swept parameters, named after
    them)."""
    out = {}
    scales = set()
    with h5py.File(path, "r") as f:
        def visit(g, name):
            out[name] = {a for a in g.attrs if a not in skip_attrs}
            if name == "/":
                out[name] -= set(skip_root)
            if not isinstance(g, h5py.Group):
                if h5py.h5ds.is_scale(g.id):
                    scales.add(name)
                return
            for key in g:
                child = f"{name.rstrip('/')}/{key}"
                if isinstance(g.get(key, getlink=True), h5py.ExternalLink):
                    out[child] = set()
                else:
                    visit(g[key], child)
        visit(f["/"], "/")
    return out, scales


class LayoutDoc(TempDirTest):
    @classmethod
    def setUpClass(cls):
        with open(DOC, encoding="utf-8") as f:
            layout = section(f.read(), "## 4. The HDF5 layout", 2)
        cls.run_doc = documented(section(layout, "### The run file", 3))
        cls.sweep_doc = documented(section(layout, "### The sweep file", 3))
        hdf5_own = [p for p in layout.split("\n\n") if p.startswith("HDF5's dimension-scale")]
        cls.hdf5_own = set(names(hdf5_own[0])) if hdf5_own else set()

    def sweep(self, name, table_text):
        need_cli(self)
        with open(QUICKSTART) as f:
            text = f.read() + table_text
        scenario = self.path(f"{name}.toml")
        with open(scenario, "w") as f:
            f.write(text.replace("t_end = 0.2", "t_end = 0.02").replace("t_from = 0.1",
                                                                           "t_from = 0.01"))
        out = self.path(f"{name}.h5")
        p = subprocess.run([CLI, "sweep", scenario, "-o", out, "--quiet", "--threads", "1"],
                           capture_output=True, text=True, cwd=self.tmp)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        with h5py.File(out, "r") as f:
            params = [p.decode() if isinstance(p, bytes) else str(p)
                      for p in f["sweep"].attrs["parameters"]]
            runs = sorted(f["runs"])
        folder = os.path.join(self.tmp, f"{name}.runs")
        return out, [os.path.join(folder, f"{i}.h5") for i in runs], params

    def check(self, doc, files):
        """Every object and attribute of files is documented in doc; everything in doc is
        written in at least one of them."""
        self.assertGreater(len(self.hdf5_own), 0, "the paragraph on HDF5's own attributes")
        seen = {p: set() for p in doc}
        for path, skip_root in files:
            objects, scales = written(path, self.hdf5_own, skip_root)
            for obj, attrs in objects.items():
                p = pattern_of(obj, doc, obj in scales)
                self.assertIsNotNone(p, f"{os.path.basename(path)}: {obj} is not documented")
                self.assertLessEqual(attrs, doc[p], f"{obj}: undocumented attributes "
                                                    f"{sorted(attrs - doc[p])}")
                seen[p] |= attrs | {None}
        for p, attrs in doc.items():
            self.assertIn(None, seen[p], f"{p} is documented but not written")
            missing = {a for a in attrs - seen[p] if (p, a) not in MAY_BE_ABSENT}
            self.assertEqual(missing, set(), f"{p}: documented but not written")

    def test_run_files(self):
        run = self.path("q.h5")
        run_cli(self, QUICKSTART, run)
        afm = self.path("afm.h5")
        run_cli(self, self.path("afm.toml"), afm, text=AFM)
        _, grid_runs, params = self.sweep("grid", GRID)
        self.assertEqual(params, ["pid.kp"])
        self.check(self.run_doc, [(run, ()), (afm, ())] + [(r, params) for r in grid_runs])
        with h5py.File(run, "r") as f:            # the keys, one by one, named in the message
            self.assertEqual(set(f["meta"].attrs), self.run_doc["/meta"])

    def test_sweep_files(self):
        grid, _, params = self.sweep("grid", GRID)
        monte_carlo, _, _ = self.sweep("mc", MONTE_CARLO)
        self.check(self.sweep_doc, [(grid, ()), (monte_carlo, ())])
        with h5py.File(monte_carlo, "r") as f:
            self.assertEqual(set(f["sweep"].attrs), self.sweep_doc["/sweep"])

    def test_the_tables_are_read(self):
        """The parser finds what the page lists (a doc edit that breaks the tables fails here,
        not silently)."""
        self.assertIn("steps", self.run_doc["/meta"])
        self.assertIn("cycle_instants", self.run_doc["/meta"])
        self.assertEqual(self.run_doc["/signals/<block>/<port>"],
                         {"units", "long_name", "block_type", "sample_period"})
        self.assertIn("seed", self.sweep_doc["/sweep"])
        self.assertEqual(self.sweep_doc["/summary/<column>"], {"kind", "units", "long_name"})
        self.assertEqual(self.run_doc["/time/<axis>"],
                         {"units", "long_name", "standard_name", "axis"})
        self.assertIn("Conventions", self.run_doc["/"])
        self.assertEqual(self.hdf5_own, {"CLASS", "NAME", "REFERENCE_LIST", "DIMENSION_LIST",
                                         "DIMENSION_LABELS"})


if __name__ == "__main__":
    pzutil.main()
