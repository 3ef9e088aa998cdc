"""`python3 -m piezosim.report RUN.h5`: print the metrics table and write a one-page HTML report.

The HTML file is self-contained (the figures of piezosim.plot are embedded as PNG data), so it
can be mailed or archived on its own. By default it is written beside the run file as
<run name>.html; -o chooses another path, --figures DIR also keeps the PNGs.
"""

from __future__ import annotations

import base64
import datetime
import html
import os
import sys

from . import cli
from . import plot as _plot
from .run import Metric

STAT_LABELS = [("steps", "steps"), ("rhs_evals", "rhs evaluations"),
               ("failed_steps", "failed steps"), ("resets", "resets"),
               ("instants", "instants"), ("sample_hits", "sample hits"),
               ("time_events", "time events"), ("zero_crossings", "zero crossings"),
               ("logged_rows", "logged rows"), ("dense_rows", "of them from dense output")]


def _num(v):
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


def metrics_rows(run):
    """[(block, metric, value, unit)] in file order."""
    return [(m.block, m.name, float(m), m.unit) for m in run.metrics.values()
            if isinstance(m, Metric)]


def metrics_table(run):
    """The metrics as an aligned text table (block, metric, value, unit)."""
    rows = [("block", "metric", "value", "unit")]
    rows += [(b, n, f"{v:.6g}", u) for b, n, v, u in metrics_rows(run)]
    if len(rows) == 1:
        return "  (no metrics)"
    w = [max(len(r[k]) for r in rows) for k in range(4)]
    lines = []
    for i, r in enumerate(rows):
        lines.append("  " + "  ".join([r[0].ljust(w[0]), r[1].ljust(w[1]), r[2].rjust(w[2]),
                                       r[3]]).rstrip())
        if i == 0:
            lines.append("  " + "  ".join("-" * x for x in w))
    return "\n".join(lines)


def sweep_table_text(run):
    table = run.sweep_table()
    names = table.parameters + table.metrics
    rows = [["run", "status"] + names]
    for i in range(len(table)):
        rows.append([str(table.index[i]), str(table.status[i] or "")]
                    + [f"{table[n][i]:.6g}" for n in names])
    w = [max(len(r[k]) for r in rows) for k in range(len(rows[0]))]
    out = []
    for i, r in enumerate(rows):
        out.append("  " + "  ".join(c.rjust(w[k]) if k >= 2 and i else c.ljust(w[k])
                                    for k, c in enumerate(r)).rstrip())
        if i == 0:
            out.append("  " + "  ".join("-" * x for x in w))
    return "\n".join(out)


def summary_text(run):
    """The run's status, solver statistics and metrics, as printed by the report."""
    m = run.meta
    lines = []
    head = f"piezosim {'sweep' if run.is_sweep else 'run'} {run.path}"
    if run.status:
        head += f": {run.status}"
    if m.get("t_reached") is not None and m.get("t_end") is not None:
        head += f" ({_num(m['t_reached'])} s of {_num(m['t_end'])} s"
        head += f", {m['wall_time']:.3g} s wall time)" if "wall_time" in m else ")"
    lines.append(head)
    if run.message:
        lines.append(f"  message   {run.message}")
    if m.get("scenario_path"):
        s = f"  scenario  {m['scenario_path']}"
        if m.get("overrides"):
            s += f"   overrides: {m['overrides']}"
        lines.append(s)
    if m.get("solver"):
        lines.append(f"  solver    {m['solver']}")
    stats = [f"{label} {m[k]}" for k, label in STAT_LABELS if k in m]
    if stats:
        lines.append("  " + ", ".join(stats))
    if run.signals:
        lines.append(f"  signals   {', '.join(run.signals)}")
    if run.metrics or not run.is_sweep:
        lines.append("metrics")
        lines.append(metrics_table(run))
    if run.is_sweep:
        try:
            lines.append(f"sweep ({run.run_count} runs in /runs)" if run.run_count
                         else "sweep summary")
            lines.append(sweep_table_text(run))
        except ValueError as e:
            lines.append(f"  ({e})")
    return "\n".join(lines)


# ----------------------------------------------------------------------------------------------
# HTML

_CSS = """
body { font-family: system-ui, sans-serif; max-width: 1100px; margin: 1.5em auto; color: #222; }
h1 { font-size: 1.4em; margin-bottom: 0.2em; } h2 { font-size: 1.1em; margin-top: 1.4em; }
.sub { color: #666; margin-top: 0; }
table { border-collapse: collapse; font-size: 0.92em; }
td, th { padding: 0.2em 0.8em; border-bottom: 1px solid #ddd; text-align: left; }
td.num { text-align: right; font-variant-numeric: tabular-nums; font-family: monospace; }
.status-completed { color: #1a7f37; } .status-failed, .status-incomplete { color: #cf222e; }
.figs { display: flex; flex-wrap: wrap; gap: 1em; }
figure { margin: 0; flex: 1 1 480px; } figure img { width: 100%; border: 1px solid #eee; }
figcaption { font-size: 0.85em; color: #555; text-align: center; }
pre { background: #f6f8fa; padding: 0.8em; overflow-x: auto; font-size: 0.85em; }
"""


def _table(headers, rows, numeric=()):
    h = "".join(f"<th>{html.escape(x)}</th>" for x in headers)
    body = []
    for r in rows:
        cells = []
        for k, x in enumerate(r):
            cls = ' class="num"' if k in numeric else ""
            cells.append(f"<td{cls}>{html.escape(_num(x))}</td>")
        body.append("<tr>" + "".join(cells) + "</tr>")
    return f"<table><tr>{h}</tr>{''.join(body)}</table>"


def html_report(run, figures):
    """The report as an HTML string; figures: [(name, png bytes)]."""
    m = run.meta
    status = run.status or ""
    parts = [f"<!DOCTYPE html><html><head><meta charset='utf-8'>"
             f"<title>piezosim report: {html.escape(os.path.basename(run.path))}</title>"
             f"<style>{_CSS}</style></head><body>"]
    parts.append(f"<h1>piezosim report: {html.escape(os.path.basename(run.path))}</h1>")
    sub = []
    if status:
        sub.append(f"<span class='status-{html.escape(status)}'>{html.escape(status)}</span>")
    if m.get("t_reached") is not None and m.get("t_end") is not None:
        sub.append(f"{_num(m['t_reached'])} s of {_num(m['t_end'])} s simulated")
    if m.get("scenario_path"):
        sub.append(f"scenario {html.escape(str(m['scenario_path']))}")
    if m.get("version"):
        sub.append(f"piezosim {html.escape(str(m['version']))}")
    sub.append(f"report written {datetime.datetime.now():%Y-%m-%d %H:%M}")
    parts.append(f"<p class='sub'>{' · '.join(sub)}</p>")
    if run.message:
        parts.append(f"<p><b>message:</b> {html.escape(run.message)}</p>")

    rows = metrics_rows(run)
    if rows:
        parts.append("<h2>Metrics</h2>")
        parts.append(_table(["block", "metric", "value", "unit"], rows, numeric={2}))
    if run.is_sweep:
        try:
            t = run.sweep_table()
            names = t.parameters + t.metrics
            parts.append(f"<h2>Sweep ({len(t)} runs)</h2>")
            heads = ["run", "status"] + [f"{n} [{t.units[n]}]" if t.units.get(n) else n
                                         for n in names]
            parts.append(_table(heads, [[t.index[i], t.status[i] or ""]
                                        + [float(t[n][i]) for n in names] for i in range(len(t))],
                                numeric=set(range(2, 2 + len(names)))))
        except ValueError:
            pass
    if figures:
        parts.append("<h2>Figures</h2><div class='figs'>")
        for name, data in figures:
            b64 = base64.b64encode(data).decode("ascii")
            parts.append(f"<figure><img alt='{html.escape(name)}' "
                         f"src='data:image/png;base64,{b64}'>"
                         f"<figcaption>{html.escape(name)}</figcaption></figure>")
        parts.append("</div>")
    solver = [(label, m[k]) for k, label in STAT_LABELS if k in m]
    if m.get("solver") or solver:
        parts.append("<h2>Solver</h2>")
        if m.get("solver"):
            parts.append(f"<p>{html.escape(str(m['solver']))}</p>")
        extra = [("wall time (s)", m["wall_time"])] if "wall_time" in m else []
        parts.append(_table(["statistic", "value"], solver + extra, numeric={1}))
    if run.signals:
        parts.append("<h2>Signals</h2>")
        parts.append(_table(["signal", "unit", "block type", "rows × width", "time axis",
                             "sample period (s)"],
                            [(s.name, s.unit, s.block_type, f"{s.rows} × {s.width}", s.axis or "",
                              s.sample_period) for s in run.signals.values()]))
    if run.scenario_text:
        parts.append("<h2>Scenario</h2><details><summary>the scenario as run</summary>"
                     f"<pre>{html.escape(run.scenario_text)}</pre></details>")
    parts.append("</body></html>")
    return "\n".join(parts)


# ----------------------------------------------------------------------------------------------

def _parser():
    p = cli.parser("report",
                   "Print the metrics of a piezosim run and write a one-page HTML report.")
    p.add_argument("-o", "--output", metavar="FILE.html",
                   help="the report (default: the run file with .html)")
    p.add_argument("--figures", metavar="DIR", help="also save the figures as PNGs in DIR")
    cli.add_signals(p, "figures of these signals only (as piezosim.plot --signals)")
    p.add_argument("--no-figures", action="store_true", help="a report without figures")
    p.add_argument("--text-only", action="store_true", help="print the summary, write nothing")
    return p


def _report(args):
    run = cli.open_run_file(args.run)
    print(summary_text(run))
    if args.text_only:
        return
    figs = []
    if not args.no_figures:
        folder = cli.folder(args.figures) if args.figures else None
        figs = [(name, data) for name, data, _path in
                _plot.pngs(_plot.figures(run, args.signals), folder)]
    out = args.output or os.path.splitext(args.run)[0] + ".html"
    with open(out, "w", encoding="utf-8") as f:
        f.write(html_report(run, figs))
    print(f"report    {out} ({len(figs)} figures)")


def main(argv=None):
    return cli.main("report", _parser(), argv, _report)


if __name__ == "__main__":
    sys.exit(main())
