"""A full disk, a read-only file system or a folder one may not write: exit 4, one line, nothing changed.

The full and read-only file systems are small tmpfs mounts (root only: skipped elsewhere);
the folder one may not write is tried as user nobody (when root) or with a read-only folder.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

from conftest import ROOT, TEMPLATES

CLI = [sys.executable, str(ROOT / "cli.py")]


def _hashes(out: Path) -> dict[str, str]:
    """sha256 of each file the report lists, and of report.json itself."""
    report = json.loads((out / "report.json").read_text())
    got = {f["path"]: hashlib.sha256((out / f["path"]).read_bytes()).hexdigest() for f in report["files"]}
    assert got == {f["path"]: f["sha256"] for f in report["files"]}
    got["report.json"] = hashlib.sha256((out / "report.json").read_bytes()).hexdigest()
    return got


def _run(*args: str, user: int | None = None, env: dict | None = None) -> subprocess.CompletedProcess:
    cmd = list(CLI) + list(args)
    if user is not None:
        cmd = ["setpriv", f"--reuid={user}", f"--regid={user}", "--clear-groups"] + cmd
    return subprocess.run(cmd, capture_output=True, text=True, timeout=600, env=env)


def _expect_exit_4(r: subprocess.CompletedProcess, path_part: str) -> None:
    assert r.returncode == 4, r.stderr
    lines = [line for line in r.stderr.splitlines() if line.strip()]
    assert 1 <= len(lines) <= 3, r.stderr
    assert "Traceback" not in r.stderr
    error = [line for line in lines if line.startswith("geomgen: error: cannot write ")]
    assert error and path_part in error[0] and "previous output is kept" in error[0], r.stderr


@pytest.fixture
def tmpfs(request):
    """A small tmpfs mounted for the test (size in kB from the test's parameter), unmounted after."""
    if os.geteuid() != 0 or shutil.which("mount") is None:
        pytest.skip("mounting a tmpfs needs root")
    where = Path(tempfile.mkdtemp(prefix="geomgen-fs-"))
    # a check of the pick-up fits, a generate beside it does not: measured with du -sk on the template's
    # outputs (with cylinder I and the screws), a check writes 1968 kB and a generate 8628 kB
    size = getattr(request, "param", 3000)
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}k", "tmpfs", str(where)], capture_output=True)
    if r.returncode != 0:
        where.rmdir()
        pytest.skip(f"cannot mount a tmpfs here: {r.stderr.decode().strip()}")
    yield where
    subprocess.run(["umount", str(where)], check=False)
    where.rmdir()


def test_generate_into_a_full_file_system(tmpfs, pickup_checked):
    out = tmpfs / "pickup"
    shutil.copytree(pickup_checked, out)                 # a previous output: geomgen check's
    before = _hashes(out)
    r = _run("generate", str(TEMPLATES / "pickup.toml"), "--out", str(out))
    _expect_exit_4(r, str(out))
    assert "No space left on device" in r.stderr
    assert _hashes(out) == before
    assert sorted(p.name for p in tmpfs.iterdir()) == ["pickup"]          # the temporary folder is gone


def test_generate_into_a_read_only_file_system(tmpfs, pickup_checked):
    out = tmpfs / "pickup"
    shutil.copytree(pickup_checked, out)
    before = _hashes(out)
    subprocess.run(["mount", "-o", "remount,ro", str(tmpfs)], check=True)
    r = _run("generate", str(TEMPLATES / "pickup.toml"), "--out", str(out))
    _expect_exit_4(r, str(out))
    assert "Read-only file system" in r.stderr
    assert _hashes(out) == before


def test_generate_into_a_folder_the_user_cannot_write(tmp_path, pickup_checked):
    base = Path(tempfile.mkdtemp(prefix="geomgen-perm-"))           # reachable by every user
    try:
        os.chmod(base, 0o755)
        params = base / "pickup.toml"
        shutil.copy(TEMPLATES / "pickup.toml", params)
        out = base / "pickup"
        shutil.copytree(pickup_checked, out)
        before = _hashes(out)
        if os.geteuid() == 0:
            if shutil.which("setpriv") is None:
                pytest.skip("setpriv is needed to run as another user")
            # nobody's caches (matplotlib's, and fontconfig's where fc-list runs) in a folder it may write
            env = dict(os.environ, MPLCONFIGDIR=str(base / "mpl"), XDG_CACHE_HOME=str(base / "mpl"), HOME=str(base))
            (base / "mpl").mkdir()
            os.chmod(base / "mpl", 0o777)
            r = _run("generate", str(params), "--out", str(out), user=65534, env=env)
        else:
            os.chmod(base, 0o555)
            os.chmod(out, 0o555)
            r = _run("generate", str(params), "--out", str(out))
        _expect_exit_4(r, str(out))
        assert "Permission denied" in r.stderr
        assert _hashes(out) == before
    finally:
        os.chmod(base, 0o755)
        shutil.rmtree(base, ignore_errors=True)


def test_an_output_folder_whose_parent_is_missing_or_a_file(tmp_path):
    r = _run("check", str(TEMPLATES / "pickup.toml"), "--out", str(tmp_path / "no" / "such" / "pickup"), "-q")
    assert r.returncode == 4 and "its parent folder" in r.stderr and "does not exist" in r.stderr, r.stderr
    (tmp_path / "a_file").write_text("x")
    r = _run("check", str(TEMPLATES / "pickup.toml"), "--out", str(tmp_path / "a_file" / "pickup"), "-q")
    assert r.returncode == 4 and "is not a folder" in r.stderr, r.stderr
    assert [p.name for p in tmp_path.iterdir()] == ["a_file"]


def test_exit_4_is_in_the_help():
    r = subprocess.run(CLI + ["--help"], capture_output=True, text=True, timeout=60)
    assert "4 the output cannot be written" in " ".join(r.stdout.split())
