"""Greenwood-Tripp asperity contact, applied locally (eqs. 39, 40, 43).

Statistical functions
---------------------
For a Gaussian distribution of composite asperity heights,

    F_n(lam) = (2 pi)^(-1/2) int_lam^inf (s - lam)^n exp(-s^2 / 2) ds,

the film ratio ``lam = h / sigma``. Two identities give every closed form:

- the parabolic-cylinder representation (substitute ``s = lam + t``)
  ``F_n(lam) = Gamma(n+1) (2 pi)^(-1/2) exp(-lam^2/4) D_{-n-1}(lam)``;
- integration by parts, ``F_{n+1} = n F_{n-1} - lam F_n`` and ``F_n' = -n F_{n-1}``.

Integer order: ``F_0 = erfc(lam/sqrt 2)/2``, ``F_1 = phi - lam F_0``,
``F_2 = (1 + lam^2) F_0 - lam phi`` (``phi`` the standard normal density).
Half-integer order (``lam > 0``, ``x = lam^2/4``): DLMF 12.7.10
``D_{-1/2}(lam) = sqrt(lam/(2 pi)) K_{1/4}(x)`` and, from ``D_nu' = lam D_nu/2 - D_{nu+1}``
with ``K_{1/4}' = -K_{3/4} - K_{1/4}/(4x)``,
``D_{1/2}(lam) = lam^{3/2} (K_{1/4}(x) + K_{3/4}(x)) / (2 sqrt(2 pi))``; the recurrence
``D_{nu-1} = (lam D_nu - D_{nu+1}) / nu`` then gives ``D_{-3/2}``, ``D_{-5/2}``, ``D_{-7/2}``,
hence ``F_{3/2}`` and ``F_{5/2}`` (exponentially scaled Bessel functions keep it finite).
For ``lam <= 0.25`` (where ``K(x)`` with tiny ``x`` loses accuracy) and ``lam < 0``,
scipy's parabolic-cylinder function ``pbdv`` evaluates the same representation; for
``lam > 4``, where the recurrence loses ~``lam^6`` in relative accuracy by cancellation,
generalized Gauss-Laguerre quadrature (40 nodes, weight ``u^n e^-u``) of
``F_n = phi(lam) lam^-(n+1) int_0^inf u^n e^-u exp(-u^2/(2 lam^2)) du`` is exact to rounding.

Fast evaluation: the cycle needs these for ~10^4 nodes thousands of times; the Bessel
route costs ~0.4 us per value. ``method="exact"`` therefore evaluates a piecewise-cubic
Hermite interpolant of ``ln F_n`` built once from the closed form (values and exact
derivatives ``-n F_{n-1}/F_n`` on a 0.01 grid over ``[-4, 12]``; relative error < 1e-10,
tested); its derivative is the interpolant's own derivative, so ``p_a`` and
``dp_a/dh`` are exactly consistent for Newton iterations. ``F = 0`` for ``lam > 12``
(``F_5/2(12) ~ 1e-35``); below ``-4`` the closed form is evaluated directly.

The paper's fit, eq. (40), ``F_5/2 ~ -0.0046 l^5 + 0.0574 l^4 - 0.2958 l^3 + 0.7844 l^2
- 1.0776 l + 0.6167``, has a single real root at ``lam = 2.2239`` and is negative beyond
(docs/design.md s.5); ``method="polynomial"`` clamps it to zero from that root on (so also
for every ``lam > 4``). The companion F_2 fit attributed to the Loughborough papers
(``-0.0018, 0.0281, -0.1728, 0.5258, -0.8043, 0.5003``; root 2.2946) is treated alike.
This paper does not print it and its coefficients could not be checked against a
published source here: it agrees with the exact F_2 to 0.12 % for ``lam <= 1`` (tested),
but treat it as unverified; the exact form is the default.

Asperity load and area (Greenwood & Tripp 1970-71)
--------------------------------------------------
Summing Hertz contacts of asperity pairs (tip radius ``kappa`` each, so ``kappa/2``
combined), ``P = (4/3) E* sqrt(kappa/2) w^{3/2}``, over the lateral offset ``r`` of the pair
(approach reduced by ``r^2/(4 kappa)``; ``2 pi r dr = 4 pi kappa du``) gives
``(16 sqrt 2 / 15) pi E* kappa^{3/2} w^{5/2}`` per unit pair density, and over the composite
height distribution (std ``sigma``)

    p_a(h) = (16 sqrt 2 / 15) pi (zeta kappa sigma)^2 sqrt(sigma/kappa) E* F_5/2(h/sigma)

-- eq. (39) per unit apparent area, with ``1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2``
(:func:`tribology.params.composite_modulus_pa`, no factor 2). The same sum of Hertz
contact areas ``pi (kappa/2)(w - u)`` gives ``A_a/A = pi^2 (zeta kappa sigma)^2 F_2(h/sigma)``,
confirming eq. (43)'s prefactor. docs/design.md s.5 (i): both are applied **locally**, with
the local film ``h(x)`` across the face; integrate ``p_a(h(x))`` for the load ``W_a``.
"""

from __future__ import annotations

import math
from functools import cache, partial

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import special

from analytic.errors import InputError
from tribology.params import Roughness

_SQRT2PI = math.sqrt(2.0 * math.pi)

#: Coefficients of eq. (40) for F_5/2, highest power first.
F52_POLYNOMIAL = (-0.0046, 0.0574, -0.2958, 0.7844, -1.0776, 0.6167)
#: Companion F_2 fit attributed to the Loughborough group (source unverified, see the module
#: docstring), highest power first. Option only; the exact F_2 is the default.
F2_POLYNOMIAL = (-0.0018, 0.0281, -0.1728, 0.5258, -0.8043, 0.5003)

#: Interpolation table range and spacing of the "exact" method.
TABLE_LAMBDA_MIN = -4.0
TABLE_LAMBDA_MAX = 12.0
TABLE_STEP = 0.01
#: Below this the Bessel route is replaced by scipy's parabolic-cylinder function.
_BESSEL_MIN_LAMBDA = 0.25
#: Above this the closed form is evaluated by generalized Gauss-Laguerre quadrature.
_LAGUERRE_MIN_LAMBDA = 4.0
_LAGUERRE_NODES = 40

METHODS = ("exact", "polynomial")


def _method_check(method: str) -> None:
    if method not in METHODS:
        raise InputError("method", method, "one of: " + ", ".join(METHODS))


# --- closed forms (reference; slow) ------------------------------------------------------
def _phi(lam: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.exp(-0.5 * lam * lam) / _SQRT2PI


def f0_closed_form(lam: ArrayLike) -> NDArray[np.float64]:
    """``F_0(lam) = erfc(lam / sqrt 2) / 2`` (exact)."""
    lam = np.asarray(lam, dtype=float)
    return 0.5 * special.erfc(lam / math.sqrt(2.0))


def _mills(lam: NDArray[np.float64]) -> NDArray[np.float64]:
    """``F_0 / phi`` (Mills ratio), computed without underflow for large ``lam``."""
    return math.sqrt(math.pi / 2.0) * special.erfcx(lam / math.sqrt(2.0))


def f1_closed_form(lam: ArrayLike) -> NDArray[np.float64]:
    """``F_1(lam) = phi(lam) - lam F_0(lam)`` (exact)."""
    lam = np.asarray(lam, dtype=float)
    return np.where(lam > 0.0, _phi(lam) * (1.0 - lam * _mills(np.abs(lam))),
                    _phi(lam) - lam * f0_closed_form(lam))


def f2_closed_form(lam: ArrayLike) -> NDArray[np.float64]:
    """``F_2(lam) = (1 + lam^2) F_0(lam) - lam phi(lam)`` (exact, eq. 43's function)."""
    lam = np.asarray(lam, dtype=float)
    pos = _phi(lam) * ((1.0 + lam * lam) * _mills(np.abs(lam)) - lam)
    neg = (1.0 + lam * lam) * f0_closed_form(lam) - lam * _phi(lam)
    return np.where(lam > 0.0, pos, neg)


def _half_order_bessel(lam: NDArray[np.float64]) -> tuple[NDArray, NDArray]:
    """``(F_3/2, F_5/2)`` for ``lam > 0`` by the Bessel-K route (see module docstring)."""
    x = 0.25 * lam * lam
    k14 = special.kve(0.25, x)
    k34 = special.kve(0.75, x)
    scale = np.exp(-0.5 * lam * lam)          # exp(-lam^2/4) * exp(-x) from kve
    e_m12 = np.sqrt(lam / (2.0 * math.pi)) * k14 * scale            # e^{-l^2/4} D_{-1/2}
    e_p12 = lam**1.5 * (k14 + k34) / (2.0 * _SQRT2PI) * scale       # e^{-l^2/4} D_{1/2}
    e_m32 = 2.0 * (e_p12 - lam * e_m12)
    e_m52 = (2.0 / 3.0) * (e_m12 - lam * e_m32)
    e_m72 = 0.4 * (e_m32 - lam * e_m52)
    return (special.gamma(2.5) / _SQRT2PI * e_m52,
            special.gamma(3.5) / _SQRT2PI * e_m72)


def _half_order_pbdv(n: float, lam: NDArray[np.float64]) -> NDArray[np.float64]:
    d, _ = special.pbdv(-n - 1.0, lam)
    return special.gamma(n + 1.0) / _SQRT2PI * np.exp(-0.25 * lam * lam) * d


@cache
def _laguerre(n: float) -> tuple[NDArray, NDArray]:
    return special.roots_genlaguerre(_LAGUERRE_NODES, n)


def _large_lambda(n: float, lam: NDArray[np.float64]) -> NDArray[np.float64]:
    """``F_n = phi(lam) lam^-(n+1) int_0^inf u^n e^-u exp(-u^2/(2 lam^2)) du`` by Gauss-Laguerre.

    Exact to rounding for ``lam >= 2`` with 40 nodes (the factor ``exp(-u^2/(2 lam^2))`` is
    smooth on the scale of the weight); avoids the ``~lam^6`` cancellation of the Bessel
    recurrence at large ``lam``.
    """
    x, w = _laguerre(n)
    s = np.exp(-np.square(x[None, :] / lam[:, None]) / 2.0) @ w
    return _phi(lam) * lam ** (-(n + 1.0)) * s


def _half_order(n: float, lam: NDArray[np.float64]) -> NDArray[np.float64]:
    out = np.empty_like(lam)
    small = lam <= _BESSEL_MIN_LAMBDA
    large = lam > _LAGUERRE_MIN_LAMBDA
    mid = ~(small | large)
    out[small] = _half_order_pbdv(n, lam[small])
    out[mid] = _half_order_bessel(lam[mid])[0 if n == 1.5 else 1]
    out[large] = _large_lambda(n, lam[large])
    return out


def f32_closed_form(lam: ArrayLike) -> NDArray[np.float64]:
    """``F_3/2(lam)`` exact (``-F_5/2' / 2.5``); routes as :func:`f52_closed_form`."""
    lam = np.atleast_1d(np.asarray(lam, dtype=float))
    return _half_order(1.5, lam.ravel()).reshape(lam.shape)


def f52_closed_form(lam: ArrayLike) -> NDArray[np.float64]:
    """``F_5/2(lam)`` of eq. (39), exact; Bessel-K route for ``lam > 0.25``.

    ``F_5/2 = Gamma(7/2) (2 pi)^(-1/2) exp(-lam^2/4) D_{-7/2}(lam)`` with ``D_{-7/2}``
    from ``K_{1/4}(lam^2/4)``, ``K_{3/4}(lam^2/4)`` (module docstring) for
    ``0.25 < lam <= 4``; scipy ``pbdv`` for ``lam <= 0.25``; Gauss-Laguerre quadrature of
    the defining integral for ``lam > 4``. Returns an array of at least one dimension.
    """
    lam = np.atleast_1d(np.asarray(lam, dtype=float))
    return _half_order(2.5, lam.ravel()).reshape(lam.shape)


# --- polynomial fits ---------------------------------------------------------------------
@cache
def _poly_root(coeffs: tuple[float, ...]) -> float:
    roots = np.roots(coeffs)
    real = np.sort(roots[np.abs(roots.imag) < 1e-12].real)
    pos = real[real > 0.0]
    return float(pos[0]) if pos.size else math.inf


def _poly_clamped(coeffs: tuple[float, ...], lam: NDArray[np.float64], deriv: bool):
    root = min(_poly_root(coeffs), 4.0)
    c = np.asarray(coeffs)
    val = np.polyval(np.polyder(c) if deriv else c, lam)
    return np.where(lam < root, val, 0.0)


def f52_polynomial(lam: ArrayLike) -> NDArray[np.float64]:
    """Eq. (40), clamped: zero from its only real root (2.2239) on, i.e. never negative."""
    return _poly_clamped(F52_POLYNOMIAL, np.asarray(lam, dtype=float), False)


def f2_polynomial(lam: ArrayLike) -> NDArray[np.float64]:
    """Companion 5th-order F_2 fit, clamped: zero from its only real root (2.2946) on."""
    return _poly_clamped(F2_POLYNOMIAL, np.asarray(lam, dtype=float), False)


# --- fast exact evaluation by an interpolant of ln F -------------------------------------
class _LogTable:
    """Piecewise-cubic Hermite interpolant of ``g = ln F_n`` on a uniform grid."""

    def __init__(self, lam: NDArray, f: NDArray, df: NDArray) -> None:
        h = lam[1] - lam[0]
        g = np.log(f)
        dg = df / f * h                      # derivative w.r.t. the local coordinate
        g0, g1, d0, d1 = g[:-1], g[1:], dg[:-1], dg[1:]
        # g(t) = c0 + c1 t + c2 t^2 + c3 t^3 on t in [0, 1]
        self.c0 = g0
        self.c1 = d0
        self.c2 = 3.0 * (g1 - g0) - 2.0 * d0 - d1
        self.c3 = 2.0 * (g0 - g1) + d0 + d1
        self.lo = float(lam[0])
        self.hi = float(lam[-1])
        self.inv_h = 1.0 / h
        self.n = lam.size - 1

    def __call__(self, lam: NDArray, deriv: bool):
        t = (lam - self.lo) * self.inv_h
        i = np.clip(t.astype(np.intp), 0, self.n - 1)
        t = t - i
        c1, c2, c3 = self.c1[i], self.c2[i], self.c3[i]
        f = np.exp(self.c0[i] + t * (c1 + t * (c2 + t * c3)))
        if not deriv:
            return f, None
        return f, f * (c1 + t * (2.0 * c2 + 3.0 * t * c3)) * self.inv_h


def _table_grid() -> NDArray[np.float64]:
    n = round((TABLE_LAMBDA_MAX - TABLE_LAMBDA_MIN) / TABLE_STEP)
    return np.linspace(TABLE_LAMBDA_MIN, TABLE_LAMBDA_MAX, n + 1)


@cache
def _table_f52() -> _LogTable:
    lam = _table_grid()
    return _LogTable(lam, f52_closed_form(lam), -2.5 * f32_closed_form(lam))


@cache
def _table_f2() -> _LogTable:
    lam = _table_grid()
    return _LogTable(lam, f2_closed_form(lam), -2.0 * f1_closed_form(lam))


def _eval_table(table: _LogTable, closed, closed_deriv, lam: ArrayLike, deriv: bool):
    lam = np.asarray(lam, dtype=float)
    f = np.zeros_like(lam)
    df = np.zeros_like(lam) if deriv else None
    inside = (lam >= table.lo) & (lam <= table.hi)
    if inside.all():                        # common case: no masking copies
        return table(lam, deriv)
    fi, dfi = table(lam[inside], deriv)
    f[inside] = fi
    below = lam < table.lo
    if below.any():
        f[below] = closed(lam[below])
    if deriv:
        df[inside] = dfi
        if below.any():
            df[below] = closed_deriv(lam[below])
    if np.isnan(lam).any():
        raise InputError("lambda", "nan", "finite film ratios h/sigma")
    return f, df


def gt_f52(lam: ArrayLike, method: str = "exact") -> NDArray[np.float64]:
    """Greenwood-Tripp ``F_5/2(lam)`` (eq. 39), vectorised.

    Parameters
    ----------
    lam : array_like
        Film ratio ``h / sigma`` (-).
    method : {"exact", "polynomial"}
        ``"exact"``: closed form via the ln-F interpolant (relative error < 1e-10);
        ``"polynomial"``: eq. (40) clamped at its root 2.2239 (zero beyond).
    """
    _method_check(method)
    if method == "polynomial":
        return f52_polynomial(lam)
    return _eval_table(_table_f52(), f52_closed_form, None, lam, False)[0]


def gt_f52_and_derivative(lam: ArrayLike, method: str = "exact"
                          ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``(F_5/2(lam), dF_5/2/dlam)``; the derivative is that of the evaluated function."""
    _method_check(method)
    lam = np.asarray(lam, dtype=float)
    if method == "polynomial":
        return (f52_polynomial(lam),
                _poly_clamped(F52_POLYNOMIAL, lam, True))
    return _eval_table(_table_f52(), f52_closed_form,
                       lambda x: -2.5 * f32_closed_form(x), lam, True)


def gt_f52_derivative(lam: ArrayLike, method: str = "exact") -> NDArray[np.float64]:
    """``dF_5/2 / dlam`` (exact: ``-5/2 F_3/2``, from the same interpolant)."""
    return gt_f52_and_derivative(lam, method)[1]


def gt_f2(lam: ArrayLike, method: str = "exact") -> NDArray[np.float64]:
    """Greenwood-Tripp ``F_2(lam)`` (eq. 43), vectorised; methods as :func:`gt_f52`."""
    _method_check(method)
    if method == "polynomial":
        return f2_polynomial(lam)
    return _eval_table(_table_f2(), f2_closed_form, None, lam, False)[0]


# --- local asperity pressure and contact area --------------------------------------------
def asperity_pressure_coefficient_pa(rough: Roughness, composite_modulus_pa: float) -> float:
    """``K = (16 sqrt 2 / 15) pi (zeta kappa sigma)^2 sqrt(sigma/kappa) E'`` (Pa): ``p_a = K F``.

    ~9.72e8 Pa for the default roughness and E' = 67.4 GPa (p_a = 7.8e7 Pa at lam = 1).
    """
    if not (math.isfinite(composite_modulus_pa) and composite_modulus_pa > 0.0):
        raise InputError("composite_modulus_pa", composite_modulus_pa, "> 0")
    return (16.0 * math.sqrt(2.0) / 15.0 * math.pi * rough.zeta_kappa_sigma**2
            * math.sqrt(rough.sigma_over_kappa) * composite_modulus_pa)


def asperity_pressure_pa(rough: Roughness, composite_modulus_pa: float,
                         film_m: ArrayLike) -> NDArray[np.float64]:
    """Local asperity pressure ``p_a(h) = K F_5/2(h/sigma)`` (Pa), eq. (39) per unit area.

    Parameters
    ----------
    rough : Roughness
        Roughness groups, composite sigma and ``f52_method``.
    composite_modulus_pa : float
        ``E'`` with ``1/E' = sum (1 - nu^2)/E``
        (:meth:`tribology.params.Liner.composite_modulus_pa`).
    film_m : array_like
        Local film thickness ``h(x)`` (m) (separation of the mean planes).
    """
    k = asperity_pressure_coefficient_pa(rough, composite_modulus_pa)
    lam = np.asarray(film_m, dtype=float) / rough.sigma_m
    return k * gt_f52(lam, rough.f52_method)


def asperity_pressure_and_derivative(rough: Roughness, composite_modulus_pa: float,
                                     film_m: ArrayLike
                                     ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``(p_a(h)`` in Pa, ``dp_a/dh`` in Pa/m``)``, ``dp_a/dh = K F_5/2'(h/sigma) / sigma < 0``."""
    k = asperity_pressure_coefficient_pa(rough, composite_modulus_pa)
    sigma = rough.sigma_m
    f, df = gt_f52_and_derivative(np.asarray(film_m, dtype=float) / sigma, rough.f52_method)
    return k * f, (k / sigma) * df


def asperity_area_fraction(rough: Roughness, film_m: ArrayLike) -> NDArray[np.float64]:
    """Local asperity contact-area fraction ``A_a/A = pi^2 (zeta kappa sigma)^2 F_2(h/sigma)``.

    Eq. (43) per unit apparent area; integrate over the face for ``A_e``.
    """
    lam = np.asarray(film_m, dtype=float) / rough.sigma_m
    return math.pi**2 * rough.zeta_kappa_sigma**2 * gt_f2(lam, rough.f2_method)


# --- higher orders for integrals of F_5/2 over a linear film (tribology.land_film) ----------
#: Above this the orders 7/2 and 9/2 use Gauss-Laguerre (the recurrence loses ~lam^10).
_LAGUERRE_MIN_LAMBDA_HIGH = 2.0


def _half_order_bessel_high(lam: NDArray[np.float64]) -> tuple[NDArray, NDArray]:
    """``(F_7/2, F_9/2)`` for ``lam > 0`` by the Bessel-K route, two more recurrence steps.

    From ``e^{-lam^2/4} D_{-5/2}``, ``D_{-7/2}`` (i.e. ``F_3/2``, ``F_5/2``):
    ``D_{-9/2} = (2/7)(D_{-5/2} - lam D_{-7/2})``, ``D_{-11/2} = (2/9)(D_{-7/2} - lam D_{-9/2})``
    (``D_{nu-1} = (lam D_nu - D_{nu+1}) / nu``, as the module docstring).
    """
    f32, f52 = _half_order_bessel(lam)
    e_m52 = f32 * _SQRT2PI / special.gamma(2.5)
    e_m72 = f52 * _SQRT2PI / special.gamma(3.5)
    e_m92 = (2.0 / 7.0) * (e_m52 - lam * e_m72)
    e_m112 = (2.0 / 9.0) * (e_m72 - lam * e_m92)
    return (special.gamma(4.5) / _SQRT2PI * e_m92,
            special.gamma(5.5) / _SQRT2PI * e_m112)


def _half_order_high(n: float, lam: NDArray[np.float64]) -> NDArray[np.float64]:
    """``F_n`` for ``n = 7/2, 9/2``: pbdv, Bessel-K, then Gauss-Laguerre from ``lam > 2``."""
    out = np.empty_like(lam)
    pick = np.digitize(lam, [_BESSEL_MIN_LAMBDA, _LAGUERRE_MIN_LAMBDA_HIGH], right=True)
    routes = (partial(_half_order_pbdv, n),
              lambda x: _half_order_bessel_high(x)[0 if n == 3.5 else 1],
              partial(_large_lambda, n))
    for k, route in enumerate(routes):
        sel = pick == k
        out[sel] = route(lam[sel])
    return out


def f72_closed_form(lam: ArrayLike) -> NDArray[np.float64]:
    """``F_7/2(lam)`` exact: ``dF_7/2/dlam = -(7/2) F_5/2``, so ``int F_5/2 = -F_7/2 / (7/2)``.

    Routes as :func:`f52_closed_form` but with Gauss-Laguerre from ``lam > 2`` (two more
    recurrence steps). Returns an array of at least one dimension.
    """
    lam = np.atleast_1d(np.asarray(lam, dtype=float))
    return _half_order_high(3.5, lam.ravel()).reshape(lam.shape)


def f92_closed_form(lam: ArrayLike) -> NDArray[np.float64]:
    """``F_9/2(lam)`` exact (``dF_9/2/dlam = -(9/2) F_7/2``); routes as :func:`f72_closed_form`."""
    lam = np.atleast_1d(np.asarray(lam, dtype=float))
    return _half_order_high(4.5, lam.ravel()).reshape(lam.shape)


def f52_polynomial_root() -> float:
    """``lambda`` from which the clamped eq. (40) is zero (its root 2.2239, at most 4)."""
    return min(_poly_root(F52_POLYNOMIAL), 4.0)


@cache
def _table_high(n: float) -> _LogTable:
    """ln-F table of ``F_7/2`` (``n = 3.5``) or ``F_9/2`` (4.5), derivative ``-n F_(n-1)``."""
    lam = _table_grid()
    f, lower = ((f72_closed_form, f52_closed_form) if n == 3.5
                else (f92_closed_form, f72_closed_form))
    return _LogTable(lam, f(lam), -n * lower(lam))


def gt_f72_f92(lam: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``(F_7/2(lam), F_9/2(lam))`` fast: ln-F interpolants as :func:`gt_f52` (exact method).

    The antiderivatives of ``F_5/2`` over a linear film (``int F_5/2 = -F_7/2/(7/2)``,
    ``int F_7/2 = -F_9/2/(9/2)``); closed forms below the table, 0 above it.
    """
    return (_eval_table(_table_high(3.5), f72_closed_form, None, lam, False)[0],
            _eval_table(_table_high(4.5), f92_closed_form, None, lam, False)[0])
