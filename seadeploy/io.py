"""Whole-or-nothing file writing (temp file in the target's directory + rename).

A temp file is named ``.NAME.HOST.PID.XXXXXXXX.part`` beside its target ``NAME``. A process
killed outright (SIGKILL, the OOM killer) cannot remove its own; the next write to the same
target removes those of this host's processes that are gone (:func:`temp_file_beside`).
"""

from __future__ import annotations

import json
import os
import socket
import tempfile
from pathlib import Path

__all__ = ["write_json_atomic", "write_text_atomic", "default_file_mode", "temp_file_beside"]


def default_file_mode() -> int:
    """The mode a plainly created file gets (0666 less the umask); mkstemp's temp files are 0600."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


def _gone(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except PermissionError:  # another user's process
        return False
    return False


def temp_file_beside(path) -> tuple[int, str]:
    """``(fd, name)`` of a new hidden temp file in ``path``'s directory, for a write that is
    renamed onto ``path`` when whole. First removes the temp files of ``path`` that processes of
    this host left when they were killed (their PID no longer runs). Other hosts' (a shared
    file system) and live processes' temp files are left alone."""
    p = Path(path)
    directory = p.parent if str(p.parent) else Path(".")
    host = socket.gethostname().replace("/", "_") or "host"
    prefix = f".{p.name}."
    try:
        leftovers = [q for q in directory.iterdir() if q.name.startswith(prefix) and q.name.endswith(".part")]
    except OSError:
        leftovers = []
    for q in leftovers:
        fields = q.name[len(prefix):].rsplit(".", 3)  # HOST, PID, XXXXXXXX, part
        if len(fields) == 4 and fields[0] == host and fields[1].isdigit() and _gone(int(fields[1])):
            try:
                q.unlink()
            except OSError:
                pass
    return tempfile.mkstemp(prefix=f"{prefix}{host}.{os.getpid()}.", suffix=".part", dir=directory)


def write_text_atomic(path, text: str) -> None:
    p = Path(path)
    fd, tmp = temp_file_beside(p)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, default_file_mode())
        os.replace(tmp, p)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def write_json_atomic(path, data) -> None:
    write_text_atomic(path, json.dumps(data, indent=2, allow_nan=False) + "\n")
