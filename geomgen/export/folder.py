"""Atomic output folders: everything is written into a temporary sibling, then renamed into place."""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

from geomgen.params.errors import ParamError

MARKER = ".geomgen"
"""A file geomgen leaves in every folder it writes, so it knows the folder is its own."""


def check_target(target: Path) -> None:
    """Refuse an output folder geomgen may not replace.

    Raises:
        ParamError: ``target`` is a file, or a non-empty folder without geomgen's marker.
    """
    if target.exists() and not target.is_dir():
        raise ParamError(f"output path {target} is a file, not a folder", key="--out")
    if target.is_dir() and any(target.iterdir()) and not (target / MARKER).exists():
        raise ParamError(f"output folder {target} is not empty and was not written by geomgen; "
                         "choose another --out", key="--out")


def begin(target: Path) -> Path:
    """Create and return a temporary folder beside ``target`` to write into."""
    check_target(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    return Path(tempfile.mkdtemp(prefix=f".{target.name}.tmp-", dir=target.parent))


def commit(tmp: Path, target: Path) -> None:
    """Move the finished ``tmp`` folder to ``target``, replacing geomgen's previous output."""
    (tmp / MARKER).write_text("written by geomgen; this folder is replaced on the next run\n",
                              encoding="utf-8")
    os.chmod(tmp, 0o755)
    old = None
    if target.exists():
        check_target(target)
        old = target.parent / f".{target.name}.old-{os.getpid()}"
        target.rename(old)
    tmp.rename(target)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def abort(tmp: Path) -> None:
    """Remove an unfinished temporary folder."""
    shutil.rmtree(tmp, ignore_errors=True)
