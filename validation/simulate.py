"""``ringdyn simulate``: one engine cycle of the ring tribodynamics at an operating point.

:func:`run_case` is the same from Python (a notebook): a case, a named point, a result.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from analytic.errors import ConvergenceError, InputError

Progress = Callable[[str], None] | None
MODELS = ("rigid", "in-plane", "full")
#: Modal-basis methods of the elastic models.
BASIS_METHODS = ("analytic", "fe-beam", "fe-solid")
#: Parameters that state an operating point explicitly (instead of a named ``point``).
_EXPLICIT = ("speed_rpm", "oil_temperature_c", "throttle")


def resolve_operating_point(case: Any, point: str | None, speed_rpm: float | None,
                            oil_temperature_c: float | None, throttle: str | None) -> Any:
    """Operating point from a name of the case or from explicit values.

    Explicit values override those of the named point; without a name, all three are
    needed (the default is the paper's 1500 rpm / 120 degC / full-throttle point of
    Figs. 5-6 when nothing at all is given). Errors name this function's parameter
    (``speed_rpm``), not the dataclass field behind it (``OperatingPoint.speed_rpm``).
    """
    try:
        return _operating_point(case, point, speed_rpm, oil_temperature_c, throttle)
    except InputError as err:
        name = err.field.split(".")[-1]
        if name not in _EXPLICIT or name == err.field:
            raise
        raise InputError(name, err.value, err.expected, err.hint) from None


def _operating_point(case: Any, point: str | None, speed_rpm: float | None,
                     oil_temperature_c: float | None, throttle: str | None) -> Any:
    import dataclasses

    from tribology.params import OperatingPoint

    if point is not None:
        base = case.operating_point(point)
    elif speed_rpm is None and oil_temperature_c is None and throttle is None:
        base = OperatingPoint(1500.0, 120.0, "full")
    else:
        given = dict(zip(_EXPLICIT, (speed_rpm, oil_temperature_c, throttle), strict=True))
        missing = [n for n, v in given.items() if v is None]
        if missing:
            raise InputError(missing[0], "<missing>",
                             "a value (or `point` NAME for a named operating point)")
        base = OperatingPoint(float(speed_rpm), float(oil_temperature_c), str(throttle))
    changes = {k: v for k, v in (("speed_rpm", speed_rpm),
                                 ("oil_temperature_c", oil_temperature_c),
                                 ("throttle", throttle)) if v is not None}
    return dataclasses.replace(base, **changes) if changes else base


def progress_printer(stream: Any = None, every_s: float = 0.5) -> Callable[..., None]:
    """A progress callback showing ``crank angle / 720`` on ``stream`` (default stderr).

    On a terminal the line is updated in place at most every ``every_s`` s; otherwise
    (a log, a pipe) one plain line when the cycle is done, and one at most every
    :data:`validation.console.HEARTBEAT_S` s before that.
    """
    from validation import console

    out = stream if stream is not None else sys.stderr
    tty = console.is_terminal(out)
    t0 = time.perf_counter()
    last = [0.0 if tty else t0]

    def report(crank_angle_deg: float, total_deg: float = 720.0, **info: Any) -> None:
        now = time.perf_counter()
        done = crank_angle_deg >= total_deg
        if now - last[0] < (every_s if tty else console.HEARTBEAT_S) and not done:
            return
        last[0] = now
        extra = " ".join(f"{k}={v:.3g}" if isinstance(v, float) else f"{k}={v}"
                         for k, v in info.items())
        text = (f"  crank angle {crank_angle_deg:6.1f}/{total_deg:.0f} deg "
                f"({now - t0:5.1f} s) {extra}")
        if not tty:
            console.line(text.rstrip(), out)
            return
        console.update(text + "   ", out)
        if done:
            console.end_line(out)

    return report


def run_model(case: Any, op: Any, *, model: str = "rigid", basis: str = "analytic",
              step_deg: float = 0.25, n_modes: int = 10, progress: Progress = None,
              modal_basis: Any = None) -> Any:
    """One cycle of the ``model`` ring at ``op``; the elastic models use a modal basis
    computed by ``basis`` (or the given ``modal_basis``)."""
    from tribology.cycle import run_cycle
    from validation.section import require_rectangular_section

    # the Python entry points (run_case, sweep) refuse what the CLI refuses
    require_rectangular_section(case, "simulate")
    if model not in MODELS:
        raise InputError("model", model, "one of: " + ", ".join(MODELS))
    if not (0.0 < step_deg <= 5.0):
        raise InputError("step_deg", step_deg, "> 0 and <= 5 deg")
    printer = progress_printer() if progress else None
    if model == "rigid":
        return run_cycle(case.ring, case.engine, case.gas, case.lubricant, case.roughness,
                         case.liner, op, profile=case.profile, options=case.cycle,
                         step_deg=step_deg, progress=printer, provenance=case.provenance())
    from tribology.elastic import run_elastic_cycle

    if modal_basis is None:
        if basis not in BASIS_METHODS:
            raise InputError("basis", basis, "one of: " + ", ".join(BASIS_METHODS))
        if progress:
            progress(f"computing the {basis} modal basis ({n_modes} modes per plane)...")
        plane = "in-plane" if model == "in-plane" else "both"
        modal_basis = _basis(case, model, basis, plane, n_modes)
    return run_elastic_cycle(case.ring, case.engine, case.gas, case.lubricant,
                             case.roughness, case.liner, op, basis=modal_basis, model=model,
                             groove=case.groove, profile=case.profile, step_deg=step_deg,
                             options=case.cycle, elastic=case.elastic, progress=printer,
                             provenance={**case.provenance(), "basis_method": basis})


def run_case(case: Any = None, point: str = "1500rpm-120C-full", *, model: str = "rigid",
             basis: str = "analytic", step_deg: float = 0.25, n_modes: int = 10,
             modal_basis: Any = None, progress: Progress = None) -> Any:
    """One engine cycle of a case at one of its named operating points (for notebooks).

    Parameters
    ----------
    case : validation.case.Case, str, os.PathLike or None
        The case, a path to its TOML file, or None for the built-in V12 case of the paper.
    point : str
        Name of an operating point of the case (default: the paper's Figs. 5-6 point).
    model : str
        ``"rigid"``, ``"in-plane"`` or ``"full"`` ring.
    basis : str
        Modal basis method of the elastic models: ``"analytic"``, ``"fe-beam"`` or
        ``"fe-solid"`` (ignored by the rigid model or when ``modal_basis`` is given).
    step_deg : float
        Crank-angle step (deg), > 0 and <= 5.
    n_modes : int
        Elastic modes per plane of the computed basis.
    modal_basis : analytic.modal_basis.ModalBasis, optional
        A basis already computed (e.g. to run several points on one basis).
    progress : callable, optional
        Takes one line of text (e.g. ``print``); when given, the crank angle is also
        shown on stderr.

    Returns
    -------
    tribology.cycle.CycleResult
        (an ``ElasticCycleResult`` for the elastic models): ``summary()``, ``arrays``,
        ``save(path)``, ``to_csv(path)``.

    Examples
    --------
    >>> from validation import run_case
    >>> res = run_case(step_deg=1.0)                      # doctest: +SKIP
    >>> res.summary()["power_loss_mean_w"]                # doctest: +SKIP
    """
    import os

    from validation.case import Case, load_case

    if case is not None and not isinstance(case, (Case, str, os.PathLike)):
        raise InputError("case", type(case).__name__,
                         "a Case, a path to a TOML case file, or None (the built-in case)")
    resolved = case if isinstance(case, Case) else load_case(case)
    return run_model(resolved, resolved.operating_point(point), model=model, basis=basis,
                     step_deg=step_deg, n_modes=n_modes, progress=progress,
                     modal_basis=modal_basis)


def _basis(case: Any, model: str, method: str, plane: str, n_modes: int) -> Any:
    """The modal basis of an elastic run; with twist inertia for the two-way twist (the
    solid has it built in: its basis is then normalised with ``rho I_p beta^2`` too)."""
    from fem.basis import compute_basis

    twist = needs_twist_inertia(case, model)
    if twist and method == "fe-solid":
        from fem.solid import solve_fe_solid

        return solve_fe_solid(case.ring, n_per_plane=n_modes, twist_inertia=True)
    return compute_basis(case.ring, method, plane=plane, n_modes=n_modes,
                         twist_inertia=twist)


def needs_twist_inertia(case: Any, model: str) -> bool:
    """The full model with the two-way twist needs a basis with twist inertia (a basis
    without it misses a torque's direct twist)."""
    return model == "full" and case.elastic.twist_coupling == "two-way"


def check_simulate_request(case: Any, *, model: str = "rigid", basis: str | None = None,
                           point: str | None = None, speed_rpm: float | None = None,
                           oil_temperature_c: float | None = None,
                           throttle: str | None = None, step_deg: float = 0.25,
                           n_modes: int = 10) -> tuple[Any, str | None]:
    """Every input of ``ringdyn simulate`` and their combinations, before any computation.

    Returns the operating point and the basis method (None for the rigid model, which
    uses no basis: a ``basis`` given with it is refused, not ignored; the elastic models
    default to ``"analytic"``).
    """
    from tribology.cycle import cycle_steps
    from validation.modes import check_basis_request

    if model not in MODELS:
        raise InputError("model", model, "one of: " + ", ".join(MODELS))
    if model == "rigid" and basis is not None:
        raise InputError("basis", basis, "no basis with `model` rigid (the rigid ring has "
                         "no modal basis; the elastic models in-plane and full use one)")
    op = resolve_operating_point(case, point, speed_rpm, oil_temperature_c, throttle)
    cycle_steps(step_deg, 200)
    if model == "rigid":
        return op, None
    basis = basis or "analytic"
    if basis not in BASIS_METHODS:
        raise InputError("basis", basis, "one of: " + ", ".join(BASIS_METHODS))
    check_basis_request(case.ring, basis, plane="in-plane" if model == "in-plane" else "both",
                        n_modes=n_modes,
                        twist_inertia=needs_twist_inertia(case, model) and basis != "fe-solid")
    return op, basis


def simulate_command(case: Any, *, model: str = "rigid", basis: str | None = None,
                     point: str | None = None, speed_rpm: float | None = None,
                     oil_temperature_c: float | None = None, throttle: str | None = None,
                     step_deg: float = 0.25, out_dir: Path | None = None,
                     progress: Progress = None) -> dict[str, Any]:
    """Run one cycle and return the summary document (``ringdyn simulate --json``).

    Every input (and ``out_dir``) is checked before anything is computed or printed. The
    .npz and .csv files appear in ``out_dir`` together, after the cycle; a failed cycle
    keeps its completed steps in one ``_partial.npz`` file (none if no step completed).
    """
    from validation.outputs import check_files_dir

    op, basis = check_simulate_request(case, model=model, basis=basis, point=point,
                                       speed_rpm=speed_rpm,
                                       oil_temperature_c=oil_temperature_c,
                                       throttle=throttle, step_deg=step_deg)
    check_files_dir(out_dir)
    if progress:
        progress(f"simulating {model} ring at {op.name} (step {step_deg:g} deg)...")
    t0 = time.perf_counter()
    stem = f"cycle_{model}_{op.name}" + ("" if basis is None else f"_{basis}")
    try:
        result = run_model(case, op, model=model, basis=basis or "analytic",
                           step_deg=step_deg, progress=progress)
    except ConvergenceError as err:
        raise _kept_partial(err, out_dir, stem) from err
    elapsed = time.perf_counter() - t0
    doc = {"model": model, "basis": basis,
           "case": case.name, "case_hash": case.hash, "operating_point": op.name,
           "speed_rpm": op.speed_rpm, "oil_temperature_c": op.oil_temperature_c,
           "throttle": op.throttle, "step_deg": step_deg,
           "summary": result.summary(), "elapsed_s": elapsed}
    if out_dir is not None:
        from analytic._infra.files import staged_files

        with staged_files(out_dir) as stage:
            result.save(stage.path(f"{stem}.npz"))
            result.to_csv(stage.path(f"{stem}.csv"))
        out = Path(out_dir)
        doc["files"] = {"results": str(out / f"{stem}.npz"), "csv": str(out / f"{stem}.csv")}
    return doc


def _kept_partial(err: ConvergenceError, out_dir: Path | None,
                  stem: str) -> ConvergenceError:
    """The failure to report: with the partial results file written (if any step
    completed and there is an ``out_dir``), or saying that no step completed."""
    partial = err.partial
    steps = partial.n_steps if partial is not None else 0
    if steps == 0:
        return ConvergenceError(f"{err}; no step completed")
    if out_dir is None:
        return ConvergenceError(f"{err}; {steps} steps completed (not kept: no output folder)")
    from analytic._infra.files import staged_files

    path = Path(out_dir) / f"{stem}_partial.npz"
    with staged_files(out_dir) as stage:
        partial.save(stage.path(path.name))
    return ConvergenceError(f"{err} (partial results of {steps} steps kept in {path})")


def format_summary(doc: dict[str, Any]) -> str:
    """Plain-text summary of a ``simulate`` document."""
    lines = [f"{doc['model']} ring, case {doc['case']}, {doc['operating_point']} "
             f"({doc['elapsed_s']:.2f} s)"]
    for k, v in doc["summary"].items():
        lines.append(f"  {k:32s} {v:.6g}" if isinstance(v, float) else f"  {k:32s} {v}")
    for k, v in doc.get("files", {}).items():
        lines.append(f"  {k} file: {v}")
    return "\n".join(lines)
