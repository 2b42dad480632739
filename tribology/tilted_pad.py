"""Squeeze film of a tilted groove-land pad (a twisted ring flank approaching its land).

The groove land film of :mod:`tribology.groove` (paper eqs. 47, 49) is a parallel gap.
A twisted ring wedges it: across the land width ``L`` the gap is linear,

    h(y) = h1 + (h2 - h1) y / L,        0 <= y <= L,

with ambient pressure at both edges and pure approach, ``dh/dt = -V`` everywhere (both
edge gaps close at ``V > 0``); isoviscous (``mu``), incompressible. The 1-D Reynolds
equation ``d/dy (h^3 dp/dy) = 12 mu dh/dt`` integrates in closed form
(docs/twist_kernels.md, eqs. T1-T9). With the mean gap ``h_m = (h1 + h2) / 2`` and the
wedge ratio ``e = (h2 - h1) / (h1 + h2)`` (``|e| < 1``; ``artanh e = ln(h2/h1) / 2``):

    W' = 3 mu V L^3 (artanh e - e) / (h_m^3 e^3)                              (T6)
       = 12 mu V L^3 [(h1+h2) ln(h1/h2) - 2 (h1-h2)] / [(h1-h2)^3 (h1+h2)]
    M'_c = (3/4) mu V L^4 [3 e - (3 - e^2) artanh e] / (h_m^3 e^4)            (T7)
    M' = M'_c + (L/2) W',      y_cp = M' / W'                                 (T8)

``W'`` is the load per unit circumferential length (N/m), ``M'`` the moment of the
pressure about the inner edge ``y = 0`` (N m/m = N), ``M'_c`` about the pad centre, and
``y_cp`` the centre of pressure (m from ``y = 0``). For ``h1 = h2 = h``: ``W' = mu V L^3 /
h^3`` (eq. 49, :func:`tribology.groove.squeeze_reaction` without cavitation),
``M' = W' L / 2``.

Near ``e = 0`` the closed forms cancel (``artanh e - e ~ e^3/3``); for ``|e| <
SERIES_THRESHOLD`` the convergent series (T9)

    (artanh e - e) / e^3 = sum_k e^(2k) / (2k + 3)
    [3 e - (3 - e^2) artanh e] / e^4 = -4 sum_k (k + 1) e^(2k+1) / ((2k + 3)(2k + 5))

are summed instead (``SERIES_TERMS`` terms: truncation < 1e-18 relative at the switch).

Sign: ``V > 0`` (approach) gives ``W' > 0``, pushing the faces apart. With ``V < 0`` (the
gap opening) the same formulas give the full film in tension (no cavitation); the
cavitated opening film is not part of this module.
"""

from __future__ import annotations

import math
from functools import cache
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from analytic.errors import InputError

#: ``|e|`` below which the series (T9) replace the closed forms (T6, T7).
SERIES_THRESHOLD = 0.75
#: Terms of each series; ``0.75^(2 * 72) ~ 1e-18`` bounds the truncation at the switch.
SERIES_TERMS = 72

_K = np.arange(SERIES_TERMS, dtype=float)
#: coefficients of ``e^(2k)`` in ``(artanh e - e) / e^3``
_LOAD_COEF = 1.0 / (2.0 * _K + 3.0)
#: coefficients of ``e^(2k)`` in ``-[3 e - (3 - e^2) artanh e] / (4 e^5)``
_MOMENT_COEF = (_K + 1.0) / ((2.0 * _K + 3.0) * (2.0 * _K + 5.0))


class TiltedPadSqueeze(NamedTuple):
    """Load, moment about the inner edge and centre of pressure of a tilted pad."""

    load_n_m: NDArray[np.float64]
    moment_n: NDArray[np.float64]
    centre_of_pressure_m: NDArray[np.float64]


def _positive_scalar(name: str, value: float) -> float:
    v = float(value)
    if not (np.isfinite(v) and v > 0.0):
        raise InputError(name, value, "> 0 (finite)")
    return v


def _horner(coef: NDArray[np.float64], x: NDArray[np.float64]) -> NDArray[np.float64]:
    """``sum_k coef[k] x^k`` by Horner's rule (elementwise)."""
    acc = np.full_like(x, coef[-1])
    for c in coef[-2::-1]:
        acc = acc * x + c
    return acc


def wedge_factors(e: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Dimensionless load and centre-moment factors of the wedge ratio ``e``.

    Parameters
    ----------
    e : array_like
        ``(h2 - h1) / (h1 + h2)``, ``|e| < 1``.

    Returns
    -------
    (f_w, f_m) : ndarrays
        ``f_w = 3 (artanh e - e) / e^3`` (1 at ``e = 0``) and
        ``f_m = (3/4) [3 e - (3 - e^2) artanh e] / e^4`` (0 at ``e = 0``), so that
        ``W' = f_w mu V L^3 / h_m^3`` and ``M'_c = f_m mu V L^4 / h_m^3`` (T6, T7); the
        series (T9) below :data:`SERIES_THRESHOLD`, the closed forms above.
    """
    e = np.asarray(e, dtype=float)
    small = np.abs(e) < SERIES_THRESHOLD
    # closed forms on the large-|e| entries only (the others would divide by ~0)
    el = np.where(small, SERIES_THRESHOLD, e)
    at = np.arctanh(el)
    f_w = np.where(small, 3.0 * _horner(_LOAD_COEF, e * e), 3.0 * (at - el) / el**3)
    f_m = np.where(small, -3.0 * e * _horner(_MOMENT_COEF, e * e),
                   0.75 * (3.0 * el - (3.0 - el * el) * at) / el**4)
    return f_w, f_m


def tilted_pad_squeeze(h1_m: ArrayLike, h2_m: ArrayLike, approach_speed_m_s: ArrayLike, *,
                       viscosity_pa_s: float, width_m: float) -> TiltedPadSqueeze:
    """Squeeze film of a linearly tilted pad in pure approach (T6-T8), per unit length.

    Parameters
    ----------
    h1_m, h2_m : array_like
        Gaps at the inner edge ``y = 0`` and the outer edge ``y = L`` (m), > 0;
        broadcast together with ``approach_speed_m_s``.
    approach_speed_m_s : array_like
        ``V = -dh/dt`` (m/s), the same at every ``y``; > 0 when the gap closes.
    viscosity_pa_s : float
        Oil viscosity ``mu`` (Pa s), > 0.
    width_m : float
        Land width ``L`` (m), > 0.

    Returns
    -------
    TiltedPadSqueeze
        ``load_n_m`` = ``W' = int_0^L p dy`` (N/m, + pushing the faces apart),
        ``moment_n`` = ``M' = int_0^L p y dy`` about ``y = 0`` (N m/m), and
        ``centre_of_pressure_m`` = ``M'/W'`` (m from ``y = 0``; independent of ``V``,
        NaN where ``V = 0``).

    Raises
    ------
    InputError
        A gap not > 0, a width or viscosity not > 0, a non-finite speed.
    """
    mu = _positive_scalar("viscosity_pa_s", viscosity_pa_s)
    length = _positive_scalar("width_m", width_m)
    h1, h2, v = (np.asarray(a, dtype=float)
                 for a in np.broadcast_arrays(h1_m, h2_m, approach_speed_m_s))
    for name, h in (("h1_m", h1), ("h2_m", h2)):
        if h.size and not np.all(np.isfinite(h) & (h > 0.0)):
            raise InputError(name, float(np.min(h)), "> 0 (finite) everywhere")
    if v.size and not np.all(np.isfinite(v)):
        raise InputError("approach_speed_m_s", "non-finite values", "finite speeds")
    hm = 0.5 * (h1 + h2)
    f_w, f_m = wedge_factors((h2 - h1) / (h1 + h2))
    scale = mu * v * length**3 / hm**3
    load = f_w * scale
    moment = (f_m + 0.5 * f_w) * scale * length
    with np.errstate(invalid="ignore", divide="ignore"):
        ycp = np.where(v != 0.0, (f_m / f_w + 0.5) * length, np.nan)
    return TiltedPadSqueeze(load, moment, ycp)


def tilted_pad_pressure(y_m: ArrayLike, h1_m: float, h2_m: float, approach_speed_m_s: float,
                        *, viscosity_pa_s: float, width_m: float) -> NDArray[np.float64]:
    """Gauge pressure ``p(y)`` of the tilted pad in pure approach (T4), Pa.

    ``p(y) = 12 mu V (y_bar I_0(y) - I_1(y))`` with ``I_n(y) = int_0^y t^n / h(t)^3 dt``
    and ``y_bar = I_1(L) / I_0(L)`` (docs/twist_kernels.md, T3-T4), from the elementary
    antiderivatives of ``t^n / h^3`` (parallel gap: ``p = 6 mu V y (L - y) / h^3``).

    Parameters
    ----------
    y_m : array_like
        Positions across the land, ``0 <= y <= L`` (m).
    h1_m, h2_m, approach_speed_m_s, viscosity_pa_s, width_m : float
        As :func:`tilted_pad_squeeze`.
    """
    mu = _positive_scalar("viscosity_pa_s", viscosity_pa_s)
    length = _positive_scalar("width_m", width_m)
    h1 = _positive_scalar("h1_m", h1_m)
    h2 = _positive_scalar("h2_m", h2_m)
    y = np.asarray(y_m, dtype=float)
    i0, i1 = _gap_moments(y, h1, h2, length)
    i0_l, i1_l = _gap_moments(np.asarray(length), h1, h2, length)
    return 12.0 * mu * float(approach_speed_m_s) * (i1_l / i0_l * i0 - i1)


def _gap_moments(y: NDArray[np.float64], h1: float, h2: float, length: float
                 ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``I_0 = int_0^y h^-3 dt`` and ``I_1 = int_0^y t h^-3 dt`` for ``h = h1 + s t``.

    ``I_0 = y (h1 + h) / (2 h1^2 h^2)`` and ``I_1 = y^2 / (2 h1 h^2)`` (exact for any
    slope ``s``, including 0: no division by ``s``).
    """
    h = h1 + (h2 - h1) * y / length
    return y * (h1 + h) / (2.0 * h1 * h1 * h * h), y * y / (2.0 * h1 * h * h)


# --- central moments of a linear gap (the twisted land film, tribology.land_film) -------
#: ``|e|`` below which :func:`gap_moments` sums the series (T11), closed forms (T12) above.
MOMENT_SERIES_THRESHOLD = 0.6
#: Terms of each series (T11): ``k^3 0.6^k < 1e-17`` for the last term kept.
MOMENT_SERIES_TERMS = 110


@cache
def _moment_coefficients(power: int, orders: int) -> NDArray[np.float64]:
    """Series (T11) as a matrix: ``K_n = e^(n mod 2) sum_m C[m, n] (e^2)^m``."""
    m = np.arange(MOMENT_SERIES_TERMS)
    coef = np.empty((MOMENT_SERIES_TERMS, orders))
    for n in range(orders):
        par = n % 2
        k = 2 * m + par
        binom = np.array([float(math.comb(int(kk) + power - 1, power - 1)) for kk in k])
        coef[:, n] = binom * 2.0 / (n + k + 1.0) * (-1.0) ** par
    return coef


def _terms_needed(e2_max: float) -> int:
    """Series terms for ``(2m + 3)^3 (e^2)^m < 1e-18`` at the largest ``e^2`` of a batch."""
    if e2_max <= 1e-300:
        return 1
    m = 1.0
    for _ in range(4):                  # fixed point of m = (ln 1e-18 - 3 ln(2m+3)) / ln e^2
        m = max((math.log(1e-18) - 3.0 * math.log(2.0 * m + 3.0)) / math.log(e2_max), 1.0)
    return min(math.ceil(m) + 2, MOMENT_SERIES_TERMS)


def _moment_series(e: NDArray[np.float64], power: int, orders: int) -> NDArray[np.float64]:
    """``K_n^(p)(e) = sum_k C(k+p-1, p-1) (-e)^k 2/(n+k+1)``, ``n + k`` even (T11).

    All orders at once: the powers ``(e^2)^m`` times the coefficient matrix (every term
    of one order has one sign, so the sum is as accurate as Horner's rule).
    """
    flat = e.ravel()
    e2 = flat * flat
    terms = _terms_needed(float(e2.max(initial=0.0)))
    powers = np.empty((terms, flat.size))
    powers[0] = 1.0
    if terms > 1:
        powers[1:] = e2
        np.cumprod(powers[1:], axis=0, out=powers[1:])
    k = (powers.T @ _moment_coefficients(power, orders)[:terms]).T
    k[1::2] *= flat
    return k.reshape((orders, *e.shape))


def _moment_closed(e: NDArray[np.float64], power: int, n: int) -> NDArray[np.float64]:
    """``K_n^(p) = e^-(n+1) sum_j C(n,j) (-1)^(n-j) int_{1-e}^{1+e} u^(j-p) du`` (T12)."""
    lo, hi = 1.0 - e, 1.0 + e
    acc = np.zeros_like(e)
    for j in range(n + 1):
        q = j - power + 1
        part = (np.log(hi / lo) if q == 0 else (hi**q - lo**q) / q)
        acc = acc + math.comb(n, j) * (-1.0) ** (n - j) * part
    return acc / e ** (n + 1)


def gap_moments(e: ArrayLike, power: int, orders: int) -> NDArray[np.float64]:
    """Central moments ``K_n^(p)(e) = int_-1^1 s^n (1 + e s)^-p ds``, ``n = 0..orders-1``.

    The weight of a linear gap ``h = h_m (1 + e s)`` about the pad centre
    (docs/twist_kernels.md s.4, T11-T12): ``p = 3`` for the film's moments, ``p = 4`` for
    their ``e``-derivatives (``dK_n^(3)/de = -3 K_(n+1)^(4)``).

    Parameters
    ----------
    e : array_like
        Wedge ratio ``(h2 - h1)/(h1 + h2)``, ``|e| < 1``.
    power : int
        ``p >= 1``.
    orders : int
        Number of moments.

    Returns
    -------
    ndarray, shape ``(orders,) + e.shape``
        The series (T11) for ``|e| <`` :data:`MOMENT_SERIES_THRESHOLD`, the closed forms
        (T12) above (no cancellation near ``e = 0``).
    """
    e = np.asarray(e, dtype=float)
    flat = e.ravel()
    small = np.abs(flat) < MOMENT_SERIES_THRESHOLD
    out = np.empty((orders, flat.size))
    if np.any(small):
        out[:, small] = _moment_series(flat[small], power, orders)
    if not np.all(small):
        el = flat[~small]
        out[:, ~small] = np.stack([_moment_closed(el, power, n) for n in range(orders)])
    return out.reshape((orders, *e.shape))
