"""Reading piezosim run files (and sweep files) into numpy.

Their layout is stated in docs/postprocessing.md, section "The HDF5 layout". A sweep's
/runs/<index> may also be a group laid out like a run file inside the sweep file, with the run's
parameter values as its attributes.

No HDF5 handle is kept open: the structure and the small values are read when the file is opened,
the signal arrays the first time they are used (then cached). A file that is still marked as being
written (a killed run, or a run still going) is opened in SWMR read mode.
"""

from __future__ import annotations

import os
import re
import warnings
from dataclasses import dataclass
from typing import ClassVar, NamedTuple

import h5py
import numpy as np

from . import analysis
from . import scenario as _scenario

# attributes of a sweep's run group that are not swept parameters
NOT_PARAMETERS = {"sweep_index", "index", "run", "status", "message", "file", "Conventions"}

SOLVER_STATS = ("steps", "rhs_evals", "failed_steps", "resets", "zero_crossings", "time_events",
                "sample_hits", "instants", "logged_rows", "dense_rows", "wall_time")


# ----------------------------------------------------------------------------------------------
# opening

def h5open(path):
    """h5py.File(path, 'r'), or with swmr=True when the file is still marked open for writing.

    A run that was killed leaves its file flagged as open for SWMR writing; HDF5 then refuses a
    normal open ("file is already open for write ... may use h5clear") but reads it in SWMR mode.
    """
    path = os.fspath(path)
    if not os.path.exists(path):
        raise FileNotFoundError(f"no such run file: {path}")
    try:
        return h5py.File(path, "r")
    except OSError as first:
        try:
            return h5py.File(path, "r", swmr=True)
        except OSError:
            raise OSError(f"cannot open {path} as an HDF5 file (also tried SWMR read mode): "
                          f"{first}") from first


def _py(value):
    """numpy scalars / bytes from h5py attributes -> plain Python values."""
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if isinstance(value, np.ndarray):
        if value.dtype.kind in "SO":
            return [_py(v) for v in value.tolist()]
        return value
    if isinstance(value, np.generic):
        return value.item()
    return value


def _attrs(obj, skip=("DIMENSION_LIST", "DIMENSION_LABELS", "REFERENCE_LIST", "CLASS", "NAME")):
    out = {}
    for key in obj.attrs:
        if key in skip:
            continue
        try:
            out[key] = _py(obj.attrs[key])
        except (OSError, TypeError, ValueError):   # an attribute type h5py cannot read
            continue
    return out


def _plain_dimension(ds):
    """Whether ds is a netCDF dimension without a variable (a scale that holds no values)."""
    name = ds.attrs.get("NAME", b"") if h5py.h5ds.is_scale(ds.id) else b""
    if isinstance(name, bytes):
        name = name.decode("utf-8", "replace")
    return str(name).startswith("This is a netCDF dimension but not a netCDF variable")


def _text(ds):
    value = ds[()]
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if isinstance(value, np.ndarray):              # a 1-element array of strings
        return "".join(_py(v) if isinstance(v, (bytes, str)) else str(v) for v in value.ravel())
    return str(value)


# ----------------------------------------------------------------------------------------------
# signals and metrics

class Metric(float):
    """A scalar metric: a float with .unit, .block and .name (run.metrics['err.rms_error'])."""

    def __new__(cls, value, unit="", block="", name=""):
        self = super().__new__(cls, value)
        self.unit, self.block, self.name = unit, block, name
        return self

    @property
    def value(self):
        return float(self)

    def __repr__(self):
        return f"Metric({self.block}.{self.name} = {float(self):.6g} {self.unit})".replace(" )", ")")

    def __reduce__(self):
        return (Metric, (float(self), self.unit, self.block, self.name))


class Signal:
    """One logged signal /signals/<block>/<port>.

    name ('stage.y'), block, port, unit, block_type, sample_period (s; 0 continuous, -1 every
    solver step), axis (the name of its time axis, e.g. 'log'), path, rows, width, attrs.
    t: the time axis (s, 1-D); data: [rows x width]; values: data[:, 0] when width == 1.
    """

    def __init__(self, run, path, block, port, shape, attrs, axis_path):
        self._run = run
        self.path = path
        self.block, self.port = block, port
        self.name = f"{block}.{port}"
        self.rows = int(shape[0]) if len(shape) else 1
        self.width = int(shape[1]) if len(shape) > 1 else 1
        self.attrs = attrs
        self.unit = attrs.get("units", "") or ""
        self.block_type = attrs.get("block_type", "") or ""
        self.sample_period = float(attrs.get("sample_period", 0.0))
        self.axis_path = axis_path
        self.axis = axis_path.rsplit("/", 1)[-1] if axis_path else None
        self._t = self._data = None

    # -- the arrays, read on first use
    def _load(self):
        if self._data is not None:
            return
        with self._run._open() as f:
            ds = f[self.path]
            data = np.asarray(ds[()], dtype=float)
            if self.axis_path is not None:
                t = np.asarray(f[self.axis_path][()], dtype=float).ravel()
            else:
                t = None
        if data.ndim == 0:
            data = data.reshape(1, 1)
        elif data.ndim == 1:
            data = data.reshape(-1, 1)
        if t is None:
            raise ValueError(f"{self.path} in {self._run.path} has no time axis attached "
                             "(no dimension scale on dim 0)")
        n = min(len(t), data.shape[0])             # a killed run may stop between the two writes
        self._t, self._data = t[:n], data[:n]
        self.rows = n

    @property
    def t(self):
        """The time axis (s): the dimension scale attached to dim 0 of the dataset."""
        self._load()
        return self._t

    @property
    def data(self):
        """All components, [rows x width]."""
        self._load()
        return self._data

    @property
    def values(self):
        """data[:, 0] for a scalar signal (width 1), else data."""
        d = self.data
        return d[:, 0] if d.shape[1] == 1 else d

    @property
    def discrete(self):
        """True for a signal held between sample hits (a positive sample period)."""
        return self.sample_period > 0

    def at(self, t):
        """The signal at times t: held (zero-order) for a discrete signal, linear otherwise.

        Before the first sample the first value is returned, after the last the last.
        """
        t = np.asarray(t, dtype=float)
        out = analysis.sample(self.t, self.data, t.ravel(), hold=self.discrete)
        return out[:, 0].reshape(t.shape) if self.data.shape[1] == 1 else out

    def window(self, t_from=None, t_to=None):
        """(t, values) restricted to t_from <= t <= t_to."""
        t = self.t
        keep = np.ones(len(t), bool)
        if t_from is not None:
            keep &= t >= t_from
        if t_to is not None:
            keep &= t <= t_to
        return t[keep], self.values[keep]

    def dataframe(self):
        """A pandas DataFrame indexed by time (column 'block.port', or 'block.port[k]')."""
        from .frames import signal_frame
        return signal_frame(self)

    def to_xarray(self):
        """An xarray.DataArray with a 'time' coordinate and the unit in attrs['units']."""
        from .frames import signal_xarray
        return signal_xarray(self)

    def __array__(self, dtype=None):
        v = self.values
        return v.astype(dtype) if dtype is not None else v

    def __len__(self):
        return self.rows

    def __repr__(self):
        unit = f" [{self.unit}]" if self.unit else ""
        return (f"Signal({self.name}{unit}, {self.rows} x {self.width}, axis {self.axis}, "
                f"{self.block_type})")


class Aligned(NamedTuple):
    """Two signals on one time axis (Run.aligned): t (s), the values a(t) and b(t), and the path
    of the time axis used (a signal on another axis was resampled onto it)."""
    t: np.ndarray
    a: np.ndarray
    b: np.ndarray
    axis: str | None


@dataclass
class Image:
    """An image a block wrote (/images/<block>): `image` ny × nx (row j at y[j], column i at
    x[i]; NaN where no sample fell), `count` the samples behind each value."""
    DATASETS: ClassVar[tuple] = ("image", "count", "x", "y")
    block: str
    image: np.ndarray
    count: np.ndarray
    x: np.ndarray
    y: np.ndarray
    unit: str
    x_unit: str
    y_unit: str
    plot: str


# ----------------------------------------------------------------------------------------------
# runs

class Run:
    """A run file, a run inside a sweep file (/runs/<index>), or a sweep file itself.

    signals:  {'block.port': Signal}            (run['stage.y'] is run.signals['stage.y'])
    plot_kinds: {block: kind}                   the figure a block asks for (attribute plot of
                                                /signals/<block>: 'tracking', 'hysteresis', …)
    metrics:  {'block.name': Metric}            (floats with .unit)
    images:   {block: Image}                    /images/<block> (afm.image): .image (ny × nx,
                                                NaN where empty), .count, .x, .y, units, .plot
    meta:     the /meta attributes;  status, message, solver (the statistics), t_end, t_reached
    scenario_text, scenario (parsed: .blocks, .types, .connections; None if absent or invalid)
    time:     {axis name: array}
    runs:     the runs of a sweep file (a list of Run, each with .index and .params), else []
    params:   this run's swept parameter values (a run of a sweep), else {}
    summary:  the /summary table of a sweep as {column: array}, or None
    """

    def __init__(self, path, group="/", parent=None, index=None):
        self.path = os.fspath(path)
        self.group = group if group.endswith("/") else group + "/"
        self.parent = parent
        self.index = index
        self._swmr = parent._swmr if parent is not None else None
        with self._open() as f:
            g = f[self.group]
            self._read_structure(f, g)

    # -- file access: no handle is kept between calls
    def _open(self):
        if self._swmr is None:
            f = h5open(self.path)
            self._swmr = bool(getattr(f, "swmr_mode", False))
            return f
        if self._swmr:
            return h5py.File(self.path, "r", swmr=True)
        return h5py.File(self.path, "r")

    def _read_structure(self, f, g):
        # scenario
        self.scenario_text = _text(g["scenario"]) if isinstance(g.get("scenario"), h5py.Dataset) \
            else (self.parent.scenario_text if self.parent is not None else None)
        self.scenario = _scenario.parse(self.scenario_text)
        # meta
        self.meta = _attrs(g["meta"]) if "meta" in g else {}
        # Paths are kept relative to this run's group as reached from the opened file: a run of
        # a sweep may be an external link to a file of its own, where h5py's .name is the path
        # inside that file ("/signals/…", "/time/log"), not "/runs/<i>/…".
        root = g.name.rstrip("/") + "/"

        def here(name):
            return self.group + (name[len(root):] if name.startswith(root) else name.lstrip("/"))

        # time axes
        self.time_axes = {}
        if isinstance(g.get("time"), h5py.Group):
            for name, ds in g["time"].items():
                if isinstance(ds, h5py.Dataset):
                    self.time_axes[name] = f"{self.group}time/{name}"
        # signals
        self.signals = {}
        self.plot_kinds = {}
        sig = g.get("signals")
        if isinstance(sig, h5py.Group):
            for block, bg in sig.items():
                if not isinstance(bg, h5py.Group):
                    continue
                kind = _attrs(bg).get("plot")
                if isinstance(kind, str) and kind:
                    self.plot_kinds[block] = kind
                for port, ds in bg.items():
                    # A dimension scale in a block group is the netCDF view of a /time axis.
                    if not isinstance(ds, h5py.Dataset) or h5py.h5ds.is_scale(ds.id):
                        continue
                    axis = None
                    try:
                        if ds.ndim >= 1 and len(ds.dims[0]) > 0:
                            axis = here(ds.dims[0][0].name)
                    except (RuntimeError, KeyError, ValueError, OSError):
                        axis = None
                    if axis is None:                 # no scale: an axis of the same length
                        same = [p for p in self.time_axes.values() if f[p].shape[:1] == ds.shape[:1]]
                        axis = same[0] if len(same) == 1 else None
                    s = Signal(self, f"{self.group}signals/{block}/{port}", block, port, ds.shape,
                               _attrs(ds), axis)
                    self.signals[s.name] = s
        # metrics
        self.metrics = {}
        met = g.get("metrics")
        if isinstance(met, h5py.Group):
            for block, bg in met.items():
                if not isinstance(bg, h5py.Group):
                    continue
                for name, ds in bg.items():
                    if not isinstance(ds, h5py.Dataset):
                        continue
                    value = ds[()]
                    unit = _py(ds.attrs.get("units", "")) or ""
                    if np.ndim(value) == 0:
                        self.metrics[f"{block}.{name}"] = Metric(float(value), unit, block, name)
                    else:
                        self.metrics[f"{block}.{name}"] = np.asarray(value)
        # images (/images/<block>: image, count and their x, y pixel centres)
        self.images = {}
        imgs = g.get("images")
        if isinstance(imgs, h5py.Group):
            for block, bg in imgs.items():
                if not isinstance(bg, h5py.Group) or not all(k in bg for k in Image.DATASETS):
                    continue
                kind = _attrs(bg).get("plot") or ""
                if isinstance(kind, str) and kind:
                    self.plot_kinds.setdefault(block, kind)
                self.images[block] = Image(
                    block, np.asarray(bg["image"][()], dtype=float),
                    np.asarray(bg["count"][()]), np.asarray(bg["x"][()], dtype=float),
                    np.asarray(bg["y"][()], dtype=float),
                    _py(bg["image"].attrs.get("units", "")) or "",
                    _py(bg["x"].attrs.get("units", "")) or "",
                    _py(bg["y"].attrs.get("units", "")) or "", kind)
        # sweep: runs and summary
        self.params = {}
        if self.parent is not None:
            self.params = {k: v for k, v in _attrs(g).items() if k not in NOT_PARAMETERS}
        self._run_groups = []
        runs = g.get("runs")
        if isinstance(runs, h5py.Group):
            keys = []
            for k in runs:                   # a group, or an external link to a run file
                link = runs.get(k, getlink=True)
                if isinstance(link, (h5py.ExternalLink, h5py.SoftLink)) or \
                        isinstance(runs.get(k), h5py.Group):
                    keys.append(k)
            keys.sort(key=lambda k: (0, int(k)) if k.isdigit() else (1, k))
            self._run_groups = [(k, f"{self.group}runs/{k}") for k in keys]
        self.sweep_attrs = _attrs(g["sweep"]) if isinstance(g.get("sweep"), h5py.Group) or \
            isinstance(g.get("sweep"), h5py.Dataset) else {}
        self._runs = None
        self.summary = None
        self.summary_attrs = {}
        if "summary" in g:
            self.summary, self.summary_attrs = _read_table(g["summary"])

    # -- conveniences
    @property
    def name(self):
        base = os.path.basename(self.path)
        return base if self.parent is None else f"{base}:{self.group.rstrip('/')}"

    @property
    def status(self):
        return self.meta.get("status")

    @property
    def message(self):
        return self.meta.get("message", "")

    @property
    def t_end(self):
        return self.meta.get("t_end")

    @property
    def t_reached(self):
        return self.meta.get("t_reached")

    @property
    def solver(self):
        """Solver statistics from /meta: steps, rhs_evals, failed_steps, ..., wall_time, and
        the solver's description (solver, solver_method, solver_rtol, solver_atol, ...)."""
        out = {k: v for k, v in self.meta.items() if k.startswith("solver")}
        out.update({k: self.meta[k] for k in SOLVER_STATS if k in self.meta})
        return out

    @property
    def time(self):
        """{axis name: the time axis array}."""
        with self._open() as f:
            return {n: np.asarray(f[p][()], float) for n, p in self.time_axes.items()}

    @property
    def runs(self):
        """The runs of a sweep file, in index order (each a Run with .index and .params)."""
        if self._runs is None:
            runs = []
            for k, p in self._run_groups:
                try:
                    runs.append(Run(self.path, p, parent=self, index=int(k) if k.isdigit() else k))
                except (KeyError, OSError) as e:   # an external link to a missing run file
                    warnings.warn(f"{self.path}: run {k} cannot be read: {e}", stacklevel=2)
            self._runs = runs
        return self._runs

    @property
    def run_count(self):
        """The number of runs in /runs (without opening them)."""
        return len(self._run_groups)

    def run(self, i):
        """Run i of the sweep (the i-th entry of /runs), opened alone; None if unreadable."""
        if self._runs is not None:
            return self._runs[i] if i < len(self._runs) else None
        if i >= len(self._run_groups):
            return None
        k, p = self._run_groups[i]
        try:
            return Run(self.path, p, parent=self, index=int(k) if k.isdigit() else k)
        except (KeyError, OSError):
            return None

    @property
    def is_sweep(self):
        return bool(self._run_groups) or self.summary is not None

    def signal(self, name):
        """The signal 'block.port' (or 'block/port'); a KeyError lists the logged ones."""
        key = name.replace("/", ".")
        if key not in self.signals:
            raise KeyError(f"{name!r} is not logged in {self.name}; logged: "
                           + (", ".join(self.signals) or "none"))
        return self.signals[key]

    __getitem__ = signal

    def __contains__(self, name):
        return name.replace("/", ".") in self.signals

    def aligned(self, a, b, on=None):
        """Signals a and b ('block.port') on one time axis, as an Aligned (t, a, b, axis).

        on: the signal whose time axis is used; by default the denser of the two (b when both
        have as many rows). A signal on that axis gives its values as logged, the other is
        resampled onto it by Signal.at (held if discrete, linear otherwise)."""
        sa, sb = self.signal(a), self.signal(b)
        if on is None:
            base = sb if sb.rows >= sa.rows else sa
        else:
            base = self.signal(on)
            if base is not sa and base is not sb:
                raise ValueError(f"aligned({a!r}, {b!r}): on={on!r} is neither of them")
        if sa.axis_path == sb.axis_path:
            va, vb = sa.values, sb.values
            n = min(len(va), len(vb))     # a killed run may stop between two signals' rows
            return Aligned(base.t[:n], va[:n], vb[:n], base.axis_path)
        t = base.t
        va = sa.values if sa is base else sa.at(t)
        vb = sb.values if sb is base else sb.at(t)
        return Aligned(t, va, vb, base.axis_path)

    def metric(self, block, name=None):
        key = block if name is None else f"{block}.{name}"
        return self.metrics[key]

    def metrics_of(self, block):
        """{name: Metric} of one metrics block."""
        return {m.name: m for k, m in self.metrics.items()
                if isinstance(m, Metric) and m.block == block}

    def load(self):
        """Read every signal now (they are otherwise read on first use)."""
        for s in self.signals.values():
            s._load()
        return self

    def dataframe(self, signals=None):
        """A pandas DataFrame of the given signals (default all), indexed by time.

        Signals on different time axes are joined on the union of their times (NaN where a
        signal has no sample)."""
        from .frames import run_frame
        return run_frame(self, signals)

    def sweep_table(self):
        """The sweep as a SweepTable (parameters and metrics as columns, one row per run)."""
        return SweepTable.from_run(self)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False

    def close(self):
        """Nothing to close (no handle is kept); for symmetry with h5py."""

    def __repr__(self):
        kind = "sweep" if self.is_sweep else "run"
        extra = f", {len(self._run_groups)} runs" if self._run_groups else ""
        par = f", params {self.params}" if self.params else ""
        return (f"<piezosim {kind} {self.name}: status {self.status}, {len(self.signals)} signals, "
                f"{len(self.metrics)} metrics{extra}{par}>")


def open(path):  # noqa: A001 - the package's entry point, piezosim.open(path)
    """Open a piezosim run file (or sweep file) and return a Run."""
    return Run(path)


# ----------------------------------------------------------------------------------------------
# sweep tables

def _read_table(obj):
    """/summary in any of the plausible forms -> ({column: array}, attrs).

    A compound dataset (one field per column); a group of 1-D datasets (one per column); or a 2-D
    dataset with the column names in an attribute (columns, names, header or column_names)."""
    attrs = _attrs(obj)
    cols = {}
    if isinstance(obj, h5py.Group):
        for name, ds in obj.items():
            if isinstance(ds, h5py.Dataset) and not _plain_dimension(ds):
                v = ds[()]
                if isinstance(v, np.ndarray) and v.dtype.names:
                    for fld in v.dtype.names:
                        cols[fld] = _column(v[fld])
                else:
                    cols[name] = _column(v)
                    for key, value in _attrs(ds).items():   # e.g. units, kind of the column
                        attrs.setdefault(f"{name}.{key}", value)
        return cols, attrs
    v = obj[()]
    if isinstance(v, np.ndarray) and v.dtype.names:
        for fld in v.dtype.names:
            cols[fld] = _column(v[fld])
        return cols, attrs
    names = None
    for key in ("columns", "names", "header", "column_names"):
        if key in attrs:
            names = attrs[key]
            if isinstance(names, str):
                names = [s.strip() for s in re.split(r"[,\t]", names)]
            break
    v = np.atleast_2d(np.asarray(v))
    if names is None:
        names = [f"col{k}" for k in range(v.shape[1])]
    for k, n in enumerate(names[: v.shape[1]]):
        cols[str(n)] = _column(v[:, k])
    return cols, attrs


def _column(v):
    v = np.asarray(v)
    if v.dtype.kind in "SO":
        return np.array([_py(x) for x in v.tolist()], dtype=object)
    return v


class SweepTable:
    """A sweep as columns: parameters (the swept values), metrics ('block.name'), one row per run.

    columns {name: array}, parameters [names], metrics [names], units {name: unit}, index (the
    run indices), status (each run's status, None where unknown)."""

    def __init__(self, columns, parameters, metrics, units=None, index=None, status=None):
        self.columns = columns
        self.parameters = list(parameters)
        self.metrics = list(metrics)
        self.units = units or {}
        n = len(next(iter(columns.values()))) if columns else 0
        self.index = list(index) if index is not None else list(range(n))
        self.status = list(status) if status is not None else [None] * n

    def __len__(self):
        return len(self.index)

    def __getitem__(self, name):
        return self.columns[name]

    def rows(self):
        names = self.parameters + self.metrics
        return [{n: self.columns[n][i] for n in names} for i in range(len(self))]

    def dataframe(self):
        from .frames import _pandas
        pd = _pandas()
        return pd.DataFrame({n: self.columns[n] for n in self.parameters + self.metrics},
                            index=pd.Index(self.index, name="run"))

    @classmethod
    def from_run(cls, run):
        """From /summary when it names the parameters and metrics (it has a row for every run,
        also those that left no run file), else from the runs in /runs."""
        if run.summary is not None:
            table = cls._from_summary(run)
            if table.parameters and table.metrics:
                if run._run_groups and any(not table.units.get(m) for m in table.metrics):
                    first = run.run(0)
                    for m in table.metrics:      # units from a run's /metrics
                        got = first.metrics.get(m) if first is not None else None
                        if isinstance(got, Metric) and got.unit and not table.units.get(m):
                            table.units[m] = got.unit
                return table
        if run._run_groups:
            return cls._from_runs(run)
        if run.summary is not None:
            return cls._from_summary(run)
        raise ValueError(f"{run.name} is not a sweep file (no /runs and no /summary)")

    @classmethod
    def _from_runs(cls, run):
        runs = run.runs
        pnames, mnames, units = [], [], {}
        kinds = _summary_kinds(run)
        for r in runs:
            for k, v in r.params.items():
                if k not in pnames and _is_number(v) and kinds.get(k, "parameter") == "parameter":
                    pnames.append(k)
            for k, m in r.metrics.items():
                if isinstance(m, Metric):
                    if k not in mnames:
                        mnames.append(k)
                    units.setdefault(k, m.unit)
        for r in runs:                             # optional units: attribute '<param>.unit'
            for p in pnames:
                u = r.params.get(f"{p}.unit") or run.summary_attrs.get(f"{p}.unit")
                if isinstance(u, str) and u:
                    units.setdefault(p, u)
        sweep = run.scenario.sweep if run.scenario is not None else {}
        if sweep:                                  # the scenario's order where it names them
            pnames.sort(key=lambda p: list(sweep).index(p) if p in sweep else len(sweep))
        cols = {p: np.array([float(r.params.get(p, np.nan)) if _is_number(r.params.get(p))
                             else np.nan for r in runs]) for p in pnames}
        for m in mnames:
            cols[m] = np.array([float(r.metrics[m]) if isinstance(r.metrics.get(m), Metric)
                                else np.nan for r in runs])
        return cls(cols, pnames, mnames, units, [r.index for r in runs],
                   [r.status for r in runs])

    @classmethod
    def _from_summary(cls, run):
        cols = dict(run.summary)
        attrs = run.summary_attrs
        names = list(cols)
        kinds = _summary_kinds(run)
        given = attrs.get("parameters")
        if isinstance(given, str):
            given = [s.strip() for s in given.split(",") if s.strip()]
        sweep = run.scenario.sweep if run.scenario is not None else {}
        if given:
            pnames = [n for n in given if n in names]
        elif sweep:
            pnames = [n for n in sweep if n in names]          # the scenario's order
        elif kinds:
            pnames = [n for n in names if kinds.get(n) == "parameter"]
        else:                                      # metric columns look like block.name of a metric
            pnames = [n for n in names if "." in n and not _looks_like_metric(run, n)]
        skip = {"index", "run", "status", "file", "message", "error", "t_reached", "steps",
                "wall_time"}
        if kinds:
            mnames = [n for n in names if kinds.get(n) == "metric"]
        else:
            mnames = [n for n in names if n not in pnames and n not in skip
                      and np.asarray(cols[n]).dtype.kind in "fiu"]
        units = {}
        for n in names:
            u = attrs.get(f"{n}.units") or attrs.get(f"units:{n}")
            if u:
                units[n] = u
        index = cols.get("index", cols.get("run"))
        status = cols.get("status")
        return cls({n: np.asarray(cols[n], dtype=float) for n in pnames + mnames}, pnames,
                   mnames, units, None if index is None else list(index),
                   None if status is None else list(status))


def _summary_kinds(run):
    """{column: kind} from the /summary columns' `kind` attributes (parameter, metric, …)."""
    return {k[: -len(".kind")]: v for k, v in run.summary_attrs.items()
            if k.endswith(".kind") and isinstance(v, str)}


def _looks_like_metric(run, name):
    sc = run.scenario
    if sc is None:
        return False
    block = name.split(".", 1)[0]
    return sc.types.get(block, "").startswith("metrics.")


def _is_number(v):
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool)
