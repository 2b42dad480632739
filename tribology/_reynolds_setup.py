"""Input checks and starting fields shared by the Reynolds solvers (private).

Used by :mod:`tribology.reynolds`, :mod:`tribology.balance` and :mod:`tribology.sor`:
the film grid check, the cavitation pressure (one resolution, one check, one message),
the starting pressure field, and the grid transfer of the nested-iteration cold start.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from analytic.errors import InputError

COARSEST = 16  # nodes of the coarsest grid of the nested-iteration cold start


def validate_grid(h, hdot, dx_m) -> tuple[np.ndarray, np.ndarray, bool]:
    """Film ``h`` (m) and squeeze velocity as ``(n_y, n_x)`` arrays, and whether ``h`` was 1-D.

    ``h`` must be positive and finite with ``n_x >= 3``; ``hdot`` is broadcast to it.
    """
    h = np.asarray(h, dtype=float)
    one_d = h.ndim == 1
    h2 = np.atleast_2d(h)
    if h2.ndim != 2 or h2.shape[1] < 3:
        raise InputError("h", h.shape, "shape (n_x,) or (n_y, n_x) with n_x >= 3")
    if not np.all(np.isfinite(h2)) or h2.min() <= 0.0:
        raise InputError("h", float(np.nanmin(h2)), "a film > 0 everywhere",
                         "film positivity violated")
    hd = np.broadcast_to(np.asarray(hdot, dtype=float), h2.shape if not one_d else h.shape)
    hd = np.atleast_2d(hd)
    if not (math.isfinite(dx_m) and dx_m > 0):
        raise InputError("dx_m", dx_m, "> 0")
    return h2, hd, one_d


def sliding_speed(u_m_s, n_y: int) -> float | np.ndarray:
    """``U`` (m/s) as the solvers take it: a float, or an ``(n_y,)`` array, one per line.

    A scalar stays a Python float (the arithmetic of a single-speed solve is unchanged
    to the last bit); an array must have shape ``(n_y,)`` (one speed per circumferential
    line) and be finite.
    """
    if np.ndim(u_m_s) == 0:
        u = float(u_m_s)
        if not math.isfinite(u):
            raise InputError("sliding_speed_m_s", u, "a finite speed (m/s)")
        return u
    u = np.asarray(u_m_s, dtype=float)
    if u.shape != (n_y,) or not np.all(np.isfinite(u)):
        raise InputError("sliding_speed_m_s", f"array of shape {u.shape}",
                         f"a finite float or an array of shape ({n_y},), one per line")
    return u


def check_dy(n_y: int, dy_m: float | None) -> None:
    """A circumferential spacing ``dy_m > 0`` is needed for a film of ``n_y > 1`` rows."""
    if n_y > 1 and not (dy_m and dy_m > 0):
        raise InputError("dy_m", dy_m, "> 0 when the film has n_y > 1 rows")


def cavitation_pressure(p_lower_pa: float, p_upper_pa: float,
                        cavitation_pressure_pa: float | None) -> float:
    """``p_cav`` in the solver datum (Pa): as given, else the lower of the edge pressures.

    A ``p_cav`` above either edge pressure is an InputError (the edge pressures are
    boundary conditions and must be admissible), for every solver alike.
    """
    p_edge = min(float(p_lower_pa), float(p_upper_pa))
    p_cav = p_edge if cavitation_pressure_pa is None else float(cavitation_pressure_pa)
    if p_cav > p_edge:
        raise InputError("cavitation_pressure_pa", p_cav,
                         f"<= the lower edge pressure {p_edge:.6g} Pa")
    return p_cav


def start_field(p_start: np.ndarray | None, shape: tuple[int, int], p_lower_pa: float,
                p_upper_pa: float) -> np.ndarray:
    """Starting pressure (Pa), a new ``shape`` array with the edge pressures imposed.

    ``p_start`` (a warm start, broadcast to ``shape``) or, without one, the linear ramp
    between the edge pressures.
    """
    if p_start is not None:
        p = np.array(np.broadcast_to(np.atleast_2d(np.asarray(p_start, float)), shape))
    else:
        p = np.empty(shape)
        p[:] = p_lower_pa + (p_upper_pa - p_lower_pa) * np.linspace(0.0, 1.0, shape[1])
    p[:, 0], p[:, -1] = p_lower_pa, p_upper_pa
    return p


@dataclass(frozen=True)
class CoarseGrid:
    """Every other node of a line: the grid of the nested-iteration cold start.

    An active-set Newton step moves an upstream free boundary by one node, so a cold
    start on ``n`` nodes would take O(n) steps; solving on a grid half as fine first
    leaves O(1) steps per level (O(n) work overall).
    """

    x_fine: np.ndarray
    x_coarse: np.ndarray

    @staticmethod
    def pays_off(n_x: int) -> bool:
        """Whether a line of ``n_x`` nodes is worth a coarse solve first."""
        return n_x > 2 * COARSEST

    @classmethod
    def of(cls, n_x: int) -> CoarseGrid:
        """The coarse grid of a line of ``n_x`` nodes (normalised coordinates)."""
        return cls(np.linspace(0.0, 1.0, n_x), np.linspace(0.0, 1.0, (n_x - 1) // 2 + 1))

    def dx_m(self, dx_fine_m: float) -> float:
        """Coarse node spacing (m)."""
        return dx_fine_m * (self.x_fine.size - 1) / (self.x_coarse.size - 1)

    def restrict(self, rows: np.ndarray) -> np.ndarray:
        """Fine-grid rows interpolated onto the coarse grid."""
        return np.array([np.interp(self.x_coarse, self.x_fine, r) for r in rows])

    def prolong(self, rows: np.ndarray) -> np.ndarray:
        """Coarse-grid rows interpolated onto the fine grid."""
        return np.array([np.interp(self.x_fine, self.x_coarse, r) for r in rows])
