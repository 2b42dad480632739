"""ringdyn.validation: case files, the ``ringdyn`` CLI, comparisons, reports and renders.

Nothing else in ringdyn imports this package; pyvista and matplotlib are imported only
inside it, lazily, so the physics imports without GL.

From a notebook::

    from validation import run_case, load_case
    res = run_case(step_deg=1.0)                  # built-in case, rigid ring, 1500 rpm
    res.summary()["power_loss_mean_w"]
    res = run_case(load_case("my.toml"), "2000rpm-40C-part", model="full")
    run_sweep("validation/cases/sweep_example.toml", "sweep/")   # many cases, resumable
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

__all__ = ["Case", "SweepSpec", "__version__", "builtin_case", "load_case",
           "load_sweep_spec", "run_case", "run_sweep"]

# Imported on first use, so ``import validation`` loads nothing (not even numpy: the CLI
# sets the BLAS thread count before numpy's first import). This is why the package does
# not use analytic._infra.lazy like the others: importing it would import analytic, numpy.
_LAZY = {"Case": "validation.case", "builtin_case": "validation.case",
         "load_case": "validation.case", "run_case": "validation.simulate",
         "SweepSpec": "validation.sweep_spec", "load_sweep_spec": "validation.sweep_spec",
         "run_sweep": "validation.sweep",
         "__version__": "analytic._version"}

if TYPE_CHECKING:
    from analytic._version import __version__
    from validation.case import Case, builtin_case, load_case
    from validation.simulate import run_case
    from validation.sweep import run_sweep
    from validation.sweep_spec import SweepSpec, load_sweep_spec


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'validation' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *_LAZY})
