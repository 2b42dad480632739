"""Cavitated branches of the twisted land film (tribology.land_film), T16-T17.

Stage 1: the land opening everywhere with no tensile film (``dp_cav = 0``): the cavity
fills the land, ``p = 0``, no load. The Swift-Stieber free boundaries of the mixed and
``dp_cav > 0`` cases follow.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from analytic.errors import InputError


def cavitated(full, opening: NDArray, h1: NDArray, h2: NDArray, v1: NDArray, v2: NDArray,
              eta: float, length: float, dp: float):
    """Replace the full film by the cavitated solution where the land opens somewhere."""
    both = (v1 >= 0.0) & (v2 >= 0.0) & opening
    if dp == 0.0 and np.all(both == opening):
        load, moment = full.load_n_m.copy(), full.moment_n.copy()
        d_gap, d_rate = full.d_gap.copy(), full.d_rate.copy()
        load[both] = 0.0
        moment[both] = 0.0
        d_gap[both] = 0.0
        d_rate[both] = 0.0
        branch = full.branch.copy()
        branch[both] = 1
        a, b = full.inner_boundary_m.copy(), full.outer_boundary_m.copy()
        a[both], b[both] = 0.0, length
        return full._replace(load_n_m=load, moment_n=moment, d_gap=d_gap, d_rate=d_rate,
                             branch=branch, inner_boundary_m=a, outer_boundary_m=b)
    raise InputError("rate_inner_m_s, rate_outer_m_s", "one edge opening, or dp_cav > 0",
                     "closing edges, or both opening with dp_cav = 0 (free boundaries: "
                     "not yet implemented)")
