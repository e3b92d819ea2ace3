"""Dotted key paths into nested dicts and lists: ``metrics.spacings.2.hole_size_mm``.

A ``*`` segment stands for every item of a list or every value of a table.  Pure functions.
"""

from __future__ import annotations

import copy
from typing import Any


def leaves(data: Any, path: str) -> list[tuple[str, Any]]:
    """Every ``(concrete path, value)`` that ``path`` names in ``data``, in document order.

    Args:
        data: nested dicts and lists (a report or a parameter set).
        path: dotted key path; list items by index, ``*`` for all items.

    Raises:
        KeyError: some segment names nothing (the message is the path up to it).
    """
    found: list[tuple[str, Any]] = [("", data)]
    for seg in path.split("."):
        nxt: list[tuple[str, Any]] = []
        for where, node in found:
            for key, child in _children(node, seg, where):
                nxt.append((f"{where}.{key}" if where else str(key), child))
        if not nxt:
            raise KeyError(path)
        found = nxt
    return found


def _children(node: Any, seg: str, where: str) -> list[tuple[str, Any]]:
    if isinstance(node, dict):
        if seg == "*":
            return [(str(k), v) for k, v in node.items()]
        return [(seg, node[seg])] if seg in node else []
    if isinstance(node, list):
        if seg == "*":
            return [(str(i), v) for i, v in enumerate(node)]
        if seg.isdigit() and int(seg) < len(node):
            return [(seg, node[int(seg)])]
    return []


def get(data: Any, path: str) -> Any:
    """The one value at ``path`` (no ``*``).

    Raises:
        KeyError: the path names nothing.
        ValueError: the path has a ``*``.
    """
    if "*" in path.split("."):
        raise ValueError(f"{path}: '*' names several values")
    return leaves(data, path)[0][1]


def with_values(data: dict[str, Any], values: dict[str, Any]) -> dict[str, Any]:
    """A deep copy of ``data`` with each ``path: value`` of ``values`` set (tables made as needed).

    Raises:
        KeyError: a path runs through a value that is not a table.
    """
    out = copy.deepcopy(data)
    for path, value in values.items():
        node = out
        *head, last = path.split(".")
        for seg in head:
            node = node.setdefault(seg, {})
            if not isinstance(node, dict):
                raise KeyError(path)
        node[last] = value
    return out
