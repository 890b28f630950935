"""The sweep database: one SQLite row per finished run, one transaction per run.

A killed sweep (even ``kill -9``) loses at most the runs in flight; started again with the same
arguments it skips what is stored.  Sweeps running at once on one database share the work:
each *claims* a batch of runs (table ``claims``, one row per run, naming its owner process)
before computing it, and skips the runs another live process has claimed; the claims of a
process that is gone (killed) are taken over.  The ``meta`` table pins the database to one map, one
parameter set and one code version: a run with other ones is refused with a clear message and
nothing stored is touched.
"""

from __future__ import annotations

import os
import socket
import sqlite3
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from trisearch.errors import InputError
from trisearch.io.limits import shown_path
from trisearch.io.sqlite import check_database_file, check_schema, lock_holders
from trisearch.io.write import read_only

__all__ = ["RESULT_COLUMNS", "RunRow", "SweepStore", "StoreError"]

SCHEMA_VERSION = "1"

#: Seconds to wait for a store another process holds locked before giving up (one line
#: saying who holds it, exit 2).
LOCK_WAIT_S = 60.0

#: The columns of the ``runs`` table, in order.
RUN_COLUMNS = ("algorithm", "robots", "situation", "run_index", "map", "map_hash",
               "params_hash", "code_version", "seed", "loops", "seconds", "collisions",
               "targets_found", "coverage", "terminated", "wall_time")

#: The columns of the ``claims`` table: a run's key, who computes it, since when.
CLAIM_COLUMNS = ("algorithm", "robots", "situation", "run_index", "owner", "claimed_at")

#: A claim by a process on another host is taken over after this many seconds (a process on
#: this host is asked directly whether it still runs).
CLAIM_TTL_S = 24 * 3600.0

Key = tuple[str, int, int, int]

#: Result columns of a run row, after the key columns.
RESULT_COLUMNS = ("seed", "loops", "seconds", "collisions", "targets_found", "coverage",
                  "terminated", "wall_time")


def _start_time(pid: int) -> str:
    """The start time of process ``pid`` (Linux ``/proc``; '' elsewhere or when it is gone),
    so a reused process id is not taken for the owner of a claim."""
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii", errors="replace") as fh:
            stat = fh.read()
    except OSError:
        return ""
    fields = stat.rsplit(")", 1)[-1].split()
    return fields[19] if len(fields) > 19 else ""


def _owner() -> str:
    """This process as a claim's owner: ``host:pid:start``."""
    return f"{socket.gethostname()}:{os.getpid()}:{_start_time(os.getpid())}"


def _alive(owner: str, claimed_at: float, now: float) -> bool:
    """Whether the owner of a claim may still be computing it."""
    parts = owner.split(":")
    if len(parts) < 3:
        return False
    host, pid_text, start = ":".join(parts[:-2]), parts[-2], parts[-1]
    if host != socket.gethostname():
        return now - claimed_at < CLAIM_TTL_S
    try:
        pid = int(pid_text)
        os.kill(pid, 0)
    except (ValueError, ProcessLookupError, OverflowError):
        return False
    except PermissionError:  # a process of another user: it exists
        pass
    return not start or _start_time(pid) == start


class StoreError(InputError):
    """The database cannot be used for this sweep (other version/map/parameters, disk full)."""


@dataclass(frozen=True)
class RunRow:
    """A stored run."""

    algorithm: str
    robots: int
    situation: int
    run_index: int
    seed: int
    loops: int
    seconds: float
    collisions: int
    targets_found: int
    coverage: float
    terminated: bool
    wall_time: float


def _one_line(exc: BaseException) -> str:
    """An SQLite error as one bounded line (its messages may hold newlines)."""
    return " ".join(str(exc).split())[:200]


def _store_error(path: Path, exc: BaseException, doing: str) -> StoreError:
    """The one line for an SQLite error while ``doing`` something with the store: a store
    locked past :data:`LOCK_WAIT_S` names who holds it; a read-only one says so."""
    where, text = f"--db {shown_path(path)}", str(exc).lower()
    if "locked" in text or "busy" in text:
        holders = ", ".join(lock_holders(path)) or "a process this one cannot name"
        return StoreError(f"{where}: locked by another process for over {LOCK_WAIT_S:g} s "
                          f"(held by {holders}); nothing was changed: try again when it has "
                          f"finished, or use another --db file")
    if "readonly" in text or "read-only" in text:
        return StoreError(f"{where}: cannot be written (read-only file or directory); every "
                          f"run is stored in it as it finishes: make it writable or use "
                          f"another --db file")
    if doing == "open it":
        return StoreError(f"{where}: not a usable SQLite database ({_one_line(exc)})")
    return StoreError(f"{where}: cannot {doing} ({_one_line(exc)})")


_ROW_TYPES = (str, int, int, int, int, int, float, int, int, float, int, float)


def _row(r: tuple[object, ...], path: Path) -> RunRow:
    """A stored row, type-checked (a value edited into a text would break the analysis)."""
    for value, kind in zip(r, _ROW_TYPES, strict=True):
        ok = isinstance(value, kind) or (kind is float and isinstance(value, int))
        if not ok or isinstance(value, bool):
            raise StoreError(f"--db {shown_path(path)}: a stored run holds {str(value)[:40]!r} "
                             f"where a {kind.__name__} belongs; the database was edited")
    return RunRow(*r[:10], bool(r[10]), float(r[11]))  # type: ignore[arg-type]


class SweepStore:
    """An SQLite database of runs, pinned to (map hash, params hash, code version)."""

    def __init__(self, path: str | Path, *, map_name: str, map_hash: str, params_hash: str,
                 code_version: str, max_loops: int | None = None) -> None:
        self.path = Path(path)
        where = f"--db {shown_path(self.path)}"
        if not str(path).strip():
            raise StoreError("--db: empty file name")
        if self.path.parent and not self.path.parent.is_dir():
            raise StoreError(f"{where}: directory {shown_path(self.path.parent)} does not exist")
        check_database_file(self.path, where=where, error=StoreError)
        if self.path.is_file() and read_only(self.path):
            raise StoreError(f"{where}: the file is read-only; every run is stored in it as "
                             f"it finishes (even a complete sweep records its engine): make "
                             f"it writable or use another --db file")
        try:
            self.conn = sqlite3.connect(self.path, timeout=LOCK_WAIT_S, isolation_level=None)
            self.conn.execute("PRAGMA trusted_schema=OFF")
            check_schema(self.conn, {"meta": ("key", "value"), "runs": RUN_COLUMNS,
                                     "claims": CLAIM_COLUMNS}, where=where, error=StoreError)
            (health,) = self.conn.execute("PRAGMA quick_check").fetchone()
            if health != "ok":
                why = " ".join(str(health).split())[:80]
                raise StoreError(f"{where}: the database is damaged ({why}); nothing was "
                                 f"changed: use another --db file")
            self.conn.execute("PRAGMA journal_mode=WAL")
            self.conn.execute("PRAGMA synchronous=FULL")
            self._init(map_name, map_hash, params_hash, code_version,
                       "none" if max_loops is None else str(max_loops))
        except sqlite3.OperationalError as exc:
            raise _store_error(self.path, exc, "open it") from None
        except sqlite3.DatabaseError as exc:
            raise StoreError(f"{where}: not a usable SQLite database ({_one_line(exc)})"
                             ) from None
        except UnicodeDecodeError:
            raise StoreError(f"{where}: not a usable SQLite database (text that is not UTF-8)"
                             ) from None
        except OSError as exc:  # pragma: no cover - sqlite3 reports most as DatabaseError
            raise StoreError(f"{where}: cannot open ({exc.strerror or exc})") from None

    def _init(self, map_name: str, map_hash: str, params_hash: str, code_version: str,
              max_loops: str = "none") -> None:
        c = self.conn
        c.execute("CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)")
        c.execute(
            "CREATE TABLE IF NOT EXISTS runs ("
            " algorithm TEXT NOT NULL, robots INTEGER NOT NULL, situation INTEGER NOT NULL,"
            " run_index INTEGER NOT NULL, map TEXT NOT NULL, map_hash TEXT NOT NULL,"
            " params_hash TEXT NOT NULL, code_version TEXT NOT NULL,"
            " seed INTEGER NOT NULL, loops INTEGER NOT NULL, seconds REAL NOT NULL,"
            " collisions INTEGER NOT NULL, targets_found INTEGER NOT NULL,"
            " coverage REAL NOT NULL, terminated INTEGER NOT NULL, wall_time REAL NOT NULL,"
            " PRIMARY KEY (algorithm, robots, situation, run_index))")
        c.execute(
            "CREATE TABLE IF NOT EXISTS claims ("
            " algorithm TEXT NOT NULL, robots INTEGER NOT NULL, situation INTEGER NOT NULL,"
            " run_index INTEGER NOT NULL, owner TEXT NOT NULL, claimed_at REAL NOT NULL,"
            " PRIMARY KEY (algorithm, robots, situation, run_index))")
        self.owner = _owner()
        want = {"schema_version": SCHEMA_VERSION, "map": map_name, "map_hash": map_hash,
                "params_hash": params_hash, "code_version": code_version, "max_loops": max_loops}
        have = dict(c.execute("SELECT key, value FROM meta").fetchall())
        if not have:
            c.execute("BEGIN IMMEDIATE")
            c.executemany("INSERT OR IGNORE INTO meta VALUES (?, ?)", sorted(want.items()))
            c.execute("COMMIT")
            have = dict(c.execute("SELECT key, value FROM meta").fetchall())
        have.setdefault("max_loops", "none")  # databases written before the cap was pinned
        for key, value in want.items():
            if have.get(key) != value:
                what = {"schema_version": "database schema", "map": "map",
                        "map_hash": "map geometry", "params_hash": "parameters",
                        "code_version": "trisearch version",
                        "max_loops": "loop cap (--max-loops)"}[key]
                raise StoreError(
                    f"--db {self.path} holds runs of another {what} ({key} "
                    f"{have.get(key)!r}, this sweep {value!r}); nothing was changed: use "
                    f"another --db file")
        self.map_name, self.map_hash, self.params_hash = map_name, map_hash, params_hash
        self.code_version = code_version

    def record_engine(self, engine: str) -> None:
        """Note in ``meta`` (key ``engines``) which engine ran (part of) this sweep.  The
        engines give the same rows (the differential property), so both may add to one
        database; the record says which did."""
        c = self.conn
        try:
            c.execute("BEGIN IMMEDIATE")
            row = c.execute("SELECT value FROM meta WHERE key = 'engines'").fetchone()
            engines = set(row[0].split(",")) if row and row[0] else set()
            engines.add(engine)
            c.execute("INSERT OR REPLACE INTO meta VALUES ('engines', ?)",
                      (",".join(sorted(engines)),))
            c.execute("COMMIT")
        except sqlite3.DatabaseError as exc:
            if c.in_transaction:
                c.execute("ROLLBACK")
            raise _store_error(self.path, exc, "record the engine") from None

    def engines(self) -> list[str]:
        """The engines recorded by :meth:`record_engine`."""
        row = self.conn.execute("SELECT value FROM meta WHERE key = 'engines'").fetchone()
        return sorted(row[0].split(",")) if row and row[0] else []

    def done_keys(self) -> set[tuple[str, int, int, int]]:
        """Keys (algorithm, robots, situation, run_index) of the stored runs."""
        try:
            rows = self.conn.execute(
                "SELECT algorithm, robots, situation, run_index FROM runs").fetchall()
        except (sqlite3.DatabaseError, UnicodeDecodeError) as exc:
            raise StoreError(f"--db {shown_path(self.path)}: cannot read the runs "
                             f"({type(exc).__name__})") from None
        return {tuple(r) for r in rows}  # type: ignore[misc]

    def add(self, row: RunRow) -> None:
        """Store one run in its own transaction (a stored key is never overwritten)."""
        try:
            self.conn.execute("BEGIN IMMEDIATE")
            self.conn.execute(
                "INSERT OR IGNORE INTO runs VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
                (row.algorithm, row.robots, row.situation, row.run_index, self.map_name,
                 self.map_hash, self.params_hash, self.code_version, row.seed, row.loops,
                 row.seconds, row.collisions, row.targets_found, row.coverage,
                 int(row.terminated), row.wall_time))
            self.conn.execute("COMMIT")
        except sqlite3.OperationalError as exc:
            if self.conn.in_transaction:
                self.conn.execute("ROLLBACK")
            if "full" in str(exc).lower():
                raise StoreError(f"--db {self.path}: the disk is full; the runs stored so far "
                                 f"are kept, start the sweep again when there is space") from None
            raise _store_error(self.path, exc, "store a run") from None

    def add_many(self, rows: Sequence[RunRow]) -> None:
        """Store ``rows`` in one transaction (a stored key is never overwritten): for callers
        that finish runs faster than one fsync each (``smc``: a killed check loses at most
        the rows not yet added)."""
        if not rows:
            return
        try:
            self.conn.execute("BEGIN IMMEDIATE")
            self.conn.executemany(
                "INSERT OR IGNORE INTO runs VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
                [(r.algorithm, r.robots, r.situation, r.run_index, self.map_name,
                  self.map_hash, self.params_hash, self.code_version, r.seed, r.loops,
                  r.seconds, r.collisions, r.targets_found, r.coverage, int(r.terminated),
                  r.wall_time) for r in rows])
            self.conn.execute("COMMIT")
        except sqlite3.OperationalError as exc:
            if self.conn.in_transaction:
                self.conn.execute("ROLLBACK")
            raise _store_error(self.path, exc, "store runs") from None

    def claim(self, keys: Sequence[Key], limit: int) -> list[Key]:
        """Claim up to ``limit`` of ``keys`` (in their order) that are neither stored nor
        claimed by another live process; return them.  Claims of processes that are gone
        are taken over.  One transaction: two sweeps never claim the same run."""
        c, now = self.conn, time.time()
        try:
            c.execute("BEGIN IMMEDIATE")
            taken = {}
            for *key, owner, at in c.execute("SELECT * FROM claims").fetchall():
                if owner != self.owner and _alive(str(owner), float(at), now):
                    taken[tuple(key)] = owner
            done = {tuple(r) for r in c.execute(
                "SELECT algorithm, robots, situation, run_index FROM runs").fetchall()}
            mine = [k for k in keys if k not in done and k not in taken][:max(0, limit)]
            c.executemany("INSERT OR REPLACE INTO claims VALUES (?,?,?,?,?,?)",
                          [(*k, self.owner, now) for k in mine])
            c.execute("COMMIT")
        except sqlite3.DatabaseError as exc:
            if c.in_transaction:
                c.execute("ROLLBACK")
            raise _store_error(self.path, exc, "claim runs") from None
        return mine  # type: ignore[return-value]

    def claimed_elsewhere(self, keys: Iterable[Key]) -> dict[Key, str]:
        """Of ``keys``, those not stored that another live process has claimed: its owner."""
        now, wanted = time.time(), set(keys)
        try:
            rows = self.conn.execute("SELECT * FROM claims").fetchall()
        except sqlite3.DatabaseError as exc:
            raise _store_error(self.path, exc, "read the claims") from None
        done = self.done_keys()
        return {tuple(key): str(owner) for *key, owner, at in rows  # type: ignore[misc]
                if tuple(key) in wanted and tuple(key) not in done
                and owner != self.owner and _alive(str(owner), float(at), now)}

    def release(self) -> None:
        """Drop this process's claims (its runs are stored, or it stops)."""
        try:
            self.conn.execute("DELETE FROM claims WHERE owner = ?", (self.owner,))
        except sqlite3.DatabaseError:  # closing anyway: a stale claim is taken over later
            pass

    def rows(self, *, situation: int | None = None) -> list[RunRow]:
        """Stored runs, in key order."""
        sql = ("SELECT algorithm, robots, situation, run_index, seed, loops, seconds, collisions,"
               " targets_found, coverage, terminated, wall_time FROM runs")
        args: Iterable[object] = ()
        if situation is not None:
            sql += " WHERE situation = ?"
            args = (situation,)
        sql += " ORDER BY situation, algorithm, robots, run_index"
        try:
            found = self.conn.execute(sql, tuple(args)).fetchall()
        except (sqlite3.DatabaseError, UnicodeDecodeError) as exc:
            raise StoreError(f"--db {shown_path(self.path)}: cannot read the runs "
                             f"({type(exc).__name__})") from None
        return [_row(r, self.path) for r in found]

    def table(self) -> list[tuple[object, ...]]:
        """All stored result values except wall time (what must not depend on --jobs)."""
        return [(r.algorithm, r.robots, r.situation, r.run_index, r.seed, r.loops, r.seconds,
                 r.collisions, r.targets_found, r.coverage, r.terminated) for r in self.rows()]

    def close(self) -> None:
        self.conn.close()
