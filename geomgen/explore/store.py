"""The study's store: one SQLite file in the output folder, a row committed per finished
candidate, and a lock so that two studies never write the same folder at once."""

from __future__ import annotations

import errno
import fcntl
import json
import os
import sqlite3
from pathlib import Path
from typing import Any

from geomgen.export.oserrors import WriteError
from geomgen.params import ParamError

STORE = "study.sqlite"
LOCK = ".study.lock"


class Busy(Exception):
    """Another study holds the folder's lock."""


def lock(folder: Path) -> int:
    """Take the folder's lock (held until the process ends or ``unlock``); returns its descriptor.

    Raises:
        Busy: another study is writing the folder.
    """
    fd = os.open(folder / LOCK, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError as exc:
        os.close(fd)
        if exc.errno in (errno.EAGAIN, errno.EACCES, errno.EWOULDBLOCK):
            raise Busy(f"another study is writing {folder}") from None
        raise
    return fd


def unlock(fd: int) -> None:
    """Release a lock taken by ``lock``."""
    os.close(fd)


def _sqlite_error(exc: sqlite3.Error, path: Path) -> Exception:
    text = str(exc)
    if any(s in text for s in ("disk is full", "readonly", "unable to open", "disk I/O")):
        return WriteError(str(path), text)
    return exc


class Store:
    """Finished candidates by id (0 is the base design), each committed as it is put."""

    def __init__(self, path: Path, digest: str, *, resume: bool) -> None:
        """Open or make the store at ``path`` for the study with ``digest``.

        Raises:
            ParamError: the folder holds a study and ``resume`` is False, or it holds another study.
            WriteError: the file cannot be written.
        """
        self.path = path
        existed = path.exists()
        try:
            self.db = sqlite3.connect(path, isolation_level=None)
            self.db.execute("PRAGMA synchronous=FULL")
            self.db.execute("CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)")
            self.db.execute("CREATE TABLE IF NOT EXISTS rows (id INTEGER PRIMARY KEY, row TEXT NOT NULL)")
            found = self.db.execute("SELECT value FROM meta WHERE key = 'digest'").fetchone()
            if existed and found is not None and not resume:
                raise ParamError(f"{path.parent} already holds a study; give --resume to go on with it, "
                                 "or another --out", key="--out")
            if found is not None and found[0] != digest:
                raise ParamError(f"{path.parent} holds a different study (its file, base, budget or seed "
                                 "changed); give another --out", key="--out")
            if found is None:
                self.db.execute("INSERT INTO meta VALUES ('digest', ?)", (digest,))
        except sqlite3.Error as exc:
            raise _sqlite_error(exc, path) from None

    def rows(self) -> dict[int, dict[str, Any]]:
        """Every stored row by id."""
        return {i: json.loads(text) for i, text in self.db.execute("SELECT id, row FROM rows ORDER BY id")}

    def put(self, row: dict[str, Any]) -> None:
        """Commit one finished candidate's row.

        Raises:
            WriteError: the disk is full or the file cannot be written.
        """
        try:
            self.db.execute("INSERT OR REPLACE INTO rows VALUES (?, ?)",
                            (int(row["id"]), json.dumps(row, sort_keys=True, allow_nan=True)))
        except sqlite3.Error as exc:
            raise _sqlite_error(exc, self.path) from None

    def close(self) -> None:
        """Close the file."""
        self.db.close()
