"""The sweep's page ``index.html``: the table (stage placeholder)."""

from __future__ import annotations

from pathlib import Path
from typing import Any


def write_report(out: Path, spec: Any, table: list[dict[str, Any]]) -> Path:
    from validation import html

    cols = [(k, k, "s" if k in ("id", "point", "throttle", "model", "basis", "status",
                                "error") else ".4g") for k in table[0]] if table else []
    return html.write_page(Path(out) / "index.html", html.page(
        "ringdyn sweep", [html.table(table, cols)]))
