"""A study's output files: results.csv, results.parquet, best/NNN.toml, pareto.png, study.md.

Each file is written beside its place and renamed into it, so a kill leaves the old file or
the new one; ``best/`` is made whole in a temporary folder and swapped in.
"""

from __future__ import annotations

import csv
import io
import os
import shutil
from pathlib import Path
from typing import Any, Callable

from geomgen.explore.ranking import best_rows, closest_rows, front_rows
from geomgen.explore.study import Study
from geomgen.explore.tomledit import set_values
from geomgen.export.oserrors import write_bytes, write_text, writing

FIXED = ("feasible", "min_clearance_mm", "stage", "error")


def _replacing(path: Path, write: Callable[[Path], None]) -> None:
    """``write(tmp)`` beside ``path`` (same suffix), then rename it into place in one step."""
    tmp = path.with_name(f".{path.stem}.tmp{path.suffix}")
    write(tmp)
    os.replace(tmp, path)


def table(study: Study, rows: dict[int, dict[str, Any]]) -> list[dict[str, Any]]:
    """One record per candidate (not the base), in id order: ``id``, each column key path,
    ``feasible``, ``min_clearance_mm``, ``stage`` and ``error``."""
    out = []
    for cid, row in sorted(rows.items()):
        if cid == 0:
            continue
        rec: dict[str, Any] = {"id": cid}
        for key in study.columns:
            rec[key] = row["values"][key] if key in row["values"] else row["columns"].get(key)
        rec.update({k: row[k] for k in FIXED})
        out.append(rec)
    return out


def write_csv(study: Study, rows: dict[int, dict[str, Any]], path: Path) -> None:
    """results.csv: the records of ``table``; empty cells where a value was not reached."""
    buf = io.StringIO()
    names = ["id", *study.columns, *FIXED]
    w = csv.DictWriter(buf, fieldnames=names, lineterminator="\n")
    w.writeheader()
    for rec in table(study, rows):
        w.writerow({k: _cell(v) for k, v in rec.items()})
    _replacing(path, lambda tmp: write_text(tmp, buf.getvalue()))


def _cell(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    return repr(v) if isinstance(v, float) else str(v)


def write_parquet(study: Study, rows: dict[int, dict[str, Any]], path: Path) -> None:
    """results.parquet: the records of ``table``, typed columns (nulls where not reached)."""
    import pyarrow as pa
    import pyarrow.parquet as pq
    recs = table(study, rows)
    names = ["id", *study.columns, *FIXED]
    arrays = []
    for name in names:
        col = [r[name] for r in recs]
        arrays.append(pa.array(col, type=_arrow_type(col)))
    sink = pa.BufferOutputStream()
    pq.write_table(pa.Table.from_arrays(arrays, names=names), sink)
    _replacing(path, lambda tmp: write_bytes(tmp, sink.getvalue().to_pybytes()))


def _arrow_type(col: list[Any]) -> Any:
    import pyarrow as pa
    present = [v for v in col if v is not None]
    if present and all(isinstance(v, bool) for v in present):
        return pa.bool_()
    if present and all(isinstance(v, int) and not isinstance(v, bool) for v in present):
        return pa.int64()
    if present and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in present):
        return pa.float64()
    return pa.string() if present else pa.float64()


def best_text(study: Study, row: dict[str, Any]) -> str:
    """A best design as a complete parameter file: the base file with the candidate's values."""
    note = f"explore: study {study.name}, candidate {row['id']}"
    text = set_values(study.base_text, row["values"], note)
    clearance = row["min_clearance_mm"]
    head = (f"# explore: study {study.name} ({study.path.name}, seed {study.seed}), candidate {row['id']}; "
            f"feasible, smallest clearance {clearance:.3f} mm\n" if clearance is not None else
            f"# explore: study {study.name} ({study.path.name}, seed {study.seed}), candidate {row['id']}; feasible\n")
    lines = text.splitlines(keepends=True)
    at = next((i for i, line in enumerate(lines) if not line.startswith("#")), len(lines))
    return "".join(lines[:at] + [head] + lines[at:])


def write_best(study: Study, rows: dict[int, dict[str, Any]], folder: Path) -> list[dict[str, Any]]:
    """best/NNN.toml for each best design (NNN its candidate id), swapped in whole; returns them."""
    from geomgen.params import parse_params
    from geomgen.explore import keypaths
    chosen = best_rows(study, rows)
    tmp = folder.with_name(f".{folder.name}.tmp")
    if tmp.exists():
        shutil.rmtree(tmp)
    with writing(tmp):
        tmp.mkdir()
    width = max(3, len(str(study.budget)))
    for row in chosen:
        text = best_text(study, row)
        params = parse_params(text, f"best/{row['id']:0{width}d}.toml").model_dump(mode="json")
        if params != keypaths.with_values(study.base, row["values"]):
            raise RuntimeError(f"best design {row['id']} does not read back as its candidate")
        write_text(tmp / f"{row['id']:0{width}d}.toml", text)
    old = folder.with_name(f".{folder.name}.old")
    if folder.exists():
        os.replace(folder, old)
    os.replace(tmp, folder)
    if old.exists():
        shutil.rmtree(old)
    return chosen


def write_pareto(study: Study, rows: dict[int, dict[str, Any]], path: Path) -> None:
    """pareto.png: the first two objectives (or one against candidate id), feasible and
    infeasible candidates, the feasible front and the base design."""
    from geomgen.export.plots import plt, save_png
    fig, ax = plt.subplots(figsize=(7, 5))
    cands = [r for i, r in sorted(rows.items()) if i > 0]
    objs = study.objectives
    if len(objs) >= 2:
        def xy(r: dict[str, Any]) -> tuple[float, float] | None:
            v = r["objectives"]
            return None if v[0] is None or v[1] is None else (v[0], v[1])
        xlabel, ylabel = objs[0].key, objs[1].key
    else:
        def xy(r: dict[str, Any]) -> tuple[float, float] | None:
            v = r["objectives"][0] if objs else r["min_clearance_mm"]
            return None if v is None else (float(r["id"]), v)
        xlabel, ylabel = "candidate", objs[0].key if objs else "min_clearance_mm"
    for feasible, marker, color, label in ((False, "x", "0.6", "infeasible"), (True, "o", "tab:blue", "feasible")):
        pts = [p for r in cands if r["feasible"] == feasible for p in [xy(r)] if p is not None]
        if pts:
            ax.scatter([p[0] for p in pts], [p[1] for p in pts], s=18, marker=marker, color=color,
                       label=label)
    front = [p for r in front_rows(study, rows) for p in [xy(r)] if p is not None]
    if len(objs) >= 2 and front:
        ax.plot([p[0] for p in front], [p[1] for p in front], "o-", color="tab:red", lw=1.5, ms=10,
                mfc="none", label="feasible front")
    base = rows.get(0)
    if base is not None and xy(base) is not None and len(objs) >= 2:
        bx, by = xy(base)  # type: ignore[misc]
        ax.scatter([bx], [by], marker="*", s=160, color="tab:orange", zorder=5, label="base design")
    ax.set_xlabel(xlabel + (f" ({objs[0].sense})" if len(objs) >= 2 else ""))
    ax.set_ylabel(ylabel + (f" ({objs[1].sense})" if len(objs) >= 2 else f" ({objs[0].sense})" if objs else ""))
    ax.set_title(f"Study {study.name}: {sum(r['feasible'] for r in cands)} of {len(cands)} feasible")
    ax.grid(True, alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    save_png(fig, path, dpi=100)


def write_outputs(study: Study, rows: dict[int, dict[str, Any]], out_dir: Path) -> list[dict[str, Any]]:
    """Every output file of a study; returns the best designs written."""
    from geomgen.export.study_md import write_study_md
    write_csv(study, rows, out_dir / "results.csv")
    write_parquet(study, rows, out_dir / "results.parquet")
    chosen = write_best(study, rows, out_dir / "best")
    _replacing(out_dir / "pareto.png", lambda tmp: write_pareto(study, rows, tmp))
    _replacing(out_dir / "study.md", lambda tmp: write_study_md(study, rows, chosen, closest_rows(rows, 5), tmp))
    return chosen

