"""Read a TOML parameter file into a validated, typed parameter model."""

from __future__ import annotations

import difflib
import math
import tomllib
from pathlib import Path
from typing import Any, get_args, get_origin

import annotated_types as at
from pydantic import BaseModel, ValidationError

from geomgen.params.common import MechanismParams as Params
from geomgen.params.errors import ParamError


def schemas() -> dict[str, type[BaseModel]]:
    """The parameter schema of each registered mechanism, by its ``mechanism`` key."""
    from geomgen.mechanisms.registry import mechanisms     # the mechanisms import the params
    return {name: m.schema for name, m in mechanisms().items()}


def load_params(path: str | Path) -> Params:
    """Read and validate a parameter file.

    Args:
        path: the TOML file.

    Returns:
        The validated model of the file's mechanism.

    Raises:
        ParamError: the file cannot be read, is not TOML, or a key is missing,
            unknown, of the wrong type or out of range.  The message names the
            file, the key path and the allowed range.
    """
    name = str(path)
    try:
        text = Path(path).read_bytes().decode("utf-8")
    except OSError as exc:
        raise ParamError(f"cannot read the file: {exc.strerror or exc}", file=name) from None
    except UnicodeDecodeError:
        raise ParamError("the file is not UTF-8 text, so it is not TOML", file=name) from None
    return parse_params(text, name)


def parse_params(text: str, name: str = "<string>") -> Params:
    """Validate parameter-file text; ``name`` is used in error messages."""
    if not text.strip():
        raise ParamError("the file is empty; start from 'geomgen new seedmeter'", file=name)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ParamError(f"not valid TOML: {exc}", file=name) from None
    return validate_data(data, name)


def validate_data(data: dict[str, Any], name: str = "<data>") -> Params:
    """Validate a parameter file's tables already read (TOML's tables, or the same as JSON);
    ``name`` is used in error messages.

    Raises:
        ParamError: as ``load_params``.
    """
    if not isinstance(data, dict):
        raise ParamError("the parameters must be a table of tables", file=name)
    mech = data.get("mechanism")
    known = schemas()
    if not isinstance(mech, str) or mech not in known:
        got = "missing" if mech is None else f"got {mech!r}"
        raise ParamError(f"unknown mechanism ({got})", key="mechanism",
                         allowed=", ".join(f'"{k}"' for k in known), file=name)
    schema = known[mech]
    try:
        return schema.model_validate(data)  # type: ignore[return-value]
    except ValidationError as exc:
        raise _explain(exc, schema, data, name) from None


def _explain(exc: ValidationError, schema: type[BaseModel], data: dict[str, Any],
             name: str) -> ParamError:
    """Turn the first pydantic error into one ParamError."""
    errors = exc.errors()
    # A typo shows up as an unknown key and a missing one: name the typo first.
    err = next((e for e in errors if e["type"] == "extra_forbidden"), errors[0])
    return _explain_error(err, len(errors) - 1, schema, name)


def validation_errors(data: dict[str, Any], name: str = "<data>") -> list[ParamError]:
    """Every problem of a parameter set's tables, one ``ParamError`` per key (none when valid):
    what ``validate_data`` raises first, and the rest after it."""
    try:
        validate_data(data, name)
    except ParamError as first:
        mech = data.get("mechanism") if isinstance(data, dict) else None
        schema = schemas().get(mech) if isinstance(mech, str) else None
        if schema is None:
            return [first]
        try:
            schema.model_validate(data)
        except ValidationError as exc:
            errors = sorted(exc.errors(), key=lambda e: e["type"] != "extra_forbidden")
            return [_explain_error(e, 0, schema, name) for e in errors]
        return [first]
    return []


def _explain_error(err: Any, extra: int, schema: type[BaseModel], name: str) -> ParamError:
    """One pydantic error as a ParamError; ``extra`` more problems are said to follow it."""
    loc = [str(p) for p in err["loc"]]
    key = ".".join(loc)
    kind = err["type"]
    more = f"; {extra} more problem{'s' if extra > 1 else ''} after this one" if extra else ""
    if kind == "extra_forbidden":
        known = _field_names(schema, loc[:-1])
        close = difflib.get_close_matches(loc[-1], known, n=1, cutoff=0.5)
        hint = f"; did you mean '{'.'.join(loc[:-1] + close)}'?" if close else ""
        return ParamError(f"unknown key{hint}{more}", key=key,
                          allowed="keys " + ", ".join(known), file=name)
    if kind == "missing":
        return ParamError(f"missing key{more}", key=key, allowed=_allowed(schema, loc), file=name)
    value = err.get("input")
    shown = _show(value)
    msg = err["msg"]
    if msg.startswith("Value error, "):          # our own validators' messages
        msg = msg[len("Value error, "):]
    return ParamError(f"{msg[:1].lower()}{msg[1:]} (got {shown}){more}", key=key,
                      allowed=_allowed(schema, loc), file=name)


def _show(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    text = repr(value)
    return text if len(text) < 60 else text[:57] + "..."


def _field_info(schema: type[BaseModel], loc: list[str]):
    """The FieldInfo at ``loc`` inside ``schema``, or None."""
    model: Any = schema
    info = None
    for part in loc:
        if not (isinstance(model, type) and issubclass(model, BaseModel)):
            return info
        info = model.model_fields.get(part)
        if info is None:
            return None
        model = _model_of(info.annotation)
    return info


def _model_of(annotation: Any) -> Any:
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in get_args(annotation):
        found = _model_of(arg)
        if found is not None:
            return found
    return None


def _field_names(schema: type[BaseModel], loc: list[str]) -> list[str]:
    model: Any = schema
    for part in loc:
        info = model.model_fields.get(part) if model else None
        model = _model_of(info.annotation) if info else None
    return sorted(model.model_fields) if model else []


def _allowed(schema: type[BaseModel], loc: list[str]) -> str | None:
    """The allowed range of the field at ``loc``, in words, with its meaning and unit."""
    info = _field_info(schema, loc)
    if info is None:
        return None
    ann = info.annotation
    if get_origin(ann) is tuple:                    # [x, y, z]: each element's own bounds
        elements = get_args(ann)
        metadata = [m for extra in get_args(elements[0])[1:] for m in getattr(extra, "metadata", [extra])]
        bounds = _bounds(metadata)
        text = f"{len(elements)} numbers" + (", each " + " and ".join(bounds) if bounds else "")
        return text + (f"; {info.description}" if info.description else "")
    bounds = _bounds(info.metadata)
    kind = ann.__name__ if isinstance(ann, type) else str(ann).replace("typing.", "")
    if get_origin(ann) is not None and str(get_origin(ann)).endswith("Literal"):
        kind = "one of " + ", ".join(repr(a) for a in get_args(ann))
    text = kind + (" " + " and ".join(bounds) if bounds else "")
    if info.description:
        text += f"; {info.description}"
    return text


def _bounds(metadata: list[Any]) -> list[str]:
    """Range constraints in words: ``> 0``, ``<= 10000``."""
    bounds = []
    for meta in metadata:
        if isinstance(meta, at.Gt):
            bounds.append(f"> {meta.gt:g}")
        elif isinstance(meta, at.Ge):
            bounds.append(f">= {meta.ge:g}")
        elif isinstance(meta, at.Lt):
            bounds.append(f"< {meta.lt:g}")
        elif isinstance(meta, at.Le):
            bounds.append(f"<= {meta.le:g}")
    return bounds
