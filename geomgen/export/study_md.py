"""study.md: what a study searched, how many candidates worked, and the best beside the base."""

from __future__ import annotations

from collections import Counter
from pathlib import Path
from typing import Any

from geomgen.explore import keypaths
from geomgen.explore.study import Study
from geomgen.export.oserrors import write_text


def _v(x: Any) -> str:
    if x is None:
        return "–"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, float):
        return f"{x:.4g}" if abs(x) < 1e4 else f"{x:.0f}"
    return str(x)


def _short(error: str) -> str:
    """An error without the candidate's numbers: its key and message, no allowed range."""
    text = error.split(" (allowed:")[0].split(" (got ")[0]
    return text if len(text) <= 160 else text[:157] + "..."


def _row_cells(study: Study, row: dict[str, Any], label: str) -> list[str]:
    cells = [label]
    for v in study.variables:
        cells.append(_v(row["values"].get(v.key, keypaths.get(study.base, v.key))))
    for key in study.columns[len(study.variables):]:
        cells.append(_v(row["columns"].get(key)))
    cells += [_v(row["min_clearance_mm"]), _v(row["feasible"])]
    return cells


def _table(study: Study, rows: list[tuple[str, dict[str, Any]]]) -> list[str]:
    head = ["design", *[f"`{k}`" for k in study.columns], "min clearance (mm)", "feasible"]
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    out += ["| " + " | ".join(_row_cells(study, r, label)) + " |" for label, r in rows]
    return out


def _searched(study: Study) -> list[str]:
    lines = ["| key path | searched | base |", "|---|---|---|"]
    lines += [f"| `{v.key}` | {v.describe()} | {_v(keypaths.get(study.base, v.key))} |" for v in study.variables]
    lines += ["", "Constraints (report.json key paths; a design that collides is never feasible):", ""]
    lines += [f"- `{c.key}` {c.describe()}" + ("" if c.cheap else " (after the sweep)") for c in study.constraints]
    lines += ["", "Objectives:", ""]
    lines += [f"- {o.sense}imise `{o.key}`" for o in study.objectives] or ["- none: the largest clearance ranks first"]
    return lines


def write_study_md(study: Study, rows: dict[int, dict[str, Any]], best: list[dict[str, Any]],
                   closest: list[dict[str, Any]], path: Path) -> None:
    """Write study.md.

    Args:
        study: the study.
        rows: every row by id (0 the base design).
        best: the best designs written to best/.
        closest: the infeasible candidates that miss by least.
        path: the file.
    """
    cands = [r for i, r in sorted(rows.items()) if i > 0]
    stages = Counter(r["stage"] for r in cands)
    feasible = sum(r["feasible"] for r in cands)
    settled = stages["validation"] + stages["build"] + stages["constraints"]
    width = max(3, len(str(study.budget)))
    lines = [f"# Study {study.name}: {study.mechanism}", "",
             f"Base design `{study.base_path.name}`; sampler {study.sampler}, budget {study.budget} candidates, "
             f"seed {study.seed}" + (f", population {study.population}" if study.sampler == "nsga2" else "")
             + f"; at most {study.time_limit_s:g} s per candidate. Every candidate is judged as "
             "`geomgen check` judges it, with the certified interference sweep.", "",
             "## Searched", "", *_searched(study), "",
             "## Outcome", "",
             f"**Feasible: {feasible} of {len(cands)} candidates.**", "",
             f"- {settled} were settled before the sweep: {stages['validation']} refused by the parameter "
             f"checks, {stages['build']} could not be built, {stages['constraints']} failed a constraint "
             "known from the kinematics;",
             f"- {stages['sweep']} were swept; {stages['time limit']} ran out of time; "
             f"{stages['internal']} hit an internal error.", ""]
    base = rows.get(0)
    if best:
        lines += ["## Best designs", "",
                  "The feasible designs on the best Pareto fronts, beside the base design. Each is a complete "
                  "parameter file in `best/`, ready for `geomgen generate`.", ""]
        lines += _table(study, ([("base", base)] if base else []) +
                        [(f"[{r['id']}](best/{r['id']:0{width}d}.toml)", r) for r in best])
    else:
        lines += ["## How close it gets", "",
                  "No candidate is feasible. These miss their constraints by least (the sum of how far each "
                  "constraint is missed, in its own unit, plus 1 for a collision and its depth in mm).", ""]
        lines += _table(study, ([("base", base)] if base else []) + [(str(r["id"]), r) for r in closest])
        misses = Counter(_short(r["error"]) for r in cands if r["error"])
        if misses:
            lines += ["", "Most common errors:", ""]
            lines += [f"- {n} x {text}" for text, n in misses.most_common(3)]
    lines += ["", "## Figure", "", "![objectives of every candidate](pareto.png)", "",
              "## Files", "", "- `results.csv`, `results.parquet`: one row per candidate",
              "- `best/`: the best designs as parameter files", "- `study.sqlite`: the store the study "
              "resumes from (`--resume`)", ""]
    write_text(path, "\n".join(lines))
