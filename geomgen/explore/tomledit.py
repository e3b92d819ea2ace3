"""Set values in a parameter file's TOML text, keeping its layout and comments.  Pure."""

from __future__ import annotations

import json
import re
from typing import Any

_HEADER = re.compile(r"^\s*\[([A-Za-z0-9_.\-]+)\]\s*(#.*)?$")
_KEY = re.compile(r"^(\s*)([A-Za-z0-9_\-]+)(\s*=\s*)(.*)$")


def toml_value(value: Any) -> str:
    """A scalar as TOML: ``true``, ``12``, ``75.1``, ``"cycloidal"``.

    Raises:
        ValueError: not a bool, int, finite float or string.
    """
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if value != value or value in (float("inf"), float("-inf")):
            raise ValueError(f"{value} is not a finite number")
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    raise ValueError(f"cannot write {value!r} as a TOML scalar")


def _split_comment(rest: str) -> tuple[str, str]:
    """A scalar value's text and its trailing comment (strings may hold '#')."""
    in_str = False
    for i, ch in enumerate(rest):
        if ch == '"':
            in_str = not in_str
        elif ch == "#" and not in_str:
            return rest[:i], rest[i:]
    return rest, ""


def set_values(text: str, values: dict[str, Any], note: str) -> str:
    """``text`` with each ``table.key: value`` set; a changed line's comment becomes ``note``
    followed by the value it replaced.  Missing keys are added at the end of their table,
    missing tables at the end of the file.

    Raises:
        ValueError: a value cannot be written as TOML.
    """
    lines = text.splitlines()
    for path, value in values.items():
        table, _, key = path.rpartition(".")
        lines = _set(lines, table, key, toml_value(value), note)
    return "\n".join(lines) + "\n"


def _set(lines: list[str], table: str, key: str, value: str, note: str) -> list[str]:
    current, last_in_table = "", -1
    for i, line in enumerate(lines):
        header = _HEADER.match(line)
        if header:
            current = header.group(1)
            if current == table:
                last_in_table = i
            continue
        if current != table:
            continue
        m = _KEY.match(line)
        if m and not line.lstrip().startswith("#"):
            last_in_table = i
            if m.group(2) == key:
                old, comment = _split_comment(m.group(4))
                head = f"{m.group(1)}{key}{m.group(3)}{value}"
                pad = max(len(m.group(1) + key + m.group(3) + old) - len(head), 1) if comment else 2
                return lines[:i] + [f"{head}{' ' * pad}# {note} (was {old.strip()})"] + lines[i + 1:]
    entry = f"{key} = {value}  # {note}"
    if last_in_table >= 0:
        return lines[:last_in_table + 1] + [entry] + lines[last_in_table + 1:]
    return lines + ["", f"[{table}]", entry]
