"""``verify MAP --out DIR``: counterexamples and worst cases published through the output ledger.

Everything a verification writes (``counterexamples/<property>-<hash>/``,
``worst/<label>-<hash>/``) is built in a private directory beside ``DIR``
(:func:`trisearch.io.build_dir`) and moved in at the end by :func:`publish`, through the ledger
of :mod:`trisearch.io.outdir` (``DIR/.trisearch-files``).  So:

* a ``DIR`` holding files trisearch did not write is refused before any work
  (:func:`prepare`), unless ``--force``;
* a file trisearch did not write (or that changed since) is never deleted or replaced, with or
  without ``--force``, even inside a counterexample folder and even when it has one of our
  names: a run that would write over one is refused, naming it;
* an existing file that cannot be written (read-only) is refused, not replaced;
* our own unchanged files of an earlier run that this run does not write are removed, so
  ``DIR`` holds the last run's findings (plus, with ``--force``, whatever else was there).
"""

from __future__ import annotations

import os
from pathlib import Path

from trisearch.errors import InputError
from trisearch.io import bounded, foreign_entries, install_tree, prepare_out_dir, shown_path

__all__ = ["prepare", "publish"]

FLAG = "--out"


def prepare(out: Path, *, force: bool = False) -> Path:
    """Refuse, before any work, an ``out`` that is not a usable directory, or that holds
    files trisearch did not write (unless ``force``)."""
    if not force and out.is_dir() and not out.is_symlink():
        foreign = foreign_entries(out)
        if foreign:
            raise InputError(f"{FLAG} {shown_path(out)}: holds {len(foreign)} file(s) "
                             f"trisearch did not write (or that changed since), e.g. "
                             f"{bounded(foreign[0], 80)}; choose a new or empty directory, or "
                             f"pass --force to write beside them (they are never replaced)")
    return prepare_out_dir(out, flag=FLAG, force=force)


def _built(tmp: Path) -> list[str]:
    return sorted(p.relative_to(tmp).as_posix() for p in tmp.rglob("*") if p.is_file())


def _read_only(path: Path) -> bool:
    """An existing file no one may write (no write bit; or not writable by this user)."""
    try:
        mode = os.lstat(path).st_mode
    except FileNotFoundError:
        return False
    return not mode & 0o222 or not os.access(path, os.W_OK)


def publish(tmp: Path, out: Path, *, force: bool = False) -> None:
    """Move the files built in ``tmp`` into ``out`` (module doc); nothing when none was built.

    Raises :class:`InputError` (and writes nothing) when a file to write would replace one
    trisearch did not write, or a read-only one."""
    files = _built(tmp)
    if not files:
        return
    if out.is_dir():
        foreign = set(foreign_entries(out))
        clash = [f for f in files if f in foreign]
        if clash:
            raise InputError(f"{FLAG} {shown_path(out)}: {bounded(clash[0], 80)} there was not "
                             f"written by trisearch (or changed since); it is never replaced, "
                             f"even with --force: move it away or choose another directory "
                             f"(nothing was written)")
        locked = [f for f in files if _read_only(out / f)]
        if locked:
            raise InputError(f"{FLAG} {shown_path(out)}: {bounded(locked[0], 80)} there is "
                             f"read-only; refusing to replace it (nothing was written)")
    install_tree(tmp, out, flag=FLAG, force=force)
