"""A run owns its log path: a lock, a ``.part`` file while writing, a rename when done.

:class:`LogClaim` is what :class:`~yori.telemetry.writer.RunLog` uses so that

- two live runs never write one path: the second is refused (:class:`LogBusyError`, exit 2)
  while the first holds ``<log>.lock`` (an ``flock``; the OS drops it when the holder dies,
  so a killed run never leaves a stale lock);
- an existing log is never truncated: the run writes ``<log>.part`` and renames it onto
  ``<log>`` when it closes; the log that was there is kept as ``<log>.1`` (one generation);
- a killed run's ``<log>.part`` is kept (as ``<log>.part.1``) by the next run of that path,
  and ``yori-cli log info`` reads it up to its last flushed chunk.

:func:`check_log_path` is the up-front check of a ``--record`` path (before anything is
planned): an ``.mcap`` file name, not a folder, not one of the run's input files, in a folder
that exists or can be made.
"""

from __future__ import annotations

import errno
import os
from collections.abc import Iterable
from pathlib import Path

from yori.exceptions import InvalidInputError

__all__ = ["LogBusyError", "LogClaim", "check_log_path", "commit_file", "write_text_atomic"]


class LogBusyError(InvalidInputError):
    """Another live run holds this log path."""


def check_log_path(path: Path, inputs: Iterable[Path] = ()) -> None:
    """Refuse a log path that is not a writable ``.mcap`` file name (see module docstring)."""
    if path.suffix != ".mcap":
        raise InvalidInputError(
            f"--record {path}: a run log is an MCAP file; give a path ending in .mcap"
        )
    if path.is_dir():
        raise InvalidInputError(f"--record {path}: is a folder; give a file path ending in .mcap")
    if path.exists() and not path.is_file():
        raise InvalidInputError(f"--record {path}: not a regular file (a device or pipe?)")
    for item in inputs:
        try:
            same = path.exists() and item.exists() and path.samefile(item)
        except OSError:
            same = False
        if same or path.resolve() == item.resolve():
            raise InvalidInputError(
                f"--record {path}: that is an input file of this run ({item}); "
                "the log would overwrite it"
            )
    parent = path.parent
    for folder in (parent, *parent.parents):
        if folder.exists():
            if not folder.is_dir():
                raise InvalidInputError(
                    f"--record {path}: {folder} is not a folder, so the log cannot be written there"
                )
            if not os.access(folder, os.W_OK | os.X_OK):
                raise InvalidInputError(f"--record {path}: the folder {folder} is not writable")
            return


class LogClaim:
    """The lock on one log path and its ``.part`` file; see the module docstring."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.lock_path = self.path.with_name(self.path.name + ".lock")
        self.part_path = self.path.with_name(self.path.name + ".part")
        self._fd: int | None = None

    @property
    def held(self) -> bool:
        return self._fd is not None

    def acquire(self) -> LogClaim:
        """Take the lock (idempotent); raises :class:`LogBusyError` when another run holds it."""
        import fcntl

        if self._fd is not None:
            return self
        self.path.parent.mkdir(parents=True, exist_ok=True)
        for _ in range(10):  # the holder may unlink the lock file between our open and flock
            fd = os.open(self.lock_path, os.O_RDWR | os.O_CREAT, 0o644)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError as exc:
                holder = _read_pid(fd)
                os.close(fd)
                if exc.errno in (errno.EAGAIN, errno.EACCES, errno.EWOULDBLOCK):
                    who = f" (pid {holder})" if holder else ""
                    raise LogBusyError(
                        f"the run log {self.path} is being written by another run{who}; "
                        "wait for it or give another --record path"
                    ) from None
                raise InvalidInputError(f"cannot lock the run log {self.path}: {exc}") from exc
            try:
                same = os.fstat(fd).st_ino == os.stat(self.lock_path).st_ino
            except FileNotFoundError:
                same = False
            if same:
                os.ftruncate(fd, 0)
                os.write(fd, f"{os.getpid()}\n".encode())
                self._fd = fd
                break
            os.close(fd)
        else:  # pragma: no cover - a lock file replaced ten times in a row
            raise LogBusyError(f"cannot lock the run log {self.path}: the lock keeps changing")
        if self.part_path.exists():  # a killed run's log: keep it for `log info`
            os.replace(self.part_path, self.part_path.with_name(self.part_path.name + ".1"))
        return self

    def commit(self) -> None:
        """Rename the ``.part`` file onto the log path (the previous log becomes ``.1``)."""
        commit_file(self.part_path, self.path)

    def release(self) -> None:
        """Drop the lock (the lock file is removed first, then unlocked)."""
        fd, self._fd = self._fd, None
        if fd is None:
            return
        try:
            os.unlink(self.lock_path)
        except FileNotFoundError:
            pass
        finally:
            os.close(fd)


def commit_file(part: Path, path: Path) -> None:
    """``part`` replaces ``path``; what ``path`` held is kept as ``<path>.1``."""
    if path.exists() and path.is_file():
        os.replace(path, path.with_name(path.name + ".1"))
    os.replace(part, path)


def write_text_atomic(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a ``.part`` file and a rename (previous kept as .1)."""
    part = path.with_name(path.name + ".part")
    part.write_text(text, encoding="utf-8")
    commit_file(part, path)


def _read_pid(fd: int) -> int | None:
    try:
        text = os.pread(fd, 32, 0).decode("ascii", "replace").strip()
    except OSError:
        return None
    return int(text) if text.isdigit() else None
