"""Groove-land film of a twisted ring: linear gap and linear squeeze rate across the land.

:func:`tribology.groove.land_reaction` takes the land film parallel (paper eqs. 47-49).
A twisted ring section wedges it: across the wetted width ``L`` the gap and its rate are

    h(y) = h1 + (h2 - h1) y / L,     dh/dt(y) = v1 + (v2 - v1) y / L,     0 <= y <= L

(``y = 0`` the inner, groove-back edge; approach and rotation of the flank). Pure squeeze,
isoviscous, gauge pressure 0 at both edges:

    d/dy (h^3 dp/dy) = 12 eta dh/dt(y)                                          (T10)

Full film in closed form through the central moments ``K_n = int_-1^1 s^n (1 + e s)^-3 ds``
of the gap weight (:func:`tribology.tilted_pad.gap_moments`; ``h = h_m (1 + e s)``,
``s = 2y/L - 1``, ``dh/dt = v_m + v_t s``), docs/twist_kernels.md s.4, eqs. T10-T21:

    W = -(3 eta L^3 / (2 h_m^3)) (v_m S11 + v_t S12 / 2)                        (T14)
    M = -(3 eta L^4 / (8 h_m^3)) (v_m S12 + v_t S22 / 2)                        (T15)

with ``S_ab = K_(a+b) - K_a K_b / K_0`` (the weight's covariances; no cancellation as
``h1 -> h2``). ``M`` is the moment about the land's mid-width, ``int (y - L/2) p dy``.
Cavitation (``p >= -dp_cav``, T18) with Swift-Stieber free boundaries (T19-T21) is in
:mod:`tribology._land_cavity`; asperity contact integrates the Greenwood-Tripp pressure of
``h(y)`` over the land exactly (:func:`asperity_land`), the flooded switch takes the mean
gap. All per unit circumferential length, force + away from the land (as
:mod:`tribology.groove`).
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from analytic.errors import InputError
from tribology._land_cavity import cavitated
from tribology.contact import (
    TABLE_LAMBDA_MAX,
    asperity_pressure_and_derivative,
    asperity_pressure_coefficient_pa,
    f52_polynomial_root,
    gt_f52,
    gt_f72_f92,
)
from tribology.groove import (
    Groove,
    _check_dp,  # one wording of the argument checks
    flooded_fraction,
)
from tribology.tilted_pad import _positive_scalar as _positive
from tribology.tilted_pad import gap_moments

#: Gauss-Legendre pairs ``(+s, -s)`` of the asperity integral's quadrature branch.
_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(16)
_GL_S = _GL_NODES[_GL_NODES > 0.0]
_GL_W = _GL_WEIGHTS[_GL_NODES > 0.0]
#: ``|lambda2 - lambda1|`` below which the asperity integral uses the quadrature (T17).
ASPERITY_CLOSED_FORM_MIN_SPAN = 1.0


class TwistedLandReaction(NamedTuple):
    """Reaction of one twisted land on the ring per unit length (+ away from the land).

    Arrays of shape ``(n,)``; ``stiffness = d(total, moment)/d(gap_inner, gap_outer)``
    and ``damping = d(total, moment)/d(rate_inner, rate_outer)``, shape ``(n, 2, 2)``
    (row: total, moment; column: inner, outer edge).
    """

    total_n_m: NDArray[np.float64]
    moment_n: NDArray[np.float64]
    squeeze_n_m: NDArray[np.float64]
    asperity_n_m: NDArray[np.float64]
    squeeze_moment_n: NDArray[np.float64]
    asperity_moment_n: NDArray[np.float64]
    flooded: NDArray[np.float64]
    stiffness: NDArray[np.float64]
    damping: NDArray[np.float64]


class TwistedSqueeze(NamedTuple):
    """Squeeze film of a linear gap and rate (T10-T21) with its exact Jacobians.

    ``load_n_m`` and ``moment_n`` (about mid-width), shape ``(n,)``; ``d_gap`` and
    ``d_rate`` shape ``(n, 2, 2)`` as :class:`TwistedLandReaction`; ``branch``: 0 full
    film, 1 cavitated (free boundaries ``inner_boundary_m`` ``<`` ``outer_boundary_m``,
    the cavity between; NaN on the full film); ``boundary_error_m``: bound of the root
    solve's error in the free boundaries (0 on the full film).
    """

    load_n_m: NDArray[np.float64]
    moment_n: NDArray[np.float64]
    d_gap: NDArray[np.float64]
    d_rate: NDArray[np.float64]
    branch: NDArray[np.int64]
    inner_boundary_m: NDArray[np.float64]
    outer_boundary_m: NDArray[np.float64]
    boundary_error_m: NDArray[np.float64]


def _edges_to_centre(h1: NDArray, h2: NDArray) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """``h_m, e`` and ``de/dh1, de/dh2`` of the edge gaps (``dh_m/dh_i = 1/2``)."""
    s = h1 + h2
    return 0.5 * s, (h2 - h1) / s, -2.0 * h2 / (s * s), 2.0 * h1 / (s * s)


#: ``|e|`` from which the covariances are taken about the thin edge (T13a).
THIN_EDGE_THRESHOLD = 0.9


def _covariances(e: NDArray) -> tuple[NDArray, NDArray]:
    """``(S11, S12, S22)`` and their ``e``-derivatives (T13), shape ``(3,) + e.shape``.

    From the central moments for ``|e| <`` :data:`THIN_EDGE_THRESHOLD`; beyond, where the
    weight crowds into the thin edge and ``K_(a+b) - K_a K_b/K_0`` would lose
    ``eps/(1 - |e|)^2``, from the moments about that edge (:func:`_thin_edge_covariances`).
    """
    e = np.asarray(e, dtype=float)
    thin = np.abs(e) >= THIN_EDGE_THRESHOLD
    el = np.where(thin, 0.0, e)
    k = gap_moments(el, 3, 5)
    dk = -3.0 * gap_moments(el, 4, 6)[1:]          # dK_n/de = -3 K_(n+1)^(4)
    k0, dk0 = k[0], dk[0]
    s, ds = [], []
    for a, b in ((1, 1), (1, 2), (2, 2)):
        s.append(k[a + b] - k[a] * k[b] / k0)
        ds.append(dk[a + b] - (dk[a] * k[b] + k[a] * dk[b]) / k0
                  + k[a] * k[b] * dk0 / (k0 * k0))
    s, ds = np.stack(s), np.stack(ds)
    if np.any(thin):
        s[:, thin], ds[:, thin] = _thin_edge_covariances(e[thin])
    return s, ds


def _edge_moments(lo: NDArray, hi: NDArray, power: int) -> NDArray:
    """``N_j = int_0^(hi-lo) t^j (lo + t)^-power dt``, ``j = 0..4``, about the thin end.

    Binomial in ``u = lo + t``: ``sum_k C(j,k) (-lo)^(j-k) int_lo^hi u^(k-power) du``;
    every term is O(1) relative to the result as ``lo -> 0`` (no cancellation there).
    """
    ints = [np.log(hi / lo) if k - power + 1 == 0
            else (hi ** (k - power + 1) - lo ** (k - power + 1)) / (k - power + 1)
            for k in range(5)]
    return np.stack([sum(math.comb(j, k) * (-lo) ** (j - k) * ints[k] for k in range(j + 1))
                     for j in range(5)])


def _thin_edge_covariances(e: NDArray) -> tuple[NDArray, NDArray]:
    """(T13a): ``S`` from the moments ``N_j`` of ``t = e (1 + s)`` about the thin edge.

    For ``e > 0`` (``e < 0`` by the mirror ``s -> -s``: ``S12`` changes sign) with
    ``c_jk = N_(j+k) - N_j N_k / N_0``: ``S11 = c11/e^3``,
    ``S12 = c12/e^4 - 2 c11/e^3``, ``S22 = c22/e^5 - 4 c12/e^4 + 4 c11/e^3``;
    ``dN_j/de = 2 (2e)^j/(1+e)^3 + 3 int t^j (lo + t)^-4 dt``.
    """
    sign = np.sign(e)
    a = np.abs(e)
    lo, hi = 1.0 - a, 1.0 + a
    n3 = _edge_moments(lo, hi, 3)
    dn = (2.0 * (2.0 * a) ** np.arange(5)[:, None] / hi**3
          + 3.0 * _edge_moments(lo, hi, 4))
    n0, dn0 = n3[0], dn[0]

    def cov(j, k):
        c = n3[j + k] - n3[j] * n3[k] / n0
        dc = dn[j + k] - (dn[j] * n3[k] + n3[j] * dn[k]) / n0 + n3[j] * n3[k] * dn0 / n0**2
        return c, dc

    (c11, d11), (c12, d12), (c22, d22) = cov(1, 1), cov(1, 2), cov(2, 2)
    s11 = c11 / a**3
    s12 = c12 / a**4 - 2.0 * c11 / a**3
    s22 = c22 / a**5 - 4.0 * c12 / a**4 + 4.0 * c11 / a**3
    ds11 = d11 / a**3 - 3.0 * c11 / a**4
    ds12 = d12 / a**4 - 4.0 * c12 / a**5 - 2.0 * d11 / a**3 + 6.0 * c11 / a**4
    ds22 = (d22 / a**5 - 5.0 * c22 / a**6 - 4.0 * d12 / a**4 + 16.0 * c12 / a**5
            + 4.0 * d11 / a**3 - 12.0 * c11 / a**4)
    # mirror: S11, S22 even in e, S12 odd; derivatives the other way round
    return (np.stack([s11, sign * s12, s22]),
            np.stack([sign * ds11, ds12, sign * ds22]))


def full_film(h1: NDArray, h2: NDArray, v1: NDArray, v2: NDArray, eta: float,
              length: float) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """Full film (T14, T15): load, moment, ``d/d(h1, h2)`` and ``d/d(v1, v2)``.

    Arrays of shape ``(n,)``; the Jacobians have shape ``(n, 2, 2)`` (row: load, moment).
    """
    hm, e, de1, de2 = _edges_to_centre(h1, h2)
    vm, vt = 0.5 * (v1 + v2), 0.5 * (v2 - v1)
    (s11, s12, s22), (d11, d12, d22) = _covariances(e)
    c = 3.0 * eta * length**2 / hm**3
    cw, cm = 0.5 * length * c, 0.25 * length**2 * c
    load = -cw * (vm * s11 + 0.5 * vt * s12)
    moment = -0.5 * cm * (vm * s12 + 0.5 * vt * s22)
    dload_de = -cw * (vm * d11 + 0.5 * vt * d12)
    dmom_de = -0.5 * cm * (vm * d12 + 0.5 * vt * d22)
    d_gap = np.empty((*h1.shape, 2, 2))
    for j, de in enumerate((de1, de2)):          # dh_m/dh_j = 1/2
        d_gap[:, 0, j] = -1.5 * load / hm + dload_de * de
        d_gap[:, 1, j] = -1.5 * moment / hm + dmom_de * de
    dw_vm, dw_vt = -cw * s11, -0.5 * cw * s12
    dm_vm, dm_vt = -0.5 * cm * s12, -0.25 * cm * s22
    d_rate = np.empty_like(d_gap)
    d_rate[:, 0, 0], d_rate[:, 0, 1] = 0.5 * (dw_vm - dw_vt), 0.5 * (dw_vm + dw_vt)
    d_rate[:, 1, 0], d_rate[:, 1, 1] = 0.5 * (dm_vm - dm_vt), 0.5 * (dm_vm + dm_vt)
    return load, moment, d_gap, d_rate


def twisted_squeeze(gap_inner_m: ArrayLike, gap_outer_m: ArrayLike, rate_inner_m_s: ArrayLike,
                    rate_outer_m_s: ArrayLike, *, viscosity_pa_s: float, width_m: float,
                    cavitation_dp_pa: float = 0.0) -> TwistedSqueeze:
    """Squeeze film of a land with linear gap and rate, cavitated at ``-dp_cav`` (T10-T21).

    Parameters
    ----------
    gap_inner_m, gap_outer_m : array_like
        Gaps at ``y = 0`` and ``y = L`` (m), > 0; broadcast to shape ``(n,)``.
    rate_inner_m_s, rate_outer_m_s : array_like
        ``dh/dt`` at the two edges (m/s), < 0 closing.
    viscosity_pa_s, width_m : float
        ``eta`` (Pa s) and the wetted width ``L`` (m).
    cavitation_dp_pa : float
        ``p_ambient - p_cav >= 0`` (Pa); ``inf``: full film in any tension (eq. 47 as
        printed); 0 (default): no tensile film.

    Returns
    -------
    TwistedSqueeze
    """
    eta = _positive("viscosity_pa_s", viscosity_pa_s)
    length = _positive("width_m", width_m)
    dp = _check_dp(cavitation_dp_pa)
    h1, h2, v1, v2 = (np.atleast_1d(np.asarray(a, dtype=float)).ravel() for a in
                      np.broadcast_arrays(gap_inner_m, gap_outer_m, rate_inner_m_s,
                                          rate_outer_m_s))
    for name, h in (("gap_inner_m", h1), ("gap_outer_m", h2)):
        if h.size and not np.all(np.isfinite(h) & (h > 0.0)):
            raise InputError(name, float(np.min(h)), "> 0 (finite) everywhere")
    for name, v in (("rate_inner_m_s", v1), ("rate_outer_m_s", v2)):
        if v.size and not np.all(np.isfinite(v)):
            raise InputError(name, "non-finite values", "finite rates")
    load, moment, d_gap, d_rate = full_film(h1, h2, v1, v2, eta, length)
    nan = np.full(h1.shape, np.nan)
    out = TwistedSqueeze(load, moment, d_gap, d_rate, np.zeros(h1.shape, dtype=np.int64),
                         nan, nan.copy(), np.zeros(h1.shape))
    opening = (v1 > 0.0) | (v2 > 0.0)
    if math.isinf(dp) or not np.any(opening):
        return out
    return cavitated(out, opening, h1, h2, v1, v2, eta, length, dp)


# --- asperity contact over the land ------------------------------------------------------
def _asperity_quadrature(rough: Any, modulus: float, h1: NDArray, h2: NDArray, length: float
                         ) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """Gauss-Legendre (16 nodes in symmetric pairs) of ``p_a(h(y))`` over the land (T17).

    For the polynomial ``F_5/2`` (eq. 40, clamped at its root ``r``) the rule runs over
    the part of the land where ``lambda < r`` only, so it is exact (degree <= 6).
    """
    lo, hi = np.full(h1.shape, -1.0), np.full(h1.shape, 1.0)
    if rough.f52_method == "polynomial":
        # h(s) = hc + half s stays below the root's gap on [lo, hi]
        root_h = f52_polynomial_root() * rough.sigma_m
        hc, half = 0.5 * (h1 + h2), 0.5 * (h2 - h1)
        with np.errstate(divide="ignore", invalid="ignore"):
            s_root = np.clip((root_h - hc) / half, -1.0, 1.0)
        flat = np.where(hc < root_h, 1.0, -1.0)
        hi = np.where(half > 0.0, s_root, np.where(half == 0.0, flat, 1.0))
        lo = np.where(half < 0.0, s_root, -1.0)
    mid, rad = 0.5 * (lo + hi), 0.5 * (hi - lo)
    # all nodes at once: rows (+s_k, -s_k) pairs, so the sums below are symmetric
    s = mid[None, :] + np.concatenate([_GL_S, -_GL_S])[:, None] * rad[None, :]
    w = np.concatenate([_GL_W, _GL_W])[:, None] * rad[None, :]
    p, dpdh = asperity_pressure_and_derivative(rough, modulus, 0.5 * (1.0 - s) * h1
                                               + 0.5 * (1.0 + s) * h2)
    npair = _GL_S.size

    def pair_sum(x):         # sum over the (+s, -s) pairs, the pairs added first
        return np.sum(x[:npair] + x[npair:], axis=0)

    wl, wr = w * 0.5 * (1.0 - s), w * 0.5 * (1.0 + s)
    area = (pair_sum(w * p), pair_sum(w * s * p), pair_sum(wl * dpdh), pair_sum(wr * dpdh))
    dmom = np.stack([pair_sum(wl * s * dpdh), pair_sum(wr * s * dpdh)])
    # boundary terms of a moving limit vanish: the clamped polynomial is 0 at its root
    return (0.5 * length * area[0], 0.25 * length**2 * area[1],
            0.5 * length * np.stack(area[2:]), 0.25 * length**2 * dmom)


def _asperity_closed(rough: Any, modulus: float, h1: NDArray, h2: NDArray, length: float
                     ) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """Exact integral of ``K F_5/2(lambda(y))`` through ``F_7/2``, ``F_9/2`` (T16).

    The three from the ln-F tables of :mod:`tribology.contact` (< 1.2e-11 relative).

    ``Phi_7 = (2/7) F_7/2``, ``Phi_9 = (4/63) F_9/2`` (``Phi_7' = -F_5/2``,
    ``Phi_9' = -Phi_7``); ``A = int_-1^1 F_5/2 ds = 2 (Phi_7(l1) - Phi_7(l2)) / D`` and
    ``B = int s F_5/2 ds = 4 [-(D/2)(Phi_7(l1) + Phi_7(l2)) + Phi_9(l1) - Phi_9(l2)] / D^2``
    with ``D = l2 - l1`` (used for ``|D| >=`` :data:`ASPERITY_CLOSED_FORM_MIN_SPAN`).
    """
    k = asperity_pressure_coefficient_pa(rough, modulus)
    sigma = rough.sigma_m
    l1, l2 = h1 / sigma, h2 / sigma
    lam = np.concatenate([l1, l2])
    f5 = gt_f52(lam)
    f7, f9 = gt_f72_f92(lam)
    n = l1.size
    f5a, f5b = f5[:n], f5[n:]
    p7a, p7b = (2.0 / 7.0) * f7[:n], (2.0 / 7.0) * f7[n:]
    p9a, p9b = (4.0 / 63.0) * f9[:n], (4.0 / 63.0) * f9[n:]
    d = l2 - l1
    a = 2.0 * (p7a - p7b) / d
    da = np.stack([-2.0 * f5a / d + a / d, 2.0 * f5b / d - a / d])
    num = -0.5 * d * (p7a + p7b) + p9a - p9b
    b = 4.0 * num / (d * d)
    dn1 = 0.5 * (p7b - p7a) + 0.5 * d * f5a
    dn2 = 0.5 * (p7b - p7a) + 0.5 * d * f5b
    db = np.stack([4.0 * dn1 / d**2 + 2.0 * b / d, 4.0 * dn2 / d**2 - 2.0 * b / d])
    cw, cm = 0.5 * length * k, 0.25 * length**2 * k
    return cw * a, cm * b, cw * da / sigma, cm * db / sigma


def asperity_land(rough: Any, composite_modulus_pa: float, gap_inner_m: NDArray,
                  gap_outer_m: NDArray, width_m: float
                  ) -> tuple[NDArray, NDArray, NDArray]:
    """Greenwood-Tripp load and moment of a land with a linear gap, exact (T16, T17).

    ``W_a = int_0^L p_a(h(y)) dy``, ``M_a = int_0^L (y - L/2) p_a(h(y)) dy`` with
    ``p_a = K F_5/2(h/sigma)`` (eq. 39, :func:`tribology.contact.asperity_pressure_pa`).
    Gaps below ``-10 sigma`` are clipped there (as :func:`tribology.groove.land_reaction`;
    a wall already, it keeps wild iterates finite; beyond it the derivative is the one at
    the clip, so an iterate is still pushed back).

    Returns
    -------
    (W_a, M_a, jac) : ndarrays
        N/m, N m/m, and ``d(W_a, M_a)/d(h1, h2)`` of shape ``(n, 2, 2)``.
    """
    floor = -10.0 * rough.sigma_m
    h1 = np.maximum(gap_inner_m, floor)
    h2 = np.maximum(gap_outer_m, floor)
    load, moment = np.zeros(h1.shape), np.zeros(h1.shape)
    jac = np.zeros((*h1.shape, 2, 2))
    span = np.abs(h2 - h1) / rough.sigma_m
    closed = (span >= ASPERITY_CLOSED_FORM_MIN_SPAN) & (rough.f52_method == "exact")
    # no asperity load where the whole land is beyond the table's end (F_5/2(12) ~ 1e-35,
    # zero in land_reaction too)
    touching = np.minimum(h1, h2) < TABLE_LAMBDA_MAX * rough.sigma_m
    for mask, fn in ((closed & touching, _asperity_closed),
                     (~closed & touching, _asperity_quadrature)):
        if np.any(mask):
            w, m, dw, dm = fn(rough, composite_modulus_pa, h1[mask], h2[mask], width_m)
            load[mask], moment[mask] = w, m
            jac[mask, 0, :], jac[mask, 1, :] = dw.T, dm.T
    return load, moment, jac


# --- one land ----------------------------------------------------------------------------
def twisted_land_reaction(groove: Groove, gap_inner_m: ArrayLike, gap_outer_m: ArrayLike,
                          rate_inner_m_s: ArrayLike, rate_outer_m_s: ArrayLike, *,
                          viscosity_pa_s: float, ambient_pressure_pa: float,
                          roughness: Any | None = None,
                          composite_modulus_pa: float | None = None) -> TwistedLandReaction:
    """Squeeze film (flooded by the mean gap) + asperity contact of one twisted land.

    The twisted counterpart of :func:`tribology.groove.land_reaction`, same conventions
    and switches; with ``gap_inner == gap_outer`` and equal rates it is that function
    (total; stiffness and damping summed over the two edges) and the moment is 0.

    Parameters
    ----------
    groove : Groove
        Land width ``L``, flooded threshold and band, cavitation pressure, asperity model.
    gap_inner_m, gap_outer_m : array_like
        Gaps at the inner (groove-back, ``y = 0``) and outer (``y = L``) edge (m); any
        sign (the squeeze film is evaluated at ``max(h, 1e-3 sigma)`` per edge, the
        asperity model takes over); broadcast to shape ``(n,)``.
    rate_inner_m_s, rate_outer_m_s : array_like
        ``dh/dt`` at the two edges (m/s); linear in between.
    viscosity_pa_s : float
        Oil viscosity (Pa s), isoviscous.
    ambient_pressure_pa : float
        Absolute gas pressure at the land's edges (Pa).
    roughness : tribology.params.Roughness, optional
        Asperity model (no asperity load unless given).
    composite_modulus_pa : float, optional
        ``E'`` of ring and piston (:meth:`Groove.composite_modulus_pa`).

    Returns
    -------
    TwistedLandReaction
        ``moment_n = int (y - L/2) p dy`` about the land's mid-width (N m/m).
    """
    h1, h2, v1, v2 = (np.atleast_1d(np.asarray(a, dtype=float)).ravel() for a in
                      np.broadcast_arrays(gap_inner_m, gap_outer_m, rate_inner_m_s,
                                          rate_outer_m_s))
    if groove.cavitation_pressure_pa is None:
        dp = 0.0
    else:
        dp = max(float(ambient_pressure_pa) - float(groove.cavitation_pressure_pa), 0.0)
    floor = 1e-3 * (roughness.sigma_m if roughness is not None else 1e-6)
    chi, dchi = flooded_fraction(0.5 * (h1 + h2), groove.flooded_gap_m, groove.flooded_band_m)
    # the squeeze film only where the land is (partly) flooded: a dry land costs nothing
    wet = (chi > 0.0) | (dchi != 0.0)
    w, m = np.zeros(h1.shape), np.zeros(h1.shape)
    d_gap, d_rate = np.zeros((*h1.shape, 2, 2)), np.zeros((*h1.shape, 2, 2))
    sq = twisted_squeeze(np.maximum(h1[wet], floor), np.maximum(h2[wet], floor), v1[wet],
                         v2[wet], viscosity_pa_s=viscosity_pa_s,
                         width_m=groove.land_width_m, cavitation_dp_pa=dp)
    w[wet], m[wet], d_gap[wet], d_rate[wet] = sq.load_n_m, sq.moment_n, sq.d_gap, sq.d_rate
    d_gap *= np.stack([h1 > floor, h2 > floor], axis=-1)[:, None, :]
    sq_w, sq_m = chi * w, chi * m
    stiff = chi[:, None, None] * d_gap
    stiff[:, 0, :] += 0.5 * (dchi * w)[:, None]
    stiff[:, 1, :] += 0.5 * (dchi * m)[:, None]
    damp = chi[:, None, None] * d_rate
    asp_w, asp_m = np.zeros(h1.shape), np.zeros(h1.shape)
    if groove.asperity == "greenwood-tripp" and roughness is not None:
        if composite_modulus_pa is None:
            raise InputError("composite_modulus_pa", None, "E' (Pa) with a roughness model")
        asp_w, asp_m, asp_jac = asperity_land(roughness, composite_modulus_pa, h1, h2,
                                              groove.land_width_m)
        stiff = stiff + asp_jac
    return TwistedLandReaction(sq_w + asp_w, sq_m + asp_m, sq_w, asp_w, sq_m, asp_m, chi,
                               stiff, damp)
