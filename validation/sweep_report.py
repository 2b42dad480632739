"""The sweep's page ``DIR/index.html``: maps over two axes, one-at-a-time sensitivities,
and the table with a link to every case's folder.

Everything on the page is computed from the table rows (:mod:`validation.sweep_table`),
so it shows exactly what ``results.csv`` holds; cells carry the raw values
(``data-value``, :func:`validation.html.table`).

- **Maps** (a factorial ``[axes]`` design of two or more axes): mean power and minimum
  film over the two axes with the most values, the other axes at the value nearest the
  base case's, one pair of maps per operating point, model and basis.
- **One-at-a-time sensitivities**: each axis varied alone, the others at the base case's
  (nearest) value: the outputs at its lowest and highest value and the log-log slope
  ``d ln y / d ln x`` between them (the elasticity: +1 means y grows like x).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from validation import html

#: The mapped outputs: column, label of the map, display scale of the map, SI label.
MAPPED = (("power_loss_mean_w", "mean power (W)", 1.0, "mean power (W)"),
          ("h_min_min_m", "min film (um)", html.UM, "min film (m)"))
Group = tuple[str, str, str]


def _groups(table: Sequence[dict[str, Any]]) -> list[Group]:
    return list(dict.fromkeys((r["point"], r["model"], r["basis"]) for r in table))


def _label(g: Group) -> str:
    return f"{g[1]} ring at {g[0]}" + (f", {g[2]} basis" if g[2] else "")


def _base_values(spec: Any, table: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """Each axis at the value in the table nearest the base case's own value."""
    out = {}
    for axis in spec.axes:
        sec, key = axis.split(".", 1)
        base = getattr(getattr(spec.base, sec), key)
        values = _levels(table, axis)
        nums = [v for v in values if _num(v)]
        if _num(base) and len(nums) == len(values):
            out[axis] = min(values, key=lambda v: abs(v - base))
        else:
            out[axis] = base if base in values else values[0]
    return out


def _num(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _levels(table: Sequence[dict[str, Any]], axis: str) -> list[Any]:
    """The distinct values of ``axis`` in the table, in table order."""
    return list(dict.fromkeys(r[axis] for r in table))


def _select(table: Sequence[dict[str, Any]], group: Group,
            fixed: dict[str, Any]) -> list[dict[str, Any]]:
    return [r for r in table if (r["point"], r["model"], r["basis"]) == group
            and r["status"] == "ok" and all(r.get(a) == v for a, v in fixed.items())]


def one_at_a_time(spec: Any, table: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """Rows of the sensitivity table: per group, axis and mapped output."""
    base = _base_values(spec, table)
    out = []
    for g in _groups(table):
        for axis in spec.axes:
            fixed = {a: v for a, v in base.items() if a != axis}
            rows = [r for r in _select(table, g, fixed) if _num(r.get(axis))]
            if len(rows) < 2:
                continue
            lo, hi = min(rows, key=lambda r: r[axis]), max(rows, key=lambda r: r[axis])
            for key, _, _, label in MAPPED:
                y0, y1 = lo[key], hi[key]
                slope = math.nan
                if min(lo[axis], y0, y1) > 0:
                    slope = math.log(y1 / y0) / math.log(hi[axis] / lo[axis])
                out.append({"group": _label(g), "axis": axis, "output": label,
                            "x_low": lo[axis], "x_high": hi[axis], "y_low": y0,
                            "y_high": y1, "change": y1 / y0 - 1.0 if y0 else math.nan,
                            "elasticity": slope})
    return out


def _map_axes(spec: Any, table: Sequence[dict[str, Any]]) -> tuple[str, str] | None:
    """The two axes of the maps (most values first), for a factorial design."""
    if "axes" not in spec.settings or len(spec.axes) < 2:
        return None
    x, y = sorted(spec.axes, key=lambda a: -len(_levels(table, a)))[:2]
    return x, y


def _map_figure(spec: Any, table: Sequence[dict[str, Any]], group: Group,
                axes: tuple[str, str], path: Path) -> Path | None:
    """Mean power and min film over the two axes (annotated heat maps), one PNG."""
    from validation.plots import _plt, save_figure

    x, y = axes
    fixed = {a: v for a, v in _base_values(spec, table).items() if a not in axes}
    rows = _select(table, group, fixed)
    xs, ys = _levels(table, x), _levels(table, y)
    if not rows:
        return None
    plt = _plt()
    fig, panels = plt.subplots(1, 2, figsize=(5.0 + 1.6 * len(xs), 2.0 + 0.5 * len(ys)),
                               layout="constrained")
    for ax, (key, label, scale, _) in zip(panels, MAPPED, strict=True):
        z = np.full((len(ys), len(xs)), np.nan)
        for r in rows:
            z[ys.index(r[y]), xs.index(r[x])] = r[key] * scale
        im = ax.imshow(z, origin="lower", aspect="auto", cmap="viridis")
        mid = np.nanmean(z) if np.any(np.isfinite(z)) else 0.0
        for i in range(len(ys)):
            for j in range(len(xs)):
                if np.isfinite(z[i, j]):
                    ax.text(j, i, f"{z[i, j]:.3g}", ha="center", va="center", fontsize=7,
                            color="black" if z[i, j] > mid else "white")
        ax.set_xticks(range(len(xs)), [f"{v:.3g}" for v in xs], fontsize=7)
        ax.set_yticks(range(len(ys)), [f"{v:.3g}" for v in ys], fontsize=7)
        ax.set_xlabel(x, fontsize=8)
        ax.set_ylabel(y, fontsize=8)
        ax.set_title(label, fontsize=9)
        fig.colorbar(im, ax=ax, fraction=0.046, pad=0.04)
    fig.suptitle(_label(group), fontsize=9)
    return save_figure(fig, path)


def _case_links(table: Sequence[dict[str, Any]]) -> str:
    """The table's id column as links to the case folders."""
    items = "".join(f'<a href="cases/{html.esc(r["id"])}/case.json">{html.esc(r["id"])}</a> '
                    for r in table)
    return f"<p>Case records: {items}</p>"


def _table_html(spec: Any, table: Sequence[dict[str, Any]]) -> str:
    cols = [("id", "case", "s"), *[(a, a, ".4g") for a in spec.axes],
            ("point", "point", "s"), ("model", "model", "s"), ("basis", "basis", "s"),
            ("status", "status", "s"), ("power_loss_mean_w", "mean power (W)", ".4g"),
            ("power_loss_peak_w", "peak power (W)", ".4g"),
            ("h_min_min_m", "min film (um)", ".4g", html.UM),
            ("ring_lift_max_m", "max lift (um)", ".4g", html.UM),
            ("twist_abs_max_rad", "max |twist| (rad)", ".3g"),
            ("run_time_s", "run time (s)", ".2f"), ("error", "error", "s")]
    return ("<h2>All cases</h2><p>The same rows as <a href=\"results.csv\">results.csv</a> "
            "and <a href=\"results.npz\">results.npz</a> (columns).</p>"
            + html.table(table, cols) + _case_links(table))


def write_report(out: Path, spec: Any, table: Sequence[dict[str, Any]]) -> Path:
    """Write ``index.html`` (and its figures in ``figures/``) for the sweep in ``out``."""
    out = Path(out)
    n_ok = sum(r["status"] == "ok" for r in table)
    sections = [html.paragraphs([
        f"{len(table)} cases of case {spec.base.name} (hash {spec.base.hash}), "
        f"{n_ok} finished, {len(table) - n_ok} failed; step {spec.settings['step_deg']:g} "
        f"deg; spec {spec.source} (hash {spec.hash}). Axes: "
        + (", ".join(spec.axes) or "none") + "."])]
    axes = _map_axes(spec, table)
    if axes is not None:
        figs = []
        for k, g in enumerate(_groups(table)):
            path = _map_figure(spec, table, g, axes, out / "figures" / f"map_{k}.png")
            if path is not None:
                figs.append(html.image(path, _label(g), embed=False, rel_to=out))
        fixed = {a: v for a, v in _base_values(spec, table).items() if a not in axes}
        note = ("Other axes at " + ", ".join(f"{a} = {v:.4g}" for a, v in fixed.items())
                + " (nearest the base case).") if fixed else ""
        sections.append(f"<h2>Maps over {html.esc(axes[0])} and {html.esc(axes[1])}</h2>"
                        + html.paragraphs([note] if note else []) + "".join(figs))
    sens = one_at_a_time(spec, table)
    if sens:
        sections.append("<h2>One-at-a-time sensitivities</h2>" + html.paragraphs([
            "Each axis varied alone, the others at the base case's (nearest) value; "
            "elasticity = d ln y / d ln x between the lowest and the highest value."])
            + html.table(sens, [("group", "operating point / model", "s"),
                                ("axis", "axis", "s"), ("output", "output", "s"),
                                ("x_low", "x low", ".4g"), ("x_high", "x high", ".4g"),
                                ("y_low", "y at low", ".4g"), ("y_high", "y at high", ".4g"),
                                ("change", "change (%)", ".3g", html.PERCENT),
                                ("elasticity", "elasticity", ".3g")]))
    sections.append(_table_html(spec, table))
    return html.write_page(out / "index.html", html.page("ringdyn sweep", sections))
