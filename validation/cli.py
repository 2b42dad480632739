"""The ``ringdyn`` command line (also ``python -m validation``).

Contracts (docs/design.md s.3): every computing command takes ``--case FILE`` (TOML;
default the built-in V12 case), ``--json`` prints exactly one JSON document on stdout
(progress and messages go to stderr), ``--out DIR`` writes files there, ``--quiet``
silences progress. Bad input: one line on stderr naming the field and value, exit code 2,
before any progress, computation, file or folder (every option, their combinations and
the ``--out`` folder are checked first). A failed computation: one line saying where,
exit code 1; numerical warnings are kept off the terminal (a success mentions their
count). Outputs appear together or not at all (:mod:`validation.outputs`); Ctrl-C exits
130 (SIGTERM 143) with the previous results untouched; a closed stdout is a quiet exit.
Never a traceback for a user mistake (``RINGDYN_DEBUG=1`` shows it, and the warnings).

This module only parses arguments and prints: what each command does is in
:mod:`validation.commands`, :mod:`validation.modes` and :mod:`validation.simulate`, whose
errors name their parameters (``step_deg``); :data:`FLAGS` turns those into the flags the
user typed (``--step-deg``) when an error is printed.
"""

from __future__ import annotations

import os

# The CLI's dense linear algebra is many small matrices (modal steps, beam eigenproblems):
# BLAS threads only add contention on small machines (measured: 8 ms vs 0.15 ms per small matrix
# exponential on 2 cores). Set before numpy is first imported; users may override.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import contextlib
import re
import signal
import sys
import threading
import time
import warnings
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any, NoReturn

from analytic.errors import ConvergenceError, InputError
from validation import console

PLANE_CHOICES = ("out-of-plane", "in-plane", "both")
METHODS = ("analytic", "fe-beam", "fe-solid")

#: Library field (parameter) -> the flag or argument that sets it, for error messages.
#: Exact names only: a case-file field such as ``operating_points.x.speed_rpm`` is shown
#: as it is, since the user typed it in the file.
FLAGS = {
    "case_path": "--case", "out_dir": "--out", "template_path": "FILE",
    "overwrite": "--force", "method": "--method", "plane": "--plane", "n_modes": "-n",
    "twist_inertia": "--twist-inertia", "rotary_inertia": "--rotary-inertia",
    "convergence": "--convergence", "model": "--model", "basis": "--basis",
    "point": "--point", "operating_point": "--point", "speed_rpm": "--speed-rpm",
    "oil_temperature_c": "--oil-temp-c", "throttle": "--throttle", "step_deg": "--step-deg",
    "modes": "--modes", "spec_path": "SPEC", "workers": "--workers", "dask": "--dask",
}


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line and exit code 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _emit_json(doc: Any) -> None:
    from validation.jsonio import dumps

    sys.stdout.write(dumps(doc) + "\n")
    sys.stdout.flush()


def _user_message(err: InputError) -> str:
    """``err`` in the user's terms: its field, and the parameters a library message names
    in backticks (``"or `point` NAME"``), shown as their flags."""
    def flags(text: str) -> str:
        return re.sub(r"`([A-Za-z_][A-Za-z0-9_]*)`", lambda m: FLAGS.get(m[1], m[0]), text)

    return str(InputError(FLAGS.get(err.field, err.field), err.value, flags(err.expected),
                          flags(err.hint)))


def _info(msg: str) -> None:
    console.line(msg)


def _progress(args: argparse.Namespace) -> Callable[[str], None] | None:
    return None if args.quiet else _info


def _case(args: argparse.Namespace):
    from validation.case import load_case

    case = load_case(args.case)
    if args.command not in ("case", "section"):   # they model only the rectangle
        from validation.section import require_rectangular_section

        require_rectangular_section(case, args.command)
    return case


def _positive_int(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"{n} is not >= 1")
    return n


# --- commands ------------------------------------------------------------------------
def cmd_case_show(args: argparse.Namespace) -> int:
    from validation.case import describe_case

    doc = describe_case(_case(args))
    if args.json:
        _emit_json(doc)
        return 0
    from validation.jsonio import format_case

    print(format_case(doc))
    return 0


def cmd_case_init(args: argparse.Namespace) -> int:
    from validation.case import write_template

    path = write_template(args.file, overwrite=args.force)
    _info(f"wrote case template {path} (edit it, then pass --case {path})")
    return 0


def cmd_modes(args: argparse.Namespace) -> int:
    from validation.modes import modes_command

    doc = modes_command(_case(args), method=args.method, plane=args.plane,
                        n_modes=args.n, twist_inertia=args.twist_inertia,
                        rotary_inertia=args.rotary_inertia,
                        convergence=args.convergence, out_dir=args.out,
                        progress=None if args.json else _progress(args))
    if args.json:
        _emit_json(doc)
    else:
        from validation.modes import format_modes

        print(format_modes(doc))
    return 0


def cmd_simulate(args: argparse.Namespace) -> int:
    from validation.simulate import simulate_command

    doc = simulate_command(_case(args), model=args.model, basis=args.basis,
                           point=args.point, speed_rpm=args.speed_rpm,
                           oil_temperature_c=args.oil_temp_c, throttle=args.throttle,
                           step_deg=args.step_deg, out_dir=args.out,
                           progress=_progress(args))
    if args.json:
        _emit_json(doc)
    else:
        from validation.simulate import format_summary

        print(format_summary(doc))
    return 0


def cmd_section(args: argparse.Namespace) -> int:
    from validation.section import format_section, section_command

    doc = section_command(_case(args), out_dir=args.out,
                          progress=None if args.json else _progress(args))
    if args.json:
        _emit_json(doc)
    else:
        print(format_section(doc))
    return 0


def cmd_validate_modes(args: argparse.Namespace) -> int:
    from validation.commands import validate_modes_command

    doc = validate_modes_command(_case(args), out_dir=args.out, quick=args.quick,
                                 progress=_progress(args))
    if args.json:
        _emit_json(doc)
    return 0


def cmd_render(args: argparse.Namespace) -> int:
    from validation.commands import render_command

    doc = render_command(_case(args), method=args.method, modes=args.modes, plane=args.plane,
                         out_dir=args.out, progress=_progress(args))
    if args.json:
        _emit_json(doc)
    return 0


def cmd_compare(args: argparse.Namespace) -> int:
    from validation.commands import compare_command

    doc = compare_command(_case(args), out_dir=args.out, quick=args.quick,
                          point=args.point, progress=_progress(args))
    if args.json:
        _emit_json(doc)
    return 0


def cmd_report(args: argparse.Namespace) -> int:
    from validation.commands import report_command

    doc = report_command(_case(args), out_dir=args.out, quick=args.quick,
                         progress=_progress(args))
    if args.json:
        _emit_json(doc)
    else:
        print(f"report written: {doc['index']}")
    return 0


def cmd_sweep(args: argparse.Namespace) -> int:
    from validation.sweep import format_sweep, run_sweep

    try:
        doc = run_sweep(args.spec, args.out, workers=args.workers, dask=args.dask,
                        retry_failed=args.retry_failed, progress=_progress(args))
    except KeyboardInterrupt as err:   # the finished cases and their table are kept
        what = "terminated" if isinstance(err, _Terminated) else "interrupted"
        console.line(f"ringdyn: sweep {what}; the finished cases and their table are in "
                     f"{args.out} (run the same command again to resume)")
        return 143 if isinstance(err, _Terminated) else 130
    if args.json:
        _emit_json(doc)
    else:
        print(format_sweep(doc))
    if doc["failed"] and not args.quiet:   # recorded, not fatal: the others ran
        _info(f"ringdyn: note: {doc['failed']} case(s) failed; their errors are in the "
              "status and error columns of results.csv")
    return 0


# --- parser ----------------------------------------------------------------------------
class _Help(argparse.RawDescriptionHelpFormatter):
    """Help with each option's default (when it has a meaningful one) and the examples
    epilog kept as written."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        if ("default" in text or not action.option_strings
                or action.default in (None, False, argparse.SUPPRESS)):
            return text
        return f"{text} (default: %(default)s)"


def _builtin_point_names() -> list[str]:
    """Named operating points of the built-in case (read from its TOML, cheap)."""
    import tomllib

    from validation.case import builtin_case_text

    return list(tomllib.loads(builtin_case_text()).get("operating_points", {}))


def _examples(*lines: str) -> str:
    return "examples:\n" + "\n".join(f"  ringdyn {x}" for x in lines)


def _command(sub: Any, name: str, help_text: str, func: Callable[..., int],
             examples: Sequence[str], *, out: bool = True, json_flag: bool = True,
             quiet: bool = True, case_flag: bool = True) -> argparse.ArgumentParser:
    """A subcommand parser with the common options and an examples epilog."""
    p = sub.add_parser(name, help=help_text, description=help_text, formatter_class=_Help,
                       epilog=_examples(*examples))
    if case_flag:
        p.add_argument("--case", metavar="FILE", default=None,
                       help="case file (TOML); default: the built-in V12 case of the paper")
    if json_flag:
        p.add_argument("--json", action="store_true",
                       help="print one JSON document on stdout (nothing else)")
    if out:
        p.add_argument("--out", metavar="DIR", default=None, type=Path,
                       help="write result files into DIR")
    if quiet:
        p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.set_defaults(func=func)
    return p


def _case_parsers(sub: Any) -> None:
    case = sub.add_parser("case", help="show a resolved case or write a template",
                          formatter_class=_Help, epilog=_examples(
                              "case show", "case init my_ring.toml"))
    case_sub = case.add_subparsers(dest="case_command", metavar="ACTION", parser_class=_Parser)
    case_sub.required = True
    _command(case_sub, "show", "print the resolved case with derived quantities",
             cmd_case_show, ["case show", "case show --case my_ring.toml --json"],
             out=False, quiet=False)
    init = _command(case_sub, "init", "write a commented case template to FILE",
                    cmd_case_init, ["case init my_ring.toml", "case init my_ring.toml --force"],
                    out=False, json_flag=False, quiet=False, case_flag=False)
    init.add_argument("file", metavar="FILE", help="the case file to write (TOML)")
    init.add_argument("--force", action="store_true", help="overwrite an existing file")


def _modes_parser(sub: Any) -> None:
    p = _command(sub, "modes", "free-free natural frequencies of the split ring", cmd_modes,
                 ["modes --method analytic -n 10", "modes --method fe-beam --convergence",
                  "modes --method fe-solid -n 7 --out out/ --json"])
    p.add_argument("--method", choices=METHODS, default="analytic",
                   help="closed-form curved beam, curved-beam FE or 3-D solid FE")
    p.add_argument("--plane", choices=PLANE_CHOICES, default="both",
                   help="which plane's modes")
    p.add_argument("-n", type=_positive_int, default=10, metavar="N",
                   help="number of elastic modes per plane (each method has an upper limit; "
                        "a larger N is refused with it)")
    p.add_argument("--twist-inertia", action="store_true",
                   help="out-of-plane: include the section's twist inertia (analytic, "
                        "fe-beam; the solid has it built in)")
    p.add_argument("--rotary-inertia", action="store_true",
                   help="in-plane: include the section's rotary inertia (analytic only)")
    p.add_argument("--convergence", action="store_true",
                   help="mesh-convergence study (fe-beam, fe-solid) with Richardson estimate")


def _section_parser(sub: Any) -> None:
    _command(sub, "section", "cross-section properties: area, centroid, second moments "
             "and principal axes (exact), torsion constant and shear centre (2-D FE)",
             cmd_section, ["section", "section --case keystone.toml --json",
                           "section --case bevel.toml --out out/  # section.json, "
                           "section.png"])


def _simulate_parser(sub: Any, points: str) -> None:
    p = _command(sub, "simulate", "transient ring tribodynamics over the 720 deg cycle",
                 cmd_simulate, [
                     "simulate --speed-rpm 1500 --oil-temp-c 120 --throttle full --out out/",
                     "simulate --point 1000rpm-40C-part --json",
                     "simulate --model full --basis fe-solid --point 1500rpm-120C-full"])
    p.add_argument("--model", choices=("rigid", "in-plane", "full"), default="rigid",
                   help="rigid ring, or the elastic ring in its plane / in 3-D")
    p.add_argument("--basis", choices=METHODS, default=None,
                   help="modal basis of the elastic models (default: analytic; not with "
                        "--model rigid, which has none)")
    p.add_argument("--point", metavar="NAME", default=None,
                   help=f"a named operating point of the case (built-in case: {points}); "
                        "default: 1500rpm-120C-full unless --speed-rpm, --oil-temp-c and "
                        "--throttle are given (they override a named point's values)")
    p.add_argument("--speed-rpm", metavar="RPM", type=float, default=None,
                   help="engine speed (rpm)")
    p.add_argument("--oil-temp-c", metavar="DEGC", type=float, default=None,
                   help="oil temperature (degC)")
    p.add_argument("--throttle", choices=("full", "part"), default=None,
                   help="throttle position (gas pressure model)")
    p.add_argument("--step-deg", metavar="DEG", type=float, default=0.25,
                   help="crank-angle step (deg; > 0, <= 5, a divisor of 720)")


def _report_parsers(sub: Any, points: str) -> None:
    val = _command(sub, "validate-modes", "modal validation report: analytic vs FE",
                   cmd_validate_modes, ["validate-modes --out out/modes",
                                        "validate-modes --quick --out /tmp/modes"])
    val.add_argument("--quick", action="store_true", help="coarse FE meshes (a smoke run)")
    cmp_ = _command(sub, "compare", "rigid vs in-plane vs full tribodynamics, analytic vs "
                    "FE basis", cmd_compare, ["compare --out out/compare",
                                              "compare --quick --point 2000rpm-40C-part "
                                              "--out /tmp/cmp"])
    cmp_.add_argument("--point", metavar="NAME", default=None,
                      help=f"operating point (built-in case: {points}); default: "
                           "1000rpm-40C-part (the paper's Fig. 7), else the case's first")
    cmp_.add_argument("--quick", action="store_true", help="coarse steps and meshes")
    ren = _command(sub, "render", "off-screen renders of mode shapes (PNG)", cmd_render,
                   ["render --method fe-solid --modes 1-6 --out out/png",
                    "render --modes 1,3,5 --plane in-plane --out out/png"])
    ren.add_argument("--method", choices=METHODS, default="analytic",
                     help="which solver's modes to draw")
    ren.add_argument("--modes", default="1-6",
                     help="mode numbers per plane (1..30), e.g. 1-6 or 1,3,5")
    ren.add_argument("--plane", choices=PLANE_CHOICES, default="both", help="which plane")
    rep = _command(sub, "report", "the main job: everything for the case into --out",
                   cmd_report, ["report --out report", "report --quick --out /tmp/r"],
                   out=False)
    rep.add_argument("--out", metavar="DIR", default=Path("report"), type=Path,
                     help="the report's folder (replaced whole; new, empty or an earlier "
                          "report's)")
    rep.add_argument("--quick", action="store_true", help="coarse meshes and steps (smoke run)")


def _sweep_parser(sub: Any) -> None:
    p = _command(sub, "sweep", "many cycles of a case from a sweep spec (TOML), resumable",
                 cmd_sweep, ["sweep validation/cases/sweep_example.toml --out sweep/",
                             "sweep spec.toml --out sweep/ --workers 2 --quiet",
                             "sweep spec.toml --out sweep/ --dask local:2"],
                 out=False, case_flag=False)
    p.add_argument("spec", metavar="SPEC", help="the sweep spec (TOML; docs/sweeps.md)")
    p.add_argument("--out", metavar="DIR", type=Path, required=True,
                   help="the sweep folder (new, empty, or this spec's earlier sweep: "
                        "finished cases are skipped)")
    p.add_argument("--workers", metavar="N", type=_positive_int, default=None,
                   help="local worker processes (default: the cores)")
    p.add_argument("--dask", metavar="ADDRESS", default=None,
                   help="run on the Dask scheduler at ADDRESS (tcp://HOST:PORT), or on a "
                        "LocalCluster of N workers with local:N (pip install -e \".[dask]\")")
    p.add_argument("--retry-failed", action="store_true",
                   help="run again the cases an earlier run recorded as failed")


def build_parser() -> argparse.ArgumentParser:
    """The ``ringdyn`` argument parser."""
    from validation import __version__

    parser = _Parser(prog="ringdyn", formatter_class=_Help, description=(
        "Transient 3-D tribodynamics of the top compression ring, with "
        "finite-element cross-validation."), epilog=_examples(
            "report --out report", "modes --method fe-beam -n 20",
            "simulate --point 1000rpm-40C-part --json", "COMMAND --help"))
    parser.add_argument("--version", action="version", version=f"ringdyn {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    points = ", ".join(_builtin_point_names())
    _case_parsers(sub)
    _modes_parser(sub)
    _section_parser(sub)
    _simulate_parser(sub, points)
    _report_parsers(sub, points)
    _sweep_parser(sub)
    return parser


# --- running ---------------------------------------------------------------------------
class _Terminated(KeyboardInterrupt):
    """SIGTERM, raised like Ctrl-C so that every output is cleaned up the same way."""


@contextlib.contextmanager
def _sigterm_as_interrupt() -> Iterator[None]:
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(_n: int, _f: Any) -> NoReturn:
        raise _Terminated

    old = signal.signal(signal.SIGTERM, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, old)


def _run(func: Callable[[argparse.Namespace], int], args: argparse.Namespace) -> int:
    """``func(args)`` with numpy's and the solvers' warnings kept off the terminal: a
    failure says where in one line; a success mentions how many there were."""
    if os.environ.get("RINGDYN_DEBUG"):
        return func(args)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("default")   # once per place: a bounded list
        rc = func(args)
    if caught and not getattr(args, "quiet", False):
        _info(f"ringdyn: note: {len(caught)} numerical warning(s) during the run, first: "
              f"{str(caught[0].message).splitlines()[0]!r} (RINGDYN_DEBUG=1 shows them)")
    return rc


def _interrupted(out: Path | None, existed: bool) -> str:
    if out is None:
        return "no files were being written"
    if existed:
        return f"the previous results in {out} are untouched"
    return f"nothing was written to {out}"


def _quiet_stdout() -> None:
    """After a closed stdout (``ringdyn case show | head -1``): nothing more to say, and
    no second error when Python flushes stdout at exit."""
    with contextlib.suppress(OSError, ValueError, AttributeError):
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``ringdyn`` console script."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except BrokenPipeError:   # ringdyn --help | head -1
        _quiet_stdout()
        return 0
    func: Callable[[argparse.Namespace], int] = args.func
    out: Path | None = getattr(args, "out", None)
    existed = out is not None and out.exists()
    t0 = time.perf_counter()
    try:
        with _sigterm_as_interrupt():
            return _run(func, args)
    except InputError as err:
        console.line(f"ringdyn: error: {_user_message(err)}")
        return 2
    except ConvergenceError as err:
        console.line(f"ringdyn: computation failed: {err}")
        return 1
    except BrokenPipeError:
        _quiet_stdout()
        return 0
    except KeyboardInterrupt as err:
        what = "terminated" if isinstance(err, _Terminated) else "interrupted"
        console.line(f"ringdyn: {what}; {_interrupted(out, existed)}")
        return 143 if isinstance(err, _Terminated) else 130
    except Exception as err:  # a bug, not a user mistake: say so, keep the traceback opt-in
        if os.environ.get("RINGDYN_DEBUG"):
            raise
        msg = " ".join(str(err).split())
        console.line(f"ringdyn: internal error after {time.perf_counter() - t0:.1f} s: "
                     f"{type(err).__name__}: {msg} (set RINGDYN_DEBUG=1 for the traceback; "
                     "please report it)")
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
