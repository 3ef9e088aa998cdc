"""Figures of a piezosim run: `python3 -m piezosim.plot RUN.h5 [--signals ...] [-o DIR]`.

Each plot function returns a matplotlib Figure (no pyplot state, no display needed) whose lines
carry the data exactly as read from the file (in SI units; only the tick labels are scaled to a
prefix such as µm or ms, and the axis label says so). figures(run) chooses what a run shows; a
block asks for its figure in the file, by the attribute `plot` of its group /signals/<block>
(from its description, BlockDescription::plot):

    tracking_<blk>.png      reference and output, tracking error beneath   (plot = "tracking")
    phase_<blk>.png         error phase portrait de/dt against e; with --bounds, the
                            parallelogram of Eq. (3.36)                     (plot = "tracking")
    hysteresis_<blk>.png    output against input of the block               (plot = "hysteresis")
    image_<blk>_<port>.png  an image of a signal with attribute `image`, or of a block's signal
                                                                            (plot = "image")
    afm_image_<blk>.png     the image a block wrote to /images/<blk> (afm.image), over its
                            pixel centres in µm               (plot = "afm_image" on that group)
    bode_<blk>.png          Bode magnitude/phase of a plant.* / hysteresis.* block driven by a
                            chirp or multisine (or --bode IN OUT)
    sweep_<blk>_<metric>.png  a metric against the swept parameter (a sweep file)
    signal_<blk>_<port>.png time series of one signal (--signals, or when nothing else applies)
"""

from __future__ import annotations

import io
import math
import os
import re
import sys
import textwrap
import warnings

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Polygon
from matplotlib.ticker import FuncFormatter, MaxNLocator

from . import analysis, cli
from .run import Metric

SIZE = (8.0, 5.0)      # inches
DPI = 100              # so a figure is 800 x 500 pixels unless told otherwise
COLORS = {"ref": "#1f77b4", "out": "#d62728", "err": "#2ca02c", "loop": "#9467bd",
          "bound": "#ff7f0e"}
# the values of a block's attribute `plot` that this module draws (docs/postprocessing.md)
PLOT_KINDS = ("tracking", "hysteresis", "image", "afm_image")

# ----------------------------------------------------------------------------------------------
# axes with units

_PREFIXES = [(1e-15, "f"), (1e-12, "p"), (1e-9, "n"), (1e-6, "µ"), (1e-3, "m"), (1.0, ""),
             (1e3, "k"), (1e6, "M"), (1e9, "G")]
_NO_PREFIX = {"", "1", "%", "dB", "deg", "rad", "–", "-"}
# What a unit may be written with: the display prefixes above, their ASCII / Greek spellings of
# micro, and centi and deci, which are read but never shown.
_PARSE_PREFIXES = {"f": 1e-15, "p": 1e-12, "n": 1e-9, "µ": 1e-6, "μ": 1e-6, "u": 1e-6,
                   "m": 1e-3, "c": 1e-2, "d": 1e-1, "k": 1e3, "M": 1e6, "G": 1e9}
# SI units that take a prefix (checked before a prefix, so "m", "Pa" and "mol" are units).
_BASE_UNITS = {"m", "s", "g", "A", "K", "mol", "cd", "V", "N", "Hz", "W", "J", "Pa", "C", "F",
               "Ω", "ohm", "S", "T", "H", "Wb", "lm", "lx"}


def parse_unit(unit):
    """(factor, base, rest) of a unit: 'um' -> (1e-6, 'm', ''), 'mV' -> (1e-3, 'V', ''),
    'um/s' -> (1e-6, 'm', '/s'), 'm/s²' -> (1.0, 'm', '/s²'), 'V/s' -> (1.0, 'V', '/s'); a value
    in `unit` is value * factor in base + rest. None for what takes no prefix (%, dB, deg, rad,
    a power or product in the numerator, a unit it does not know)."""
    unit = (unit or "").strip()
    if unit in _NO_PREFIX or unit[0] in "/1^(":
        return None
    head, slash, tail = unit.partition("/")
    rest = slash + tail
    if any(c in head for c in "^²³·* "):
        return None
    if head in _BASE_UNITS:
        return 1.0, head, rest
    if len(head) > 1 and head[0] in _PARSE_PREFIXES and head[1:] in _BASE_UNITS:
        return _PARSE_PREFIXES[head[0]], head[1:], rest
    return None


def si_scale(unit, values):
    """(factor, shown unit) for values given in `unit`: value / factor in the shown unit.
    3e-5 m -> (1e-6, 'µm'); 0.032 um -> (1e-3, 'nm'), since 'um' is parsed into micro and metre
    (parse_unit) before the prefix is chosen. No prefix for %, dB, deg, rad or a compound unit;
    no unit or '1' with very small or large values -> (1e-6, '×1e-6')."""
    unit = unit or ""
    v = np.asarray(values, float).ravel()
    v = v[np.isfinite(v)]
    m = float(np.max(np.abs(v))) if v.size else 0.0
    if unit in ("", "1", "–", "-"):
        if m == 0.0 or 1e-2 <= m < 1e4:
            return 1.0, unit
        exp = int(np.floor(np.log10(m) / 3.0)) * 3
        return 10.0 ** exp, f"×1e{exp}"
    parsed = parse_unit(unit)
    if parsed is None or m == 0.0:
        return 1.0, unit
    given, base, rest = parsed
    m *= given                                   # the largest magnitude in the base unit
    factor, prefix = _PREFIXES[0]
    for f, p in _PREFIXES:
        if m >= f * 0.9999999:
            factor, prefix = f, p
    scale = factor / given
    return (1.0 if math.isclose(scale, 1.0) else scale), prefix + base + rest


def label_axis(axis, name, unit, values):
    """Label an x/y axis 'name [unit]', tick labels scaled to an SI prefix of the unit."""
    factor, shown = si_scale(unit, values)
    axis.set_major_locator(MaxNLocator(nbins=6, steps=[1, 2, 2.5, 5, 10]))
    if factor != 1.0:
        axis.set_major_formatter(FuncFormatter(lambda v, _pos, f=factor: f"{v / f:.6g}"))
    axis.set_label_text(f"{name} [{shown or '–'}]")
    return factor, shown


def new_figure(nrows=1, size=None, dpi=None, sharex=True, height_ratios=None):
    fig = Figure(figsize=size or SIZE, dpi=dpi or DPI, layout="constrained")
    kw = {"height_ratios": height_ratios} if height_ratios else {}
    axes = fig.subplots(nrows, 1, sharex=sharex, squeeze=False, gridspec_kw=kw)[:, 0]
    for ax in axes:
        ax.grid(True, alpha=0.3)
    return fig, list(axes)


_ABOVE = {"loc": "lower left", "bbox_to_anchor": (0.0, 1.0), "ncol": 3, "frameon": False,
          "fontsize": "small", "borderaxespad": 0.1}     # a legend in one row above the axes


def _tag(fig, kind, **info):
    fit_titles(fig)
    fig.piezosim = {"kind": kind, **info}
    return fig


def _overflow(text, canvas_width, renderer):
    """How far (pixels, > 0) a title reaches past the figure's left or right edge."""
    box = text.get_window_extent(renderer)
    return max(-box.x0, box.x1 - canvas_width, 0.0)


def fit_titles(fig, min_fontsize=7.0):
    """Keeps the figure's titles (suptitle and axes titles) on the canvas: a title that is wider
    than the figure is wrapped at spaces into as many lines as it needs, then shrunk down to
    `min_fontsize` if a word alone is still too wide. Measured on a draw (constrained layout
    places the axes only then)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    if not isinstance(fig.canvas, FigureCanvasAgg):
        FigureCanvasAgg(fig)
    titles = [t for ax in fig.axes for t in (ax.title, ax._left_title, ax._right_title)]
    if fig._suptitle is not None:
        titles.append(fig._suptitle)
    titles = [t for t in titles if t.get_text()]
    if not titles:
        return
    for _ in range(6):
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        width = fig.bbox.width
        over = [t for t in titles if _overflow(t, width, renderer) > 0.0]
        if not over:
            return
        for t in over:
            box = t.get_window_extent(renderer)
            text = " ".join(re.split(r"[ \n]+", t.get_text().strip(" \n")))
            lines = t.get_text().count("\n") + 1
            # The room a centred title has: twice the distance from its centre to the nearer edge.
            centre = 0.5 * (box.x0 + box.x1)
            room = max(2.0 * min(centre, width - centre) - 8.0, 1.0)
            per_line = max(int(len(text) * room / (box.x1 - box.x0) * lines), 1)
            wrapped = textwrap.fill(text, per_line, break_long_words=False)
            if wrapped.count("\n") + 1 > lines:
                t.set_text(wrapped)
            else:
                t.set_fontsize(max(min_fontsize, 0.9 * t.get_fontsize()))


def _fmt(m):
    if not isinstance(m, Metric):
        return str(m)
    factor, shown = si_scale(m.unit, [float(m)])
    # a no-break space: a wrapped title (fit_titles) keeps the value and its unit together
    return f"{float(m) / factor:.4g}\u00a0{shown}" if shown else f"{float(m) / factor:.4g}"


# ----------------------------------------------------------------------------------------------
# choosing signals: the blocks' plot kinds, their ports from the scenario

def blocks_to_plot(run, kind):
    """The blocks whose attribute `plot` is `kind`, in scenario order (file order without one)."""
    blocks = [b for b, k in run.plot_kinds.items() if k == kind]
    order = list(run.scenario.blocks) if run.scenario is not None else []
    return sorted(blocks, key=lambda b: order.index(b) if b in order else len(order))


def tracking_blocks(run):
    """Blocks with plot = "tracking" (inputs r and y, e.g. metrics.tracking_error) whose r and y
    drivers are both logged: [(blk, r, y)]."""
    sc = run.scenario
    out = []
    if sc is None:
        return out
    for blk in blocks_to_plot(run, "tracking"):
        r, y = sc.driver(blk, "r"), sc.driver(blk, "y")
        if r in run.signals and y in run.signals:
            out.append((blk, r, y))
    return out


def hysteresis_ports(run, block):
    """(input signal, output signal) of a hysteresis block: the driver of its input u and its
    output y; for an inverse model (input y, output u) the driver of y and its output u."""
    sc = run.scenario
    if sc is None:
        return None, None
    if sc.driver(block, "u") is not None:
        return sc.driver(block, "u"), f"{block}.y"
    if sc.driver(block, "y") is not None:
        return sc.driver(block, "y"), f"{block}.u"
    return None, None


def hysteresis_blocks(run):
    """Blocks with plot = "hysteresis" whose input (its driver) and output are logged:
    [(blk, in, out)]."""
    sc = run.scenario
    out = []
    if sc is None:
        return out
    for blk in blocks_to_plot(run, "hysteresis"):
        u, y = hysteresis_ports(run, blk)
        if u in run.signals and y in run.signals:
            out.append((blk, u, y))
    return out


def image_signals(run):
    """Signals to show as images: attribute `image` set, or logged from a block with
    plot = "image"."""
    return [s for s in run.signals.values()
            if s.attrs.get("image") not in (None, 0, "", False)
            or run.plot_kinds.get(s.block) == "image"]


def image_lines(sig, lines=None):
    """The scan-line count of an image signal: given, else its attribute `lines` or `image`
    when that is an integer > 1; None when neither says."""
    if lines:
        return int(lines)
    for key in ("lines", "image"):
        v = sig.attrs.get(key)
        if isinstance(v, (int, float, np.integer)) and not isinstance(v, bool) and v > 1:
            return int(v)
    return None


def bode_pairs(run):
    """(blk, input, output) of plant.* / hysteresis.* blocks in a run driven by a chirp or a
    multisine (a frequency-response run), with both signals logged."""
    sc = run.scenario
    if sc is None:
        return []
    if not (sc.of_type("trajectory.chirp") or sc.of_type("trajectory.multisine")):
        return []
    out = []
    for blk in sc.of_family("plant") + sc.of_family("hysteresis"):
        u, y = sc.driver(blk, "u"), f"{blk}.y"
        if u in run.signals and y in run.signals:
            out.append((blk, u, y))
    return out


def multisine_frequencies(run):
    sc = run.scenario
    if sc is None:
        return None
    f = []
    for blk in sc.of_type("trajectory.multisine"):
        f += [float(x) for x in sc.param(blk, "frequencies", []) if x > 0]
    return sorted(set(f)) or None


def chirp_band(run):
    sc = run.scenario
    if sc is None:
        return None
    band = []
    for blk in sc.of_type("trajectory.chirp"):
        band += [float(sc.param(blk, "f0", 0.0)), float(sc.param(blk, "f1", 0.0))]
    return (min(band), max(band)) if band else None


# ----------------------------------------------------------------------------------------------
# the tracking error

def tracking_error(run, block=None, r=None, y=None):
    """(t, e, unit, source): e = r - y of a tracking block, from its logged output e when it is
    logged (source 'blk.e'), else computed from the logged r and y (source 'r - y')."""
    if block is not None:
        sc = run.scenario
        r = r or sc.driver(block, "r")
        y = y or sc.driver(block, "y")
        if f"{block}.e" in run.signals:
            s = run.signal(f"{block}.e")
            return s.t, s.values, _unit_of(run, block, s, r, y), s.name
    both = run.aligned(r, y)
    return both.t, both.a - both.b, _unit_of(run, block, None, r, y), f"{r} - {y}"


def _unit_of(run, block, e_sig, r, y):
    """The unit of a tracking error: the signals' own unit, else the tracking block's `unit`
    parameter (which it applies to r and y; default m)."""
    for s in (e_sig, run.signals.get(r), run.signals.get(y)):
        if s is not None and s.unit:
            return s.unit
    if block is not None and run.scenario is not None:
        return run.scenario.param(block, "unit", "m")
    return ""


# ----------------------------------------------------------------------------------------------
# the plots

def plot_signal(run, name, size=None, dpi=None):
    """Time series of one signal (every component)."""
    s = run.signal(name)
    fig, (ax,) = new_figure(1, size, dpi)
    d = s.data
    for k in range(s.width):
        ax.plot(s.t, d[:, k], lw=1.0, label=s.name if s.width == 1 else f"{s.name}[{k}]",
                drawstyle="steps-post" if s.discrete else "default")
    label_axis(ax.xaxis, "time", "s", s.t)
    label_axis(ax.yaxis, s.name, s.unit, d)
    ax.set_title(f"{s.name} ({s.block_type})" if s.block_type else s.name)
    if s.width > 1:
        ax.legend(loc="best", fontsize="small")
    return _tag(fig, "signal", signals=[s.name])


def plot_tracking(run, block=None, r=None, y=None, size=None, dpi=None):
    """Reference and output against time, the tracking error e = r - y beneath."""
    if block is None and (r is None or y is None):
        found = tracking_blocks(run)
        if not found:
            raise ValueError(f"{run.name} has no metrics.tracking_error block with logged r, y")
        block, r, y = found[0]
    sc = run.scenario
    if block is not None:
        r = r or sc.driver(block, "r")
        y = y or sc.driver(block, "y")
    rs, ys = run.signal(r), run.signal(y)
    t_e, e, unit, source = tracking_error(run, block, r, y)
    fig, (ax1, ax2) = new_figure(2, size, dpi, height_ratios=[3, 2])
    ax1.plot(rs.t, rs.values, lw=1.2, color=COLORS["ref"], label=f"{r} (reference)")
    ax1.plot(ys.t, ys.values, lw=1.0, color=COLORS["out"], ls="--", label=f"{y} (output)")
    length = (parse_unit(unit) or (None, None, None))[1:] == ("m", "")
    label_axis(ax1.yaxis, "position" if length else "value", unit,
               np.concatenate([rs.values, ys.values]))
    ax1.legend(**_ABOVE)
    ax2.plot(t_e, e, lw=1.0, color=COLORS["err"], label=f"e = {source}" if " - " in source
             else f"{source} (e = r − y)")
    label_axis(ax2.yaxis, "tracking error", unit, e)
    label_axis(ax2.xaxis, "time", "s", t_e)
    title = f"Tracking: {r} → {y}"
    if block is not None:
        p = sc.blocks.get(block, {})
        t_from, t_to = float(p.get("t_from", 0.0)), float(p.get("t_to", math.inf))
        if t_from > t_e[0] or t_to < t_e[-1]:
            ax2.axvspan(max(t_from, t_e[0]), min(t_to, t_e[-1]), color="0.85", alpha=0.5,
                        label="metrics window")
        m = run.metrics_of(block)
        parts = [f"{k.replace('_', ' ')} {_fmt(m[k])}" for k in ("rms_error", "max_abs_error")
                 if k in m]
        if parts:
            title += f"   ({block}: " + ", ".join(parts) + ")"
    ax2.legend(**_ABOVE)
    fig.suptitle(title)
    return _tag(fig, "tracking", block=block, r=r, y=y, e=source)


def draw_parallelogram(ax, sigma, lam, beta=None, **style):
    """Draw the region |de/dt + sigma e| <= lam, |e| <= beta (Eq. 3.36) on an e–de/dt axes;
    returns the Polygon patch."""
    v = analysis.parallelogram(sigma, lam, beta)
    kw = {"closed": True, "fill": False, "edgecolor": COLORS["bound"], "lw": 1.5,
          "label": "|s| ≤ λ, |e| ≤ β (Eq. 3.36)"}
    kw.update(style)
    patch = Polygon(v, **kw)
    ax.add_patch(patch)
    ax.update_datalim(v)
    ax.autoscale_view()
    return patch


def plot_phase(run, block=None, r=None, y=None, bounds=None, t_from=None, size=None, dpi=None):
    """Error phase portrait: de/dt against e (e of a tracking block, or r - y). bounds =
    (sigma, lambda[, beta]) draws the parallelogram of Eq. (3.36)."""
    if block is None and (r is None or y is None):
        found = tracking_blocks(run)
        if not found:
            raise ValueError(f"{run.name} has no metrics.tracking_error block with logged r, y")
        block = found[0][0]
    t, e, unit, source = tracking_error(run, block, r, y)
    if t_from is not None:
        keep = t >= t_from
        t, e = t[keep], e[keep]
    t, e, de = analysis.derivative(t, e)
    fig, (ax,) = new_figure(1, size, dpi)
    ax.plot(e, de, lw=0.8, color=COLORS["loop"], label="error trajectory")
    ax.plot(e[:1], de[:1], "o", color="k", ms=4, label=f"t = {t[0]:.4g} s")
    ax.plot(e[-1:], de[-1:], "s", color="k", ms=4, label=f"t = {t[-1]:.4g} s")
    if bounds is not None:
        sigma, lam = bounds[0], bounds[1]
        beta = bounds[2] if len(bounds) > 2 else None
        draw_parallelogram(ax, sigma, lam, beta)
    label_axis(ax.xaxis, "e", unit, e)
    label_axis(ax.yaxis, "de/dt", f"{unit}/s" if unit else "1/s", de)
    ax.axhline(0, color="0.5", lw=0.5)
    ax.axvline(0, color="0.5", lw=0.5)
    ax.set_title(f"Error phase portrait: e = {source}" if " - " in source
                 else f"Error phase portrait: {source}")
    ax.legend(loc="best", fontsize="small")
    return _tag(fig, "phase", block=block, e=source, bounds=bounds)


def plot_hysteresis(run, block=None, u=None, y=None, t_from=None, size=None, dpi=None):
    """The input–output loop of a hysteresis block, output against input (y against u; u
    against y for an inverse model), or of any two signals u, y."""
    if block is not None:
        bu, by = hysteresis_ports(run, block)
        u, y = u or bu, y or by
    elif u is None or y is None:
        found = hysteresis_blocks(run)
        if not found:
            raise ValueError(f"{run.name} has no hysteresis block with logged input and output")
        block, u, y = found[0]
    us, ys = run.signal(u), run.signal(y)
    t, x, v, _ = run.aligned(u, y, on=y)
    if t_from is not None:
        keep = t >= t_from
        x, v = x[keep], v[keep]
    fig, (ax,) = new_figure(1, size, dpi)
    ax.plot(x, v, lw=1.0, color=COLORS["loop"], label=f"{y} against {u}")
    label_axis(ax.xaxis, f"input {u}", us.unit, x)
    label_axis(ax.yaxis, f"output {y}", ys.unit, v)
    typ = run.scenario.types.get(block, "") if (block and run.scenario) else ""
    ax.set_title(f"Hysteresis loop: {block} ({typ})" if block else f"{y} against {u}")
    ax.legend(loc="best", fontsize="small")
    return _tag(fig, "hysteresis", block=block, u=u, y=y)


def plot_image(run, signal, lines=None, pixels=None, retrace=False, serpentine=False,
               size=None, dpi=None):
    """An AFM image: a 2-D signal (one scan line per row) as it is, or a 1-D scan rasterised
    into `lines` lines (analysis.rasterise)."""
    s = run.signal(signal)
    if s.width > 1 and not lines:
        img = s.data
    else:
        n = image_lines(s, lines)
        if n is None:
            raise ValueError(f"{s.name}: give the number of scan lines (--lines N)")
        img = analysis.rasterise(s.values if s.width == 1 else s.data[:, 0], n, pixels,
                                 retrace, serpentine)
    fig, (ax,) = new_figure(1, size, dpi, sharex=False)
    ax.grid(False)
    im = ax.imshow(img, origin="lower", aspect="auto", cmap="afmhot", interpolation="nearest")
    cb = fig.colorbar(im, ax=ax)
    label_axis(cb.ax.yaxis, s.name, s.unit, img)
    ax.set_xlabel("fast axis [pixel]")
    ax.set_ylabel("scan line [–]")
    ax.set_title(f"Image: {s.name} ({img.shape[0]} lines × {img.shape[1]} pixels)")
    return _tag(fig, "image", signal=s.name, shape=img.shape)


def plot_afm_image(run, block, size=None, dpi=None):
    """The image block `block` wrote (/images/<block>): the values over the pixel centres as
    written (SI; the ticks scaled to µm, nm), the slow axis up, empty pixels blank."""
    img = run.images[block]
    fig, (ax,) = new_figure(1, size, dpi, sharex=False)
    ax.grid(False)
    dx = (img.x[1] - img.x[0]) if img.x.size > 1 else 1.0
    dy = (img.y[1] - img.y[0]) if img.y.size > 1 else 1.0
    extent = [img.x[0] - dx / 2, img.x[-1] + dx / 2, img.y[0] - dy / 2, img.y[-1] + dy / 2]
    im = ax.imshow(np.ma.masked_invalid(img.image), origin="lower", extent=extent,
                   aspect="equal", cmap="afmhot", interpolation="nearest")
    cb = fig.colorbar(im, ax=ax)
    label_axis(cb.ax.yaxis, "height", img.unit, img.image)
    label_axis(ax.xaxis, "x", img.x_unit, extent[:2])
    label_axis(ax.yaxis, "y", img.y_unit, extent[2:])
    ny, nx = img.image.shape
    ax.set_title(f"AFM image: {block} ({nx} × {ny} pixels, {int((img.count == 0).sum())} empty)")
    return _tag(fig, "afm_image", block=block, shape=img.image.shape)


def frequency_response(run, input, output, frequencies=None, t_from=None, nperseg=None):
    """H(f) from input to output: a multisine fit at `frequencies`, else Welch's H1 estimate.
    For a multisine fit t_from defaults to a quarter of the run (the start-up transient would
    bias the fit); Welch's estimate uses the whole run (a chirp sweeps through it)."""
    t, u, y, axis = run.aligned(input, output)
    if frequencies:
        if t_from is None:
            t_from = t[0] + 0.25 * (t[-1] - t[0])
        return analysis.multisine_response(t, u, y, frequencies, t_from)
    us = run.signal(input)
    held = us.discrete and us.axis_path != axis      # u was resampled: hold it, as it was held
    return analysis.frequency_response(t, u, y, nperseg=nperseg, t_from=t_from, hold_u=held)


def plot_bode(run, input, output, frequencies=None, band=None, t_from=None, nperseg=None,
              min_coherence=0.5, block=None, size=None, dpi=None):
    """Bode magnitude (dB) and phase (deg) of H(f) = output/input."""
    fr = frequency_response(run, input, output, frequencies, t_from, nperseg)
    keep = np.ones(len(fr.f), bool)
    if fr.coherence is not None:
        keep &= fr.coherence >= min_coherence
    if band is not None:
        keep &= (fr.f >= band[0]) & (fr.f <= band[1])
    if not keep.any():
        keep[:] = True
    f, mag, ph = fr.f[keep], fr.magnitude_db[keep], fr.phase_deg[keep]
    us, ys = run.signal(input), run.signal(output)
    ref = f"1 {ys.unit or '–'}/{us.unit or '–'}"     # – : the file gives no unit
    fig, (ax1, ax2) = new_figure(2, size, dpi)
    style = {"marker": "o", "ms": 4} if fr.method == "multisine" else {}
    ax1.semilogx(f, mag, lw=1.2, color=COLORS["ref"], label=f"|H|, {fr.method}", **style)
    ax2.semilogx(f, ph, lw=1.2, color=COLORS["out"], label=f"∠H, {fr.method}", **style)
    ax1.set_ylabel(f"|H| [dB re {ref}]")
    ax2.set_ylabel("phase [deg]")
    ax2.set_xlabel("frequency [Hz]")
    ax1.set_title(f"Bode: {output} / {input}" + (f" ({block})" if block else ""))
    decades = np.log10(f.max() / f.min()) if len(f) > 1 else 0.0
    for ax in (ax1, ax2):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(loc="best", fontsize="small")
        if decades < 2:                    # few decades: label 2 and 5 between the powers of 10
            ax.xaxis.set_minor_formatter(FuncFormatter(_minor_log_label))
    return _tag(fig, "bode", input=input, output=output, method=fr.method, response=fr)


def _minor_log_label(v, _pos):
    if v <= 0:
        return ""
    lead = v / 10 ** np.floor(np.log10(v) + 1e-12)
    return f"{v:g}" if abs(lead - 2) < 1e-6 or abs(lead - 5) < 1e-6 else ""


def plot_sweep(table, metric, parameter=None, size=None, dpi=None):
    """A metric against a swept parameter; one line per combination of the other parameters
    (a scatter when there are too many, e.g. a Monte-Carlo sweep)."""
    if not table.parameters:
        raise ValueError("the sweep has no numeric parameters")
    p = parameter or table.parameters[0]
    x = np.asarray(table[p], float)
    v = np.asarray(table[metric], float)
    others = [q for q in table.parameters if q != p]
    fig, (ax,) = new_figure(1, size, dpi)
    keys = [tuple(table[q][i] for q in others) for i in range(len(x))]
    groups = sorted(set(keys), key=lambda k: tuple(float(z) for z in k))
    members = {g: [i for i, k in enumerate(keys) if k == g] for g in groups}
    if len(groups) <= 8 and all(len({x[i] for i in m}) > 1 for m in members.values()):
        for g in groups:                   # a grid: one line per value of the others
            idx = list(members[g])
            idx.sort(key=lambda i: x[i])
            lab = ", ".join(f"{q} = {z:.4g}" for q, z in zip(others, g)) or metric
            ax.plot(x[idx], v[idx], "o-", ms=4, lw=1.2, label=lab)
    else:
        ax.plot(x, v, "o", ms=4, ls="none", label=metric)
    xs = x[np.isfinite(x)]
    if xs.size and xs.min() > 0 and xs.max() / xs.min() > 20:
        ax.set_xscale("log")
        ax.set_xlabel(f"{p} [{table.units.get(p, '–')}]")
    else:
        label_axis(ax.xaxis, p, table.units.get(p, ""), x)
    label_axis(ax.yaxis, metric, table.units.get(metric, ""), v)
    ax.set_title(f"Sweep: {metric} against {p} ({len(x)} runs)")
    ax.legend(loc="best", fontsize="small")
    return _tag(fig, "sweep", metric=metric, parameter=p)


# ----------------------------------------------------------------------------------------------
# what a run shows

def _safe(s):
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", s).strip("_")


def figures(run, signals=None, kinds=None, lines=None, pixels=None, retrace=False,
            serpentine=False, bode=None, bounds=None, t_from=None, size=None, dpi=None):
    """Yield (file name, Figure) for everything the run shows (see the module docstring).

    signals: restrict to figures that use only these signals, and add a time series of each;
    kinds: any of tracking, phase, hysteresis, image, afm_image, bode, sweep, signal. A figure that cannot
    be drawn from this run's data (a ValueError, e.g. too few samples for a Bode plot) is
    skipped with a warning; unknown signal names are a KeyError."""
    for blk, kind in run.plot_kinds.items():
        if kind not in PLOT_KINDS:
            warnings.warn(f"block {blk} asks for a {kind!r} figure, which this piezosim.plot "
                          f"does not draw (it draws {', '.join(PLOT_KINDS)})", stacklevel=2)
    made = 0
    for name, make in _planned(run, signals, kinds, lines, pixels, retrace, serpentine, bode,
                               bounds, t_from, size, dpi):
        try:
            fig = make()
        except ValueError as e:
            warnings.warn(f"{name} skipped: {e}", stacklevel=2)
            continue
        made += 1
        yield name, fig
    if made == 0 and not signals and (not kinds or "signal" in kinds):
        for n in run.signals:             # nothing else could be drawn: the time series
            yield f"signal_{_safe(n.replace('.', '_'))}.png", plot_signal(run, n, size=size,
                                                                         dpi=dpi)


def _planned(run, signals, kinds, lines, pixels, retrace, serpentine, bode, bounds, t_from,
             size, dpi):
    """(file name, a function drawing the figure) for figures()."""
    want = set(kinds) if kinds else None
    sel = None if not signals else [run.signal(s).name for s in signals]

    def ok(kind, *names):
        return (want is None or kind in want) and (sel is None or all(n in sel for n in names))

    made = set()
    kw = {"size": size, "dpi": dpi}
    both = {blk for blk, _, _ in tracking_blocks(run)}
    sc = run.scenario
    for blk in (blocks_to_plot(run, "tracking") if sc is not None else []):
        r, y = sc.driver(blk, "r"), sc.driver(blk, "y")
        if blk in both and ok("tracking", r, y):
            made |= {r, y}
            yield f"tracking_{_safe(blk)}.png", lambda: plot_tracking(run, blk, **kw)
        e = f"{blk}.e"                     # the phase portrait uses e when it is logged
        uses = (e,) if e in run.signals else (r, y)
        if (blk in both or e in run.signals) and ok("phase", *uses):
            made |= set(uses)
            yield f"phase_{_safe(blk)}.png", lambda: plot_phase(run, blk, bounds=bounds,
                                                         t_from=t_from, **kw)
    for blk, u, y in hysteresis_blocks(run):
        if ok("hysteresis", u, y):
            made |= {u, y}
            yield (f"hysteresis_{_safe(blk)}.png",
                   lambda: plot_hysteresis(run, blk, t_from=t_from, **kw))
    for s in image_signals(run):
        if ok("image", s.name) and (s.width > 1 or image_lines(s, lines)):
            made.add(s.name)
            yield (f"image_{_safe(s.block)}_{_safe(s.port)}.png",
                   lambda: plot_image(run, s.name, lines, pixels, retrace, serpentine, **kw))
    for blk in getattr(run, "images", {}):
        if run.images[blk].plot == "afm_image" and (want is None or "afm_image" in want) \
                and sel is None:
            yield f"afm_image_{_safe(blk)}.png", lambda: plot_afm_image(run, blk, **kw)
    pairs = [(None, *bode)] if bode else bode_pairs(run)
    for blk, u, y in pairs:
        if ok("bode", u, y):
            made |= {u, y}
            name = (f"bode_{_safe(blk)}.png" if blk else
                    f"bode_{_safe(u.replace('.', '_'))}_to_{_safe(y.replace('.', '_'))}.png")
            yield name, lambda: plot_bode(run, u, y, multisine_frequencies(run), chirp_band(run),
                                  t_from=t_from, block=blk, **kw)
    if run.is_sweep and (want is None or "sweep" in want):
        try:
            table = run.sweep_table()
        except ValueError:
            table = None
        if table is not None and table.parameters:
            for m in table.metrics:
                yield (f"sweep_{_safe(m.replace('.', '_'))}.png",
                       lambda: plot_sweep(table, m, **kw))
    if want is None or "signal" in want:
        rest = sel if sel is not None else ([] if made or run.is_sweep else list(run.signals))
        for n in rest:
            yield (f"signal_{_safe(n.replace('.', '_'))}.png",
                   lambda: plot_signal(run, n, **kw))


def png(fig, compact=False):
    """The figure as PNG bytes at its own size (figsize x dpi pixels). compact=True gives a
    64-colour palette PNG, about a third of the size (for documentation)."""
    buf = io.BytesIO()
    fig.savefig(buf, dpi=fig.dpi, format="png")
    if not compact:
        return buf.getvalue()
    from PIL import Image                  # a dependency of matplotlib
    buf.seek(0)
    out = io.BytesIO()
    with Image.open(buf) as im:
        im.convert("RGB").quantize(colors=64).save(out, format="PNG", optimize=True)
    return out.getvalue()


def save(fig, path, compact=False):
    """Write a figure as PNG (png()); returns path."""
    with open(path, "wb") as f:
        f.write(png(fig, compact))
    return path


def pngs(figs, folder=None, compact=False):
    """Yield (name, PNG bytes, path) for each (name, Figure) of figs, saving each in `folder`
    (path None without a folder)."""
    for name, fig in figs:
        data = png(fig, compact)
        path = None
        if folder is not None:
            path = os.path.join(folder, name)
            with open(path, "wb") as f:
                f.write(data)
        yield name, data, path


# ----------------------------------------------------------------------------------------------
# command line

def _parser():
    p = cli.parser("plot", "Write PNG figures of a piezosim run file (one figure per file).")
    cli.add_signals(p, "plot these signals (a time series each, and the figures that use only "
                       "these)")
    p.add_argument("-o", "--output", metavar="DIR",
                   help="folder for the PNGs (default: <run name>_figures)")
    p.add_argument("--only", nargs="+", metavar="KIND",
                   choices=["tracking", "phase", "hysteresis", "image", "afm_image", "bode", "sweep",
                            "signal"],
                   help="only these kinds of figure")
    p.add_argument("--run-index", type=int, metavar="I",
                   help="in a sweep file: plot run /runs/I instead of the sweep")
    p.add_argument("--bode", nargs=2, metavar=("INPUT", "OUTPUT"),
                   help="Bode plot of OUTPUT/INPUT (signals block.port)")
    p.add_argument("--lines", type=int, help="scan lines of an AFM image signal")
    p.add_argument("--pixels", type=int, help="pixels per line of an AFM image")
    p.add_argument("--retrace", action="store_true",
                   help="each AFM scan line is trace + retrace: keep the trace")
    p.add_argument("--serpentine", action="store_true",
                   help="every other AFM line is scanned backwards")
    p.add_argument("--bounds", nargs="+", type=float, metavar="X",
                   help="SIGMA LAMBDA [BETA]: draw this parallelogram on the phase portrait")
    p.add_argument("--t-from", type=float, metavar="S",
                   help="start phase portraits and loops at this time (s)")
    p.add_argument("--size", nargs=2, type=float, metavar=("W", "H"),
                   help=f"figure size in inches (default {SIZE[0]:g} {SIZE[1]:g})")
    p.add_argument("--dpi", type=int, help=f"pixels per inch (default {DPI})")
    p.add_argument("--compact", action="store_true",
                   help="64-colour PNGs, about a third of the size (for documents)")
    return p


def _plot(args):
    from . import tune_plot
    if tune_plot.is_tune_file(args.run):  # `piezosim tune -o` file: its own figures
        out = cli.folder(args.output or os.path.splitext(os.path.basename(args.run))[0] + "_figures")
        size = tuple(args.size) if args.size else None
        for _name, _data, path in pngs(tune_plot.figures(args.run, size, args.dpi), out,
                                       args.compact):
            print(path)
        return
    run = cli.open_run_file(args.run, args.run_index)
    if args.bounds is not None and len(args.bounds) not in (2, 3):
        raise ValueError("--bounds takes SIGMA LAMBDA [BETA]")
    out = cli.folder(args.output or
                     os.path.splitext(os.path.basename(args.run))[0] + "_figures")
    n = 0
    for _name, _data, path in pngs(
            figures(run, args.signals, args.only, args.lines, args.pixels, args.retrace,
                    args.serpentine, args.bode, args.bounds, args.t_from,
                    tuple(args.size) if args.size else None, args.dpi), out, args.compact):
        print(path)
        n += 1
    if n == 0:
        print(f"nothing to plot in {args.run}", file=sys.stderr)


def main(argv=None):
    return cli.main("plot", _parser(), argv, _plot)


if __name__ == "__main__":
    sys.exit(main())
