"""A lock on a sweep's output folder, so that two runs never write the same files.

The lock is an advisory ``flock`` on a file in the folder, which the kernel releases when
its holder dies however it dies (SIGKILL included); the file itself names the holder (pid,
host, start time), so a refused run can say who holds the folder and a run that takes the
lock over from a dead holder can say so. The file is emptied, never removed, on release:
removing it would let two later runs lock two different files of the same name.
"""

from __future__ import annotations

import fcntl
import json
import os
import pathlib
import re
import socket
import time


class FolderBusy(RuntimeError):
    """Another live run holds the folder (one-line message naming it)."""


class FolderLock:
    """``with FolderLock(folder, name) as lock:`` holds ``folder/name`` for this process.

    Raises :class:`FolderBusy` when another process holds it. ``lock.previous`` is the
    holder record left by a process that died holding it (None after a clean release).
    """

    def __init__(self, folder: str | os.PathLike, name: str = ".aspjax-sweep.lock"):
        self.path = pathlib.Path(folder) / name
        self.fd: int | None = None
        self.previous: dict | None = None

    def acquire(self) -> "FolderLock":
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = _read(fd)
            os.close(fd)
            who = f"pid {holder.get('pid', '?')} on {holder.get('host', '?')}" if holder else "another process"
            since = f" since {holder['started']}" if holder and "started" in holder else ""
            tool = re.match(r"\.?(aspjax-[a-z]+)", self.path.name).group(1)  # .aspjax-sweep-0-of-2.lock -> aspjax-sweep
            raise FolderBusy(f"{self.path.parent} is in use by a running {tool} ({who}{since}); wait for it or choose another --out") from None
        self.previous = _read(fd)  # non-empty only if its holder died without releasing
        record = {"pid": os.getpid(), "host": socket.gethostname(), "started": time.strftime("%Y-%m-%d %H:%M:%S")}
        os.ftruncate(fd, 0)
        os.pwrite(fd, json.dumps(record).encode(), 0)
        os.fsync(fd)
        self.fd = fd
        return self

    def release(self) -> None:
        if self.fd is not None:
            os.ftruncate(self.fd, 0)
            fcntl.flock(self.fd, fcntl.LOCK_UN)
            os.close(self.fd)
            self.fd = None

    def __enter__(self) -> "FolderLock":
        return self.acquire()

    def __exit__(self, *exc) -> None:
        self.release()


def _read(fd: int) -> dict | None:
    try:
        text = os.pread(fd, 4096, 0).decode()
        return json.loads(text) if text.strip() else None
    except (OSError, ValueError):
        return None
