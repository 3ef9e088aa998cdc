"""piezosim.open: signals with their time axes and units, metrics, scenario, solver statistics,
the pandas helper, and files of killed runs (SWMR)."""

import re
import signal
import subprocess
import sys
import time

import pzutil  # noqa: F401  (sets sys.path to output/python)
from pzutil import CLI, QUICKSTART, TempDirTest, run_cli

import h5py
import numpy as np

import piezosim


class OpenQuickstart(TempDirTest):
    def setUp(self):
        super().setUp()
        self.file = self.path("q.h5")
        run_cli(self, QUICKSTART, self.file)
        self.run = piezosim.open(self.file)

    def test_signals_equal_the_file(self):
        with h5py.File(self.file, "r") as f:
            # the signals: not the netCDF view's scales (/signals/width_<n>, the time axes
            # linked into each block group)
            names = [f"{b}.{p}" for b, g in f["signals"].items() if isinstance(g, h5py.Group)
                     for p, ds in g.items() if not h5py.h5ds.is_scale(ds.id)]
            self.assertEqual(sorted(self.run.signals), sorted(names))
            for name in names:
                ds = f["/signals/" + name.replace(".", "/")]
                s = self.run[name]
                np.testing.assert_array_equal(s.data, ds[()])
                np.testing.assert_array_equal(s.values, ds[:, 0])
                np.testing.assert_array_equal(s.t, ds.dims[0][0][()])   # the attached scale
                self.assertEqual(s.unit, ds.attrs["units"])
                self.assertEqual(s.block_type, ds.attrs["block_type"])
                self.assertEqual(s.sample_period, ds.attrs["sample_period"])
                self.assertEqual(s.axis_path, ds.dims[0][0].name)
                self.assertEqual((s.rows, s.width), ds.shape)
        s = self.run["stage.y"]
        self.assertEqual(s.unit, "m")
        self.assertEqual(s.axis, "log")
        self.assertEqual(len(s.t), 4001)
        self.assertAlmostEqual(s.t[-1], 0.2, places=12)
        self.assertIs(self.run.signal("stage/y"), s)
        self.assertIn("stage.y", self.run)
        np.testing.assert_array_equal(np.asarray(s), s.values)

    def test_unknown_signal_names_the_logged_ones(self):
        with self.assertRaises(KeyError) as cm:
            self.run["stage.x"]
        self.assertIn("stage.y", str(cm.exception))

    def test_metrics_with_units(self):
        with h5py.File(self.file, "r") as f:
            for name, ds in f["metrics/err"].items():
                m = self.run.metrics[f"err.{name}"]
                self.assertEqual(float(m), ds[()])
                self.assertEqual(m.unit, ds.attrs["units"])
                self.assertEqual((m.block, m.name), ("err", name))
        self.assertEqual(self.run.metrics["err.rms_error"].unit, "m")
        self.assertEqual(self.run.metrics["err.max_error_percent"].unit, "%")
        self.assertGreater(self.run.metrics["err.rms_error"] * 1e6, 1.0)    # a float
        self.assertEqual(set(self.run.metrics_of("err")),
                         {"max_abs_error", "rms_error", "max_error_percent", "samples"})

    def test_scenario_and_meta(self):
        with h5py.File(self.file, "r") as f:
            text = f["scenario"][()].decode("utf-8")
            meta = dict(f["meta"].attrs)
        self.assertEqual(self.run.scenario_text, text)
        self.assertEqual(self.run.scenario.types["stage"], "plant.second_order")
        self.assertEqual(self.run.scenario.driver("err", "r"), "ref.y")
        self.assertEqual(self.run.scenario.driver("err", "y"), "stage.y")
        self.assertEqual(self.run.scenario.connections["stage.u"], "pid.u")
        self.assertEqual(self.run.status, "completed")
        for k in ("steps", "rhs_evals", "failed_steps", "resets", "zero_crossings",
                  "time_events", "sample_hits", "instants", "logged_rows", "dense_rows", "wall_time"):
            self.assertEqual(self.run.solver[k], meta[k], k)
        self.assertEqual(self.run.solver["solver_method"], "erk")
        self.assertEqual(self.run.t_end, 0.2)
        self.assertEqual(self.run.runs, [])
        self.assertFalse(self.run.is_sweep)
        self.assertEqual(set(self.run.time), {"log"})

    def test_overrides_are_in_the_stored_scenario(self):
        out = self.path("kp.h5")
        run_cli(self, QUICKSTART, out, "--set", "pid.kp=3e5")
        r = piezosim.open(out)
        self.assertEqual(r.scenario.param("pid", "kp"), 3e5)
        self.assertIn("pid.kp", r.meta["overrides"])

    def test_a_gzip_log_reads_the_same(self):
        out = self.path("gzip.h5")
        run_cli(self, QUICKSTART, out, "--set", "log.compression=gzip", "--set", "log.level=6")
        r = piezosim.open(out)
        self.assertEqual(r.meta["compression"], "gzip 6, shuffle")
        self.assertEqual(self.run.meta["compression"], "none")
        for name in self.run.signals:
            np.testing.assert_array_equal(r[name].values, self.run[name].values)
            np.testing.assert_array_equal(r[name].t, self.run[name].t)
        with h5py.File(out, "r") as f:
            self.assertEqual(f["signals/stage/y"].compression, "gzip")
            self.assertTrue(f["signals/stage/y"].shuffle)

    def axes_run(self):
        """The quickstart with each signal logged on its own rate's axis (no [log] period)."""
        sc = self.path("axes.toml")
        with open(QUICKSTART) as f:
            head, log = f.read().split("[log]")
        log = re.sub(r"(?m)^period\s*=.*$", "", log)
        log = re.sub(r"(?m)^signals\s*=.*$", 'signals = ["ref.y", "stage.y", "pid.u", "err.e"]', log)
        text = head + "[log]" + log
        out = self.path("axes.h5")
        run_cli(self, sc, out, text=text)
        return piezosim.open(out)

    def test_at_holds_discrete_and_interpolates_continuous(self):
        r = self.axes_run()
        u, y = r["pid.u"], r["stage.y"]
        self.assertGreater(u.sample_period, 0)
        self.assertTrue(u.discrete)
        self.assertNotEqual(u.axis_path, y.axis_path)
        tq = np.array([u.t[10], u.t[10] + 0.4 * (u.t[11] - u.t[10]), u.t[11]])
        np.testing.assert_array_equal(u.at(tq), [u.values[10], u.values[10], u.values[11]])
        ty, vy = y.t, y.values
        mid = 0.5 * (ty[100] + ty[101])
        self.assertAlmostEqual(float(y.at(mid)), 0.5 * (vy[100] + vy[101]), delta=1e-18)
        # the tracking block's e = r - y on the continuous axis
        e = r["err.e"]
        np.testing.assert_allclose(e.values, r["ref.y"].at(e.t) - y.at(e.t), atol=1e-15)

    def test_aligned_puts_two_signals_on_one_axis(self):
        r = self.axes_run()
        u, y = r["pid.u"], r["stage.y"]
        self.assertNotEqual(u.axis_path, y.axis_path)
        # on the axis of the one with more rows (the second on a tie); it as logged, the other
        # through at()
        al = r.aligned("pid.u", "stage.y")
        dense = y if y.rows >= u.rows else u
        self.assertEqual(al.axis, dense.axis_path)
        np.testing.assert_array_equal(al.t, dense.t)
        np.testing.assert_array_equal(al.a, u.values if dense is u else u.at(dense.t))
        np.testing.assert_array_equal(al.b, y.values if dense is y else y.at(dense.t))
        # on the axis asked for
        t, a, b, axis = r.aligned("pid.u", "stage.y", on="pid.u")
        self.assertEqual(axis, u.axis_path)
        np.testing.assert_array_equal(t, u.t)
        np.testing.assert_array_equal(a, u.values)
        np.testing.assert_array_equal(b, y.at(u.t))
        with self.assertRaises(ValueError):
            r.aligned("pid.u", "stage.y", on="ref.y")
        # two signals on one axis: both as logged
        q = self.run.aligned("ref.y", "stage.y")
        self.assertEqual(q.axis, "/time/log")
        np.testing.assert_array_equal(q.t, self.run["stage.y"].t)
        np.testing.assert_array_equal(q.a, self.run["ref.y"].values)
        np.testing.assert_array_equal(q.b, self.run["stage.y"].values)

    def test_dataframe_helper(self):
        try:
            import pandas  # noqa: F401
        except ImportError:
            # the helper says how to get pandas
            with self.assertRaises(ImportError) as cm:
                self.run.dataframe()
            self.assertIn("apt-get install python3-pandas", str(cm.exception))
            self.skipTest("pandas is not installed (python3-pandas): checked the message only")
        df = self.run.dataframe(["ref.y", "stage.y"])
        np.testing.assert_array_equal(df.index.values, self.run["stage.y"].t)
        np.testing.assert_array_equal(df["stage.y"].values, self.run["stage.y"].values)
        self.assertEqual(df.attrs["units"]["stage.y"], "m")
        df2 = piezosim.dataframe(self.file)
        self.assertEqual(sorted(df2.columns), sorted(self.run.signals))

    def test_dataframe_message_without_pandas(self):
        saved = sys.modules.get("pandas")
        sys.modules["pandas"] = None          # makes `import pandas` raise ImportError
        try:
            with self.assertRaises(ImportError) as cm:
                self.run["stage.y"].dataframe()
            self.assertIn("apt-get install python3-pandas", str(cm.exception))
        finally:
            if saved is None:
                del sys.modules["pandas"]
            else:
                sys.modules["pandas"] = saved

    def test_missing_file(self):
        with self.assertRaises(FileNotFoundError):
            piezosim.open(self.path("nope.h5"))


class KilledRun(TempDirTest):
    """A run killed with SIGKILL leaves its file marked open for SWMR writing: h5py's normal open
    fails, piezosim.open falls back to swmr=True and reads what was flushed."""

    def test_open_a_killed_run(self):
        pzutil.need_cli(self)
        sc = self.path("long.toml")
        with open(QUICKSTART) as f:
            text = f.read().replace("t_end = 0.2 ", "t_end = 1e5")  # far longer than the test waits
        with open(sc, "w") as f:
            f.write(text)
        out = self.path("long.h5")
        p = subprocess.Popen([CLI, "run", sc, "-o", out, "--quiet"], stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)
        rows, t0 = 0, time.time()
        try:
            while time.time() - t0 < 60 and p.poll() is None:
                time.sleep(0.05)
                try:
                    with h5py.File(out, "r", swmr=True) as f:
                        rows = f["time/log"].shape[0]
                except (OSError, KeyError):
                    continue                    # not created yet, or not yet in SWMR mode
                if rows >= 2 * 4096:
                    break
        finally:
            if p.poll() is None:
                p.send_signal(signal.SIGKILL)
            p.wait()
        self.assertGreaterEqual(rows, 4096, "no rows were flushed before the kill")
        with self.assertRaises(OSError):
            h5py.File(out, "r").close()         # the normal open refuses the file
        r = piezosim.open(out)
        self.assertEqual(r.status, "running")
        y = r["stage.y"]
        self.assertGreaterEqual(y.rows, 4096)
        self.assertEqual(len(y.t), len(y.values))
        with h5py.File(out, "r", swmr=True) as f:
            n = min(f["signals/stage/y"].shape[0], f["time/log"].shape[0])
            np.testing.assert_array_equal(y.values, f["signals/stage/y"][:n, 0])
        self.assertTrue(np.all(np.diff(y.t) > 0))


if __name__ == "__main__":
    pzutil.main()
