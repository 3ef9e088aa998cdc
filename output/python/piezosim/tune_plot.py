"""Figures of a `piezosim tune -o OUT.h5` file (docs/tuning.md): the convergence (every
evaluation's objective and the best feasible so far) and each varied parameter's path over the
evaluations. `python3 -m piezosim.plot OUT.h5` draws them for a tune file."""

import h5py
import numpy as np


def is_tune_file(path):
    """True when `path` is an HDF5 file with a /tune/history group."""
    try:
        with h5py.File(path, "r") as f:
            return "tune" in f and "history" in f["tune"]
    except OSError:
        return False


def _text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def read_history(path):
    """The history as a dict: objective, feasible, parameters {name: (values, units)}, and the
    /tune attributes (objective name, sense)."""
    with h5py.File(path, "r") as f:
        t = f["tune"]
        h = t["history"]
        names = [_text(n) for n in t.attrs["parameters"]]
        return {
            "objective_name": _text(t.attrs["objective"]),
            "sense": _text(t.attrs["sense"]),
            "objective": h["objective"][()].astype(float),
            "objective_units": _text(h["objective"].attrs.get("units", "")),
            "feasible": h["feasible"][()].astype(bool),
            "parameters": {n: (h[n][()].astype(float), _text(h[n].attrs.get("units", "")))
                           for n in names},
        }


def best_so_far(objective, feasible, maximize=False):
    """The best feasible objective up to each evaluation (nan before the first feasible one)."""
    out = np.full(len(objective), np.nan)
    best = np.nan
    for i, (v, ok) in enumerate(zip(objective, feasible)):
        if ok and np.isfinite(v) and (np.isnan(best) or (v > best if maximize else v < best)):
            best = v
        out[i] = best
    return out


def figures(path, size=None, dpi=None):
    """Yield (file name, Figure): tune_convergence.png and tune_parameters.png."""
    from . import plot  # the figure conventions (sizes, SI prefixes) are plot.py's
    h = read_history(path)
    n = np.arange(len(h["objective"]))
    obj = h["objective"]
    ok = np.isfinite(obj)

    def convergence():
        fig, (ax,) = plot.new_figure(1, size, dpi)
        best = best_so_far(obj, h["feasible"], h["sense"] == "maximize")
        ax.plot(n[ok], obj[ok], ".", color="0.6", label="evaluation")
        ax.plot(n, best, "-", color="C0", label="best feasible so far")
        if (~ok).any():
            lo = np.nanmin(obj[ok]) if ok.any() else 0.0
            ax.plot(n[~ok], np.full((~ok).sum(), lo), "x", color="C3", label="failed run")
        if ok.any() and np.all(obj[ok] > 0):
            ax.set_yscale("log")
        ax.set_xlabel("evaluation")
        unit = h["objective_units"]
        ax.set_ylabel(h["objective_name"] + (f" ({unit})" if unit and unit != "1" else ""))
        ax.legend(loc="best")
        fig.suptitle(f"tune: {h['sense']} {h['objective_name']}")
        plot._tag(fig, "tune_convergence")
        return fig

    def parameters():
        params = h["parameters"]
        fig, axes = plot.new_figure(len(params), size, dpi)
        for ax, (name, (values, unit)) in zip(np.atleast_1d(axes), params.items()):
            ax.plot(n, values, ".-", lw=0.6, ms=2)
            ax.set_ylabel(name + (f" ({unit})" if unit and unit != "1" else ""))
        np.atleast_1d(axes)[-1].set_xlabel("evaluation")
        plot._tag(fig, "tune_parameters")
        return fig

    yield "tune_convergence.png", convergence()
    yield "tune_parameters.png", parameters()
