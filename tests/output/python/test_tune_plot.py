"""python3 -m piezosim.plot on a `piezosim tune -o OUT.h5` file: a small real tune, then the two
PNGs of the command, and the drawn data of tune_plot.figures read back from the artists and
compared with /tune/history (read with h5py): each evaluation's objective, the best feasible
objective so far (computed here from the history, not with the module's helper) and each varied
parameter's path."""

import os
import subprocess
import tempfile
import unittest

import pzutil  # noqa: F401
from pzutil import CLI, SOURCE, module, need_cli, png_size

import h5py
import numpy as np

from piezosim import tune_plot

TUNE_PID = os.path.join(SOURCE, "scenarios", "tune_pid.toml")
EVALUATIONS = 24


class TunePlot(unittest.TestCase):
    """One small tune (in setUpClass) for both tests."""

    @classmethod
    def setUpClass(cls):
        cls._tmp = tempfile.TemporaryDirectory(prefix="pz-py-")
        cls.tmp = cls._tmp.name
        cls.out = os.path.join(cls.tmp, "t.h5")
        if not os.access(CLI, os.X_OK):
            return  # each test's need_cli says so
        # The tune_pid loop shortened to 0.12 s (the metric starts at 0.1 s), a local tune of
        # the three gains under its 5 % constraint: feasible and infeasible points both occur.
        cls.tune = subprocess.run([CLI, "tune", TUNE_PID, "--method", "local", "--max-evals",
                                   str(EVALUATIONS), "--set", "simulation.t_end=0.12", "-q",
                                   "-o", cls.out], capture_output=True, text=True, cwd=cls.tmp)

    @classmethod
    def tearDownClass(cls):
        cls._tmp.cleanup()

    def setUp(self):
        need_cli(self)
        p = self.tune
        self.assertIn(p.returncode, (0, 3), p.stdout + p.stderr)  # 3: no feasible point found
        with h5py.File(self.out, "r") as f:
            h = f["tune/history"]
            self.objective = h["objective"][()].astype(float)
            self.feasible = h["feasible"][()].astype(bool)
            self.params = {n: h[n][()].astype(float) for n in ("pid.kp", "pid.ki", "pid.kd")}
        self.assertEqual(len(self.objective), EVALUATIONS)

    def test_the_command_writes_both_figures(self):
        folder = os.path.join(self.tmp, "figs")
        p = module(self, "piezosim.plot", self.out, "-o", folder)
        written = sorted(os.path.basename(line) for line in p.stdout.split())
        self.assertEqual(written, ["tune_convergence.png", "tune_parameters.png"])
        for name in written:
            w, h = png_size(os.path.join(folder, name))
            self.assertGreater(w, 100)
            self.assertGreater(h, 100)

    def test_the_drawn_data_are_the_history(self):
        figs = dict(tune_plot.figures(self.out))
        self.assertEqual(sorted(figs), ["tune_convergence.png", "tune_parameters.png"])
        n = np.arange(EVALUATIONS)

        (ax,) = figs["tune_convergence.png"].axes
        lines = {ln.get_label(): ln for ln in ax.get_lines()}
        ok = np.isfinite(self.objective)
        evals = lines["evaluation"]
        np.testing.assert_array_equal(evals.get_xdata(), n[ok])
        np.testing.assert_array_equal(evals.get_ydata(), self.objective[ok])
        # The best feasible objective after each evaluation, from the history itself.
        expected = []
        best = np.nan
        for v, feasible in zip(self.objective, self.feasible):
            if feasible and (np.isnan(best) or v < best):
                best = v
            expected.append(best)
        best_line = lines["best feasible so far"]
        np.testing.assert_array_equal(best_line.get_xdata(), n)
        np.testing.assert_array_equal(best_line.get_ydata(), expected)
        if (~ok).any():
            np.testing.assert_array_equal(lines["failed run"].get_xdata(), n[~ok])
        else:
            self.assertNotIn("failed run", lines)

        axes = figs["tune_parameters.png"].axes
        self.assertEqual(len(axes), 3)
        for ax, name in zip(axes, ("pid.kp", "pid.ki", "pid.kd")):
            self.assertTrue(ax.get_ylabel().startswith(name), ax.get_ylabel())
            (ln,) = ax.get_lines()
            np.testing.assert_array_equal(ln.get_xdata(), n)
            np.testing.assert_array_equal(ln.get_ydata(), self.params[name])
        # The start is the scenario's gains (the history's first row is the start point).
        self.assertEqual([self.params[k][0] for k in ("pid.kp", "pid.ki", "pid.kd")],
                         [2.0e5, 5.0e8, 20.0])


if __name__ == "__main__":
    pzutil.main()
