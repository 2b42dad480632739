"""Ring-liner and ring-groove tribology over the 720 deg cycle, driven by any modal basis.

The flat public namespace (names load on first use, so ``import tribology`` loads no scipy):

- parameters (frozen dataclasses, SI units, the case-file schema): :class:`Engine`,
  :class:`GasModel`, :class:`Lubricant`, :class:`Roughness`, :class:`Liner`,
  :class:`OperatingPoint`, :class:`FaceProfile`, :class:`Groove`, :class:`CycleOptions`,
  :class:`ElasticOptions`;
- drivers: :func:`run_cycle` (rigid ring), :func:`run_elastic_cycle` (in-plane / full
  model on a :class:`~analytic.ModalBasis`); results :class:`CycleResult`,
  :class:`ElasticCycleResult`;
- kernels: :func:`solve_reynolds` (Reynolds + Swift-Stieber), :func:`solve_balance` (film
  load balance), :func:`solve_reynolds_sor` (the paper's SOR, a baseline), the fluids,
  :func:`cylinder_pressure`, :func:`line_friction`, :func:`asperity_pressure_pa`,
  :func:`land_reaction`, :func:`tilted_pad_squeeze` (a twisted flank's land film),
  :func:`twisted_land_reaction` (a twisted land: linear gap and rate, cavitated, with
  asperity contact and exact Jacobians),
  :func:`bore_distortion`, :func:`ring_in_groove`,
  :func:`static_deflection`; closed-form references :func:`parabolic_film`,
  :func:`parallel_squeeze_load`.

One module per job: ``kinematics``, ``gas``, ``rheology``, ``fluids``, ``contact``,
``profile``, ``reynolds`` (with the private ``_reynolds_fd``/``_reynolds_setup``),
``balance``, ``sor``, ``friction``, ``groove``, ``tilted_pad``, ``land_film`` (with the private
``_land_cavity``), ``modal_dynamics``, ``bore``,
``stations``,
``ring_groove``, ``liner_film``, ``runin`` (the run-in / periodicity driver both cycles
share), ``cycle``, ``elastic`` (+ ``elastic_step``, ``elastic_record``), ``results``,
``reference``. Equation numbers are the paper's (docs/design.md s.1).
"""

from __future__ import annotations

from analytic._infra.lazy import lazy_names

#: Public name -> module that defines it (never a name of a submodule: ``tribology.friction``
#: is the module, its ``friction()`` stays ``tribology.friction.friction``).
_NAMES = {
    "P_ATM_PA": "tribology.constants",
    "Engine": "tribology.params", "GasModel": "tribology.params",
    "Lubricant": "tribology.params", "Roughness": "tribology.params",
    "Liner": "tribology.params", "OperatingPoint": "tribology.params",
    "OPERATING_POINTS": "tribology.params",
    "FaceProfile": "tribology.profile", "Groove": "tribology.groove",
    "CycleOptions": "tribology.cycle", "run_cycle": "tribology.cycle",
    "ElasticOptions": "tribology.elastic", "run_elastic_cycle": "tribology.elastic",
    "CycleResult": "tribology.results", "ElasticCycleResult": "tribology.results",
    "solve_reynolds": "tribology.reynolds", "ReynoldsSolution": "tribology.reynolds",
    "solve_balance": "tribology.balance", "BalanceSolution": "tribology.balance",
    "solve_reynolds_sor": "tribology.sor",
    "ConstantFluid": "tribology.fluids", "LubricantFluid": "tribology.fluids",
    "cylinder_pressure": "tribology.gas", "load_pressure_trace": "tribology.gas",
    "line_friction": "tribology.friction", "asperity_pressure_pa": "tribology.contact",
    "land_reaction": "tribology.groove", "bore_distortion": "tribology.bore",
    "ring_in_groove": "tribology.ring_groove", "static_deflection": "tribology.stations",
    "parabolic_film": "tribology.reference", "parallel_squeeze_load": "tribology.reference",
    "tilted_pad_squeeze": "tribology.tilted_pad", "TiltedPadSqueeze": "tribology.tilted_pad",
    "twisted_land_reaction": "tribology.land_film",
    "TwistedLandReaction": "tribology.land_film",
    "twisted_squeeze": "tribology.land_film", "TwistedSqueeze": "tribology.land_film",
}

__all__ = sorted(_NAMES)

__getattr__, __dir__ = lazy_names(__name__, _NAMES, globals())
