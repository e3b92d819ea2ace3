"""report.html: report.md as one self-contained page with an animated 3D view of the assembly.

The page needs no network: the plots are inlined as PNG data, the assembly as GLB data
(``gltf.glb_bytes``), and the viewer (three.js, bundled in ``viewer/viewer.min.js`` with its
licence) as a script.  Hooks for tests and scripts: the view is the ``<canvas>`` in
``#viewer``; ``input#phase`` is the phase slider in degrees and ``#phase-value`` shows the
phase; each row of the interference table is ``<tr data-phase data-a data-b>``, and clicking
it sets the view to that pair's worst phase and highlights both parts.
"""

from __future__ import annotations

import base64
import html
import json
import re
from pathlib import Path
from typing import Any

import markdown

from geomgen.export.oserrors import write_text

VIEWER = Path(__file__).resolve().parent / "viewer"

_STYLE = """
body { font: 15px/1.45 system-ui, sans-serif; margin: 0 auto; max-width: 1180px; padding: 0 18px 40px; color: #1d2430; }
h1 { margin-top: 18px; } h2 { margin-top: 30px; border-bottom: 1px solid #d9dde3; }
table { border-collapse: collapse; margin: 8px 0; font-size: 13px; }
th, td { border: 1px solid #d9dde3; padding: 3px 7px; text-align: left; vertical-align: top; }
th { background: #eef1f5; }
tr[data-phase] { cursor: pointer; } tr[data-phase]:hover { background: #fff6d6; }
tr.selected { background: #ffe9a8 !important; }
img { max-width: 100%; }
#view { position: sticky; top: 0; background: #fff; z-index: 2; padding: 6px 0; border-bottom: 1px solid #d9dde3; }
#viewer { width: 100%; height: 440px; }
#viewer canvas { width: 100%; height: 100%; display: block; }
.controls { display: flex; gap: 10px; align-items: center; margin-top: 6px; }
#phase { flex: 1; }
code { background: #f1f3f6; padding: 0 3px; }
"""


def _inline_images(body: str, folder: Path) -> str:
    """Each ``<img src="x.png">`` of ``folder`` as PNG data."""
    def repl(m: re.Match) -> str:
        data = base64.b64encode((folder / m.group(2)).read_bytes()).decode("ascii")
        return f'{m.group(1)}data:image/png;base64,{data}"'
    return re.sub(r'(<img [^>]*src=")([^":]+\.png)"', repl, body)


def _tag_interference_rows(body: str, interference: dict[str, Any] | None) -> str:
    """The interference table's body rows with ``data-phase``, ``data-a`` and ``data-b``, in the
    table's order (closest pair first, as report.md sorts them)."""
    if not interference or not interference["pairs"]:
        return body
    pairs = sorted(interference["pairs"], key=lambda q: q["min_clearance_mm"])
    head = body.find("<h2>Interference</h2>")
    start = body.find("<tbody>", head)
    end = body.find("</tbody>", start)
    if head < 0 or start < 0 or end < 0:
        raise ValueError("report.md has no interference table")
    rows = iter(pairs)

    def repl(_: re.Match) -> str:
        pr = next(rows)
        return (f'<tr data-phase="{float(pr["phase_deg"]):g}" data-a="{html.escape(pr["a"])}" '
                f'data-b="{html.escape(pr["b"])}">')
    tagged = re.sub(r"<tr>", repl, body[start:end])
    return body[:start] + tagged + body[end:]


def page(md_text: str, folder: Path, *, interference: dict[str, Any] | None, glb: bytes, cycle_deg: float,
         period_s: float, title: str) -> str:
    """The page's HTML.

    Args:
        md_text: report.md's text.
        folder: where report.md's PNG plots are.
        interference: report.json's interference block (its pairs tag the table's rows).
        glb: the animated assembly (``gltf.glb_bytes``).
        cycle_deg: the cycle's length in degrees (the slider's range).
        period_s: the cycle's duration in seconds (play speed).
        title: the page title.
    """
    body = markdown.markdown(md_text, extensions=["tables"], output_format="html")
    body = _tag_interference_rows(_inline_images(body, folder), interference)
    licence = (VIEWER / "LICENSE-three.txt").read_text(encoding="utf-8").replace("*/", "* /")
    script = (VIEWER / "viewer.min.js").read_text(encoding="utf-8")
    options = json.dumps({"cycleDeg": cycle_deg, "periodS": period_s})
    data = base64.b64encode(glb).decode("ascii")
    return "\n".join([
        "<!DOCTYPE html>", '<html lang="en">', "<head>", '<meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>{html.escape(title)}</title>", f"<style>{_STYLE}</style>", "</head>", "<body>",
        '<section id="view">', '<div id="viewer"></div>', '<div class="controls">',
        '<button id="play" type="button">Play</button>',
        f'<input type="range" id="phase" min="0" max="{cycle_deg:g}" step="0.1" value="0" '
        'aria-label="phase in degrees">',
        '<span><span id="phase-value">0.0</span> deg</span>', "</div>",
        "<p>Drag to orbit, right-drag to pan, scroll to zoom. Click a row of the interference table "
        "to see its pair at its worst phase.</p>", "</section>",
        body,
        f'<script type="application/octet-stream" id="glb-data">{data}</script>',
        f"<script>/* three.js, bundled with the geomgen viewer.\n{licence}*/\n{script}</script>",
        "<script>GeomgenViewer.start(Object.assign("
        f'{options}, {{glb: document.getElementById("glb-data").textContent}}));</script>',
        "</body>", "</html>", ""])


def write_report_html(assembly: Any, folder: Path, md_text: str, *, interference: dict[str, Any] | None,
                      view: dict[str, Any]) -> None:
    """Write ``folder/report.html`` from report.md's text and the plots in ``folder``.

    Args:
        assembly: the mechanism.
        folder: the output folder being written (the plots are in it).
        md_text: report.md's text.
        interference: report.json's interference block.
        view: the animation: ``phases_deg``, ``period_s``, ``colliding``, ``windows`` (as for the USD).
    """
    from geomgen.export.gltf import glb_bytes
    glb = glb_bytes(assembly, phases_deg=view["phases_deg"], period_s=view["period_s"],
                    colliding=view["colliding"], windows=view["windows"])
    text = page(md_text, folder, interference=interference, glb=glb, cycle_deg=float(assembly.cycle_deg),
                period_s=float(view["period_s"]), title=f"geomgen report: {assembly.mechanism}")
    write_text(folder / "report.html", text)
