"""The design page's form, built from a mechanism's pydantic schema and a parameter file.  Pure.

Every leaf of the resolved parameters (the file's values with the schema's defaults) is one
field: its key path (``arm.L4``), its kind (``number``, ``integer``, ``text``, ``choice``,
``bool``, ``numbers`` for a list or tuple of numbers), its value, its unit, its allowed range
in the command line's own words (``allowed``, and ``range`` without the description), its
description, and the template's comment on its line.
"""

from __future__ import annotations

import re
import typing
from typing import Any, get_args, get_origin

from pydantic import BaseModel

from geomgen.explore.tomledit import line_comments
from geomgen.params import Params
from geomgen.params.loader import _allowed, _field_info, _model_of

Field = dict[str, Any]


def _kind(annotation: Any) -> tuple[str, list[Any]]:
    """The input kind of an annotation, and its choices for a ``choice``."""
    origin = get_origin(annotation)
    if origin is typing.Literal:
        return "choice", list(get_args(annotation))
    if origin in (list, tuple):
        return "numbers", []
    args = [a for a in get_args(annotation) if a is not type(None)]
    if origin is not None and len(args) == 1:               # X | None
        return _kind(args[0])
    if annotation is bool:
        return "bool", []
    if annotation is int:
        return "integer", []
    if annotation is float:
        return "number", []
    return "text", []


def unit_of(description: str | None) -> str:
    """The unit at the end of a field's description (``"push rod FG length, mm"`` -> ``mm``)."""
    if not description or "," not in description:
        return ""
    tail = description.rsplit(",", 1)[1].strip()
    return tail if _UNIT.match(tail) else ""


_UNIT = re.compile(r"^(-|[A-Za-z][A-Za-z/^0-9]{0,11})$")


def _field(schema: type[BaseModel], loc: list[str], value: Any, comments: dict[str, str]) -> Field:
    info = _field_info(schema, loc)
    kind, choices = _kind(info.annotation) if info is not None else ("text", [])
    key = ".".join(loc)
    description = (info.description if info else "") or ""
    allowed = (_allowed(schema, loc) if info is not None else None) or ""
    out: Field = {"key": key, "kind": kind, "value": value, "unit": unit_of(description), "allowed": allowed,
                  "range": allowed.removesuffix(f"; {description}"), "description": description,
                  "comment": comments.get(key, ""),
                  "optional": info is not None and not info.is_required() and info.default is None}
    if choices:
        out["choices"] = choices
    return out


def _leaves(schema: type[BaseModel], loc: list[str], data: dict[str, Any], comments: dict[str, str]) -> list[Field]:
    fields: list[Field] = []
    for name, value in data.items():
        here = [*loc, name]
        info = _field_info(schema, here)
        sub = _model_of(info.annotation) if info is not None else None
        if isinstance(value, dict) and (sub is not None or info is not None):
            if sub is None:                                   # a free table (materials): its entries
                fields += [_field(schema, here, v, comments) | {"key": ".".join([*here, k]), "kind": "text", "unit": "",
                                                                  "comment": comments.get(".".join([*here, k]), "")}
                           for k, v in value.items()]
            else:
                fields += _leaves(schema, here, value, comments)
        else:
            fields.append(_field(schema, here, value, comments))
    return fields


def form(params: Params, text: str) -> dict[str, Any]:
    """The page's form for ``params`` read from the file text ``text``.

    Returns:
        ``mechanism`` and ``groups``: one per table in the file's order (``table``, its
        ``comment`` and its ``fields``, each as the module says).  Tables left out of the file
        and empty (None) are not shown.
    """
    schema: type[BaseModel] = type(params)                  # type: ignore[assignment]
    comments = line_comments(text)
    data = params.model_dump(mode="json")
    groups = []
    for table, value in data.items():
        if not isinstance(value, dict):
            continue                                            # the mechanism's name
        info = _field_info(schema, [table])
        model = _model_of(info.annotation) if info is not None else None
        doc = ((model.__doc__ if model is not None else "") or "").strip().splitlines()
        groups.append({"table": table, "comment": comments.get(table) or (doc[0] if doc else ""),
                       "fields": _leaves(schema, [table], value, comments)})
    return {"mechanism": data["mechanism"], "groups": groups}
