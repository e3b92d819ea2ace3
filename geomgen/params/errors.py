"""Errors for bad input.  Every one names the file, the key path and what is allowed."""

from __future__ import annotations


class ParamError(Exception):
    """Invalid input: the CLI prints it on one line and exits with status 2.

    Args:
        message: what is wrong, in the user's terms.
        key: dotted key path in the parameter file (``gear_train.Z1``), if one applies.
        allowed: the allowed range or set, in words (``0 < value <= 100``).
        file: the parameter file; filled in by the loader when it is known.
    """

    def __init__(self, message: str, *, key: str | None = None,
                 allowed: str | None = None, file: str | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.key = key
        self.allowed = allowed
        self.file = file

    def with_file(self, file: str) -> "ParamError":
        """The same error, naming ``file`` if it names no file yet."""
        if self.file is None:
            self.file = file
        return self

    def __str__(self) -> str:
        where = [p for p in (self.file, f"key '{self.key}'" if self.key else None) if p]
        text = ": ".join(where + [self.message])
        if self.allowed:
            text += f" (allowed: {self.allowed})"
        return text


class GeometryError(ParamError):
    """Parameters that are each in range but do not make a working mechanism."""
