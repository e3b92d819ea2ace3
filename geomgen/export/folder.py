"""Atomic output folders.

Everything is written into a temporary sibling folder, then swapped into place in one
step (``renameat2(RENAME_EXCHANGE)`` where the file system has it), so a run that is
killed leaves the previous output as it was.  geomgen's marker file lists what it
wrote; anything else found in the folder is the user's and is carried over, never
deleted or overwritten.
"""

from __future__ import annotations

import ctypes
import json
import os
import shutil
import tempfile
from pathlib import Path

from geomgen.export.oserrors import write_text
from geomgen.params.errors import ParamError

MARKER = ".geomgen"
"""geomgen's marker: a JSON list of the files it wrote in the folder."""

_RENAME_EXCHANGE = 2


def _ours(target: Path) -> set[str] | None:
    """The files geomgen wrote in ``target`` (from its marker), or None without a marker."""
    try:
        data = json.loads((target / MARKER).read_text(encoding="utf-8"))
        return set(data.get("files", []))
    except (OSError, ValueError, AttributeError):
        return None if not (target / MARKER).exists() else set()


def check_target(target: Path, *, force: bool = False) -> None:
    """Refuse an output folder geomgen may not write into.

    Raises:
        ParamError: ``target`` is a file, has ``..`` in it, or is a non-empty folder
            without geomgen's marker (unless ``force``).
    """
    if ".." in target.parts:
        raise ParamError(f"output folder {target} goes up with '..'; give it plainly", key="--out")
    if target.exists() and not target.is_dir():
        raise ParamError(f"output path {target} is a file, not a folder", key="--out")
    if (target.is_dir() and not force and any(target.iterdir()) and _ours(target) is None):
        raise ParamError(f"output folder {target} is not empty and was not written by geomgen; "
                         "choose another --out, or --force to write beside its files", key="--out")


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _clean_stale(target: Path) -> None:
    """Remove temporary folders of earlier runs on ``target`` that were killed."""
    prefix = f".{target.name}.tmp-"
    if not target.parent.is_dir():
        return
    for p in target.parent.iterdir():
        if p.name.startswith(prefix) and p.is_dir():
            try:
                pid = int(p.name[len(prefix):].split("-", 1)[0])
            except ValueError:
                continue
            if not _alive(pid):
                shutil.rmtree(p, ignore_errors=True)


def begin(target: Path, *, force: bool = False) -> Path:
    """Create and return a temporary folder beside ``target`` to write into."""
    check_target(target, force=force)
    target.parent.mkdir(parents=True, exist_ok=True)
    _clean_stale(target)
    return Path(tempfile.mkdtemp(prefix=f".{target.name}.tmp-{os.getpid()}-", dir=target.parent))


def _exchange(a: Path, b: Path) -> bool:
    """Swap two paths atomically (Linux renameat2); False where that is not available."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        fn = libc.renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd = -100
    return fn(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), _RENAME_EXCHANGE) == 0


def commit(tmp: Path, target: Path, written: list[str]) -> None:
    """Put the finished ``tmp`` folder in place of ``target``, keeping the user's files.

    Args:
        tmp: the finished temporary folder.
        target: the output folder.
        written: the files geomgen wrote, relative to the folder.

    Raises:
        ParamError: a file of the user's has the name of one geomgen writes.
    """
    if target.is_dir():
        ours = _ours(target) or set()
        mine = set(written)
        for path in sorted(target.rglob("*")):
            rel = path.relative_to(target).as_posix()
            if path.is_dir() or rel == MARKER or rel in ours:
                continue
            if rel in mine:
                raise ParamError(f"output folder {target} has a file {rel} that geomgen did not write "
                                 "and would overwrite; move it or choose another --out", key="--out")
            dest = tmp / rel
            dest.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(path, dest)                      # the user's file, carried over
    write_text(tmp / MARKER, json.dumps({"written_by": "geomgen", "files": sorted(written)}, indent=1) + "\n")
    os.chmod(tmp, 0o755)
    if not target.exists():
        tmp.rename(target)
        return
    if _exchange(tmp, target):
        shutil.rmtree(tmp, ignore_errors=True)            # tmp now holds the previous output
        return
    old = target.parent / f".{target.name}.old-{os.getpid()}"
    target.rename(old)
    tmp.rename(target)
    shutil.rmtree(old, ignore_errors=True)


def abort(tmp: Path) -> None:
    """Remove an unfinished temporary folder."""
    shutil.rmtree(tmp, ignore_errors=True)
