"""piezosim.analysis and the drawing helpers, on given numbers: the parallelogram of Eq. (3.36),
AFM rasterisation, frequency-response estimates, SI prefixes of axis labels."""

import unittest

import pzutil  # noqa: F401

import numpy as np

from piezosim import analysis, plot


class Parallelogram(unittest.TestCase):
    def test_ultimate_bound_eq_3_36(self):
        sigma, eta1, eta2, eps = 2000.0, 5.0, 0.02, 0.01
        lam, beta = analysis.ultimate_bound(sigma, eta1, eta2, eps)
        self.assertAlmostEqual(lam, eta2 * eps / (eta1 * eps + eta2))
        self.assertAlmostEqual(beta, lam / sigma)
        self.assertLess(lam, eps)             # the zone of convergence is inside the layer

    def test_vertices_on_given_bounds(self):
        sigma, lam = 4.0, 2.0                 # beta = lam / sigma = 0.5
        v = analysis.parallelogram(sigma, lam)
        np.testing.assert_allclose(v, [[0.5, -4.0], [0.5, 0.0], [-0.5, 4.0], [-0.5, 0.0]])
        # every edge lies on |s| = lam or |e| = beta, s = de + sigma e
        s = v[:, 1] + sigma * v[:, 0]
        np.testing.assert_allclose(np.abs(s), lam)
        np.testing.assert_allclose(np.abs(v[:, 0]), 0.5)
        # opposite sides parallel and equal: a parallelogram
        np.testing.assert_allclose(v[1] - v[0], v[2] - v[3])
        np.testing.assert_allclose(v[2] - v[1], v[3] - v[0])
        # a separate beta
        v2 = analysis.parallelogram(1.0, 1.0, beta=2.0)
        np.testing.assert_allclose(v2, [[2, -3], [2, -1], [-2, 3], [-2, 1]])

    def test_inside(self):
        sigma, lam = 4.0, 2.0
        inside = analysis.in_parallelogram([0.0, 0.4, 0.4, 0.6, -0.4], [0.0, -1.0, 1.0, -2.4, 3.0],
                                           sigma, lam)
        np.testing.assert_array_equal(inside, [True, True, False, False, True])

    def test_drawn_on_an_axes(self):
        fig, (ax,) = plot.new_figure()
        patch = plot.draw_parallelogram(ax, 4.0, 2.0)
        np.testing.assert_allclose(patch.get_xy()[:4], analysis.parallelogram(4.0, 2.0))
        self.assertIn(patch, ax.patches)
        x0, x1 = ax.get_xlim()
        self.assertLessEqual(x0, -0.5)
        self.assertGreaterEqual(x1, 0.5)


class Rasterise(unittest.TestCase):
    def setUp(self):
        self.img = np.arange(6 * 8, dtype=float).reshape(6, 8)      # 6 lines of 8 samples

    def test_lines(self):
        np.testing.assert_array_equal(analysis.rasterise(self.img.ravel(), 6), self.img)
        # a trailing partial line is dropped
        z = np.concatenate([self.img.ravel(), [99.0, 98.0]])
        np.testing.assert_array_equal(analysis.rasterise(z, 6), self.img)

    def test_serpentine_and_retrace(self):
        scan = self.img.copy()
        scan[1::2] = scan[1::2, ::-1]         # odd lines scanned backwards
        np.testing.assert_array_equal(analysis.rasterise(scan.ravel(), 6, serpentine=True),
                                      self.img)
        tr = np.hstack([self.img, self.img[:, ::-1]])        # trace then retrace per line
        np.testing.assert_array_equal(analysis.rasterise(tr.ravel(), 6, retrace=True), self.img)

    def test_pixels(self):
        r = analysis.rasterise(self.img.ravel(), 6, pixels=4)
        np.testing.assert_allclose(r, self.img.reshape(6, 4, 2).mean(axis=2))
        self.assertEqual(analysis.rasterise(self.img.ravel(), 6, pixels=16).shape, (6, 16))
        with self.assertRaises(ValueError):
            analysis.rasterise(np.arange(3.0), 6)


class FrequencyResponse(unittest.TestCase):
    """On a discrete first-order filter y_k = a y_{k-1} + (1 - a) u_k, H known exactly."""

    def setUp(self):
        rng = np.random.default_rng(1)
        self.fs = 1000.0
        self.t = np.arange(200000) / self.fs
        self.u = rng.standard_normal(len(self.t))
        self.a = 0.9
        y = np.zeros_like(self.u)
        for k in range(1, len(y)):
            y[k] = self.a * y[k - 1] + (1 - self.a) * self.u[k]
        self.y = y

    def H(self, f):
        z = np.exp(2j * np.pi * f / self.fs)
        return (1 - self.a) / (1 - self.a / z)

    def test_welch_h1(self):
        fr = analysis.frequency_response(self.t, self.u, self.y, nperseg=1024)
        self.assertEqual(fr.method, "welch")
        k = fr.f < 400
        np.testing.assert_allclose(np.abs(fr.H[k]), np.abs(self.H(fr.f[k])), rtol=0.03)
        np.testing.assert_allclose(np.angle(fr.H[k] / self.H(fr.f[k])), 0, atol=0.03)
        self.assertGreater(fr.coherence[k].min(), 0.95)
        np.testing.assert_allclose(fr.magnitude_db, 20 * np.log10(np.abs(fr.H)))

    def test_multisine_fit_on_non_uniform_times(self):
        rng = np.random.default_rng(2)
        t = np.sort(rng.uniform(0, 2.0, 5000))
        f = [3.0, 17.0, 40.0]
        Hs = [0.5 * np.exp(-0.3j), 2.0 * np.exp(-1.2j), 0.1 * np.exp(-2.5j)]
        u = 1.0 + sum(np.sin(2 * np.pi * fk * t + k) for k, fk in enumerate(f))
        y = 3.0 + sum(abs(H) * np.sin(2 * np.pi * fk * t + k + np.angle(H))
                      for k, (fk, H) in enumerate(zip(f, Hs)))
        fr = analysis.multisine_response(t, u, y, f)
        np.testing.assert_allclose(fr.f, f)
        np.testing.assert_allclose(fr.H, Hs, rtol=1e-9)
        self.assertIsNone(fr.coherence)

    def test_uniform_resampling(self):
        t = np.array([0.0, 0.1, 0.15, 0.4, 1.0])
        x = 2 * t
        tu, xu = analysis.uniform(t, x, 0.25)
        np.testing.assert_allclose(tu, [0, 0.25, 0.5, 0.75, 1.0])
        np.testing.assert_allclose(xu, 2 * tu)
        tu, xh = analysis.uniform(t, x, 0.25, hold=True)
        np.testing.assert_allclose(xh, [0, 0.3, 0.8, 0.8, 2.0])

    def test_derivative_drops_repeated_times(self):
        t = np.array([0.0, 1.0, 1.0, 2.0, 3.0])
        x = np.array([0.0, 5.0, 1.0, 2.0, 3.0])
        tt, xx, dx = analysis.derivative(t, x)
        np.testing.assert_array_equal(tt, [0, 1, 2, 3])
        np.testing.assert_array_equal(xx, [0, 1, 2, 3])
        np.testing.assert_allclose(dx, 1.0)


class Units(unittest.TestCase):
    def test_si_prefixes(self):
        self.assertEqual(plot.si_scale("m", [3e-5, -1e-6]), (1e-6, "µm"))
        self.assertEqual(plot.si_scale("s", [0.2]), (1e-3, "ms"))
        self.assertEqual(plot.si_scale("V", [60.0]), (1.0, "V"))
        self.assertEqual(plot.si_scale("m/s", [2e-3]), (1e-3, "mm/s"))
        self.assertEqual(plot.si_scale("%", [0.01]), (1.0, "%"))
        self.assertEqual(plot.si_scale("", [0.5]), (1.0, ""))
        self.assertEqual(plot.si_scale("", [2e-5]), (1e-6, "×1e-6"))
        self.assertEqual(plot.si_scale("", [3e5]), (1e3, "×1e3"))
        self.assertEqual(plot.si_scale("1/s", [1e-9]), (1.0, "1/s"))
        self.assertEqual(plot.si_scale("m", [0.0]), (1.0, "m"))

    def test_label_keeps_the_data_and_scales_ticks(self):
        fig, (ax,) = plot.new_figure()
        ax.plot([0, 1], [0, 2e-5])
        plot.label_axis(ax.yaxis, "position", "m", [0, 2e-5])
        self.assertEqual(ax.get_ylabel(), "position [µm]")
        self.assertEqual(ax.yaxis.get_major_formatter()(1e-5, 0), "10")
        np.testing.assert_array_equal(ax.get_lines()[0].get_ydata(), [0, 2e-5])
        plot.label_axis(ax.xaxis, "u", "", [0, 1])
        self.assertEqual(ax.get_xlabel(), "u [–]")


if __name__ == "__main__":
    pzutil.main()
