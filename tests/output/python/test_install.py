"""The package installs like one: `python3 -m venv --system-site-packages .venv &&
.venv/bin/pip install ./output/python` gives `import piezosim` (from the venv, not the source
tree) and the piezosim-plot / piezosim-report console scripts, which work on a real run file."""

import os
import subprocess
import unittest

import pzutil  # noqa: F401
from pzutil import PYDIR, QUICKSTART, TempDirTest, expect_plots, run_cli


def has_venv():
    try:
        import ensurepip  # noqa: F401  (Debian: python3-venv)
        import venv  # noqa: F401
        return True
    except ImportError:
        return False


@unittest.skipUnless(has_venv(), "the venv module (Debian's python3-venv) is missing")
class Install(TempDirTest):
    def setUp(self):
        super().setUp()
        self.venv = self.path("venv")
        subprocess.run(["/usr/bin/python3", "-m", "venv", "--system-site-packages", self.venv],
                       check=True, capture_output=True)
        # The source tree stays off the path: what is imported is what pip installed.
        self.env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
        self.env["MPLBACKEND"] = "Agg"
        p = subprocess.run([self.bin("pip"), "install", "--no-input", "-q", PYDIR],
                           capture_output=True, text=True, env=self.env, cwd=self.path("."))
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)

    def bin(self, name):
        return os.path.join(self.venv, "bin", name)

    def test_import_comes_from_the_venv(self):
        p = subprocess.run([self.bin("python"), "-c", "import piezosim; print(piezosim.__file__,"
                            " piezosim.__version__)"], capture_output=True, text=True,
                           env=self.env, cwd=self.path("."))
        self.assertEqual(p.returncode, 0, p.stderr)
        where, version = p.stdout.split()
        self.assertTrue(where.startswith(os.path.realpath(self.venv)) or
                        where.startswith(self.venv), where)
        self.assertEqual(version, "0.1.0")

    def test_console_scripts_on_a_run_file(self):
        run = self.path("q.h5")
        run_cli(self, QUICKSTART, run)
        expect_plots(self, run, {"err": "tracking"})
        figures = self.path("figures")
        p = subprocess.run([self.bin("piezosim-plot"), run, "-o", figures], capture_output=True,
                           text=True, env=self.env, cwd=self.path("."))
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertTrue(any(n.endswith(".png") for n in os.listdir(figures)))
        p = subprocess.run([self.bin("piezosim-report"), "--help"], capture_output=True,
                           text=True, env=self.env)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertTrue(p.stdout.startswith("usage: piezosim-report"), p.stdout[:80])
        # A user error keeps its exit status through the console script.
        p = subprocess.run([self.bin("piezosim-report"), self.path("missing.h5")],
                           capture_output=True, text=True, env=self.env)
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)


if __name__ == "__main__":
    unittest.main()
