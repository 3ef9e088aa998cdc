"""Sweep files. The sweep command is being written concurrently, so the files are assembled here
with h5py from real runs of the CLI (one per parameter combination), in the layouts a sweep file
may have:

  linked   as framework/sweep/sweep.hpp describes the sweep command's output: OUT with /scenario,
           /sweep, /summary/<column> (attributes kind, unit) and /runs/<i> an external link to
           OUT-stem.runs/<i>.h5:/, a run file with the attributes sweep_index and the parameters
  inline   /runs/<i>/… groups laid out like run files inside the sweep file, the parameter values
           as attributes of /runs/<i>, a compound /summary
  summary  only the /summary table (the runs in files of their own)
"""

import itertools
import os
import tempfile

import pzutil  # noqa: F401
from pzutil import QUICKSTART, expect_plots, module, png_size, run_cli, write_run_group

import h5py
import numpy as np

import piezosim
from piezosim import plot

KP = [1.0e5, 2.0e5, 3.0e5]
KI = [1.0e8, 5.0e8]
SWEEP = """
[sweep]
mode = "grid"
"pid.kp" = { linspace = [1e5, 3e5, 3] }
"pid.ki" = [1e8, 5e8]
"""
METRICS = ["err.max_abs_error", "err.max_error_percent", "err.rms_error", "err.samples"]


def copy_run(src_file, group, params):
    """Write the run in src_file into HDF5 group `group`, in the run layout, params as attrs."""
    r = piezosim.open(src_file)
    axis = next(iter({s.axis for s in r.signals.values()}))
    t = next(iter(r.signals.values())).t
    write_run_group(group, t,
                    {n: (s.data, s.unit, s.block_type) for n, s in r.signals.items()},
                    {n: (float(m), m.unit) for n, m in r.metrics.items()},
                    r.meta, r.scenario_text, axis=axis, plots=r.plot_kinds)
    for k, v in params.items():
        group.attrs[k] = v
    return r


class Sweep(pzutil.TempDirTest):
    @classmethod
    def setUpClass(cls):
        cls._cls_tmp = tempfile.TemporaryDirectory(prefix="pz-sweep-")
        d = cls.dir = cls._cls_tmp.name
        with open(QUICKSTART) as f:
            cls.scenario = f.read() + SWEEP
        os.makedirs(os.path.join(d, "linked.runs"))
        cls.runs = []                      # (file, params, metrics)
        for i, (kp, ki) in enumerate(itertools.product(KP, KI)):
            out = os.path.join(d, "linked.runs", f"{i}.h5")
            run_cli(cls(), QUICKSTART, out, "--set", f"pid.kp={kp}", "--set", f"pid.ki={ki}",
                    "--set", "simulation.t_end=0.1", "--set", "err.t_from=0.05")
            expect_plots(cls(), out, {"err": "tracking"})
            with h5py.File(out, "r") as f:
                metrics = {f"err.{n}": float(ds[()]) for n, ds in f["metrics/err"].items()}
            cls.runs.append((out, {"pid.kp": kp, "pid.ki": ki}, metrics))
        n = len(cls.runs)
        # a 7th run that failed without a file: only in the summary
        params = [p for _, p, _ in cls.runs] + [{"pid.kp": 9e5, "pid.ki": 5e8}]
        status = ["completed"] * n + ["failed"]
        metric = {m: [r[2][m] for r in cls.runs] + [np.nan] for m in METRICS}

        # -- linked
        cls.linked = os.path.join(d, "linked.h5")
        for i, (out, p, _) in enumerate(cls.runs):
            with h5py.File(out, "a") as f:
                f.attrs["sweep_index"] = i
                for k, v in p.items():
                    f.attrs[k] = v
        with h5py.File(cls.linked, "w") as h:
            h.create_dataset("scenario", data=cls.scenario, dtype=h5py.string_dtype())
            h.create_group("sweep").attrs["mode"] = "grid"
            for i in range(n):
                h[f"runs/{i}"] = h5py.ExternalLink(f"linked.runs/{i}.h5", "/")
            s = h.create_group("summary")

            def column(name, data, kind, unit=""):
                ds = s.create_dataset(name, data=data)
                ds.attrs["kind"], ds.attrs["units"] = kind, unit

            column("index", np.arange(n + 1), "index")
            column("status", np.array(status, dtype=h5py.string_dtype()), "status")
            column("pid.kp", [p["pid.kp"] for p in params], "parameter", "V/m")
            column("pid.ki", [p["pid.ki"] for p in params], "parameter", "V/(m·s)")
            for m in METRICS:
                column(m, metric[m], "metric", {"err.max_error_percent": "%",
                                                "err.samples": "1"}.get(m, "m"))
            column("steps", [1000] * (n + 1), "statistic")

        # -- inline
        cls.inline = os.path.join(d, "inline.h5")
        with h5py.File(cls.inline, "w") as h:
            h.create_dataset("scenario", data=cls.scenario, dtype=h5py.string_dtype())
            h.create_group("meta").attrs["status"] = "completed"
            for i, (src, p, _) in enumerate(cls.runs):
                copy_run(src, h.create_group(f"runs/{i}"), p)
            g = h.create_group(f"runs/{n}")             # the failed run: no metrics
            g.create_group("meta").attrs["status"] = "failed"
            g.attrs["pid.kp"], g.attrs["pid.ki"] = 9e5, 5e8
            dt = np.dtype([("index", "i8"), ("status", h5py.string_dtype()), ("pid.kp", "f8"),
                           ("pid.ki", "f8")] + [(m, "f8") for m in METRICS])
            rows = [(i, status[i], params[i]["pid.kp"], params[i]["pid.ki"])
                    + tuple(metric[m][i] for m in METRICS) for i in range(n + 1)]
            h.create_dataset("summary", data=np.array(rows, dtype=dt))

        # -- summary only: a group of columns without attributes
        cls.summary_only = os.path.join(d, "summary.h5")
        with h5py.File(cls.summary_only, "w") as h:
            h.create_dataset("scenario", data=cls.scenario, dtype=h5py.string_dtype())
            g = h.create_group("summary")
            g["index"] = np.arange(n + 1)
            g["pid.kp"] = [p["pid.kp"] for p in params]
            g["pid.ki"] = [p["pid.ki"] for p in params]
            for m in ("err.rms_error", "err.max_abs_error"):
                g[m] = metric[m]
        cls.params, cls.status, cls.metric = params, status, metric

    @classmethod
    def tearDownClass(cls):
        cls._cls_tmp.cleanup()

    # ------------------------------------------------------------------------------------------
    def check_runs(self, path, runs):
        self.assertEqual([r.index for r in runs[:6]], list(range(6)))
        for r, (src, params, metrics) in zip(runs, self.runs):
            self.assertEqual(r.params, params)          # sweep_index is not a parameter
            with h5py.File(src, "r") as f:
                np.testing.assert_array_equal(r["stage.y"].values, f["signals/stage/y"][:, 0])
                np.testing.assert_array_equal(r["stage.y"].t, f["time/log"][()])
                self.assertEqual(r["stage.y"].unit, "m")
            self.assertEqual({k: float(v) for k, v in r.metrics.items()}, metrics)
            self.assertEqual(r.metrics["err.rms_error"].unit, "m")
            self.assertEqual(r.status, "completed")
            self.assertEqual(r.scenario.param("pid", "kp"), params["pid.kp"])

    def check_table(self, t, units=True):
        self.assertEqual(t.parameters, ["pid.kp", "pid.ki"])
        self.assertEqual(len(t), 7)
        for i, p in enumerate(self.params):
            self.assertEqual(t["pid.kp"][i], p["pid.kp"])
            self.assertEqual(t["pid.ki"][i], p["pid.ki"])
        for m in t.metrics:
            np.testing.assert_array_equal(t[m], self.metric[m])
        if units:
            self.assertEqual(t.units["err.rms_error"], "m")
            self.assertEqual(t.status, self.status)

    def test_linked_runs(self):
        run = piezosim.open(self.linked)
        self.assertTrue(run.is_sweep)
        self.assertEqual(len(run.runs), 6)          # the failed run left no file
        self.check_runs(self.linked, run.runs)
        self.assertEqual(run.sweep_attrs["mode"], "grid")
        t = run.sweep_table()                       # from /summary: all 7 rows
        self.check_table(t)
        self.assertEqual(sorted(t.metrics), METRICS)
        self.assertEqual(t.units["pid.kp"], "V/m")
        self.assertNotIn("steps", t.metrics)        # a statistic, not a metric

    def test_linked_from_another_folder(self):
        cwd = os.getcwd()
        try:
            os.chdir(self.tmp)                      # external links resolve beside the file
            run = piezosim.open(self.linked)
            self.assertEqual(len(run.runs[3]["stage.y"].values), 2001)
        finally:
            os.chdir(cwd)

    def test_inline_runs(self):
        run = piezosim.open(self.inline)
        self.assertEqual(len(run.runs), 7)
        self.check_runs(self.inline, run.runs)
        self.assertEqual(run.runs[6].status, "failed")
        self.assertEqual(run.runs[6].signals, {})
        t = run.sweep_table()
        self.check_table(t)
        self.assertEqual(run.scenario.sweep["pid.kp"], {"linspace": [1e5, 3e5, 3]})
        np.testing.assert_array_equal(run.summary["pid.kp"], t["pid.kp"])

    def test_summary_only(self):
        run = piezosim.open(self.summary_only)
        self.assertEqual(run.runs, [])
        t = run.sweep_table()
        self.check_table(t, units=False)
        self.assertEqual(sorted(t.metrics), ["err.max_abs_error", "err.rms_error"])
        self.assertEqual(t.index, list(range(7)))
        out = self.path("fig")
        module(self, "piezosim.plot", self.summary_only, "-o", out)
        self.assertEqual(sorted(os.listdir(out)),
                         ["sweep_err_max_abs_error.png", "sweep_err_rms_error.png"])

    def test_plot_metric_against_parameter(self):
        out = self.path("fig")
        p = module(self, "piezosim.plot", self.linked, "-o", out)
        names = sorted(os.path.basename(x) for x in p.stdout.split())
        self.assertEqual(names, [f"sweep_{m.replace('.', '_')}.png" for m in METRICS])
        for n in names:
            self.assertEqual(png_size(os.path.join(out, n)), (800, 500))
        run = piezosim.open(self.linked)
        fig = plot.plot_sweep(run.sweep_table(), "err.rms_error")
        ax = fig.axes[0]
        self.assertEqual(ax.get_xlabel(), "pid.kp [kV/m]")
        self.assertEqual(ax.get_ylabel(), "err.rms_error [µm]")
        lines = {ln.get_label(): ln for ln in ax.get_lines()}
        self.assertEqual(set(lines), {"pid.ki = 1e+08", "pid.ki = 5e+08"})
        for ki, label in ((1e8, "pid.ki = 1e+08"), (5e8, "pid.ki = 5e+08")):
            mine = sorted((p["pid.kp"], self.metric["err.rms_error"][i])
                          for i, p in enumerate(self.params) if p["pid.ki"] == ki)
            np.testing.assert_array_equal(lines[label].get_xdata(), [m[0] for m in mine])
            np.testing.assert_array_equal(lines[label].get_ydata(), [m[1] for m in mine])

    def test_plot_one_run_of_the_sweep(self):
        out = self.path("fig")
        p = module(self, "piezosim.plot", self.linked, "-o", out, "--run-index", "2")
        self.assertEqual(sorted(os.path.basename(x) for x in p.stdout.split()),
                         ["phase_err.png", "tracking_err.png"])
        run = piezosim.open(self.inline).runs[2]
        fig = plot.plot_tracking(run, "err")
        with h5py.File(self.runs[2][0], "r") as f:
            ln = [x for x in fig.axes[0].get_lines() if x.get_label().startswith("stage.y")][0]
            np.testing.assert_array_equal(ln.get_ydata(), f["signals/stage/y"][:, 0])

    def test_report_prints_the_sweep(self):
        p = module(self, "piezosim.report", self.linked, "-o", self.path("s.html"))
        self.assertIn("sweep (6 runs in /runs)", p.stdout)
        self.assertIn("pid.kp", p.stdout)
        self.assertIn("failed", p.stdout)
        with open(self.path("s.html"), encoding="utf-8") as f:
            html = f.read()
        self.assertIn("Sweep (7 runs)", html)
        self.assertEqual(html.count("data:image/png;base64,"), 4)


if __name__ == "__main__":
    pzutil.main()
