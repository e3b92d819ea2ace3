"""geomgen's public Python API: what the command line and ``geomgen serve`` both call.

    >>> from geomgen import api
    >>> params = api.load("templates/planter.toml")
    >>> result = api.evaluate(params)             # no sweep: metrics, derived, paths, warnings
    >>> report = api.check("templates/planter.toml", "out/planter")     # report.json's content

``evaluate`` is fast (a few tenths of a second) and writes nothing; ``check`` and ``generate``
are ``geomgen check`` and ``geomgen generate``.  Every function raises ``ParamError`` for bad
input, naming the file, the key and the allowed range.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable

import numpy as np

from geomgen.params import ParamError, Params, load_params, validate_data
from geomgen.params.loader import validation_errors

if TYPE_CHECKING:
    from geomgen.timings import Timings

__all__ = ["ParamError", "Params", "check", "evaluate", "evaluate_json", "generate", "load", "model_glb", "parse",
           "problems"]

PATH_DECIMALS = 3
"""Decimals (mm) of the path and outline points ``evaluate`` returns."""


def load(path: str | Path) -> Params:
    """The validated parameters of a TOML file.

    Raises:
        ParamError: the file cannot be read or a value is refused.
    """
    return load_params(path)


def parse(data: dict[str, Any], *, name: str = "<parameters>") -> Params:
    """The validated parameters of a parameter file's tables as data (TOML's tables as JSON).

    Raises:
        ParamError: the first refused value, with ``name`` as the file.
    """
    return validate_data(data, name)


def problems(data: Any, *, name: str = "<parameters>") -> list[ParamError]:
    """Every refused value of ``data``, one error per key; empty when ``parse`` accepts it."""
    if not isinstance(data, dict):
        return [ParamError("the parameters must be a table of tables", file=name)]
    return validation_errors(data, name)


def _points(xy: np.ndarray) -> list[list[float]]:
    return np.round(np.asarray(xy, dtype=float), PATH_DECIMALS).tolist()


def evaluate(params: Params) -> dict[str, Any]:
    """The mechanism's figures without the interference sweep, writing nothing.

    Returns:
        ``metrics`` and ``derived`` as report.json gives them, except the figures that need the
        sweep: their key paths are in ``pending`` and their values are placeholders (None, or a
        note saying so); ``paths`` and ``outlines``
        (``name -> [[x, y], ...]``, mm, machine frame: what the design page draws, see
        ``geomgen.mechanisms.traces``); ``warnings`` and ``failures`` known before the sweep;
        ``mechanism`` and ``cycle_deg``.

    Raises:
        ParamError: the parameters do not make a working mechanism (``GeometryError``).
    """
    from geomgen.mechanisms import registry
    from geomgen.pipeline import build
    assembly = build(params)
    mech = registry.get(assembly.mechanism)
    # what report.json holds of them (export.report.report_data), without its provenance and parts
    metrics, pending = mech.unswept(assembly.metrics) if mech.unswept else (assembly.metrics, [])
    traces = mech.traces(assembly, params) if mech.traces else {"paths": {}, "outlines": {}}
    return {
        "mechanism": assembly.mechanism, "cycle_deg": float(assembly.cycle_deg),
        "metrics": metrics, "derived": assembly.derived, "pending": pending,
        "paths": {k: _points(v) for k, v in traces["paths"].items()},
        "outlines": {k: _points(v) for k, v in traces["outlines"].items()},
        "warnings": list(assembly.warnings), "failures": list(assembly.failures),
    }


def evaluate_json(params: Params) -> str:
    """``evaluate``'s result as JSON text (as report.json writes its values: no NaN)."""
    return json.dumps(evaluate(params), allow_nan=False, separators=(",", ":"))


def model_glb(params: Params, *, frames: int = 181) -> bytes:
    """The assembly as report.html shows it: a GLB animated over one cycle in ``frames`` steps
    (no sweep, so no part is coloured as colliding).

    Raises:
        ParamError: the parameters do not make a working mechanism.
    """
    from geomgen.export.gltf import glb_bytes
    from geomgen.mechanisms.assembly import part_windows
    from geomgen.pipeline import build
    assembly = build(params)
    return glb_bytes(assembly, phases_deg=np.linspace(0.0, assembly.cycle_deg, frames),
                     period_s=float(assembly.metrics.get("cycle_period_s", 1.0)), windows=part_windows(assembly))


def check(path: str | Path, out_dir: str | Path | None = None, *, progress: Callable[[str], None] | None = None,
          workers: int | None = None, force: bool = False, step_deg: float | None = None,
          timings: Timings | None = None) -> dict[str, Any]:
    """``geomgen check``: the certified sweep and every check, writing report.json, report.md and
    report.html into ``out_dir`` (default ``out/<file stem>``).  ``step_deg`` is the sweep's
    sampling step (default the file's ``output.sweep_step``); ``timings`` collects each
    stage's wall time; ``force`` writes into a folder geomgen did not write.

    Returns:
        report.json's content.

    Raises:
        ParamError: bad input, nothing written.  WriteError: the folder cannot be written.
    """
    from geomgen.pipeline import run
    kwargs: dict[str, Any] = {"progress": progress} if progress is not None else {}
    result = run(Path(path), None if out_dir is None else Path(out_dir), report_only=True, workers=workers,
                 force=force, step_deg=step_deg, timings=timings, **kwargs)
    return result.report


def generate(path: str | Path, out_dir: str | Path | None = None, *, formats: tuple[str, ...] | None = None,
             progress: Callable[[str], None] | None = None, workers: int | None = None,
             force: bool = False, step_deg: float | None = None, timings: Timings | None = None) -> dict[str, Any]:
    """``geomgen generate``: every file (``formats`` of stl, dxf, usd, step; default all) and the
    report, into ``out_dir``; the other options as for ``check``.

    Returns:
        report.json's content.

    Raises:
        ParamError: bad input, nothing written.  WriteError: the folder cannot be written.
    """
    from geomgen.pipeline import FORMATS, run
    kwargs: dict[str, Any] = {"progress": progress} if progress is not None else {}
    result = run(Path(path), None if out_dir is None else Path(out_dir), formats=formats or FORMATS,
                 workers=workers, force=force, step_deg=step_deg, timings=timings, **kwargs)
    return result.report
