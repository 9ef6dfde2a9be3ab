"""HTML pieces shared by the report's sections: escaped cells, tables, embedded PNG figures."""

from __future__ import annotations

import base64
import html
import math
import tempfile
from pathlib import Path


def esc(v) -> str:
    """A table cell: a float to 5 digits ('-' if not finite), None as '-', text escaped."""
    if isinstance(v, float):
        return "-" if not math.isfinite(v) else f"{v:.5g}"
    return html.escape("-" if v is None else str(v))


def table(header: list[str], rows: list[list], bad: list[bool] | None = None) -> str:
    """An HTML table; the rows flagged in ``bad`` get class "bad" (shaded)."""
    head = "".join(f"<th>{esc(h)}</th>" for h in header)
    body = []
    for i, row in enumerate(rows):
        cls = ' class="bad"' if bad and bad[i] else ""
        body.append(f"<tr{cls}>" + "".join(f"<td>{esc(c)}</td>" for c in row) + "</tr>")
    return f"<table><tr>{head}</tr>{''.join(body)}</table>"


def png(draw) -> str:
    """An <img> with the PNG that ``draw(path)`` writes, embedded as a base64 data URI."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "fig.png"
        draw(str(path))
        data = base64.b64encode(path.read_bytes()).decode("ascii")
    return f'<img alt="figure" src="data:image/png;base64,{data}">'
