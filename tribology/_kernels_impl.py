"""numba implementations behind :mod:`tribology._kernels` (private; imports numba).

Imported by :func:`tribology._kernels.kernel` on first use only. Buffers: ``nodal``
(7, n_y, n_x) holds ``rho, drho/dp, eta, deta/dp, k = rho h^3/eta, dk/dp, dk/dh`` at the
nodes; ``inner`` (8, n_y, n_x - 2) holds the residual ``f = L(p)``, the row scale ``c``
and the Jacobian ``lo, d, up`` (x), ``s, n`` (y) and ``fh = dL/dh_m`` on the interior
nodes -- the arrays of :meth:`tribology._reynolds_fd.System.eval`, same formulas.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

#: numpy's error model: a float division by zero gives inf/nan (as in the numpy path)
#: instead of a raise, which also keeps the machine code small and quick to compile.
_jit = njit(cache=True, error_model="numpy")

F, C, LO, D, UP, S, N, FH = range(8)
RHO, DRHO, ETA, DETA, K, KP, KH = range(7)


@_jit
def _properties(p, fl, nodal):
    """Rheology at the nodes into ``nodal[0:4]``; False below the Roelands limit."""
    ny, nx = p.shape
    if fl[0] == 0.0:
        for j in range(ny):
            for i in range(nx):
                nodal[RHO, j, i] = fl[2]
                nodal[DRHO, j, i] = 0.0
                nodal[ETA, j, i] = fl[1]
                nodal[DETA, j, i] = 0.0
        return True
    shift, cp, z, lnt = fl[5], fl[6], fl[4], fl[3]
    for j in range(ny):
        for i in range(nx):
            dp = p[j, i] + shift
            base = 1.0 + dp / cp
            if not base > 0.0:
                return False
            bz = base ** (z - 1.0)
            eta = math.exp(lnt * (bz * base - 1.0)) * fl[1]
            den = 1.0 + fl[8] * dp
            nodal[RHO, j, i] = fl[2] * (1.0 + fl[7] * dp / den)
            nodal[DRHO, j, i] = fl[2] * fl[7] / (den * den)
            nodal[ETA, j, i] = eta
            nodal[DETA, j, i] = eta * lnt * z * bz / cp
    return True


@_jit
def _coefficients(h, nodal, jac, want_fh):
    """``k``, ``dk/dp`` and ``dk/dh`` at the nodes from the rheology."""
    ny, nx = h.shape
    for j in range(ny):
        for i in range(nx):
            inv = 1.0 / nodal[ETA, j, i]
            g = nodal[RHO, j, i] * inv
            hh = h[j, i]
            h3 = hh * hh * hh
            nodal[K, j, i] = g * h3
            if jac:
                nodal[KP, j, i] = (nodal[DRHO, j, i] - g * nodal[DETA, j, i]) * inv * h3
            if want_fh:
                nodal[KH, j, i] = 3.0 * g * hh * hh


@_jit
def _x_terms(p, h, hd, dx2, ux, nodal, inner, jac, want_fh, dhd):
    """Axial part of the residual, row scale and Jacobian (eq. 31), line by line."""
    ny, nx = p.shape
    for j in range(ny):
        u = ux[j]
        for ii in range(nx - 2):
            i = ii + 1
            kfl = 0.5 * (nodal[K, j, i] + nodal[K, j, i - 1])
            kfr = 0.5 * (nodal[K, j, i + 1] + nodal[K, j, i])
            dpl = p[j, i] - p[j, i - 1]
            dpr = p[j, i + 1] - p[j, i]
            rho_i = nodal[RHO, j, i]
            m_up = nodal[RHO, j, i + 1] * h[j, i + 1]
            m_lo = nodal[RHO, j, i - 1] * h[j, i - 1]
            inner[F, j, ii] = (-(kfr * dpr - kfl * dpl) / dx2 + u * (m_up - m_lo)
                               + 12.0 * rho_i * hd[j, i])
            inner[C, j, ii] = (kfr + kfl) / dx2
            if jac:
                kp = nodal[KP, j]
                inner[LO, j, ii] = (-(kfl - 0.5 * kp[i - 1] * dpl) / dx2
                                    - u * (nodal[DRHO, j, i - 1] * h[j, i - 1]))
                inner[UP, j, ii] = (-(kfr + 0.5 * kp[i + 1] * dpr) / dx2
                                    + u * (nodal[DRHO, j, i + 1] * h[j, i + 1]))
                inner[D, j, ii] = ((kfr + kfl - 0.5 * kp[i] * (dpr - dpl)) / dx2
                                   + 12.0 * nodal[DRHO, j, i] * hd[j, i])
            if want_fh:
                kh = nodal[KH, j]
                khl = 0.5 * (kh[i] + kh[i - 1])
                khr = 0.5 * (kh[i + 1] + kh[i])
                inner[FH, j, ii] = (-(khr * dpr - khl * dpl) / dx2
                                    + u * (nodal[RHO, j, i + 1] - nodal[RHO, j, i - 1])
                                    + 12.0 * rho_i * dhd[j, ii])


@_jit
def _y_terms(p, dy2, periodic, nodal, inner, jac, want_fh):
    """Circumferential part (faces ``(k_j + k_{j+-1})/2``, closed ends: zero flux)."""
    ny, nx = p.shape
    for j in range(ny):
        jm = j - 1 if j > 0 else ny - 1
        jp = j + 1 if j < ny - 1 else 0
        first = (not periodic) and j == 0
        last = (not periodic) and j == ny - 1
        for ii in range(nx - 2):
            i = ii + 1
            ki = nodal[K, j, i]
            kfs = 0.0 if first else 0.5 * (ki + nodal[K, jm, i])
            kfn = 0.0 if last else 0.5 * (ki + nodal[K, jp, i])
            dps = p[j, i] - p[jm, i]
            dpn = p[jp, i] - p[j, i]
            inner[F, j, ii] -= (kfn * dpn - kfs * dps) / dy2
            inner[C, j, ii] += (kfn + kfs) / dy2
            if jac:
                dpsj = 0.0 if first else dps
                dpnj = 0.0 if last else dpn
                inner[S, j, ii] = -(kfs - 0.5 * nodal[KP, jm, i] * dpsj) / dy2
                inner[N, j, ii] = -(kfn + 0.5 * nodal[KP, jp, i] * dpnj) / dy2
                inner[D, j, ii] += (kfn + kfs - 0.5 * nodal[KP, j, i] * (dpnj - dpsj)) / dy2
            if want_fh:
                khi = nodal[KH, j, i]
                khs = 0.0 if first else 0.5 * (khi + nodal[KH, jm, i])
                khn = 0.0 if last else 0.5 * (khi + nodal[KH, jp, i])
                inner[FH, j, ii] -= (khn * dpn - khs * dps) / dy2


@_jit
def evaluate(p, h, hd, dx2, dy2, ux, periodic, fl, nodal, inner, jac, want_fh, dhd):
    """Residual, scale and Jacobian of eq. (31) at ``p`` into ``inner``; False if the
    rheology is undefined there (the numpy path's ConvergenceError)."""
    if not _properties(p, fl, nodal):
        return False
    _coefficients(h, nodal, jac, want_fh)
    _x_terms(p, h, hd, dx2, ux, nodal, inner, jac, want_fh, dhd)
    if dy2 > 0.0:
        _y_terms(p, dy2, periodic, nodal, inner, jac, want_fh)
    return True


@_jit
def active_merit(p, inner, p_cav, project, active):
    """Active set (``p - p_cav <= L/c``) and merit ``max |min(p - p_cav, L/c)|`` (Pa);
    inf if any entry is not finite."""
    ny, n = active.shape
    merit = 0.0
    for j in range(ny):
        for ii in range(n):
            fc = inner[F, j, ii] / inner[C, j, ii]
            gap = p[j, ii + 1] - p_cav
            act = project and gap <= fc
            active[j, ii] = act
            v = abs(gap) if act else abs(fc)
            if not math.isfinite(v):
                return math.inf
            if v > merit:
                merit = v
    return merit


@_jit
def pressure_scale(p, p_lo, p_up, p_cav):
    """Largest ``|p - p_cav|`` of the edges and the interior (Pa), as the numpy path."""
    top = -math.inf
    ny, nx = p.shape
    for j in range(ny):
        for i in range(1, nx - 1):
            if p[j, i] > top:
                top = p[j, i]
    return max(max(abs(p_lo - p_cav), abs(p_up - p_cav)), top - p_cav, 1e-30)


@_jit
def factor(inner, active, cp, inv_w):
    """Thomas factors of every line of the x-tridiagonal Newton matrix (active rows =
    identity rows). False on a zero or non-finite pivot (the caller uses LAPACK)."""
    ny, n = active.shape
    for j in range(ny):
        prev = 0.0
        for ii in range(n):
            free = not active[j, ii]
            lo = inner[LO, j, ii] if (free and ii > 0) else 0.0
            up = inner[UP, j, ii] if (free and ii < n - 1) else 0.0
            d = inner[D, j, ii] if free else 1.0
            w = d - lo * prev
            if not (math.isfinite(w) and w != 0.0):
                return False
            iw = 1.0 / w
            inv_w[j, ii] = iw
            prev = up * iw
            cp[j, ii] = prev
    return True


@_jit
def _thomas(inner, active, cp, inv_w, rhs, out):
    ny, n = rhs.shape
    for j in range(ny):
        y = 0.0
        for ii in range(n):
            lo = inner[LO, j, ii] if (ii > 0 and not active[j, ii]) else 0.0
            y = (rhs[j, ii] - lo * y) * inv_w[j, ii]
            out[j, ii] = y
        for ii in range(n - 2, -1, -1):
            out[j, ii] -= cp[j, ii] * out[j, ii + 1]


@_jit
def linear_solve(inner, active, cp, inv_w, rhs, out, coupled, rtol):
    """``J x = rhs`` (x-tridiagonal lines; y coupling by line relaxation).

    Returns the relaxation sweeps, or -1 when it contracts slower than 0.3 per sweep or
    does not reach ``rtol`` in 80 (the numpy path then factorises the 2-D system).
    """
    _thomas(inner, active, cp, inv_w, rhs, out)
    if not coupled:
        return 0
    ny, n = rhs.shape
    scale = 0.0
    for j in range(ny):
        for ii in range(n):
            scale = max(scale, abs(out[j, ii]))
    scale += 1e-300
    r2 = np.empty_like(rhs)
    x_new = np.empty_like(rhs)
    prev = math.inf
    for it in range(1, 80):
        for j in range(ny):
            jm = j - 1 if j > 0 else ny - 1
            jp = j + 1 if j < ny - 1 else 0
            for ii in range(n):
                ys = 0.0 if active[j, ii] else inner[S, j, ii] * out[jm, ii]
                yn = 0.0 if active[j, ii] else inner[N, j, ii] * out[jp, ii]
                r2[j, ii] = rhs[j, ii] - (ys + yn)
        _thomas(inner, active, cp, inv_w, r2, x_new)
        change = 0.0
        for j in range(ny):
            for ii in range(n):
                change = max(change, abs(x_new[j, ii] - out[j, ii]))
                out[j, ii] = x_new[j, ii]
        change /= scale
        if change < rtol:
            return it
        if it >= 2 and change > 0.3 * prev:
            return -1
        prev = change
    return -1


@_jit
def _set_trial(p, base, step, lam):
    ny, n = base.shape
    for j in range(ny):
        for ii in range(n):
            p[j, ii + 1] = base[j, ii] + lam * step[j, ii]


@_jit
def newton(p, h, hd, dx, dy2, u, fl, periodic, p_lo, p_up, p_cav, project, want_fh, dhd,
           tol, max_iter):
    """Semi-smooth Newton on ``min(p - p_cav, L(p)/c) = 0``, ``p`` updated in place.

    Damped as the numpy path: the step is tried at ``lam = 1, 1/2, ...`` (30 tries) and
    accepted when the merit is finite and within 10x the current one. One call site per
    kernel (a state machine instead of nested calls), so that LLVM's inlining keeps the
    machine code small. Returns ``(status, iterations, residual, active, linear sweeps,
    inner)``: status 0 converged, 1 ``max_iter`` reached, 2 the numpy path is needed.
    """
    ny, nx = p.shape
    n = nx - 2
    dx2 = dx * dx
    ux = 3.0 * u / dx
    nodal = np.empty((7, ny, nx))
    inner = np.zeros((8, ny, n))
    active = np.zeros((ny, n), dtype=np.bool_)
    cp = np.empty((ny, n))
    inv_w = np.empty((ny, n))
    rhs = np.empty((ny, n))
    step = np.empty((ny, n))
    base = np.empty((ny, n))
    coupled = dy2 > 0.0
    lin = 0
    it = 0
    tries = 0
    lam = 1.0
    merit = math.inf
    limit = math.inf
    trying = False
    while True:
        ok = evaluate(p, h, hd, dx2, dy2, ux, periodic, fl, nodal, inner, True, want_fh, dhd)
        trial = active_merit(p, inner, p_cav, project, active) if ok else math.inf
        if trying:
            if not (math.isfinite(trial) and trial <= limit):
                tries += 1
                if tries >= 30:
                    return 2, it, merit, active, lin, inner
                lam *= 0.5
                _set_trial(p, base, step, lam)
                continue
            it += 1
        elif not ok:
            return 2, 0, math.inf, active, lin, inner
        merit = trial
        resid = merit / pressure_scale(p, p_lo, p_up, p_cav)
        if resid <= tol or it >= max_iter:
            return (0 if resid <= tol else 1), it, resid, active, lin, inner
        if not factor(inner, active, cp, inv_w):
            return 2, it, resid, active, lin, inner
        for j in range(ny):
            for ii in range(n):
                rhs[j, ii] = (p_cav - p[j, ii + 1]) if active[j, ii] else -inner[F, j, ii]
                base[j, ii] = p[j, ii + 1]
        sweeps = linear_solve(inner, active, cp, inv_w, rhs, step, coupled,
                              max(1e-13, min(1e-4, 0.1 * resid)))
        if sweeps < 0:
            return 2, it, resid, active, lin, inner
        lin += sweeps
        trying, tries, lam, limit = True, 0, 1.0, 10.0 * merit
        _set_trial(p, base, step, lam)


@_jit
def _restrict(rows, n_c):
    """Rows interpolated linearly onto ``n_c`` equally spaced nodes of the same line (as
    ``np.interp`` between normalised grids; a hand loop compiles much faster)."""
    ny, nf = rows.shape
    out = np.empty((ny, n_c))
    for k in range(n_c):
        s = k * (nf - 1) / (n_c - 1)
        i = min(int(s), nf - 2)
        t = s - i
        for j in range(ny):
            out[j, k] = rows[j, i] + t * (rows[j, i + 1] - rows[j, i])
    return out


@_jit
def _edges(p, p_lo, p_up, p_cav, project):
    """Edge pressures imposed and, for Swift-Stieber, ``p >= p_cav`` (as ``start_field``)."""
    ny, nx = p.shape
    for j in range(ny):
        p[j, 0] = p_lo
        p[j, nx - 1] = p_up
        if project:
            for i in range(nx):
                p[j, i] = max(p[j, i], p_cav)


@_jit
def _ramp(p, p_lo, p_up, p_cav, project):
    ny, nx = p.shape
    for j in range(ny):
        for i in range(nx):
            p[j, i] = p_lo + (p_up - p_lo) * (i / (nx - 1))
    _edges(p, p_lo, p_up, p_cav, project)


@_jit
def _prolong(coarse, p, p_lo, p_up, p_cav, project):
    p[:, :] = _restrict(coarse, p.shape[1])        # interpolation onto the finer grid
    _edges(p, p_lo, p_up, p_cav, project)


@_jit
def _levels(h, hd, dx, nx, cold, project, coarsest):
    """Grids of the nested iteration, finest first: films, squeeze rates and spacings."""
    sizes = [nx]
    while cold and project and sizes[-1] > 2 * coarsest:
        sizes.append((sizes[-1] - 1) // 2 + 1)
    hs = [h]
    hds = [hd]
    dxs = [dx]
    for k in range(1, len(sizes)):
        hs.append(_restrict(hs[k - 1], sizes[k]))
        hds.append(_restrict(hds[k - 1], sizes[k]))
        dxs.append(dxs[k - 1] * (sizes[k - 1] - 1) / (sizes[k] - 1))
    return hs, hds, dxs


@_jit
def _sensitivity(inner, active, dx, coupled):
    """``d W_h / d h_m`` per line at the converged iterate (-1 sweeps: numpy path)."""
    ny, n = active.shape
    cp = np.empty((ny, n))
    inv_w = np.empty((ny, n))
    dload = np.zeros(ny)
    if not factor(inner, active, cp, inv_w):
        return dload, -1
    rhs = np.empty((ny, n))
    sens = np.empty((ny, n))
    for j in range(ny):
        for ii in range(n):
            rhs[j, ii] = 0.0 if active[j, ii] else -inner[FH, j, ii]
    sweeps = linear_solve(inner, active, cp, inv_w, rhs, sens, coupled, 1e-13)
    for j in range(ny):
        dload[j] = dx * np.sum(sens[j])
    return dload, sweeps


@_jit
def solve(h, hd, p, dx, dy2, u, fl, periodic, p_lo, p_up, p_cav, project, want, dhd, tol,
          max_iter, cold, coarsest):
    """One Reynolds solve: the nested iteration from the ramp if ``cold`` (Swift-Stieber
    and more than ``2 coarsest`` nodes; coarse levels to ``max(tol, 1e-8)``), Newton on
    the finest grid, the load sensitivity ``d W_h/d h_m`` per line if ``want``. Returns
    ``(status, iterations, residual, active, linear sweeps, dload, levels)``."""
    ny, nx = p.shape
    hs, hds, dxs = _levels(h, hd, dx, nx, cold, project, coarsest)
    levels = len(hs)
    pk = p if levels == 1 else np.empty((ny, hs[levels - 1].shape[1]))
    if cold:
        _ramp(pk, p_lo, p_up, p_cav, project)
    status, it, resid, lin = 2, 0, math.inf, 0
    active = np.zeros((ny, nx - 2), np.bool_)
    inner = np.zeros((8, ny, nx - 2))
    for k in range(levels - 1, -1, -1):
        status, it, resid, active, lin, inner = newton(
            pk, hs[k], hds[k], dxs[k], dy2, u, fl, periodic, p_lo, p_up, p_cav, project,
            want and k == 0, dhd, tol if k == 0 else max(tol, 1e-8), max_iter)
        if k == 0:
            break
        if status != 0:
            return 2, 0, math.inf, active, 0, np.zeros(ny), levels
        nxt = p if k == 1 else np.empty((ny, hs[k - 1].shape[1]))
        _prolong(pk, nxt, p_lo, p_up, p_cav, project)
        pk = nxt
    dload = np.zeros(ny)
    if status == 0 and want:
        dload, sweeps = _sensitivity(inner, active, dx, dy2 > 0.0)
        if sweeps < 0:
            return 2, it, resid, active, lin, dload, levels
        lin += sweeps
    return status, it, resid, active, lin, dload, levels


@_jit
def _sor_coefficients(p, h, hd, dx2, dy2, ux, periodic, fl, nodal, co):
    """Stencil of eq. (31) at one sweep's rheology into ``co`` (w, e, s, n, src, diag),
    as :class:`tribology.sor._Coefficients`."""
    if not _properties(p, fl, nodal):
        return False
    ny, nx = p.shape
    for j in range(ny):
        for i in range(nx):
            hh = h[j, i]
            nodal[K, j, i] = nodal[RHO, j, i] * hh ** 3 / nodal[ETA, j, i]
    for j in range(ny):
        jm = j - 1 if j > 0 else ny - 1
        jp = j + 1 if j < ny - 1 else 0
        for ii in range(nx - 2):
            i = ii + 1
            kw = 0.5 * (nodal[K, j, i] + nodal[K, j, i - 1])
            ke = 0.5 * (nodal[K, j, i + 1] + nodal[K, j, i])
            co[0, j, ii] = kw
            co[1, j, ii] = ke
            co[4, j, ii] = (ux[j] * (nodal[RHO, j, i + 1] * h[j, i + 1]
                                     - nodal[RHO, j, i - 1] * h[j, i - 1])
                            + 12.0 * nodal[RHO, j, i] * hd[j, i])
            diag = (kw + ke) / dx2
            if dy2 > 0.0:
                ki = nodal[K, j, i]
                ks = 0.0 if (not periodic and j == 0) else 0.5 * (ki + nodal[K, jm, i])
                kn = 0.0 if (not periodic and j == ny - 1) else 0.5 * (ki + nodal[K, jp, i])
                co[2, j, ii] = ks
                co[3, j, ii] = kn
                diag += (ks + kn) / dy2
            co[5, j, ii] = diag
    return True


@_jit
def sor(p, h, hd, dx, dy2, u, fl, periodic, p_cav, omega, tol, max_sweeps):
    """Projected red-black Gauss-Seidel with over-relaxation and the eq. (37) stop, as
    :func:`tribology.sor.solve_reynolds_sor` (rheology once per sweep). Returns
    ``(status, sweeps, eq. 37 criterion, relative complementarity residual)``; status 2:
    the rheology is undefined at an iterate."""
    ny, nx = p.shape
    n = nx - 2
    dx2 = dx * dx
    ux = 3.0 * u / dx
    nodal = np.empty((7, ny, nx))
    co = np.zeros((6, ny, n))
    sweeps = 0
    crit = math.inf
    while sweeps < max_sweeps:
        if not _sor_coefficients(p, h, hd, dx2, dy2, ux, periodic, fl, nodal, co):
            return 2, sweeps, crit, math.inf
        change = 0.0
        for colour in range(2):
            for j in range(ny):
                jm = j - 1 if j > 0 else ny - 1
                jp = j + 1 if j < ny - 1 else 0
                for ii in range((colour + j + 1) % 2, n, 2):
                    i = ii + 1
                    nb = (co[0, j, ii] * p[j, i - 1] + co[1, j, ii] * p[j, i + 1]) / dx2
                    if dy2 > 0.0:
                        nb = nb + (co[2, j, ii] * p[jm, i] + co[3, j, ii] * p[jp, i]) / dy2
                    p_gs = (nb - co[4, j, ii]) / co[5, j, ii]
                    new = max((1.0 - omega) * p[j, i] + omega * p_gs, p_cav)
                    change += abs(new - p[j, i])
                    p[j, i] = new
        sweeps += 1
        total = 0.0
        for j in range(ny):
            for i in range(1, nx - 1):
                total += abs(p[j, i])
        crit = change / max(total, 1e-300)
        if crit <= tol:
            break
    inner = np.zeros((8, ny, n))
    if not evaluate(p, h, hd, dx2, dy2, ux, periodic, fl, nodal, inner, False, False,
                    np.zeros((1, 1))):
        return 2, sweeps, crit, math.inf
    top = 0.0
    worst = 0.0
    for j in range(ny):
        for ii in range(n):
            gap = p[j, ii + 1] - p_cav
            top = max(top, gap)
            worst = max(worst, abs(min(gap, inner[F, j, ii] / inner[C, j, ii])))
    scale = max(abs(p[0, 0] - p_cav), abs(p[0, nx - 1] - p_cav), top, 1e-30)
    return 0, sweeps, crit, worst / scale


def compiled() -> dict:
    """The kernels by name (for :func:`tribology._kernels.kernel`)."""
    return {"solve": solve, "sor": sor, "newton": newton, "evaluate": evaluate, "factor": factor,
            "linear_solve": linear_solve, "active_merit": active_merit,
            "pressure_scale": pressure_scale}
