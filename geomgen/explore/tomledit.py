"""Set values in a parameter file's TOML text, keeping its layout and comments.  Pure."""

from __future__ import annotations

import json
import re
from typing import Any

_HEADER = re.compile(r"^\s*\[([A-Za-z0-9_.\-]+)\]\s*(#.*)?$")
_KEY = re.compile(r"^(\s*)([A-Za-z0-9_\-]+)(\s*=\s*)(.*)$")


def toml_value(value: Any) -> str:
    """A value as TOML: ``true``, ``12``, ``75.1``, ``"cycloidal"``, ``[280.0, 310.0]``,
    ``{plate = "S235"}``.

    Raises:
        ValueError: not a bool, int, finite float, string, or a list or table of them.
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
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        bare = re.compile(r"^[A-Za-z0-9_\-]+$")
        return "{" + ", ".join(f"{k if bare.match(str(k)) else json.dumps(str(k))} = {toml_value(v)}"
                               for k, v in value.items()) + "}"
    raise ValueError(f"cannot write {value!r} as a TOML value")


def _split_comment(rest: str) -> tuple[str, str]:
    """A scalar value's text and its trailing comment (strings may hold '#')."""
    in_str = False
    for i, ch in enumerate(rest):
        if ch == '"':
            in_str = not in_str
        elif ch == "#" and not in_str:
            return rest[:i], rest[i:]
    return rest, ""


def set_values(text: str, values: dict[str, Any], note: str, *, keep_comments: bool = False) -> str:
    """``text`` with each ``table.key: value`` set; a changed line's comment becomes ``note``
    followed by the value it replaced, or with ``keep_comments`` stays and gets ``[note; was
    the value it replaced]`` after it.  Missing keys are added at the end of their table,
    missing tables at the end of the file.

    Raises:
        ValueError: a value cannot be written as TOML.
    """
    lines = text.splitlines()
    for path, value in values.items():
        table, _, key = path.rpartition(".")
        lines = _set(lines, table, key, toml_value(value), note, keep_comments)
    return "\n".join(lines) + "\n"


def line_comments(text: str) -> dict[str, str]:
    """The comment at the end of each ``key = value`` line, by key path (``arm.L4``), and each
    table's header comment by the table's name; the text after ``#``, stripped."""
    out: dict[str, str] = {}
    current = ""
    for line in text.splitlines():
        header = _HEADER.match(line)
        if header:
            current = header.group(1)
            if header.group(2):
                out[current] = header.group(2)[1:].strip()
            continue
        m = _KEY.match(line)
        if m and not line.lstrip().startswith("#"):
            comment = _split_comment(m.group(4))[1]
            if comment:
                out[f"{current}.{m.group(2)}" if current else m.group(2)] = comment[1:].strip()
    return out


def _set(lines: list[str], table: str, key: str, value: str, note: str, keep: bool) -> list[str]:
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
                if keep and comment:
                    text = f"{comment.rstrip()} [{note}; was {old.strip()}]"
                else:
                    text = f"# {note} (was {old.strip()})"
                return lines[:i] + [f"{head}{' ' * pad}{text}"] + lines[i + 1:]
    entry = f"{key} = {value}  # {note}"
    if last_in_table >= 0:
        return lines[:last_in_table + 1] + [entry] + lines[last_in_table + 1:]
    return lines + ["", f"[{table}]", entry]
