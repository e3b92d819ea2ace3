"""The parameter file ``geomgen serve`` serves, and the files it saves beside it.

A parameter set from the page is written as the served file's text with each changed value set
in its line (``explore/tomledit``), so the template's comments and layout stay; the text is read
back and must give the same parameters, or it is not written.  Saves go only into the served
file's folder, under a plain ``NAME.toml``, and never replace the served file unless asked.
"""

from __future__ import annotations

import os
import re
import tempfile
from pathlib import Path
from typing import Any

from geomgen.explore.tomledit import set_values
from geomgen.params import ParamError, Params, load_params, parse_params, validate_data
from geomgen.params.loader import validation_errors
from geomgen.serve.form import form

NOTE = "set in geomgen serve"
_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.\-]{0,99}\.toml$")


class SaveError(Exception):
    """A save refused: its HTTP status, the message and the body key at fault."""

    def __init__(self, status: int, message: str, key: str = "name") -> None:
        super().__init__(message)
        self.status, self.key = status, key


def _flat(data: Any, prefix: str = "") -> dict[str, Any]:
    """Each leaf of nested tables by key path; lists are leaves."""
    if not isinstance(data, dict):
        return {prefix: data}
    out: dict[str, Any] = {}
    for k, v in data.items():
        out.update(_flat(v, f"{prefix}.{k}" if prefix else str(k)))
    return out


class Served:
    """The served file: its path, text, parameters and folder."""

    def __init__(self, path: Path) -> None:
        self.path = path.resolve()
        self.folder = self.path.parent
        self.params: Params = load_params(self.path)       # ParamError: the CLI refuses to serve it
        self.text = self.path.read_text(encoding="utf-8")

    def form(self) -> dict[str, Any]:
        """The page's form (``serve.form``) with the file's name and folder."""
        return form(self.params, self.text) | {"file": self.path.name}

    def problems(self, data: dict[str, Any]) -> list[ParamError]:
        """Every refused value of ``data``, named as the served file."""
        return validation_errors(data, self.path.name)

    def changes(self, data: dict[str, Any]) -> dict[str, Any]:
        """The values of ``data`` that differ from the served file's (defaults filled in), by key path."""
        base = _flat(self.params.model_dump(mode="json"))
        return {k: v for k, v in _flat(data).items() if v is not None and base.get(k) != v}

    def text_with(self, data: dict[str, Any], changed: dict[str, Any] | None = None) -> str:
        """The served file's text with every value ``data`` changes (``changed``, when already
        known from ``changes``) set in place.

        Raises:
            SaveError: the values cannot be written so that the text reads back as ``data``.
        """
        changed = self.changes(data) if changed is None else changed
        try:
            text = set_values(self.text, changed, NOTE, keep_comments=True) if changed else self.text
            again = parse_params(text, self.path.name).model_dump(mode="json")
        except (ValueError, ParamError) as exc:
            raise SaveError(422, f"the parameters cannot be written as TOML: {exc}", "params") from None
        if _flat(again) != _flat(validate_data(data, self.path.name).model_dump(mode="json")):
            raise SaveError(422, "the parameters cannot be written into the file's layout (a table or key "
                                 "it cannot hold)", "params")
        return text

    def save(self, name: Any, data: dict[str, Any], *, overwrite: bool) -> dict[str, Any]:
        """Write ``data`` as ``name`` in the served folder.

        Returns:
            ``{"path": name, "changed": [key paths set]}``.

        Raises:
            SaveError: the name is not a plain ``NAME.toml`` (400), it is the served file without
                ``overwrite`` or a link (409), or the folder cannot be written (507 or 403).
        """
        if not isinstance(name, str) or not _NAME.match(name) or ".." in name:
            raise SaveError(400, "the name must be a plain file name ending in .toml (letters, digits, _ - .; "
                                 "no folder, no '..')")
        target = self.folder / name
        if target.is_symlink() or (target.exists() and not target.is_file()):
            raise SaveError(409, f"{name} is a link or a folder; choose another name")
        if target.resolve() == self.path and not overwrite:
            raise SaveError(409, f"{name} is the served file; send \"overwrite\": true to replace it")
        changes = self.changes(data)
        text = self.text_with(data, changes)
        fd, tmp = tempfile.mkstemp(prefix=".geomgen-save-", suffix=".toml", dir=self.folder)
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as f:
                f.write(text)
            os.replace(tmp, target)
        except OSError as exc:
            Path(tmp).unlink(missing_ok=True)
            raise SaveError(507 if exc.errno == 28 else 403, f"cannot write {name}: {exc.strerror}") from None
        if target.resolve() == self.path:
            self.text, self.params = text, parse_params(text, self.path.name)
        return {"path": name, "changed": sorted(changes)}

