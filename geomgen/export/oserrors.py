"""Errors of the environment: a full disk, a read-only file system, a folder one may not write.

They are the user's to fix, not bugs: the CLI says so in one line and exits 4.  Libraries
that report them their own way (USD by message, OpenCascade by a status) are turned into
``OSError`` here, and their chatter on the terminal is held back while they write.
"""

from __future__ import annotations

import contextlib
import errno
import os
import sys
from pathlib import Path
from typing import Iterator

WRITE_ERRNOS = frozenset({errno.ENOSPC, errno.EDQUOT, errno.EROFS, errno.EACCES, errno.EPERM, errno.EFBIG})
"""Errors of the environment while writing."""
PLACE_ERRNOS = WRITE_ERRNOS | {errno.ENOENT, errno.ENOTDIR}
"""... and while making the output folder: its parent missing or not a folder."""


class WriteError(Exception):
    """geomgen could not write ``path`` for a reason of the environment (``cause``, in words)."""

    def __init__(self, path: str, cause: str) -> None:
        super().__init__(f"cannot write {path}: {cause}")
        self.path = path
        self.cause = cause


def write_error(exc: OSError, *, tmp: Path | None, target: Path, placing: bool = False) -> WriteError | None:
    """The environment error an ``OSError`` stands for, named by its path in the output folder.

    Args:
        exc: the error.
        tmp: the temporary folder being written (its paths are shown as the target's), or None.
        target: the output folder.
        placing: True while making the output folder (a missing parent counts too).

    Returns:
        The ``WriteError``, or None when the error is not one of the environment (a bug).
    """
    if exc.errno not in (PLACE_ERRNOS if placing else WRITE_ERRNOS):
        return None
    name = exc.filename if exc.filename is not None else target
    path = Path(os.fsdecode(name))
    if tmp is not None:
        try:
            path = target / path.relative_to(tmp)
        except ValueError:
            pass
    if path.parent == target.parent and path.name.startswith(f".{target.name}.tmp-"):
        path = target                                   # the temporary folder could not be made
    return WriteError(str(path), exc.strerror or os.strerror(exc.errno or 0))


@contextlib.contextmanager
def writing(path: Path) -> Iterator[None]:
    """Name ``path`` in an ``OSError`` raised while writing it (a failed ``write`` names no file)."""
    try:
        yield
    except OSError as exc:
        if exc.filename is None:
            exc.filename = str(path)
        raise


def write_bytes(path: Path, data: bytes) -> None:
    """``path.write_bytes(data)``, an ``OSError`` naming the path."""
    with writing(path):
        path.write_bytes(data)


def write_text(path: Path, text: str) -> None:
    """``path.write_text(text)`` in UTF-8 with ``\n`` line ends, an ``OSError`` naming the path."""
    with writing(path):
        with open(path, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)


def from_message(text: str, path: Path) -> OSError | None:
    """The ``OSError`` a library's error message reports (the first environment cause it names)."""
    for code in sorted(WRITE_ERRNOS):
        if os.strerror(code) in text:
            return OSError(code, os.strerror(code), str(path))
    return None


def probe(path: Path) -> OSError | None:
    """Why ``path`` could not be written, when a library failed without saying: no space, a
    read-only file system, or no permission on its folder; None if none of these holds."""
    folder = path.parent
    try:
        st = os.statvfs(folder)
    except OSError as exc:
        return exc
    if st.f_flag & os.ST_RDONLY:
        return OSError(errno.EROFS, os.strerror(errno.EROFS), str(path))
    if st.f_bavail * st.f_frsize < 1 << 20:
        return OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))
    if not os.access(folder, os.W_OK):
        return OSError(errno.EACCES, os.strerror(errno.EACCES), str(path))
    return None


@contextlib.contextmanager
def quiet(*fds: int) -> Iterator[None]:
    """Send what libraries print on these file descriptors (1 stdout, 2 stderr) to /dev/null."""
    for stream in (sys.stdout, sys.stderr):
        stream.flush()
    saved = [os.dup(fd) for fd in fds]
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        for fd in fds:
            os.dup2(devnull, fd)
        yield
    finally:
        for fd, old in zip(fds, saved):
            os.dup2(old, fd)
            os.close(old)
        os.close(devnull)
