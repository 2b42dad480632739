"""ringdyn.analytic: the ring as a curved beam (zero-GUI core: numpy, scipy).

Ring description (:class:`~analytic.ring.Ring`), the :class:`~analytic.modal_basis.ModalBasis`
container and its MAC comparison, and the closed-form free-free modal solvers of the split
ring, all importable from here::

    from analytic import Ring, solve_modes, out_of_plane_frequencies

``import analytic`` stays light (numpy only): the solver modules import scipy, so their
names here are loaded on first use (PEP 562 ``__getattr__``).
"""

from __future__ import annotations

from analytic._infra.lazy import lazy_names
from analytic.comparison import ModalComparison, compare_bases, pair_by_mac
from analytic.errors import ConvergenceError, InputError
from analytic.modal import solve_modes
from analytic.modal_basis import ModalBasis, mac_matrix
from analytic.ring import Ring

#: Public names of the solver modules, loaded on first access (they import scipy).
_LAZY = {
    "OutOfPlaneFields": "analytic.out_of_plane",
    "OutOfPlaneSpectrum": "analytic.out_of_plane",
    "closed_ring_frequencies_out_of_plane": "analytic.out_of_plane",
    "complete_ring_frequency_out_of_plane": "analytic.out_of_plane",
    "count_out_of_plane_modes_below": "analytic.out_of_plane",
    "out_of_plane_frequencies": "analytic.out_of_plane",
    "out_of_plane_mode_fields": "analytic.out_of_plane",
    "out_of_plane_spectrum": "analytic.out_of_plane",
    "solve_out_of_plane": "analytic.out_of_plane",
    "InPlaneMode": "analytic.in_plane",
    "complete_ring_frequency_in_plane": "analytic.in_plane",
    "in_plane_frequencies_hz": "analytic.in_plane",
    "in_plane_mode_count": "analytic.in_plane",
    "in_plane_modes": "analytic.in_plane",
    "solve_in_plane": "analytic.in_plane",
    "TorqueResponse": "analytic.static_torque",
    "closed_ring_torque_twist": "analytic.static_torque",
    "uniform_torque_response": "analytic.static_torque",
    "uniform_torque_twist": "analytic.static_torque",
    "Section": "analytic.section",
    "SectionProperties": "analytic.section",
    "polygon_properties": "analytic.section",
    "section_outline": "analytic.section",
    "section_properties": "analytic.section",
}

__all__ = [
    "ConvergenceError",
    "InPlaneMode",
    "InputError",
    "ModalBasis",
    "ModalComparison",
    "OutOfPlaneFields",
    "OutOfPlaneSpectrum",
    "Ring",
    "Section",
    "SectionProperties",
    "TorqueResponse",
    "closed_ring_frequencies_out_of_plane",
    "closed_ring_torque_twist",
    "compare_bases",
    "complete_ring_frequency_in_plane",
    "complete_ring_frequency_out_of_plane",
    "count_out_of_plane_modes_below",
    "in_plane_frequencies_hz",
    "in_plane_mode_count",
    "in_plane_modes",
    "mac_matrix",
    "out_of_plane_frequencies",
    "out_of_plane_mode_fields",
    "out_of_plane_spectrum",
    "pair_by_mac",
    "polygon_properties",
    "section_outline",
    "section_properties",
    "solve_in_plane",
    "solve_modes",
    "solve_out_of_plane",
    "uniform_torque_response",
    "uniform_torque_twist",
]

__getattr__, __dir__ = lazy_names(__name__, _LAZY, globals())
