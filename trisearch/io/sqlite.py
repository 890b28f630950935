"""Opening SQLite stores at the edge: a regular SQLite file whose schema is exactly ours.

A database given with ``--db`` that holds other tables, a ``runs`` table of another shape,
a view or a trigger is refused before anything is read or written: a trigger would run code
of the file's author on every insert, and a foreign ``runs`` table would be misread.

>>> import sqlite3
>>> c = sqlite3.connect(":memory:")
>>> check_schema(c, {"meta": ("key", "value")}, where="--db x")
"""

from __future__ import annotations

import os
import sqlite3
import stat
from collections.abc import Mapping, Sequence
from pathlib import Path

from trisearch.errors import InputError
from trisearch.io.limits import bounded

__all__ = ["check_database_file", "check_schema", "lock_holders"]

_MAGIC = b"SQLite format 3\x00"


def check_database_file(path: str | Path, *, where: str,
                        error: type[InputError] = InputError) -> None:
    """If ``path`` exists it must be a regular file that is empty or starts as SQLite does."""
    try:
        st = os.stat(path)
    except FileNotFoundError:
        return
    except OSError as exc:
        raise error(f"{where}: cannot use ({exc.strerror or type(exc).__name__})") from None
    if not stat.S_ISREG(st.st_mode):
        raise error(f"{where}: exists and is not a regular file")
    if st.st_size == 0:
        return
    try:
        with open(path, "rb") as fh:
            head = fh.read(len(_MAGIC))
    except OSError as exc:
        raise error(f"{where}: cannot read ({exc.strerror or type(exc).__name__})") from None
    if head != _MAGIC:
        raise error(f"{where}: not a usable SQLite database (no SQLite header)")


def check_schema(conn: sqlite3.Connection, tables: Mapping[str, Sequence[str]], *,
                 where: str, error: type[InputError] = InputError) -> None:
    """Refuse a database holding anything but ``tables`` (with exactly these columns).

    Automatic indexes of those tables are allowed; views, triggers, other tables and other
    indexes are not.
    """
    objects = conn.execute("SELECT type, name, tbl_name FROM sqlite_master").fetchall()
    for kind, name, table in objects:
        if kind == "table" and name in tables:
            continue
        if kind == "index" and table in tables and str(name).startswith("sqlite_autoindex_"):
            continue
        raise error(f"{where}: holds a {kind} {bounded(name, 40)} that trisearch did not "
                    f"create; refusing to use it (give another --db file)")
    for name, columns in tables.items():
        have = tuple(r[1] for r in conn.execute(f"PRAGMA table_info({name})"))
        if have and have != tuple(columns):
            raise error(f"{where}: table {name} has columns {bounded(list(have))}, not the "
                        f"ones trisearch writes; refusing to use it (give another --db file)")


def _file_id(path: str | Path) -> str | None:
    """``major:minor:inode`` of a file as ``/proc/locks`` writes it (hex device numbers)."""
    try:
        st = os.stat(path)
    except OSError:
        return None
    return f"{os.major(st.st_dev):02x}:{os.minor(st.st_dev):02x}:{st.st_ino}"


def _command(pid: int) -> str:
    try:
        raw = Path(f"/proc/{pid}/cmdline").read_bytes()[:400]
    except OSError:
        return ""
    words = [w.decode("utf-8", "replace") for w in raw.split(b"\0") if w]
    return bounded(" ".join(Path(words[0]).name if i == 0 else w
                            for i, w in enumerate(words)), 80) if words else ""


def lock_holders(path: str | Path) -> list[str]:
    """The other processes holding a lock on an SQLite database (or its ``-shm`` file, in
    WAL mode), writers first, as ``"pid N (command)"``; empty where ``/proc/locks`` is
    not available (not Linux) or nobody holds one."""
    ids = {i for i in (_file_id(path), _file_id(f"{path}-shm")) if i}
    try:
        lines = Path("/proc/locks").read_text().splitlines()
    except OSError:
        return []
    order = holders_in(lines, ids, own_pid=os.getpid())
    return [f"pid {q}" + (f" ({c})" if (c := _command(q)) else "") for q in order[:3]]


def holders_in(lines: Sequence[str], ids: set[str], *, own_pid: int) -> list[int]:
    """The pids that ``/proc/locks`` lines show holding a lock on a file of ``ids``
    (``major:minor:inode``), writers first, then by pid; waiters (``->``), malformed lines
    and ``own_pid`` are left out."""
    found: dict[int, bool] = {}
    for line in lines:
        parts = line.split()
        if "->" in parts or len(parts) < 6 or parts[5] not in ids:
            continue
        try:
            pid = int(parts[4])
        except ValueError:
            continue
        if pid != own_pid:
            found[pid] = found.get(pid, False) or parts[3] == "WRITE"
    return sorted(found, key=lambda q: (not found[q], q))
