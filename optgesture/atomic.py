"""Atomic file writes: a temporary file in the target folder, then a rename.

The temporary file is ``.<name>.<pid>.<random>.tmp`` beside the target. It is removed when
the write fails or is interrupted (any exception, KeyboardInterrupt included; the CLI turns
SIGTERM into an exit that unwinds the same way). A process killed outright (SIGKILL, a power
cut) cannot clean up: the first write of a later process into that folder removes the
temporary files whose process is gone.
"""

from __future__ import annotations

import contextlib
import logging
import os
import re
import tempfile
from pathlib import Path

log = logging.getLogger(__name__)

#: ``.<name>.<pid>.<8 random characters>.tmp`` (mkstemp's characters: letters, digits, _).
TEMP_NAME = re.compile(r"^\.(?P<name>.+)\.(?P<pid>\d+)\.\w{8}\.tmp$")

_swept: set[str] = set()  # folders this process has cleaned of dead processes' temp files


def pid_alive(pid: int) -> bool:
    """Whether a process with this pid exists on this machine (another user's counts)."""
    if pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def remove_stale_temps(folder: str | Path) -> list[Path]:
    """Delete the temporary files that dead processes left in a folder; the paths removed.

    Only files named as :func:`write_atomic` names them are considered, and only those whose
    process no longer exists (this process's own are in use).
    """
    removed: list[Path] = []
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return removed
    for entry in entries:
        m = TEMP_NAME.match(entry.name)
        if m is None or int(m["pid"]) == os.getpid() or pid_alive(int(m["pid"])):
            continue
        with contextlib.suppress(OSError):
            os.unlink(entry.path)
            removed.append(Path(entry.path))
    if removed:
        log.info("%s: removed %d temporary files of killed processes", folder, len(removed))
    return removed


def write_atomic(path: str | Path, data: str | bytes) -> Path:
    """Write a file so that readers see either the old content or the whole new one.

    Args:
        path: destination; its folder must exist.
        data: text (written as UTF-8) or bytes.

    Returns:
        The destination path.

    Raises:
        OSError: the file cannot be written (a full disk: ``errno.ENOSPC``); nothing of the
            new content is left, and the old file, if any, is untouched.

    """
    path = Path(path)
    raw = data.encode("utf-8") if isinstance(data, str) else data
    folder = str(path.parent.resolve())
    if folder not in _swept:
        _swept.add(folder)
        remove_stale_temps(folder)
    fd, tmp = tempfile.mkstemp(
        prefix=f".{path.name}.{os.getpid()}.", suffix=".tmp", dir=path.parent
    )
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp creates 0600; give the usual file mode
        with os.fdopen(fd, "wb") as fh:
            fh.write(raw)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise
    return path
