"""The study file: what to vary, what must hold, what to optimise.  Read and checked here,
before anything is written; every error names the file, the key path and the allowed form.

```toml
base = "../pickup.toml"          # the parameter file candidates start from (relative to this file)
sampler = "sobol"                # grid | sobol | nsga2
budget = 256                     # candidates
seed = 0
time_limit = 300                 # seconds per candidate, at least 0.1 (optional)
resolution = 0.01                # ranges are sampled in multiples of this, mm or deg (optional)
population = 16                  # nsga2: candidates per generation (optional)
best = 10                        # how many best designs to write (optional)
[vary]                           # key paths into the parameter file
"linkage.l1" = [55.0, 100.0]     # a range [lo, hi]
"needles.rows" = { values = [8, 10, 12] }
[constraints]                    # key paths into report.json; '*' for every item
"interference.collides" = false
"metrics.min_transmission_angle_deg" = { min = 50.0 }
[objectives]
"metrics.dx_E_mm" = "min"
```
"""

from __future__ import annotations

import hashlib
import json
import math
import tomllib
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from geomgen.explore import keypaths
from geomgen.params import ParamError, load_params, schemas

SAMPLERS = ("grid", "sobol", "nsga2")
KEYS = ("base", "sampler", "budget", "seed", "time_limit", "resolution", "population", "best", "vary", "constraints",
        "objectives")
MAX_BUDGET = 100_000
INTERFERENCE_KEYS = {"interference.collides": bool, "interference.min_clearance_mm": float}
"""The report's interference keys a study may constrain or optimise (known only after the sweep)."""


@dataclass(frozen=True)
class Variable:
    """A varied parameter: a range ``[lo, hi]`` or a list of ``values``; ``integer`` fields are rounded."""

    key: str
    lo: float | None = None
    hi: float | None = None
    values: tuple[Any, ...] = ()
    integer: bool = False
    resolution: float = 0.01

    def snap(self, x: float) -> float:
        """``x`` rounded to a multiple of the resolution, inside the range."""
        assert self.lo is not None and self.hi is not None
        k = round(x / self.resolution)
        digits = max(0, -math.floor(math.log10(self.resolution)) + 1)
        return min(max(round(k * self.resolution, digits), self.lo), self.hi)

    def pick(self, u: float) -> Any:
        """The value at ``u`` in [0, 1): a point of the range or one of the values."""
        if self.values:
            return self.values[min(int(u * len(self.values)), len(self.values) - 1)]
        assert self.lo is not None and self.hi is not None
        if self.integer:                # each whole number an equal share of [0, 1)
            return int(min(math.floor(self.lo + u * (self.hi - self.lo + 1.0)), self.hi))
        return self.snap(self.lo + u * (self.hi - self.lo))

    def describe(self) -> str:
        """The range or choices in words."""
        if self.values:
            return "one of " + ", ".join(_fmt(v) for v in self.values)
        return f"{_fmt(self.lo)} to {_fmt(self.hi)}" + (" (whole numbers)" if self.integer else "")


@dataclass(frozen=True)
class Constraint:
    """``key`` must equal ``equals`` (true/false), or lie in [``lo``, ``hi``] (either may be None)."""

    key: str
    equals: bool | None = None
    lo: float | None = None
    hi: float | None = None

    @property
    def cheap(self) -> bool:
        """Known before the sweep: the kinematics and metrics settle it."""
        return not self.key.startswith("interference.")

    def describe(self) -> str:
        """The requirement in words."""
        if self.equals is not None:
            return f"= {str(self.equals).lower()}"
        parts = ([f">= {_fmt(self.lo)}"] if self.lo is not None else []) + \
                ([f"<= {_fmt(self.hi)}"] if self.hi is not None else [])
        return " and ".join(parts)


@dataclass(frozen=True)
class Objective:
    """``key`` to minimise (``sense = "min"``) or maximise."""

    key: str
    sense: str


@dataclass(frozen=True)
class Study:
    """A checked study: the base parameter set and the search around it."""

    path: Path
    name: str
    base_path: Path
    base_text: str
    base: dict[str, Any]                    # the resolved base parameters (defaults filled in)
    mechanism: str
    sampler: str
    budget: int
    seed: int
    variables: tuple[Variable, ...]
    constraints: tuple[Constraint, ...]
    objectives: tuple[Objective, ...]
    time_limit_s: float = 300.0
    population: int = 16
    best: int = 10
    digest: str = field(default="")

    @property
    def columns(self) -> list[str]:
        """The key-path columns of results.csv: varied keys, then constraint and objective keys."""
        keys = [v.key for v in self.variables]
        for k in [c.key for c in self.constraints] + [o.key for o in self.objectives]:
            if k not in keys:
                keys.append(k)
        return keys


def _fmt(v: Any) -> str:
    if isinstance(v, bool):
        return str(v).lower()
    if isinstance(v, float):
        return f"{v:g}"
    return repr(v) if isinstance(v, str) else str(v)


def load_study(path: str | Path, *, budget: int | None = None, seed: int | None = None) -> Study:
    """Read and check a study file.

    Args:
        path: the study TOML.
        budget, seed: override the file's ``budget`` and ``seed`` (the CLI's ``--budget``, ``--seed``).

    Raises:
        ParamError: the file, a key path or a form is wrong; the message names the file, the
            key and the allowed form.
    """
    name = str(path)
    try:
        data = tomllib.loads(Path(path).read_text(encoding="utf-8"))
    except OSError as exc:
        raise ParamError(f"cannot read the study file: {exc.strerror or exc}", file=name) from None
    except (UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise ParamError(f"not valid TOML: {exc}", file=name) from None
    try:
        return _study(Path(path), data, budget=budget, seed=seed)
    except ParamError as exc:
        raise exc.with_file(name) from None


def _study(path: Path, data: dict[str, Any], *, budget: int | None, seed: int | None) -> Study:
    unknown = sorted(set(data) - set(KEYS))
    if unknown:
        raise ParamError("unknown key", key=unknown[0], allowed="keys " + ", ".join(KEYS))
    base_path, base_text, params = _base(path, data.get("base"))
    base = params.model_dump(mode="json")
    sampler = data.get("sampler", "sobol")
    if sampler not in SAMPLERS:
        raise ParamError(f"unknown sampler {sampler!r}", key="sampler", allowed=", ".join(SAMPLERS))
    budget = _whole(data, "budget", 1, MAX_BUDGET) if budget is None else _checked(budget, "budget", 1, MAX_BUDGET)
    seed = _whole(data, "seed", 0, 2**32 - 1, default=0) if seed is None else _checked(seed, "seed", 0, 2**32 - 1)
    resolution = _number(data, "resolution", 1e-6, 1000.0, default=0.01)
    variables = tuple(_variable(params.mechanism, base, k, v, resolution) for k, v in _table(data, "vary").items())
    if not variables:
        raise ParamError("nothing to vary", key="vary", allowed="at least one key path into the parameter file")
    before = _pre_sweep_report(params)
    constraints = tuple(_constraint(before, k, v) for k, v in _table(data, "constraints").items())
    objectives = tuple(_objective(before, k, v) for k, v in _table(data, "objectives").items())
    if sampler == "nsga2" and not objectives:
        raise ParamError("nsga2 needs at least one objective", key="objectives",
                         allowed='key paths into report.json, each "min" or "max"')
    if sampler == "grid":
        from geomgen.explore.samplers import grid_levels
        try:
            grid_levels(variables, budget)
        except ValueError as exc:
            raise ParamError(str(exc), key="budget", allowed="a whole number at least that") from None
    time_limit = float(_number(data, "time_limit", 0.1, 86_400.0, default=300.0))
    population = _whole(data, "population", 2, 10_000, default=min(16, max(2, budget)))
    best = _whole(data, "best", 1, 1000, default=10)
    study = Study(path=path, name=path.stem, base_path=base_path, base_text=base_text, base=base,
                  mechanism=params.mechanism, sampler=sampler, budget=budget, seed=seed, variables=variables,
                  constraints=constraints, objectives=objectives, time_limit_s=time_limit,
                  population=population, best=best)
    return _with_digest(study)


def _with_digest(study: Study) -> Study:
    """The study with the digest of everything that decides its candidates and their rows."""
    text = json.dumps({"base": study.base, "sampler": study.sampler, "budget": study.budget, "seed": study.seed,
                       "vary": [vars(v) for v in study.variables],
                       "constraints": [vars(c) for c in study.constraints],
                       "objectives": [vars(o) for o in study.objectives],
                       "time_limit": study.time_limit_s, "population": study.population},
                      sort_keys=True, default=list)
    return replace(study, digest=hashlib.sha256(text.encode()).hexdigest())


def _base(path: Path, value: Any) -> tuple[Path, str, Any]:
    if not isinstance(value, str) or not value:
        raise ParamError("missing base parameter file" if value is None else f"not a file name (got {value!r})",
                         key="base", allowed="a parameter file path, relative to the study file")
    base_path = (path.parent / value)
    if not base_path.is_file():
        raise ParamError(f"the base parameter file {base_path} does not exist", key="base",
                         allowed="a parameter file path, relative to the study file")
    params = load_params(base_path)         # its own errors name the base file
    return base_path, base_path.read_text(encoding="utf-8"), params


def _table(data: dict[str, Any], key: str) -> dict[str, Any]:
    value = data.get(key, {})
    if not isinstance(value, dict):
        raise ParamError("not a table", key=key, allowed='a table of "key.path" = ... entries')
    return value


def _checked(value: Any, key: str, lo: int, hi: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
        raise ParamError(f"out of range (got {value!r})", key=key, allowed=f"a whole number {lo} to {hi}")
    return value


def _whole(data: dict[str, Any], key: str, lo: int, hi: int, default: int | None = None) -> int:
    if key not in data:
        if default is None:
            raise ParamError("missing key", key=key, allowed=f"a whole number {lo} to {hi}")
        return default
    return _checked(data[key], key, lo, hi)


def _number(data: dict[str, Any], key: str, lo: float, hi: float, default: float) -> float:
    value = data.get(key, default)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not lo <= value <= hi:
        raise ParamError(f"out of range (got {value!r})", key=key, allowed=f"a number {lo:g} to {hi:g}")
    return float(value)


def _field_error(mechanism: str, base: dict[str, Any], key: str, value: Any) -> str | None:
    """Why the parameter schema refuses ``value`` at ``key`` (with the allowed range), or None."""
    from geomgen.params.loader import _allowed
    schema = schemas()[mechanism]
    try:
        schema.model_validate(keypaths.with_values(base, {key: value}))
    except ValidationError as exc:
        for err in exc.errors():
            if ".".join(str(p) for p in err["loc"]) == key:
                return f"{err['msg']} (allowed: {_allowed(schema, key.split('.'))})"
    except KeyError:
        return "not a parameter"
    return None


def _variable(mechanism: str, base: dict[str, Any], key: str, spec: Any, resolution: float) -> Variable:
    where = f"vary.{key}"
    form = 'a range [lo, hi] with lo < hi, or { values = [...] }'
    try:
        current = keypaths.get(base, key)
    except (KeyError, ValueError):
        raise ParamError(f"unknown key path {key!r} in the {mechanism} parameters", key=where,
                         allowed="a key path into the base parameter file, such as "
                                 + next(iter(_scalar_paths(base)), "")) from None
    if isinstance(current, (dict, list)) or isinstance(current, bool) and not isinstance(spec, dict):
        raise ParamError(f"{key} is not a number", key=where, allowed="a key path to a single number or choice")
    integer = isinstance(current, int) and not isinstance(current, bool)
    if isinstance(spec, dict):
        values = spec.get("values")
        if set(spec) != {"values"} or not isinstance(values, list) or not values:
            raise ParamError("not a list of values", key=where, allowed=form)
        if len({json.dumps(v) for v in values}) != len(values):
            raise ParamError("repeated values", key=where, allowed="distinct values")
        for v in values:
            why = _field_error(mechanism, base, key, v)
            if why:
                raise ParamError(f"value {_fmt(v)} is outside the parameter's range: {why}", key=where)
        return Variable(key, values=tuple(values), integer=integer)
    if not (isinstance(spec, list) and len(spec) == 2 and all(
            isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in spec)):
        raise ParamError(f"not a range (got {spec!r})", key=where, allowed=form)
    lo, hi = float(spec[0]), float(spec[1])
    if not lo < hi:
        raise ParamError(f"{'empty' if lo == hi else 'reversed'} range [{lo:g}, {hi:g}]", key=where, allowed=form)
    if isinstance(current, str):
        raise ParamError(f"{key} is a choice, not a number", key=where, allowed="{ values = [...] }")
    for end in (lo, hi):
        why = _field_error(mechanism, base, key, int(round(end)) if integer else end)
        if why:
            raise ParamError(f"range [{lo:g}, {hi:g}] is outside the parameter's range: {why}", key=where)
    return Variable(key, lo=lo, hi=hi, integer=integer, resolution=resolution)


def _scalar_paths(data: Any, prefix: str = "") -> list[str]:
    if isinstance(data, dict):
        return [p for k, v in data.items() for p in _scalar_paths(v, f"{prefix}{k}.")]
    return [prefix[:-1]] if isinstance(data, (int, float)) and not isinstance(data, bool) else []


def _pre_sweep_report(params: Any) -> dict[str, Any]:
    """The base design's report data known before the sweep (key paths are checked against it)."""
    from geomgen.explore.evaluate import report_before_sweep
    from geomgen.pipeline import build
    try:
        assembly = build(params)
    except ParamError as exc:
        raise ParamError(f"the base design cannot be built: {exc}", key="base") from None
    return report_before_sweep(assembly, params)


def _report_leaves(before: dict[str, Any], key: str, where: str, form: str) -> list[Any]:
    if key in INTERFERENCE_KEYS:
        return [INTERFERENCE_KEYS[key]]
    try:
        found = keypaths.leaves(before, key)
    except KeyError:
        raise ParamError(f"unknown key path {key!r} in report.json", key=where,
                         allowed=f"{form}; a key path into report.json, such as "
                                 + ", ".join(list(INTERFERENCE_KEYS) + ["metrics.<name>", "parameters.<key>"])
                         ) from None
    return [type(v) for _, v in found]


def _constraint(before: dict[str, Any], key: str, spec: Any) -> Constraint:
    where = f"constraints.{key}"
    form = "true, false, or { min = x, max = y } (either or both)"
    kinds = _report_leaves(before, key, where, form)
    if isinstance(spec, bool):
        if any(k is not bool for k in kinds):
            raise ParamError(f"{key} is not true/false", key=where, allowed="{ min = x, max = y }")
        return Constraint(key, equals=spec)
    if not isinstance(spec, dict) or not spec or set(spec) - {"min", "max"} or not all(
            isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in spec.values()):
        raise ParamError(f"not a constraint (got {spec!r})", key=where, allowed=form)
    if any(k not in (int, float) for k in kinds):
        raise ParamError(f"{key} is not a number", key=where, allowed="true or false")
    lo, hi = spec.get("min"), spec.get("max")
    if lo is not None and hi is not None and lo > hi:
        raise ParamError(f"min {lo:g} is above max {hi:g}", key=where, allowed="min <= max")
    return Constraint(key, lo=None if lo is None else float(lo), hi=None if hi is None else float(hi))


def _objective(before: dict[str, Any], key: str, spec: Any) -> Objective:
    where = f"objectives.{key}"
    form = '"min" or "max"'
    if "*" in key.split("."):
        raise ParamError("an objective names one value, not '*'", key=where, allowed="a key path without '*'")
    kinds = _report_leaves(before, key, where, form)
    if spec not in ("min", "max"):
        raise ParamError(f"not a direction (got {spec!r})", key=where, allowed=form)
    if any(k not in (int, float) for k in kinds):
        raise ParamError(f"{key} is not a number", key=where, allowed="a key path to a number")
    return Objective(key, spec)
