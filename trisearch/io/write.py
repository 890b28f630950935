"""Writing files at the edge: never through a link or onto a device, always atomically.

A target that exists must be a regular file (a symbolic link, FIFO, device node, socket or
directory is refused, never replaced); the parent directory must exist and be writable.  The
data goes to a temporary file beside the target, is flushed to disk and renamed into place,
so an interrupted write leaves the old file (or none), never half a file.  New files get the
ordinary mode ``0666`` less the umask (``0644`` usually), not ``mkstemp``'s private ``0600``.

>>> import tempfile, os
>>> d = tempfile.mkdtemp()
>>> atomic_write(os.path.join(d, "a.txt"), "hello\\n", flag="--out")
>>> open(os.path.join(d, "a.txt")).read()
'hello\\n'
"""

from __future__ import annotations

import contextlib
import os
import stat
import tempfile
from collections.abc import Iterator
from pathlib import Path

from trisearch.errors import InputError
from trisearch.io.limits import shown_path
from trisearch.io.read import describe_os_error

__all__ = ["atomic_path", "atomic_write", "check_output_file", "default_mode", "make_parents",
           "read_only"]


def default_mode(directory: bool = False) -> int:
    """``0777``/``0666`` less the process umask."""
    mask = os.umask(0)
    os.umask(mask)
    return (0o777 if directory else 0o666) & ~mask


def _kind(mode: int) -> str:
    if stat.S_ISLNK(mode):
        return "a symbolic link"
    if stat.S_ISDIR(mode):
        return "a directory"
    if stat.S_ISFIFO(mode):
        return "a FIFO"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def read_only(path: str | Path, st: os.stat_result | None = None) -> bool:
    """Whether an existing file must not be replaced because it is read-only: no write bit
    at all (even for root, who may write anything) or not writable by this user."""
    st = st if st is not None else os.stat(path)
    return not st.st_mode & 0o222 or not os.access(path, os.W_OK)


def check_output_file(path: str | Path | None, flag: str) -> None:
    """Refuse, before any work is done, an output file that cannot or must not be written."""
    if path is None:
        return
    text = str(path)
    if not text.strip():
        raise InputError(f"{flag}: empty file name")
    p = Path(path)
    name = shown_path(text)
    try:
        st = os.lstat(p)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise InputError(f"{flag} {name}: cannot use ({describe_os_error(exc)})") from None
    except ValueError:
        raise InputError(f"{flag} {name}: not a usable file name") from None
    if st is not None and not stat.S_ISREG(st.st_mode):
        raise InputError(f"{flag} {name}: exists and is {_kind(st.st_mode)}; refusing to "
                         f"replace it (give a regular file name)")
    if st is not None and read_only(p, st):
        raise InputError(f"{flag} {name}: exists and is read-only; refusing to replace it "
                         f"(make it writable or give another file name)")
    if len(p.name.encode("utf-8", "surrogateescape")) > 255:
        raise InputError(f"{flag} {name}: file name too long")
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.is_dir():
        raise InputError(f"{flag} {name}: directory {shown_path(parent)} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise InputError(f"{flag} {name}: directory {shown_path(parent)} is not writable")


@contextlib.contextmanager
def atomic_path(path: str | Path, *, flag: str) -> Iterator[Path]:
    """A temporary path beside ``path`` (same suffix) that is renamed onto ``path`` on success.

    For libraries that write by file name (``savefig``).  On an exception the temporary file
    is removed and ``path`` is untouched.
    """
    check_output_file(path, flag)
    target = Path(path)
    parent = target.parent if str(target.parent) else Path(".")
    try:
        fd, tmp_name = tempfile.mkstemp(prefix=f".{target.name[:40]}.", suffix=target.suffix,
                                        dir=parent)
    except OSError as exc:
        raise InputError(f"{flag} {shown_path(path)}: cannot write "
                         f"({describe_os_error(exc)})") from None
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        yield tmp
        os.chmod(tmp, default_mode())
        check_output_file(path, flag)  # a link or FIFO put there meanwhile is not replaced
        os.replace(tmp, target)
    except OSError as exc:
        raise InputError(f"{flag} {shown_path(path)}: cannot write "
                         f"({describe_os_error(exc)})") from None
    finally:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()


def atomic_write(path: str | Path, data: str | bytes, *, flag: str) -> None:
    """Write ``data`` (text as UTF-8) to ``path`` atomically, flushed to disk."""
    raw = data.encode("utf-8", "surrogateescape") if isinstance(data, str) else data
    with atomic_path(path, flag=flag) as tmp:
        try:
            with open(tmp, "wb") as fh:
                fh.write(raw)
                fh.flush()
                os.fsync(fh.fileno())
        except OSError as exc:
            raise InputError(f"{flag} {shown_path(path)}: cannot write "
                             f"({describe_os_error(exc)})") from None


def make_parents(directory: str | Path, *, flag: str) -> None:
    """Create ``directory`` and its missing parents (as ``mkdir -p``), for an output that
    goes there; refuse (InputError, one line) when a part of the path is not a directory."""
    d = Path(directory)
    if d.is_dir():
        return
    try:
        d.mkdir(mode=default_mode(directory=True), parents=True, exist_ok=True)
    except (OSError, ValueError) as exc:
        why = describe_os_error(exc) if isinstance(exc, OSError) else "not a usable name"
        raise InputError(f"{flag}: cannot create directory {shown_path(d)} ({why})") from None
