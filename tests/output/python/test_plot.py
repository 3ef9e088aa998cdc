"""python3 -m piezosim.plot on real runs: the PNGs exist, are images of the expected size, and the
plotted data equal the file's (read back with h5py); the figures are the ones the blocks ask for
(attribute plot of /signals/<block>)."""

import os

import pzutil  # noqa: F401
from pzutil import (QUICKSTART, TempDirTest, expect_plots, module, png_size, run_cli,
                    write_run_group)

import h5py
import matplotlib.image
import numpy as np

import piezosim
from piezosim import analysis, plot

HYSTERESIS = """
[simulation]
t_end = 0.2

[[block]]
name = "v"
type = "trajectory.sine"
amplitude = 30.0
frequency = 10.0
offset = 30.0
phase = -1.5707963267948966

[[block]]
name = "pi"
type = "hysteresis.prandtl_ishlinskii"
thresholds = [0.0, 5.0, 10.0, 20.0, 30.0]
weights = [0.2e-6, 0.1e-6, 0.1e-6, 0.05e-6, 0.05e-6]

[connections]
pi.u = "v.y"

[log]
signals = ["v.y", "pi.y"]
period = 1e-4
"""

STAGE = """
[simulation]
t_end = {t_end}

[solver]
rtol = 1e-9
atol = 1e-15

[[block]]
name = "u"
{source}

[[block]]
name = "stage"
type = "plant.second_order"
wn = 2700.0
zeta = 0.3
gain = 1e-6

[connections]
stage.u = "u.y"

[log]
signals = ["u.y", "stage.y"]
period = 2e-5
"""

MULTISINE = """type = "trajectory.multisine"
amplitudes = [1.0, 1.0, 1.0, 1.0, 1.0]
frequencies = [20.0, 100.0, 300.0, 430.0, 800.0]
phases = [0.0, 1.0, 2.0, 3.0, 4.0]"""

CHIRP = """type = "trajectory.chirp"
f0 = 10.0
f1 = 1000.0
duration = 2.0"""


def stage_H(f):
    wn, zeta, gain = 2700.0, 0.3, 1e-6
    w = 2 * np.pi * np.asarray(f)
    return gain * wn ** 2 / (wn ** 2 - w ** 2 + 2j * zeta * wn * w)


def line(fig, label, ax=None):
    axes = fig.axes if ax is None else [fig.axes[ax]]
    for a in axes:
        for ln in a.get_lines():
            if ln.get_label() == label:
                return ln
    raise AssertionError(f"no line {label!r}; lines: "
                         + ", ".join(ln.get_label() for a in axes for ln in a.get_lines()))


class PlotTestCase(TempDirTest):
    def assertPng(self, path, size=(800, 500)):
        self.assertTrue(os.path.isfile(path), f"{path} was not written")
        self.assertGreater(os.path.getsize(path), 5000, f"{path} is suspiciously small")
        self.assertEqual(png_size(path), size)
        img = matplotlib.image.imread(path)
        self.assertEqual(img.shape[:2], (size[1], size[0]))
        self.assertGreater(float(img[..., :3].std()), 0.02, f"{path} is blank")

    def plot_cli(self, run_file, *args):
        out = self.path("fig")
        p = module(self, "piezosim.plot", run_file, "-o", out, *args)
        written = [ln.strip() for ln in p.stdout.splitlines() if ln.strip()]
        return out, {os.path.basename(w) for w in written}, written


class Quickstart(PlotTestCase):
    def setUp(self):
        super().setUp()
        self.file = self.path("q.h5")
        run_cli(self, QUICKSTART, self.file)
        expect_plots(self, self.file, {"err": "tracking"})
        self.run = piezosim.open(self.file)

    def test_cli_writes_tracking_and_phase(self):
        out, names, written = self.plot_cli(self.file)
        self.assertEqual(names, {"tracking_err.png", "phase_err.png"})
        for w in written:
            self.assertPng(w)

    def test_cli_size_and_dpi(self):
        out, names, written = self.plot_cli(self.file, "--size", "6", "4", "--dpi", "50",
                                            "--only", "tracking")
        self.assertEqual(names, {"tracking_err.png"})
        self.assertPng(written[0], (300, 200))

    def test_cli_signals(self):
        out, names, written = self.plot_cli(self.file, "--signals", "stage.y")
        self.assertEqual(names, {"signal_stage_y.png"})
        self.assertPng(written[0])
        out, names, _ = self.plot_cli(self.file, "--signals", "ref.y", "stage.y")
        self.assertEqual(names, {"tracking_err.png", "phase_err.png", "signal_ref_y.png",
                                 "signal_stage_y.png"})

    def test_cli_errors(self):
        p = module(self, "piezosim.plot", self.file, "-o", self.path("x"), "--signals", "nope.y",
                   check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("nope.y", p.stderr)
        self.assertIn("stage.y", p.stderr)           # says what is logged
        p = module(self, "piezosim.plot", self.path("missing.h5"), check=False)
        self.assertEqual(p.returncode, 2)

    def test_tracking_data_equal_the_file(self):
        fig = plot.plot_tracking(self.run, "err")
        self.assertEqual(len(fig.axes), 2)
        with h5py.File(self.file, "r") as f:
            r, y = f["signals/ref/y"], f["signals/stage/y"]
            tr, ty = r.dims[0][0][()], y.dims[0][0][()]
            ln = line(fig, "ref.y (reference)", 0)
            np.testing.assert_array_equal(ln.get_xdata(), tr)
            np.testing.assert_array_equal(ln.get_ydata(), r[:, 0])
            ln = line(fig, "stage.y (output)", 0)
            np.testing.assert_array_equal(ln.get_xdata(), ty)
            np.testing.assert_array_equal(ln.get_ydata(), y[:, 0])
            ln = line(fig, "e = ref.y - stage.y", 1)     # err.e is not logged: r - y
            np.testing.assert_array_equal(ln.get_xdata(), ty)
            np.testing.assert_array_equal(ln.get_ydata(), r[:, 0] - y[:, 0])
        self.assertEqual(fig.axes[0].get_ylabel(), "position [µm]")
        self.assertEqual(fig.axes[1].get_ylabel(), "tracking error [µm]")
        self.assertEqual(fig.axes[1].get_xlabel(), "time [ms]")
        self.assertIn("rms error", fig._suptitle.get_text())

    def test_phase_portrait_data(self):
        fig = plot.plot_phase(self.run, "err")
        with h5py.File(self.file, "r") as f:
            t = f["time/log"][()]
            e = f["signals/ref/y"][:, 0] - f["signals/stage/y"][:, 0]
        ln = line(fig, "error trajectory")
        np.testing.assert_array_equal(ln.get_xdata(), e)
        np.testing.assert_allclose(ln.get_ydata(), np.gradient(e, t), rtol=0, atol=1e-12)
        ax = fig.axes[0]
        self.assertEqual(ax.get_xlabel(), "e [µm]")
        self.assertEqual(ax.get_ylabel(), "de/dt [mm/s]")
        self.assertEqual(len(ax.patches), 0)            # no robust adaptive controller here
        fig = plot.plot_phase(self.run, "err", bounds=(2000.0, 1e-3))
        np.testing.assert_allclose(fig.axes[0].patches[0].get_xy()[:4],
                                   analysis.parallelogram(2000.0, 1e-3))

    def test_image_of_a_logged_signal(self):
        fig = plot.plot_image(self.run, "stage.y", lines=40)
        with h5py.File(self.file, "r") as f:
            y = f["signals/stage/y"][:, 0]
        img = fig.axes[0].images[0].get_array()
        np.testing.assert_array_equal(img, y[:4000].reshape(40, 100))
        out, names, written = self.plot_cli(self.file, "--signals", "stage.y", "--lines", "40",
                                            "--only", "signal")
        self.assertEqual(names, {"signal_stage_y.png"})


class Hysteresis(PlotTestCase):
    def test_loop(self):
        f = self.path("h.h5")
        run_cli(self, self.path("h.toml"), f, text=HYSTERESIS)
        expect_plots(self, f, {"pi": "hysteresis"})
        out, names, written = self.plot_cli(f)
        self.assertEqual(names, {"hysteresis_pi.png"})
        self.assertPng(written[0])
        fig = plot.plot_hysteresis(piezosim.open(f), "pi")
        with h5py.File(f, "r") as h:
            ln = line(fig, "pi.y against v.y")
            np.testing.assert_array_equal(ln.get_xdata(), h["signals/v/y"][:, 0])
            np.testing.assert_array_equal(ln.get_ydata(), h["signals/pi/y"][:, 0])
        self.assertEqual(fig.axes[0].get_ylabel(), "output pi.y [µm]")
        # a loop: on the way down the output is above the way up at the same input
        x, v = ln.get_xdata(), ln.get_ydata()
        # the first peak (the input has two, equal to rounding: either may be the larger)
        peak = np.flatnonzero(x >= x.max() - 1e-9)[0]
        up = (np.arange(len(x)) < peak) & (np.abs(x - 30) < 0.5)
        down = (np.arange(len(x)) > peak) & (np.abs(x - 30) < 0.5)
        self.assertGreater(v[down].min(), v[up].max())


    def test_inverse_model_loop(self):
        """An inverse model (input y, output u): u against the desired displacement."""
        text = HYSTERESIS.replace('type = "hysteresis.prandtl_ishlinskii"',
                                  'type = "hysteresis.modified_pi_inverse"\neta = [1.0]')
        text = text.replace('pi.u = "v.y"', 'pi.y = "v.y"').replace('"pi.y"]', '"pi.u"]')
        text = text.replace("amplitude = 30.0", "amplitude = 10e-6").replace(
            "offset = 30.0", "offset = 10e-6")
        f = self.path("inv.h5")
        run_cli(self, self.path("inv.toml"), f, text=text)
        expect_plots(self, f, {"pi": "hysteresis"})
        run = piezosim.open(f)
        self.assertEqual(plot.hysteresis_blocks(run), [("pi", "v.y", "pi.u")])
        fig = plot.plot_hysteresis(run, "pi")
        with h5py.File(f, "r") as h:
            ln = line(fig, "pi.u against v.y")
            np.testing.assert_array_equal(ln.get_xdata(), h["signals/v/y"][:, 0])
            np.testing.assert_array_equal(ln.get_ydata(), h["signals/pi/u"][:, 0])
        self.assertEqual(fig.axes[0].get_ylabel(), "output pi.u [V]")


class Bode(PlotTestCase):
    def test_multisine(self):
        f = self.path("ms.h5")
        run_cli(self, self.path("ms.toml"), f, text=STAGE.format(t_end=0.5, source=MULTISINE))
        out, names, written = self.plot_cli(f)
        self.assertEqual(names, {"bode_stage.png"})
        self.assertPng(written[0])
        run = piezosim.open(f)
        fig = plot.plot_bode(run, "u.y", "stage.y", plot.multisine_frequencies(run))
        mag, ph = line(fig, "|H|, multisine", 0), line(fig, "∠H, multisine", 1)
        with h5py.File(f, "r") as h:
            t, u, y = h["time/log"][()], h["signals/u/y"][:, 0], h["signals/stage/y"][:, 0]
        fr = analysis.multisine_response(t, u, y, [20, 100, 300, 430, 800], t_from=0.125)
        np.testing.assert_array_equal(mag.get_xdata(), [20, 100, 300, 430, 800])
        np.testing.assert_allclose(mag.get_ydata(), 20 * np.log10(np.abs(fr.H)), rtol=1e-12)
        np.testing.assert_allclose(ph.get_ydata(), np.degrees(np.unwrap(np.angle(fr.H))),
                                   rtol=1e-12)
        # and it is the plant's frequency response
        np.testing.assert_allclose(fr.H, stage_H(fr.f), rtol=1e-6)
        self.assertEqual(fig.axes[1].get_xlabel(), "frequency [Hz]")
        self.assertIn("dB re 1 m/", fig.axes[0].get_ylabel())

    def test_chirp(self):
        f = self.path("chirp.h5")
        run_cli(self, self.path("chirp.toml"), f, text=STAGE.format(t_end=2.0, source=CHIRP))
        out, names, written = self.plot_cli(f)
        self.assertEqual(names, {"bode_stage.png"})
        self.assertPng(written[0])
        run = piezosim.open(f)
        fig = plot.plot_bode(run, "u.y", "stage.y", band=(10.0, 1000.0))
        mag = line(fig, "|H|, welch", 0)
        fq = np.asarray(mag.get_xdata())
        self.assertGreaterEqual(fq.min(), 10.0)
        self.assertLessEqual(fq.max(), 1000.0)
        k = (fq > 30) & (fq < 900)
        np.testing.assert_allclose(10 ** (np.asarray(mag.get_ydata())[k] / 20),
                                   np.abs(stage_H(fq[k])), rtol=0.05)
        # the same through --bode on explicit signals
        out, names, written = self.plot_cli(f, "--bode", "u.y", "stage.y", "--only", "bode")
        self.assertEqual(names, {"bode_u_y_to_stage_y.png"})


TRACKING_SCENARIO = """
[[block]]
name = "ref"
type = "trajectory.sine"

[[block]]
name = "stage"
type = "plant.second_order"

[[block]]
name = "err"
type = "metrics.tracking_error"

[connections]
err.r = "ref.y"
err.y = "stage.y"
"""


class Synthetic(PlotTestCase):
    """Figures chosen by the blocks' attribute plot, from files written with h5py in the run
    layout: a block's image signals, the parallelogram of given bounds, kinds this plotter does
    not know, and no figure for a block that does not ask for one."""

    def tracking_file(self, name, plots, extra_scenario=""):
        """A tracking run written with h5py: ref.y, stage.y logged, err not logged."""
        f = self.path(name)
        t = np.linspace(0, 0.05, 5001)
        r = 1e-5 * np.sin(2 * np.pi * 50 * t)
        e = 2e-7 * np.exp(-t / 0.01) * np.cos(2 * np.pi * 200 * t)
        with h5py.File(f, "w") as h:
            write_run_group(h, t, {"ref.y": (r, "m", "trajectory.sine"),
                                   "stage.y": (r - e, "m", "plant.second_order")},
                            {"err.rms_error": (np.sqrt(np.mean(e ** 2)), "m")},
                            scenario=TRACKING_SCENARIO + extra_scenario, plots=plots)
        return f

    def test_figures_are_chosen_by_the_attribute(self):
        f = self.tracking_file("asked.h5", {"err": "tracking"})
        run = piezosim.open(f)
        self.assertEqual(run.plot_kinds, {"err": "tracking"})
        self.assertEqual(plot.tracking_blocks(run), [("err", "ref.y", "stage.y")])
        out, names, written = self.plot_cli(f)
        self.assertEqual(names, {"tracking_err.png", "phase_err.png"})
        # the same run without the attribute: a metrics.tracking_error block alone asks nothing
        f = self.tracking_file("not_asked.h5", None)
        run = piezosim.open(f)
        self.assertEqual(run.plot_kinds, {})
        self.assertEqual(plot.tracking_blocks(run), [])
        out, names, written = self.plot_cli(f)
        self.assertEqual(names, {"signal_ref_y.png", "signal_stage_y.png"})

    def test_unknown_kind_warns_and_plots_the_signals(self):
        f = self.tracking_file("unknown.h5", {"stage": "nyquist"})
        out = self.path("fig")
        p = module(self, "piezosim.plot", f, "-o", out)
        self.assertEqual({os.path.basename(w) for w in p.stdout.split()},
                         {"signal_ref_y.png", "signal_stage_y.png"})
        self.assertIn("piezosim.plot: warning: block stage asks for a 'nyquist' figure", p.stderr)

    def test_image_of_a_block_that_asks_for_images(self):
        f = self.path("afm.h5")
        lines, px = 16, 32
        yy, xx = np.mgrid[0:lines, 0:px]
        topo = 1e-8 * np.sin(xx / 4.0) * np.cos(yy / 3.0)
        t = np.arange(lines * px) * 1e-4
        with h5py.File(f, "w") as h:
            write_run_group(h, t, {"tip.z": (topo.ravel(), "m", "afm.cantilever"),
                                   "scan.h": (topo.ravel(), "m", "math.gain")},
                            scenario='[[block]]\nname = "tip"\ntype = "afm.cantilever"\n'
                                     f"lines = {lines}\n", plots={"tip": "image"})
            h["signals/scan/h"].attrs["image"] = lines      # any signal can ask to be an image
        out, names, written = self.plot_cli(f, "--lines", str(lines))
        self.assertEqual(names, {"image_tip_z.png", "image_scan_h.png"})
        for w in written:
            self.assertPng(w)
        # a 1-D scan needs its line count: --lines or the attribute image; a parameter of the
        # block in the scenario is not read (its name would be a guess)
        out, names, written = self.plot_cli(f)
        self.assertEqual(names, {"image_scan_h.png"})
        run = piezosim.open(f)
        fig = plot.plot_image(run, "tip.z", lines=lines)
        np.testing.assert_array_equal(fig.axes[0].images[0].get_array(), topo)
        self.assertEqual(fig.axes[1].get_ylabel(), "tip.z [nm]")       # the colour bar
        fig = plot.plot_image(run, "scan.h")
        np.testing.assert_array_equal(fig.axes[0].images[0].get_array(), topo)

    def test_parallelogram_of_given_bounds(self):
        sigma, eta1, eta2, eps = 3000.0, 2.0, 0.05, 0.02
        lam, beta = analysis.ultimate_bound(sigma, eta1, eta2, eps)
        controller = f"""
[[block]]
name = "ra"
type = "control.robust_adaptive"
sigma = {sigma}
eta1 = {eta1}
eta2 = {eta2}
epsilon = {eps}
"""
        f = self.tracking_file("ra.h5", {"err": "tracking"}, controller)
        run = piezosim.open(f)
        # no bounds are read from a controller's guessed parameters
        self.assertEqual(len(plot.plot_phase(run, "err").axes[0].patches), 0)
        fig = plot.plot_phase(run, "err", bounds=(sigma, lam, beta))
        np.testing.assert_allclose(fig.axes[0].patches[0].get_xy()[:4],
                                   analysis.parallelogram(sigma, lam))
        out, names, written = self.plot_cli(f, "--bounds", repr(sigma), repr(lam), repr(beta))
        self.assertEqual(names, {"tracking_err.png", "phase_err.png"})
        for w in written:
            self.assertPng(w)


if __name__ == "__main__":
    pzutil.main()
