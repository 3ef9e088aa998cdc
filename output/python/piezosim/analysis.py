"""Numerical helpers behind the plots (numpy only): sampling and resampling, derivatives,
frequency-response estimates, AFM raster images and the error bound of the robust adaptive
controller."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


# ----------------------------------------------------------------------------------------------
# sampling

def is_uniform(t, rtol=1e-6):
    d = np.diff(np.asarray(t, float))
    return len(d) > 0 and np.all(d > 0) and (d.max() - d.min()) <= rtol * abs(d.mean())


def sample(t, x, at, hold=False):
    """x, sampled at times t (s, ascending), at the times `at`: held (hold=True: the last sample
    at or before each time, a zero-order hold) or linearly interpolated. Before t[0] this is the
    first value, after t[-1] the last. x is 1-D or [rows x width] (each column alike)."""
    t = np.asarray(t, float)
    x = np.asarray(x, float)
    at = np.asarray(at, float)
    if len(t) == 1:
        return np.repeat(x, at.size, axis=0)
    if hold:
        return x[np.clip(np.searchsorted(t, at, side="right") - 1, 0, len(t) - 1)]
    if x.ndim == 1:
        return np.interp(at, t, x)
    return np.column_stack([np.interp(at, t, x[:, k]) for k in range(x.shape[1])])


def uniform(t, x, dt=None, hold=False):
    """Resample x(t) onto a uniform grid (t0, t0 + dt, ...): returns (tu, xu).

    dt defaults to the mean spacing. hold=True samples a held (discrete) signal, else linear."""
    t = np.asarray(t, float)
    x = np.asarray(x, float)
    if dt is None:
        if is_uniform(t):
            return t, x
        dt = (t[-1] - t[0]) / max(len(t) - 1, 1)
    n = int(np.floor((t[-1] - t[0]) / dt + 1e-9)) + 1
    tu = t[0] + dt * np.arange(n)
    return tu, sample(t, x, tu, hold)


def derivative(t, x):
    """(t, x, dx/dt): central differences (np.gradient) on the given, possibly non-uniform,
    times. Repeated time stamps (two rows at one event instant) keep the later row, so t and x
    come back without them."""
    t = np.asarray(t, float)
    x = np.asarray(x, float)
    keep = np.ones(len(t), bool)
    keep[:-1] = np.diff(t) > 0
    t, x = t[keep], x[keep]
    if len(t) < 2:
        return t, x, np.zeros_like(x)
    return t, x, np.gradient(x, t)


# ----------------------------------------------------------------------------------------------
# frequency response

@dataclass
class FrequencyResponse:
    """H(f) = Y(f)/U(f): f (Hz), H (complex, in output unit per input unit), coherence (None for
    a multisine fit) and the method used ('welch' or 'multisine')."""
    f: np.ndarray
    H: np.ndarray
    coherence: np.ndarray | None = None
    method: str = "welch"

    @property
    def magnitude(self):
        return np.abs(self.H)

    @property
    def magnitude_db(self):
        with np.errstate(divide="ignore"):
            return 20.0 * np.log10(np.abs(self.H))

    @property
    def phase_deg(self):
        return np.degrees(np.unwrap(np.angle(self.H)))


def _window(name, n):
    if name in (None, "boxcar", "rect", "none"):
        return np.ones(n)
    if name == "hann":
        return np.hanning(n + 1)[:-1]          # periodic Hann, the usual choice for Welch
    if name == "hamming":
        return np.hamming(n + 1)[:-1]
    raise ValueError(f"unknown window {name!r} (hann, hamming, boxcar)")


def _pair_from(t, u, y, t_from):
    """t, u, y as float arrays, the samples before t_from (if given) dropped."""
    t = np.asarray(t, float)
    u = np.asarray(u, float)
    y = np.asarray(y, float)
    if t_from is not None:
        k = t >= t_from
        t, u, y = t[k], u[k], y[k]
    return t, u, y


def frequency_response(t, u, y, nperseg=None, overlap=0.5, window="hann", t_from=None,
                       hold_u=False, hold_y=False):
    """The H1 estimate H = S_yu / S_uu by Welch's method (averaged windowed FFT cross-spectra).

    t, u, y: one time axis for both signals (resampled to uniform spacing if it is not);
    nperseg: samples per segment (default: the largest power of two <= n/4, at least 16);
    t_from: drop the samples before this time (a start-up transient). Returns a
    FrequencyResponse with the coherence |S_yu|^2 / (S_uu S_yy), 1 where y is linear in u."""
    t, u, y = _pair_from(t, u, y, t_from)
    if not is_uniform(t):
        dt = (t[-1] - t[0]) / max(len(t) - 1, 1)
        tu, u = uniform(t, u, dt, hold_u)
        _, y = uniform(t, y, dt, hold_y)
        t = tu
    n = len(t)
    if n < 16:
        raise ValueError(f"too few samples ({n}) for a frequency response")
    dt = (t[-1] - t[0]) / (n - 1)
    if nperseg is None:
        nperseg = max(16, 1 << int(np.floor(np.log2(max(n // 4, 16)))))
    nperseg = min(int(nperseg), n)
    step = max(1, int(round(nperseg * (1.0 - overlap))))
    w = _window(window, nperseg)
    suu = np.zeros(nperseg // 2 + 1)
    syy = np.zeros_like(suu)
    syu = np.zeros(nperseg // 2 + 1, complex)
    for start in range(0, n - nperseg + 1, step):
        us = u[start:start + nperseg]
        ys = y[start:start + nperseg]
        U = np.fft.rfft((us - us.mean()) * w)
        Y = np.fft.rfft((ys - ys.mean()) * w)
        suu += np.abs(U) ** 2
        syy += np.abs(Y) ** 2
        syu += Y * np.conj(U)
    f = np.fft.rfftfreq(nperseg, dt)
    with np.errstate(divide="ignore", invalid="ignore"):
        H = syu / suu
        coh = np.abs(syu) ** 2 / (suu * syy)
    keep = f > 0
    return FrequencyResponse(f[keep], H[keep], np.nan_to_num(coh[keep]), "welch")


def multisine_response(t, u, y, frequencies, t_from=None):
    """H at the given frequencies (Hz) of a multisine: a joint least-squares fit of
    offset + sum_k (a_k cos 2 pi f_k t + b_k sin 2 pi f_k t) to u and to y, H_k = Y_k / U_k.
    Exact for a steady-state response sampled at any (even non-uniform) times; t_from drops the
    start-up transient."""
    t, u, y = _pair_from(t, u, y, t_from)
    f = np.array(sorted({float(x) for x in np.ravel(frequencies) if x > 0}))
    if len(f) == 0:
        raise ValueError("no positive frequency given")
    w = 2 * np.pi * f
    A = np.column_stack([np.ones_like(t)] + [g(wk * t) for wk in w for g in (np.cos, np.sin)])
    cu, *_ = np.linalg.lstsq(A, u, rcond=None)
    cy, *_ = np.linalg.lstsq(A, y, rcond=None)
    U = cu[1::2] - 1j * cu[2::2]                  # x ~ Re(X e^{j w t}) with X = a - j b
    Y = cy[1::2] - 1j * cy[2::2]
    return FrequencyResponse(f, Y / U, None, "multisine")


# ----------------------------------------------------------------------------------------------
# AFM images

def rasterise(samples, lines, pixels=None, retrace=False, serpentine=False):
    """A logged raster scan -> an image [lines x pixels] (row 0 is the first line scanned).

    samples: the signal over the whole scan, equally many samples per line (a trailing partial
    line is dropped); lines: the number of scan lines; retrace: each line is a trace followed by
    a retrace of the same length, and only the trace is kept; serpentine: every other line is
    scanned backwards (and is flipped back); pixels: average (or interpolate) each line down to
    this many pixels."""
    z = np.asarray(samples, float).ravel()
    lines = int(lines)
    if lines < 1:
        raise ValueError("lines must be >= 1")
    per_line = len(z) // lines
    if per_line < 1:
        raise ValueError(f"{len(z)} samples cannot make {lines} lines")
    img = z[: lines * per_line].reshape(lines, per_line).copy()
    if retrace:
        img = img[:, : per_line // 2]
    if serpentine:
        img[1::2] = img[1::2, ::-1]
    if pixels is not None and int(pixels) != img.shape[1]:
        pixels = int(pixels)
        n = img.shape[1]
        if pixels < n:
            edges = np.linspace(0, n, pixels + 1).round().astype(int)
            img = np.add.reduceat(img, edges[:-1], axis=1) / np.diff(edges)
        else:
            x = np.linspace(0, n - 1, pixels)
            img = np.array([np.interp(x, np.arange(n), row) for row in img])
    return img


# ----------------------------------------------------------------------------------------------
# robust adaptive control: the ultimate bound (3.36) and its parallelogram

def ultimate_bound(sigma, eta1, eta2, epsilon):
    """lambda = eta2 eps / (eta1 eps + eta2), the bound on |s| (s = de/dt + sigma e), and
    beta = lambda / sigma, the bound on |e|: Eq. (3.36) of the dissertation."""
    lam = eta2 * epsilon / (eta1 * epsilon + eta2)
    return lam, lam / sigma


def parallelogram(sigma, lam, beta=None):
    """The vertices (4 x 2, as (e, de/dt)) of the region |de/dt + sigma e| <= lam, |e| <= beta
    (beta = lam / sigma by default, Eq. (3.36)), counter-clockwise from (beta, -sigma beta - lam)."""
    if beta is None:
        beta = lam / sigma
    return np.array([[beta, -sigma * beta - lam],
                     [beta, -sigma * beta + lam],
                     [-beta, sigma * beta + lam],
                     [-beta, sigma * beta - lam]], float)


def in_parallelogram(e, de, sigma, lam, beta=None):
    """True where (e, de) lies inside the parallelogram."""
    if beta is None:
        beta = lam / sigma
    e = np.asarray(e, float)
    de = np.asarray(de, float)
    return (np.abs(de + sigma * e) <= lam) & (np.abs(e) <= beta)
