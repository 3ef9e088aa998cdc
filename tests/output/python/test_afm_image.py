"""The afm_image figure: a run with an afm.image block (/images/<block>, plot = "afm_image")
opens with its image as written, and python3 -m piezosim.plot draws it from exactly those
values over the pixel centres."""

import os

import pzutil
from pzutil import TempDirTest, module, png_size, run_cli

import h5py
import matplotlib.image
import numpy as np

import piezosim
from piezosim import plot

# A triangle raster over a 5 µm grating, imaged where it is scanned: every pixel is the
# grating's height at its centre (the edges fall on pixel boundaries).
SCAN = """
[simulation]
t_end = 0.2

[[block]]
name = "ref"
type = "trajectory.raster"
fast = "triangle"
line_rate = 40.0
x_range = [0.1e-6, 9.9e-6]
y_range = [0.0, 4e-6]
lines = 8

[[block]]
name = "surface"
type = "afm.topography"
pitch = 5e-6

[[block]]
name = "img"
type = "afm.image"
pixels = [20, 8]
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
signals = ["ref.x", "ref.y"]
"""


class AfmImage(TempDirTest):
    def setUp(self):
        super().setUp()
        self.file = self.path("scan.h5")
        run_cli(self, self.path("scan.toml"), self.file, text=SCAN)

    def test_open_reads_the_image_as_written(self):
        run = piezosim.open(self.file)
        self.assertEqual(run.plot_kinds.get("img"), "afm_image")
        img = run.images["img"]
        with h5py.File(self.file, "r") as f:
            g = f["images/img"]
            self.assertEqual(g.attrs["plot"], "afm_image")
            np.testing.assert_array_equal(img.image, g["image"][()])
            np.testing.assert_array_equal(img.count, g["count"][()])
            np.testing.assert_array_equal(img.x, g["x"][()])
            self.assertEqual([d.label for d in g["image"].dims], ["y", "x"])
        self.assertEqual(img.image.shape, (8, 20))
        self.assertEqual(img.unit, "m")
        # The grating at the pixel centres (lines of 200 nm on the first half of each 5 µm).
        expected = np.where(np.mod(img.x, 5e-6) < 2.5e-6, 200e-9, 0.0)
        np.testing.assert_allclose(img.image, np.tile(expected, (8, 1)), rtol=0, atol=1e-18)
        self.assertTrue((img.count > 0).all())

    def test_figure_data_and_extent(self):
        run = piezosim.open(self.file)
        fig = plot.plot_afm_image(run, "img")
        self.assertEqual(fig.piezosim["kind"], "afm_image")
        shown = fig.axes[0].images[0]
        np.testing.assert_array_equal(np.ma.filled(shown.get_array(), np.nan),
                                      run.images["img"].image)
        # The pixels span x_range and y_range exactly: centres ± half a pixel.
        np.testing.assert_allclose(shown.get_extent(), [0.0, 10e-6, 0.0, 4e-6], atol=1e-18)
        self.assertIn("µm", fig.axes[0].get_xlabel())

    def test_empty_pixels_are_blank(self):
        with h5py.File(self.file, "r+") as f:
            f["images/img/image"][0, 0] = np.nan
            f["images/img/count"][0, 0] = 0
        fig = plot.plot_afm_image(piezosim.open(self.file), "img")
        self.assertTrue(np.ma.getmaskarray(fig.axes[0].images[0].get_array())[0, 0])
        self.assertIn("1 empty", fig.axes[0].get_title())

    def test_cli_draws_it(self):
        out = self.path("fig")
        p = module(self, "piezosim.plot", self.file, "-o", out, "--only", "afm_image")
        written = [ln.strip() for ln in p.stdout.splitlines() if ln.strip()]
        self.assertEqual({os.path.basename(w) for w in written}, {"afm_image_img.png"})
        self.assertEqual(png_size(written[0]), (800, 500))
        pixels = matplotlib.image.imread(written[0])
        self.assertGreater(float(pixels[..., :3].std()), 0.02)


if __name__ == "__main__":
    pzutil.main()
