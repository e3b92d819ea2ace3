"""The whole job: parameters -> mechanism -> parts -> files in an output folder."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from geomgen.export import folder
from geomgen.export.dxf import KerfError, write_dxf
from geomgen.export.plots import plot_gear_mesh
from geomgen.export.report import report_data, sha256_file, write_report_json, write_report_md
from geomgen.export.stl import write_stl
from geomgen.export.usd import write_usd
from geomgen.mechanisms import seedmeter
from geomgen.mechanisms.assembly import Assembly
from geomgen.params import ParamError, Params, load_params
from geomgen.params.seedmeter import SeedMeterParams

FORMATS = ("stl", "dxf", "usd")

Progress = Callable[[str], None]


def _quiet(_: str) -> None:
    pass


def build(params: Params) -> Assembly:
    """Build the mechanism of a validated parameter set.

    Raises:
        ParamError: the mechanism cannot be generated (yet), or its geometry does not work.
    """
    if isinstance(params, SeedMeterParams):
        return seedmeter.build(params)
    raise ParamError(f"the {params.mechanism} parameters are valid, but generating a "
                     f"{params.mechanism} is not available in this version; the seed meter is",
                     key="mechanism", allowed='"seedmeter"')


def safe_name(part: str) -> str:
    """File stem of a part: ``arm1/back_duckbill`` -> ``arm1__back_duckbill``.

    Raises:
        ValueError: the name is empty or could leave the output folder.
    """
    if not part or part.startswith("/") or any(s in ("", ".", "..") for s in part.split("/")):
        raise ValueError(f"part name {part!r} is not a safe file name")
    stem = part.replace("/", "__")
    if not all(ch.isalnum() or ch in "_-." for ch in stem):
        raise ValueError(f"part name {part!r} is not a safe file name")
    return stem


@dataclass(frozen=True)
class Result:
    """What a run wrote: the output folder and the report data."""

    out_dir: Path
    report: dict


def run(params_path: Path, out_dir: Path | None = None, *, formats: tuple[str, ...] = FORMATS,
        report_only: bool = False, progress: Progress = _quiet) -> Result:
    """Generate every output of a parameter file into ``out_dir``.

    Args:
        params_path: the TOML parameter file.
        out_dir: the output folder; default ``out/<file stem>``.
        formats: which of ``stl``, ``dxf``, ``usd`` to write.
        report_only: write only report.json and report.md (``geomgen check``).
        progress: called with a stage name as the run goes.

    Raises:
        ParamError: invalid input; nothing is written.
    """
    progress("reading parameters")
    params = load_params(params_path)
    name = str(params_path)
    try:
        assembly = build(params)
    except ParamError as exc:
        raise exc.with_file(name) from None
    target = Path(out_dir) if out_dir is not None else Path("out") / Path(params_path).stem
    try:
        tmp = folder.begin(target)
    except ParamError as exc:
        raise exc.with_file(name) from None
    try:
        report = _write_all(assembly, params, tmp, formats=() if report_only else formats,
                           source=Path(params_path).name, progress=progress)
        folder.commit(tmp, target)
    except ParamError as exc:
        folder.abort(tmp)
        raise exc.with_file(name) from None
    except BaseException:
        folder.abort(tmp)
        raise
    return Result(target, report)


def _write_all(assembly: Assembly, params: Params, tmp: Path, *, formats: tuple[str, ...],
               source: str, progress: Progress) -> dict:
    tol = params.output.tolerance
    files: list[dict[str, str]] = []

    def record(rel: str, kind: str, part: str) -> None:
        files.append({"path": rel, "kind": kind, "part": part, "sha256": sha256_file(tmp / rel)})

    if "stl" in formats:
        (tmp / "stl").mkdir()
        for i, part in enumerate(assembly.parts, start=1):
            progress(f"STL {i}/{len(assembly.parts)} {part.name}")
            rel = f"stl/{safe_name(part.name)}.stl"
            write_stl(part, tmp / rel)
            record(rel, "stl", part.name)
    if "dxf" in formats:
        (tmp / "dxf").mkdir()
        for part in assembly.parts:
            if part.profile is None:
                continue
            progress(f"DXF {part.name}")
            rel = f"dxf/{safe_name(part.name)}.dxf"
            try:
                write_dxf(part.profile, tmp / rel, kerf=params.output.kerf, tol=tol)
            except KerfError as exc:
                raise ParamError(str(exc), key="output.kerf") from None
            record(rel, "dxf", part.name)
    if "usd" in formats:
        progress("USD stage")
        rel = f"{assembly.mechanism}.usda"
        write_usd(assembly, tmp / rel)
        record(rel, "usd", "")
    images = []
    if assembly.mechanism == "seedmeter":
        progress("plots")
        plot_gear_mesh(assembly, "sun_gear", "planet_gear_2", tmp / "mesh.png", tol=tol)
        record("mesh.png", "plot", "")
        images.append(("Sun gear meshing planet 2", "mesh.png"))
    progress("report")
    data = report_data(assembly, params.model_dump(mode="json"), source, files)
    write_report_md(data, tmp / "report.md", images=images)
    record("report.md", "report", "")
    data["files"] = files
    write_report_json(data, tmp / "report.json")
    return data
