"""The figures read units right (issue 16): a unit is parsed into a prefix and a base unit before
the display prefix is chosen ('um' is micro-metre, not a base unit 'um' to prefix with milli),
so a run written in µm and the same run written in m give the same labels; and no text of any
figure kind leaves the canvas (measured with get_window_extent after a draw)."""

import math
import os

import pzutil  # noqa: F401
from pzutil import CLI, SOURCE, TempDirTest, need_cli, run_cli, write_run_group

import h5py
import numpy as np
from matplotlib.text import Text

import piezosim
from piezosim import plot
from piezosim.run import SweepTable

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

# in m: a 10 µm sine tracked with an error of ~30 nm
T = np.linspace(0.0, 0.05, 5001)
R = 1e-5 * np.sin(2 * np.pi * 50 * T)
E = 3e-8 * np.cos(2 * np.pi * 200 * T)
SCALE = {"m": 1.0, "um": 1e6}          # value in the unit = value in m × SCALE


def flat(text):
    """A title on one line, with ordinary spaces (a wrapped title has newlines, and a value is
    joined to its unit by a no-break space)."""
    return text.replace("\n", " ").replace("\u00a0", " ")


def drawn_texts(fig):
    """The texts a draw of fig puts on the canvas: titles, axis labels, legend entries and the
    tick labels of the ticks in view."""
    fig.canvas.draw()
    out = []
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            out.append(axis.label)
            for tick in axis._update_ticks():
                out += [tick.label1, tick.label2]
        out += [ax.title, ax._left_title, ax._right_title]
        legend = ax.get_legend()
        if legend is not None:
            out += legend.get_texts()
    if fig._suptitle is not None:
        out.append(fig._suptitle)
    return [t for t in out if isinstance(t, Text) and t.get_visible() and t.get_text()]


class Units(TempDirTest):
    def test_parse_unit(self):
        cases = {"m": (1.0, "m", ""), "um": (1e-6, "m", ""), "µm": (1e-6, "m", ""),
                 "μm": (1e-6, "m", ""), "nm": (1e-9, "m", ""), "mm": (1e-3, "m", ""),
                 "mV": (1e-3, "V", ""), "V": (1.0, "V", ""), "V/s": (1.0, "V", "/s"),
                 "m/s²": (1.0, "m", "/s²"), "um/s": (1e-6, "m", "/s"), "kPa": (1e3, "Pa", ""),
                 "Pa": (1.0, "Pa", ""), "ms": (1e-3, "s", ""), "Hz": (1.0, "Hz", "")}
        for unit, want in cases.items():
            got = plot.parse_unit(unit)
            self.assertIsNotNone(got, unit)
            self.assertTrue(math.isclose(got[0], want[0]), (unit, got))
            self.assertEqual(got[1:], want[1:], unit)
        for unit in ("", "%", "dB", "deg", "rad", "m^2", "m²", "N·m", "1/s", "furlong"):
            self.assertIsNone(plot.parse_unit(unit), unit)

    def test_si_scale_chooses_the_prefix_of_the_base_unit(self):
        def shown(unit, value):
            factor, text = plot.si_scale(unit, [value])
            return f"{value / factor:.4g} {text}"
        self.assertEqual(shown("um", 0.03208), "32.08 nm")     # the figure
        self.assertEqual(shown("um", 140.9e-3), "140.9 nm")
        self.assertEqual(shown("m", 3.208e-8), "32.08 nm")
        self.assertEqual(shown("nm", 5.0), "5 nm")
        self.assertEqual(shown("nm", 5000.0), "5 µm")
        self.assertEqual(shown("mV", 2500.0), "2.5 V")
        self.assertEqual(shown("V/s", 0.002), "2 mV/s")
        self.assertEqual(shown("m/s²", 3e-3), "3 mm/s²")
        self.assertEqual(shown("%", 0.002), "0.002 %")

    def run_file(self, unit):
        """A tracking run with every signal in `unit`: ref.y, stage.y, a control voltage, a
        1-D scan for an image signal, and an AFM image in /images."""
        k = SCALE[unit]
        f = self.path(f"run_{unit}.h5")
        rms = float(np.sqrt(np.mean(E ** 2)))
        lines, px = 8, 16
        yy, xx = np.mgrid[0:lines, 0:px]
        topo = 1e-8 * np.sin(xx / 4.0) * np.cos(yy / 3.0) * k
        with h5py.File(f, "w") as h:
            write_run_group(
                h, T, {"ref.y": (R * k, unit, "trajectory.sine"),
                       "stage.y": ((R - E) * k, unit, "plant.second_order"),
                       "stage.u": (np.sin(2 * np.pi * 50 * T) * 30.0, "V", "math.gain")},
                {"err.rms_error": (rms * k, unit),
                 "err.max_abs_error": (float(np.max(np.abs(E))) * k, unit)},
                scenario=TRACKING_SCENARIO, plots={"err": "tracking"})
            g = h.create_group("images/img")
            g.attrs["plot"] = "afm_image"
            for name, data, u in (("image", topo, unit), ("count", np.ones_like(topo, int), ""),
                                  ("x", np.arange(px) * 1e-6 * k, unit),
                                  ("y", np.arange(lines) * 1e-6 * k, unit)):
                ds = g.create_dataset(name, data=data)
                if u:
                    ds.attrs["units"] = u
        return f

    _figures = {}      # unit -> {kind: Figure}: drawn once for the tests that read them

    def figures(self, unit):
        if unit not in Units._figures:
            Units._figures[unit] = self.draw_figures(unit)
        return Units._figures[unit]

    def draw_figures(self, unit):
        run = piezosim.open(self.run_file(unit))
        k = SCALE[unit]
        table = SweepTable({"pid.kp": np.array([1e5, 2e5, 3e5]),
                            "err.rms_error": np.array([3e-8, 2e-8, 1e-8]) * k},
                           ["pid.kp"], ["err.rms_error"], {"pid.kp": "V/m", "err.rms_error": unit})
        return {
            "tracking": plot.plot_tracking(run, "err"),
            "phase": plot.plot_phase(run, "err"),
            "hysteresis": plot.plot_hysteresis(run, None, "stage.u", "stage.y"),
            "signal": plot.plot_signal(run, "stage.y"),
            "image": plot.plot_image(run, "stage.y", lines=10),
            "afm_image": plot.plot_afm_image(run, "img"),
            "bode": plot.plot_bode(run, "stage.u", "stage.y"),
            "sweep": plot.plot_sweep(table, "err.rms_error"),
        }

    def test_labels_do_not_depend_on_the_unit_written(self):
        in_m, in_um = self.figures("m"), self.figures("um")
        self.assertEqual(set(in_m), set(in_um))
        rms_nm = f"{float(np.sqrt(np.mean(E ** 2))) * 1e9:.4g} nm"
        for kind in in_m:
            if kind == "bode":      # |H| in dB re 1 <output unit>/<input unit>: the unit itself
                self.assertEqual(in_um[kind].axes[0].get_ylabel(), "|H| [dB re 1 um/V]")
                continue
            labels = [[(a.get_xlabel(), a.get_ylabel()) for a in fig.axes]
                      for fig in (in_m[kind], in_um[kind])]
            self.assertEqual(labels[0], labels[1], kind)
        for fig in (in_m["tracking"], in_um["tracking"]):
            self.assertEqual(fig.axes[1].get_ylabel(), "tracking error [nm]")
            self.assertEqual(fig.axes[0].get_ylabel(), "position [µm]")
            self.assertIn(rms_nm, flat(fig._suptitle.get_text()))
            self.assertNotIn("mum", fig._suptitle.get_text())
        for fig in (in_m["phase"], in_um["phase"]):
            self.assertEqual(fig.axes[0].get_xlabel(), "e [nm]")
            self.assertEqual(fig.axes[0].get_ylabel(), "de/dt [µm/s]")

    def test_no_text_leaves_the_canvas(self):
        for unit in SCALE:
            for kind, fig in self.figures(unit).items():
                canvas = fig.bbox
                for text in drawn_texts(fig):
                    box = text.get_window_extent()
                    where = f"{unit} {kind}: {text.get_text()!r}"
                    self.assertGreaterEqual(box.x0, canvas.x0 - 0.5, where)
                    self.assertLessEqual(box.x1, canvas.x1 + 0.5, where)
                    self.assertGreaterEqual(box.y0, canvas.y0 - 0.5, where)
                    self.assertLessEqual(box.y1, canvas.y1 + 0.5, where)

    def test_a_long_title_is_wrapped_onto_the_canvas(self):
        run = piezosim.open(self.run_file("m"))
        fig = plot.plot_tracking(run, "err", size=(4.0, 3.0))
        box = fig._suptitle.get_window_extent()
        self.assertGreaterEqual(box.x0, 0.0)
        self.assertLessEqual(box.x1, fig.bbox.x1)
        self.assertIn("\n", fig._suptitle.get_text())      # too long for one line at 4 inches

    def test_the_modified_pi_figure_says_nm(self):
        """scenarios/ch2_pi_modified_vs_classical.toml writes µm (unit = "um"): its tracking
        figure labels the error in nm and titles it with the rms error in nm."""
        need_cli(self)
        scenario = os.path.join(SOURCE, "scenarios", "ch2_pi_modified_vs_classical.toml")
        out = self.path("ch2.h5")
        run_cli(self, scenario, out)
        run = piezosim.open(out)
        blocks = plot.tracking_blocks(run)
        self.assertGreater(len(blocks), 0)
        for block, _r, _y in blocks:
            fig = plot.plot_tracking(run, block)
            rms = run.metrics_of(block)["rms_error"]
            factor, shown = plot.si_scale(rms.unit, [float(rms)])
            self.assertEqual(shown, "nm", (block, rms.unit, float(rms)))
            self.assertIn(f"{float(rms) / factor:.4g} nm",
                          flat(fig._suptitle.get_text()))
            self.assertEqual(fig.axes[1].get_ylabel(), "tracking error [nm]")
            for text in drawn_texts(fig):
                box = text.get_window_extent()
                self.assertGreaterEqual(box.x0, -0.5, text.get_text())
                self.assertLessEqual(box.x1, fig.bbox.x1 + 0.5, text.get_text())


if __name__ == "__main__":
    pzutil.main()
