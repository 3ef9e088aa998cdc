"""python3 -m piezosim.report: the metrics table on stdout, a one-page HTML report with the
figures embedded; python3 -m piezosim prints the same summary."""

import base64
import os
import re

import pzutil  # noqa: F401
from pzutil import QUICKSTART, TempDirTest, expect_plots, module, png_size, run_cli

import h5py

import piezosim
from piezosim import report


class Report(TempDirTest):
    def setUp(self):
        super().setUp()
        self.file = self.path("q.h5")
        run_cli(self, QUICKSTART, self.file)
        expect_plots(self, self.file, {"err": "tracking"})

    def test_report(self):
        p = module(self, "piezosim.report", self.file)
        out = p.stdout
        self.assertIn("completed", out)
        with h5py.File(self.file, "r") as f:
            for name, ds in f["metrics/err"].items():
                row = re.search(rf"^\s*err\s+{name}\s+(\S+)\s+(\S+)\s*$", out, re.M)
                self.assertIsNotNone(row, f"no row for {name} in\n{out}")
                self.assertAlmostEqual(float(row.group(1)), ds[()], delta=abs(ds[()]) * 1e-5)
                self.assertEqual(row.group(2), ds.attrs["units"])
            steps = int(f["meta"].attrs["steps"])
        self.assertIn(f"steps {steps},", out)
        html_path = self.path("q.html")                  # default: beside the run file
        self.assertTrue(os.path.isfile(html_path))
        self.assertIn(html_path, out)
        with open(html_path, encoding="utf-8") as f:
            html = f.read()
        self.assertTrue(html.startswith("<!DOCTYPE html>"))
        for name in ("rms_error", "max_abs_error", "exact discretisation", "tracking_err.png",
                     "phase_err.png", "plant.second_order"):
            self.assertIn(name, html)
        self.assertIn("pid.r   = &quot;ref.y&quot;", html)        # the scenario, escaped
        images = re.findall(r"data:image/png;base64,([A-Za-z0-9+/=]+)", html)
        self.assertEqual(len(images), 2)
        for b64 in images:
            self.assertEqual(png_size(base64.b64decode(b64)), (800, 500))

    def test_output_path_and_figures_folder(self):
        out = self.path("r/report.html")
        os.makedirs(os.path.dirname(out))
        figs = self.path("figs")
        module(self, "piezosim.report", self.file, "-o", out, "--figures", figs)
        self.assertTrue(os.path.isfile(out))
        self.assertEqual(sorted(os.listdir(figs)), ["phase_err.png", "tracking_err.png"])
        for n in os.listdir(figs):
            self.assertEqual(png_size(os.path.join(figs, n)), (800, 500))

    def test_text_only_and_package_main(self):
        p = module(self, "piezosim.report", self.file, "--text-only")
        self.assertIn("rms_error", p.stdout)
        self.assertFalse(os.path.exists(self.path("q.html")))
        p2 = module(self, "piezosim", self.file)
        self.assertEqual(p.stdout, p2.stdout)
        self.assertEqual(report.summary_text(piezosim.open(self.file)) + "\n", p.stdout)

    def test_missing_file(self):
        p = module(self, "piezosim.report", self.path("none.h5"), check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("none.h5", p.stderr)


if __name__ == "__main__":
    pzutil.main()
