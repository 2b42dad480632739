"""Compiled (numba) kernels of the Reynolds solvers (private).

The same finite-difference system as :class:`tribology._reynolds_fd.System` (eq. 31,
conservative second-order differences, face coefficients ``(k_i + k_{i+1})/2``), the same
semi-smooth Newton on ``min(p - p_cav, L(p)/c) = 0`` with the exact Jacobian, the same
active set, merit, damping (``lam = 1, 1/2, ...``, accept within 10x the merit), inner
tolerance and line relaxation of the circumferential coupling, and the same nested
iteration for cold starts -- compiled, because on ring films (200 nodes, 1-64 lines) the
interpreter's overhead per numpy call is most of the cost (docs/kernels.md).

Differences from the numpy path, none in the discrete problem or its solution: each
line's tridiagonal system is solved by the Thomas algorithm (no pivoting; a zero or
non-finite pivot is reported and the caller falls back to LAPACK), and a line relaxation
that contracts too slowly is reported instead of switching to SuperLU (the caller then
solves with the numpy path, which does). Both agree with the numpy path to solver
tolerance (tests/test_kernels.py).

numba is imported when the first kernel is needed, never on the CLI's import path;
``cache=True`` keeps the machine code in ``tribology/__pycache__`` (compiled once per
install, 45-55 s here; later processes load it in about 1 s).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from tribology._reynolds_setup import COARSEST

#: Fluid kinds of the compiled rheology (a parameter vector, see :func:`fluid_params`).
_CONSTANT, _LUBRICANT = 0.0, 1.0

_KERNELS: dict[str, Any] = {}


def available() -> bool:
    """Whether numba can be imported (the compiled kernels are usable)."""
    try:
        import numba  # noqa: F401
    except ImportError:
        return False
    return True


def fluid_params(fluid: Any) -> np.ndarray | None:
    """The compiled rheology's parameter vector of ``fluid``, None if it has none.

    ``[kind, eta, rho, ln_term, z, datum - p_atm, c_p, dh_a, dh_b]``: the two fluids of
    :mod:`tribology.fluids` (same formulas as their ``properties``); any other
    :class:`~tribology.fluids.Fluid` is solved by the numpy path.
    """
    from tribology.fluids import ConstantFluid, LubricantFluid

    if type(fluid) is ConstantFluid:
        return np.array([_CONSTANT, fluid.viscosity_pa_s, fluid.density_kg_m3,
                         0.0, 0.0, 0.0, 1.0, 0.0, 0.0])
    if type(fluid) is LubricantFluid:
        return np.array([_LUBRICANT, fluid.eta_atm_pa_s, fluid.rho_atm_kg_m3, fluid.ln_term,
                         fluid.z, fluid.datum_pa - fluid.p_atm_pa, fluid.roelands_pa,
                         fluid.dh_a, fluid.dh_b])
    return None


def kernel(name: str):
    """The compiled kernel ``name`` (compiled, or loaded from numba's cache, on first use)."""
    if not _KERNELS:
        from tribology import _kernels_impl

        _KERNELS.update(_kernels_impl.compiled())
    return _KERNELS[name]


BACKENDS = ("auto", "compiled", "numpy")


def backend(requested: str | None = None) -> str:
    """The Reynolds backend to use: ``requested``, else ``$RINGDYN_KERNELS``, else numpy.

    ``"compiled"``: the numba kernels (an InputError if numba is missing); ``"numpy"``:
    the interpreted path (bit-identical to the releases before the kernels); ``"auto"``:
    compiled where numba is installed and the fluid is one of :mod:`tribology.fluids`.
    The default stays numpy for now: compiling the kernels takes 45-55 s in a fresh
    install on a 2-core machine, and the cycles gain only 1.1-1.6x (docs/kernels.md).
    """
    import os

    from analytic.errors import InputError

    value = requested if requested is not None else os.environ.get("RINGDYN_KERNELS", "numpy")
    if value not in BACKENDS:
        field = "backend" if requested is not None else "RINGDYN_KERNELS"
        raise InputError(field, value, "one of: " + ", ".join(BACKENDS))
    if value == "compiled" and not available():
        raise InputError("backend", value, "numba installed (pip install numba)")
    return value


def writable(a: np.ndarray) -> np.ndarray:
    """``a`` as a writable C-contiguous float array (a copy if needed): the kernels are
    compiled for one array type, and a read-only view (``np.broadcast_to``) is another."""
    a = np.ascontiguousarray(a, dtype=float)
    return a if a.flags.writeable else a.copy()


def solve_lines(h: np.ndarray, hd: np.ndarray, p: np.ndarray, *, dx_m: float,
                dy_m: float | None, u: np.ndarray, fl: np.ndarray, periodic_y: bool,
                p_lower_pa: float, p_upper_pa: float, p_cav: float, project: bool,
                dh: np.ndarray | None, tol: float, max_iter: int,
                cold: bool) -> tuple[int, int, float, np.ndarray, int, np.ndarray | None, int]:
    """Semi-smooth Newton of eq. (31) on the film ``h`` (n_y, n_x), ``p`` updated in place.

    ``u``: ``U`` per line (m/s); ``dy_m`` None for one line; ``cold``: nested iteration
    from the ramp, else ``p`` is the warm start (edges set, projected).
    Returns ``(status, iterations, residual, active, linear iterations, dload, levels)``;
    ``status`` 0 converged, 1 not converged within ``max_iter``, 2 the numpy path is
    needed (singular pivot, slow line relaxation, failed line search or coarse level).
    """
    dy2 = 0.0 if dy_m is None or h.shape[0] == 1 else float(dy_m) ** 2
    want = dh is not None
    dhd = writable(dh) if want else np.zeros((1, 1))
    status, it, resid, active, lin, dload, levels = kernel("solve")(
        writable(h), writable(hd), p, float(dx_m), dy2, u, fl, bool(periodic_y), float(p_lower_pa),
        float(p_upper_pa), float(p_cav), bool(project), want, dhd, float(tol), int(max_iter),
        bool(cold), COARSEST)
    return (int(status), int(it), float(resid), active, int(lin),
            dload if want else None, int(levels))
