"""Safe output files: checked before any computation, written whole or not at all.

Every file seislvl writes goes first to a temporary name in the folder of its target and is
then renamed into place with :func:`os.replace` (atomic on POSIX and Windows within one
file system): an interrupted run, a full disk or an error half-way leaves the previous file
(or nothing) behind, never a truncated one.  Folders of outputs (a report, a synthetic
record) are written into a temporary sibling folder and moved into place when complete.

:func:`check_output_path` refuses, before anything is computed, an empty name, an existing
folder, a missing parent folder, a parent that is a file or not writable and (for figures) a
format matplotlib cannot write.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from seislvl.errors import DataError

__all__ = [
    "atomic_dir",
    "atomic_path",
    "atomic_write_bytes",
    "atomic_write_text",
    "check_input_file",
    "check_output_dir",
    "check_output_path",
    "check_plot_path",
    "plot_formats",
    "remove_stale_siblings",
    "replace_dir",
    "save_figure",
]


def _fail(field: str, path: object, allowed: str) -> DataError:
    return DataError(field, str(path), allowed)


def _check_parent(parent: Path, field: str, path: object) -> None:
    if not parent.exists():
        raise _fail(field, path, f"a path in an existing folder ({parent} does not exist)")
    if not parent.is_dir():
        raise _fail(field, path, f"a path in a folder ({parent} is not a folder)")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise _fail(field, path, f"a path in a writable folder ({parent} is not writable)")


def check_input_file(path: str | os.PathLike[str], field: str = "input") -> Path:
    """``path`` as a :class:`~pathlib.Path`, after checking that it is a regular file: a
    FIFO, a device or a folder would block or make no sense as an input.

    Raises
    ------
    DataError
        For a missing path or one that is not a regular file (naming ``field``).
    """
    p = Path(path)
    if not p.exists():
        raise _fail(field, path, "an existing file")
    if not p.is_file():
        raise _fail(field, path, "a regular file (not a FIFO, device or folder)")
    return p


def check_output_path(path: str | os.PathLike[str], field: str = "output") -> Path:
    """Check that ``path`` can be written as a file, before anything is computed.

    Parameters
    ----------
    path
        Target file.
    field
        Name of the option, for the message (e.g. ``--csv``).

    Returns
    -------
    pathlib.Path
        The path.

    Raises
    ------
    DataError
        For an empty name, an existing folder, a missing or read-only parent folder or a
        parent that is a file.
    """
    text = os.fspath(path)
    if not str(text).strip():
        raise _fail(field, text, "a file name (not empty)")
    if str(text).endswith(("/", os.sep)):
        raise _fail(field, text, "a file name (this names a folder)")
    p = Path(text)
    if p.is_dir():
        raise _fail(field, text, "a file name (this is an existing folder)")
    if p.exists() and not p.is_file():
        raise _fail(field, text, "a regular file (this is a device, pipe or socket)")
    if p.exists() and not os.access(p, os.W_OK):
        raise _fail(field, text, "a writable file (this one is read-only)")
    _check_parent(p.parent, field, text)
    return p


def check_output_dir(path: str | os.PathLike[str], field: str = "output") -> Path:
    """Check that ``path`` can be used as an output folder (existing or to be made).

    Raises
    ------
    DataError
        For an empty name, an existing file, or a parent that is missing, a file or not
        writable; or an existing folder that is not writable.
    """
    text = os.fspath(path)
    if not str(text).strip():
        raise _fail(field, text, "a folder name (not empty)")
    p = Path(text)
    if p.exists() and not p.is_dir():
        raise _fail(field, text, "a folder (this is an existing file)")
    if p.is_dir():
        if not os.access(p, os.W_OK | os.X_OK):
            raise _fail(field, text, "a writable folder (this one is read-only)")
        return p
    parent = p.parent
    while not parent.exists() and parent != parent.parent:  # made with parents=True
        parent = parent.parent
    _check_parent(parent, field, text)
    return p


def plot_formats() -> dict[str, str]:
    """File formats matplotlib can write (extension -> description)."""
    from matplotlib.backend_bases import FigureCanvasBase

    return FigureCanvasBase.get_supported_filetypes()


def check_plot_path(path: str | os.PathLike[str], field: str = "--plot") -> Path:
    """:func:`check_output_path` for a figure, also checking the format.

    A name without an extension gets ``.png`` (as matplotlib would append it).

    Returns
    -------
    pathlib.Path
        The file that will be written.

    Raises
    ------
    DataError
        As :func:`check_output_path`, or for a format matplotlib cannot write.
    """
    text = os.fspath(path)
    if not str(text).strip():
        raise _fail(field, text, "a file name such as fig.png (not empty)")
    if str(text).endswith(("/", os.sep)):
        raise _fail(field, text, "a file name such as fig.png (this names a folder)")
    p = Path(text)
    if p.is_dir():
        raise _fail(field, text, "a file name such as fig.png (this is an existing folder)")
    if p.name.endswith("."):
        raise _fail(field, text, "a file name with an extension such as .png (not a bare dot)")
    if not p.suffix:
        p = p.with_name(p.name + ".png")
    fmt = p.suffix[1:].lower()
    formats = plot_formats()
    if fmt not in formats:
        raise _fail(field, text, f"a figure file ending in .{', .'.join(sorted(formats))}")
    return check_output_path(p, field)


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str], field: str = "output") -> Iterator[Path]:
    """Yield a temporary file name next to ``path``; rename it to ``path`` on success.

    The temporary name keeps the extension of ``path`` (writers that infer the format from
    it keep working).  On any exception the temporary file is removed and ``path`` is left
    as it was.

    Raises
    ------
    DataError
        If no file can be created in the target's folder, the target is not a regular file
        (a device such as /dev/null, a pipe, a socket), or writing it fails with an
        :class:`OSError` (a full disk, for instance).
    """
    # a link is written through (its target is replaced, not the link); a device, pipe or
    # socket is refused: renaming a file onto it would replace the special file itself
    target = Path(os.path.realpath(os.fspath(path)))
    if target.exists() and not target.is_file():
        raise _fail(field, path, "a regular file (this is a device, pipe or socket)")
    parent = target.parent
    try:
        remove_stale_siblings(target)
        fd, tmp = tempfile.mkstemp(
            prefix=_sibling_prefix(target), suffix=f".tmp{target.suffix}", dir=parent
        )
        os.close(fd)
    except OSError as exc:
        raise _fail(field, path, f"a writable location ({exc.strerror or exc})") from None
    try:
        try:
            yield Path(tmp)
            os.chmod(tmp, 0o666 & ~_umask())
            os.replace(tmp, target)
        except OSError as exc:  # full disk, quota, a folder that went away
            raise _fail(field, path, f"a writable location ({exc.strerror or exc})") from None
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes, field: str = "output") -> None:
    """Write ``data`` to ``path`` through a temporary file and :func:`os.replace`."""
    with atomic_path(path, field) as tmp:
        with open(tmp, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())


def atomic_write_text(
    path: str | os.PathLike[str], text: str, field: str = "output", encoding: str = "utf-8"
) -> None:
    """Write ``text`` to ``path`` through a temporary file and :func:`os.replace`."""
    atomic_write_bytes(path, text.encode(encoding), field)


def save_figure(fig: Any, path: str | os.PathLike[str], field: str = "--plot", **kw: Any) -> Path:
    """Save a matplotlib figure atomically (format from the extension, ``.png`` if none).

    Returns
    -------
    pathlib.Path
        The file written.
    """
    target = check_plot_path(path, field)
    with atomic_path(target, field) as tmp:
        fig.savefig(tmp, format=target.suffix[1:].lower(), **kw)
    return target


@contextlib.contextmanager
def atomic_dir(path: str | os.PathLike[str], field: str = "output") -> Iterator[Path]:
    """Yield a temporary folder next to ``path``; move its files into ``path`` on success.

    ``path`` is created if needed and other files in it are kept; each file is moved with
    :func:`os.replace`, so every file in ``path`` is either the old one or a whole new one.
    On an exception nothing is moved and the temporary folder is removed.

    Raises
    ------
    DataError
        If the folder cannot be made.
    """
    target = check_output_dir(path, field)
    try:
        target.mkdir(parents=True, exist_ok=True)
        remove_stale_siblings(target / target.name)  # a killed run's folder inside target
        tmp = Path(tempfile.mkdtemp(prefix=_sibling_prefix(target), suffix=".tmp", dir=target))
    except OSError as exc:
        raise _fail(field, path, f"a writable folder ({exc.strerror or exc})") from None
    try:
        try:
            yield tmp
            for item in sorted(tmp.iterdir()):
                os.replace(item, target / item.name)
        except OSError as exc:
            raise _fail(field, path, f"a writable folder ({exc.strerror or exc})") from None
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _sibling_prefix(target: Path) -> str:
    """``.NAME.PID.``: the temporary siblings of ``target`` name the process that made them."""
    return f".{target.name}.{os.getpid()}."


def remove_stale_siblings(target: str | os.PathLike[str]) -> list[Path]:
    """Remove the temporary siblings (``.NAME.PID.*.tmp[.ext]`` / ``.old``) that a killed
    run of :func:`atomic_path`, :func:`atomic_dir` or :func:`replace_dir` left beside
    ``target``: those whose process is no longer running.

    Returns
    -------
    list of pathlib.Path
        The folders removed.
    """
    t = Path(target).absolute()
    removed = []
    for p in t.parent.glob(f".{t.name}.*"):
        parts = p.name[len(t.name) + 2 :].split(".")
        temporary = ".tmp" in p.name or p.suffix == ".old"
        if not (temporary and len(parts) > 1 and parts[0].isdigit()):
            continue
        pid = int(parts[0])
        if pid == os.getpid() or _running(pid):
            continue
        if p.is_dir():
            shutil.rmtree(p, ignore_errors=True)
        else:
            p.unlink(missing_ok=True)
        removed.append(p)
    return removed


def _running(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process
        return True
    return True


@contextlib.contextmanager
def replace_dir(path: str | os.PathLike[str], field: str = "output") -> Iterator[Path]:
    """Yield a temporary sibling folder that replaces the folder ``path`` as a whole.

    On success an existing ``path`` is renamed aside, the new folder renamed into its place
    and the old one removed; on an exception the new folder is removed and ``path`` is left
    untouched.

    Raises
    ------
    DataError
        If the folder cannot be made.
    """
    target = check_output_dir(path, field)
    parent = target.absolute().parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
        remove_stale_siblings(target)
        tmp = Path(tempfile.mkdtemp(prefix=_sibling_prefix(target), suffix=".tmp", dir=parent))
    except OSError as exc:
        raise _fail(field, path, f"a writable folder ({exc.strerror or exc})") from None
    old = None
    try:
        yield tmp
        os.chmod(tmp, 0o777 & ~_umask())
        if target.exists():
            old = Path(tempfile.mkdtemp(prefix=_sibling_prefix(target), suffix=".old", dir=parent))
            os.replace(target, old / target.name)
        try:
            os.replace(tmp, target)
        except BaseException:
            if old is not None:  # put the previous folder back
                os.replace(old / target.name, target)
            raise
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
