"""Cavitated branches of the twisted land film (:mod:`tribology.land_film`), eqs. T18-T21.

Where the land opens (``dh/dt > 0`` somewhere) the film cannot go below the cavitation
gauge pressure ``-dp_cav``. Swift-Stieber: a cavity ``(a, b)`` at ``p = -dp_cav`` between
two full-film **edge zones** ``[0, a]`` and ``[b, L]``, with ``p = -dp_cav`` and
``p' = 0`` at each free boundary. In the inner zone ``h^3 p' = 12 eta (V(y) - V(a))``
(``V' = v``), so ``a`` is fixed by the inner zone alone,

    p_a(a) := 12 eta int_0^a (V(t) - V(a)) h^-3 dt = -dp_cav,
    dp_a/da = -12 eta v(a) I_0(a),   I_0(a) = int_0^a h^-3 dt                    (T19)

and ``b`` by the outer zone, the mirror image (``y -> L - y``). ``p_a`` rises where the
land closes and falls where it opens, so on the opening interval ``O = {v > 0}`` the root
is unique and bracketed: it exists iff ``p_a(sup O) <= -dp_cav``. The land cavitates iff
both roots exist and ``a < b`` (else the full film holds, ``p >= -dp_cav`` everywhere);
with ``dp_cav = 0`` a zone at an opening edge is empty (``a = 0`` or ``b = L``). Each zone
is a land of its own width in the central coordinates of :mod:`tribology.land_film`
(``p(-1) = 0``, ``p_s(1) = 0``; ``c = 3 eta l^2/h_m^3``, ``K_n = K_n^(3)(e)``):

    p_a = c [v_m (K1 - K0) + v_t (K2 - K0)/2]                                     (T20)
    W_z = (l c / 2) [v_m (2 K1 - K0 - K2) + v_t (K2 - K0 - K3 + K1)/2]
    M_z = -(l^2 c / 8) [v_m (K3 - K2 - K1 + K0) + v_t (K4 - 2 K2 + K0)/2]  (about its centre)

Cavity: ``W_c = -dp_cav (b - a)``, ``M_c = -(dp_cav/2) [(b - L/2)^2 - (a - L/2)^2]``.
The roots are found by a vectorised Newton iteration safeguarded by bisection on the
bracket; the Jacobians follow by implicit differentiation of (T19) (T21).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from tribology.tilted_pad import gap_moments

#: Newton/bisection iterations of the free-boundary solve (bisection alone: 2^-100).
MAX_ITERATIONS = 100
#: Stop when the Newton step is below this fraction of the land width.
STEP_TOLERANCE = 1e-14


#: Coefficients of ``K_0..K_4`` in the ``v_m`` and ``v_t`` brackets of (T20), rows
#: ``p_a``, ``W_z``, ``M_z``.
_ZONE_VM = np.array([[-1.0, 1.0, 0.0, 0.0, 0.0], [-1.0, 2.0, -1.0, 0.0, 0.0],
                     [1.0, -1.0, -1.0, 1.0, 0.0]])
_ZONE_VT = 0.5 * np.array([[-1.0, 0.0, 1.0, 0.0, 0.0], [-1.0, 1.0, 1.0, -1.0, 0.0],
                           [1.0, 0.0, -2.0, 0.0, 1.0]])


def _zone(a: NDArray, h1: NDArray, h2: NDArray, v1: NDArray, v2: NDArray, eta: float,
          length: float) -> tuple[NDArray, NDArray]:
    """Inner edge zone ``[0, a]`` (T20): ``(p_a, W_z, M_z about L/2)`` and their gradients.

    Returns ``values`` shape ``(3, n)`` and ``grad`` shape ``(3, 5, n)``, the gradient
    with respect to ``(a, h1, h2, v1, v2)``.
    """
    t = a / length
    hr, vr = h1 + (h2 - h1) * t, v1 + (v2 - v1) * t
    ssum = h1 + hr
    hm, e = 0.5 * ssum, (hr - h1) / ssum
    vm, vt = 0.5 * (v1 + vr), 0.5 * (vr - v1)
    k = gap_moments(e, 3, 5)
    dk = -3.0 * gap_moments(e, 4, 6)[1:]
    base = 3.0 * eta / hm**3
    q = np.array([2.0, 3.0, 4.0])[:, None]
    scale = np.array([1.0, 0.5, -0.125])[:, None] * base * a**q
    xm, xt = _ZONE_VM @ k, _ZONE_VT @ k
    vals = scale * (vm * xm + vt * xt)
    loc = np.empty((3, 5, *a.shape))            # d/d(l, h_m, e, v_m, v_t)
    with np.errstate(divide="ignore", invalid="ignore"):
        loc[:, 0] = np.where(a > 0.0, q * vals / a, 0.0)
    loc[:, 1] = -3.0 * vals / hm
    loc[:, 2] = scale * (vm * (_ZONE_VM @ dk) + vt * (_ZONE_VT @ dk))
    loc[:, 3], loc[:, 4] = scale * xm, scale * xt
    # local (l, h_m, e, v_m, v_t) -> (a, h1, h2, v1, v2)
    de_dh1, de_dhr = -2.0 * hr / ssum**2, 2.0 * h1 / ssum**2
    dhr = ((h2 - h1) / length, 1.0 - t, t)       # d h_r / d(a, h1, h2)
    dvr = ((v2 - v1) / length, 1.0 - t, t)       # d v_r / d(a, v1, v2)
    g = np.zeros((3, 5, *a.shape))
    dl, dhm, dee, dvm, dvt = (loc[:, j] for j in range(5))
    g[:, 0] = dl + (0.5 * dhm + dee * de_dhr) * dhr[0] + 0.5 * (dvm + dvt) * dvr[0]
    g[:, 1] = 0.5 * dhm + dee * de_dh1 + (0.5 * dhm + dee * de_dhr) * dhr[1]
    g[:, 2] = (0.5 * dhm + dee * de_dhr) * dhr[2]
    g[:, 3] = 0.5 * (dvm - dvt) + 0.5 * (dvm + dvt) * dvr[1]
    g[:, 4] = 0.5 * (dvm + dvt) * dvr[2]
    # moment about the land's mid-width: M = M_z + (a/2 - L/2) W_z
    arm = 0.5 * a - 0.5 * length
    g[2] = g[2] + arm * g[1]
    g[2, 0] = g[2, 0] + 0.5 * vals[1]
    vals[2] = vals[2] + arm * vals[1]
    return vals, g


def _edge_pressure(a: NDArray, h1: NDArray, h2: NDArray, v1: NDArray, v2: NDArray,
                   eta: float, length: float) -> tuple[NDArray, NDArray]:
    """``p_a(a)`` of (T20) and ``dp_a/da = -12 eta v(a) I_0(a)`` (T19), for the root solve.

    ``I_0(a) = a (h1 + h(a)) / (2 h1^2 h(a)^2)`` exactly; only ``K_0..K_2`` are needed.
    """
    t = a / length
    hr, vr = h1 + (h2 - h1) * t, v1 + (v2 - v1) * t
    ssum = h1 + hr
    k0, k1, k2 = gap_moments((hr - h1) / ssum, 3, 3)
    c = 24.0 * eta * a * a / ssum**3                  # 3 eta a^2 / h_m^3
    vm, vt = 0.5 * (v1 + vr), 0.5 * (vr - v1)
    p = c * (vm * (k1 - k0) + 0.5 * vt * (k2 - k0))
    return p, -6.0 * eta * vr * a * ssum / (h1 * h1 * hr * hr)


def _opening_bracket(v1: NDArray, v2: NDArray, length: float) -> tuple[NDArray, NDArray]:
    """``O = {v > 0}`` as ``[lo, hi]`` (the sign change ``y0`` of the linear rate)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        y0 = np.clip(v1 * length / (v1 - v2), 0.0, length)
    lo = np.where(v1 > 0.0, 0.0, y0)
    hi = np.where(v2 > 0.0, length, y0)
    return lo, hi


def edge_root(h1: NDArray, h2: NDArray, v1: NDArray, v2: NDArray, eta: float, length: float,
              dp: float) -> tuple[NDArray, NDArray, NDArray]:
    """Free boundary ``a`` of the inner edge zone (T19): ``(a, exists, error bound)``.

    ``a`` is NaN where no root exists. On the bracket ``[lo, hi]`` (the opening interval)
    ``p_a`` decreases and ``dp_a/da = 0`` at ``lo`` (``I_0(0) = 0``, or ``v(y0) = 0``), so
    ``p_a`` is close to linear in ``w = (a - lo)^2``, with the slope
    ``-6 eta (v1/h1^3`` at ``lo = 0``, ``v' I_0(y0)`` at ``lo = y0)``. Vectorised Newton in
    ``w`` from ``w = 0`` (its first step is the parallel film's ``a^2 = dp h^3/(6 eta v)``),
    a bisection step whenever Newton leaves the bracket. The error bound is the last
    Newton correction (in ``a``) plus the rounding of ``a``.
    """
    lo, hi = _opening_bracket(v1, v2, length)
    f_hi = _edge_pressure(hi, h1, h2, v1, v2, eta, length)[0] + dp
    exists = ((v1 > 0.0) | (v2 > 0.0)) & (f_hi <= 0.0)
    a = np.full(h1.shape, np.nan)
    err = np.zeros(h1.shape)
    if dp == 0.0:                                  # an opening edge: empty zone
        a = np.where(exists & (v1 > 0.0), 0.0, a)
    todo = np.nonzero(exists & np.isnan(a))[0]
    if todo.size:
        a[todo], err[todo] = _newton_in_w(lo[todo], hi[todo],
                                          [x[todo] for x in (h1, h2, v1, v2)], eta, length,
                                          dp)
    return a, exists, err


def _newton_in_w(lo, hi, args, eta, length, dp):
    """Safeguarded Newton of :func:`edge_root` (shrinking set of unconverged stations)."""
    h1, h2, v1, v2 = args
    p_lo, _ = _edge_pressure(lo, *args, eta, length)
    i0_lo = lo * (h1 + h1 + (h2 - h1) * lo / length) / (
        2.0 * h1 * h1 * (h1 + (h2 - h1) * lo / length) ** 2)
    f = p_lo + dp
    dfdw = -6.0 * eta * np.where(lo > 0.0, (v2 - v1) / length * i0_lo, v1 / h1**3)
    span = hi - lo
    w_lo, w_hi = np.zeros(lo.shape), span * span
    w = np.zeros(lo.shape)
    a, err = lo.copy(), np.full(lo.shape, np.inf)
    act = np.arange(lo.size)
    for _ in range(MAX_ITERATIONS):
        wa = w[act]
        w_lo[act] = np.where(f >= 0.0, wa, w_lo[act])
        w_hi[act] = np.where(f <= 0.0, wa, w_hi[act])
        with np.errstate(divide="ignore", invalid="ignore"):
            new = np.where(dfdw < 0.0, wa - f / dfdw, np.nan)
        # inclusive: a converged step below the ulp of w lands on the bracket's end
        bad = ~((new >= w_lo[act]) & (new <= w_hi[act]))
        new = np.where(bad, 0.5 * (w_lo[act] + w_hi[act]), new)
        # the correction in a (Newton), or the bracket's width in a (bisection)
        width = np.sqrt(w_hi[act]) - np.sqrt(w_lo[act])
        err[act] = np.where(bad, width, np.abs(np.sqrt(new) - np.sqrt(wa)))
        w[act] = new
        a[act] = lo[act] + np.sqrt(new)
        done = err[act] <= STEP_TOLERANCE * length
        act = act[~done]
        if act.size == 0:
            break
        f, df = _edge_pressure(a[act], *(x[act] for x in args), eta, length)
        f = f + dp
        dfdw = df / (2.0 * np.sqrt(w[act]))
    return a, err + 4e-16 * length


_MIRROR = np.array([0, 2, 1, 4, 3])   # (a, h1, h2, v1, v2) of the mirrored land


def _zone_pair(a: NDArray, ap: NDArray, args, eta: float, length: float):
    """Values ``(p_a, W, M)`` and gradients of the inner zone (width ``a``) and of the
    outer zone (width ``ap``), in land coordinates, in one batch.

    The outer zone is the inner zone of the mirrored land ``y -> L - y``: its moment
    changes sign and its edge derivatives swap.
    """
    h1, h2, v1, v2 = args
    n = a.size
    vals, grad = _zone(np.concatenate([a, ap]), np.concatenate([h1, h2]),
                       np.concatenate([h2, h1]), np.concatenate([v1, v2]),
                       np.concatenate([v2, v1]), eta, length)
    vin, gin = vals[:, :n], grad[:, :, :n]
    vout, gout = vals[:, n:].copy(), grad[:, _MIRROR, n:]
    vout[2] = -vout[2]
    gout[2] = -gout[2]
    return (vin, gin), (vout, gout)


def _assemble(a, ap, zin, zout, dp, length):
    """Load, moment and their gradients w.r.t. ``(h1, h2, v1, v2)`` (T21)."""
    (vin, gin), (vout, gout) = zin, zout
    b = length - ap                       # ap: width of the outer zone
    # implicit differentiation of p_a(a) = -dp; an empty zone at an opening edge stays so
    with np.errstate(divide="ignore", invalid="ignore"):
        da = np.where(a > 0.0, -gin[0, 1:] / gin[0, 0], 0.0)
        dap = np.where(ap > 0.0, -gout[0, 1:] / gout[0, 0], 0.0)
    db = -dap
    mid = 0.5 * length
    load = vin[1] + vout[1] - dp * (b - a)
    # (mid - ap)^2 rather than (b - mid)^2: exactly symmetric when a == ap
    moment = vin[2] + vout[2] - 0.5 * dp * ((mid - ap) ** 2 - (a - mid) ** 2)
    dload = gin[1, 1:] + gin[1, 0] * da + gout[1, 1:] + gout[1, 0] * dap + dp * (da - db)
    dmom = (gin[2, 1:] + gin[2, 0] * da + gout[2, 1:] + gout[2, 0] * dap
            + dp * ((a - mid) * da - (b - mid) * db))
    return load, moment, dload, dmom


def cavitated(full, opening: NDArray, h1: NDArray, h2: NDArray, v1: NDArray, v2: NDArray,
              eta: float, length: float, dp: float):
    """Replace the full film by the cavitated solution where it cavitates (T19-T21).

    ``full`` is the :class:`tribology.land_film.TwistedSqueeze` of the full film; returns
    it with the cavitated stations replaced.
    """
    idx = np.nonzero(opening)[0]
    args = (h1[idx], h2[idx], v1[idx], v2[idx])
    # the inner root and the outer one (the mirrored land's inner root) in one batch
    both = [np.concatenate(pair) for pair in zip(args, (args[1], args[0], args[3], args[2]),
                                                 strict=True)]
    roots, ok, errs = edge_root(*both, eta, length, dp)
    m = idx.size
    a, ap, ok_in, ok_out = roots[:m], roots[m:], ok[:m], ok[m:]
    err_a, err_b = errs[:m], errs[m:]
    cav = ok_in & ok_out
    cav[cav] = a[cav] < length - ap[cav]
    if not np.any(cav):
        return full
    sel = idx[cav]
    a, ap = a[cav], ap[cav]
    sub = tuple(x[cav] for x in args)
    zin, zout = _zone_pair(a, ap, sub, eta, length)
    load, moment, dload, dmom = _assemble(a, ap, zin, zout, dp, length)
    out = [x.copy() for x in full]
    out[0][sel], out[1][sel] = load, moment
    out[2][sel, 0, :], out[2][sel, 1, :] = dload[:2].T, dmom[:2].T
    out[3][sel, 0, :], out[3][sel, 1, :] = dload[2:].T, dmom[2:].T
    out[4][sel] = 1
    out[5][sel], out[6][sel] = a, length - ap
    out[7][sel] = np.maximum(err_a[cav], err_b[cav])
    return type(full)(*out)
