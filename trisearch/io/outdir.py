"""Output directories that never lose a file the program did not write.

A directory written by :func:`install_tree` holds a ledger, ``.trisearch-files``, listing each
file it wrote with its SHA-256.  A later run may replace those files (and remove the ones it no
longer writes) as long as they are unchanged.  Any other entry -- a file the user put there,
or one of ours the user edited, or a file not in the ledger that has one of our names -- is
*foreign*: without ``force`` the whole run is refused before anything is written; with
``force`` the foreign entries are left exactly as they are and only this program's own files
are replaced -- a run that would have to replace a foreign file is refused, with or without
``force``.  Nothing is ever deleted that is not listed, unchanged, in the ledger.  Targets that
are links, FIFOs, devices or read-only files are refused, never replaced.
A file the program keeps growing in place (``paper``'s resumable ``runs.sqlite``) is named in
``in_place``: listed in the ledger, it stays ours whatever its content.

>>> import tempfile, pathlib
>>> root = pathlib.Path(tempfile.mkdtemp())
>>> (root / "thesis.tex").write_text("mine")
4
>>> foreign_entries(root)
['thesis.tex']
>>> try:
...     prepare_out_dir(root, flag="--out")
... except InputError as exc:
...     print("refused:", "did not write" in str(exc))
refused: True
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import shutil
import stat
import tempfile
from collections.abc import Iterator
from pathlib import Path

from trisearch.errors import InputError
from trisearch.io.limits import bounded, shown_path
from trisearch.io.read import describe_os_error
from trisearch.io.write import default_mode, make_parents, read_only

__all__ = ["LEDGER", "build_dir", "foreign_entries", "install_tree", "prepare_out_dir"]

#: The ledger of the files trisearch wrote into an output directory.
LEDGER = ".trisearch-files"


def _lstat_mode(path: Path) -> int:
    try:
        return os.lstat(path).st_mode
    except OSError:
        return 0


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _ledger(out: Path) -> dict[str, str]:
    """``{relative path: sha256}`` of the ledger (empty when absent or unreadable)."""
    p = out / LEDGER
    try:
        if not stat.S_ISREG(os.lstat(p).st_mode) or os.lstat(p).st_size > 1 << 22:
            return {}
        data = json.loads(p.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    files = data.get("files") if isinstance(data, dict) else None
    if not isinstance(files, dict):
        return {}
    return {k: v for k, v in files.items() if isinstance(k, str) and isinstance(v, str)
            and not os.path.isabs(k) and ".." not in Path(k).parts}


def _own_unchanged(out: Path, ledger: dict[str, str]) -> set[str]:
    """Ledger entries that are still regular files with the recorded content."""
    own = set()
    for rel, digest in ledger.items():
        p = out / rel
        try:
            if stat.S_ISREG(os.lstat(p).st_mode) and _sha256(p) == digest:
                own.add(rel)
        except OSError:
            continue
    return own


def foreign_entries(out: str | Path, *, in_place: tuple[str, ...] = (),
                    written: tuple[str, ...] = ()) -> list[str]:
    """Entries under ``out`` that trisearch did not write (or that changed since), sorted;
    a file of ``in_place`` in the ledger is ours even when it changed, and so is one of
    ``written`` (written there by the running command)."""
    root = Path(out)
    ledger = _ledger(root)
    own = (_own_unchanged(root, ledger) | {LEDGER} | (set(in_place) & set(ledger))
           | set(written))
    foreign = []
    for dirpath, dirnames, filenames in os.walk(root):
        rel_dir = Path(dirpath).relative_to(root)
        for name in filenames + [d for d in dirnames if os.path.islink(Path(dirpath, d))]:
            rel = (rel_dir / name).as_posix()
            if rel not in own:
                foreign.append(rel)
    return sorted(foreign)


def prepare_out_dir(out: str | Path, *, flag: str, force: bool = False,
                    in_place: tuple[str, ...] = (), written: tuple[str, ...] = (),
                    reserved: tuple[str, ...] = ()) -> Path:
    """Check, before any work, that ``out`` can take this program's output; return it.

    A missing ``out`` has its missing parents created (``--out A/B`` makes ``A``).  Refused:
    an empty name, a path that exists and is not a directory, an unwritable parent, and
    (unless ``force``) a directory holding foreign entries.  A foreign file of ``in_place``
    is refused even with ``force``: the command would write into it; so is a foreign entry
    among ``reserved`` (names the command will write; one ending in ``/`` covers a whole
    directory), which the install would refuse to replace after the work.
    """
    text = str(out)
    if not text.strip():
        raise InputError(f"{flag}: empty directory name")
    root = Path(out)
    name = shown_path(text)
    parent = root.parent if str(root.parent) else Path(".")
    try:
        st = os.stat(root)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise InputError(f"{flag} {name}: cannot use ({describe_os_error(exc)})") from None
    if st is None:
        if not parent.is_dir():
            make_parents(parent, flag=flag)
        if not os.access(parent, os.W_OK | os.X_OK):
            raise InputError(f"{flag} {name}: directory {shown_path(parent)} is not writable")
        return root
    if not stat.S_ISDIR(st.st_mode):
        raise InputError(f"{flag} {name}: exists and is not a directory")
    if not os.access(root, os.W_OK | os.X_OK):
        raise InputError(f"{flag} {name}: directory is not writable")
    foreign = foreign_entries(root, in_place=in_place, written=written)
    grown = sorted(set(foreign) & set(in_place))
    if grown:
        raise InputError(f"{flag} {name}: {bounded(grown[0], 40)} there was not written by "
                         f"trisearch (it is not in {LEDGER}); move it away or choose another "
                         f"directory (--force does not help: it would be written into)")
    clash = [f for f in foreign if any(f == r or (r.endswith("/") and f.startswith(r))
                                       for r in reserved)]
    if clash:
        raise InputError(f"{flag} {name}: {bounded(clash[0], 40)} there was not written by "
                         f"trisearch (it is not in {LEDGER}, or changed since) and this command "
                         f"writes it: refusing to replace it, even with --force; move it away "
                         f"or choose another directory")
    if foreign and not force:
        raise InputError(f"{flag} {name}: holds {len(foreign)} file(s) trisearch did not "
                         f"write (e.g. {bounded(foreign[0], 40)}); choose a new or empty "
                         f"directory, or pass --force to replace only trisearch's own files")
    return root


@contextlib.contextmanager
def build_dir(out: str | Path) -> Iterator[Path]:
    """A private temporary directory beside ``out`` (removed afterwards) to build into."""
    root = Path(out)
    parent = root.parent if str(root.parent) else Path(".")
    tmp = Path(tempfile.mkdtemp(prefix=f".{root.name[:40]}.tmp-", dir=parent))
    try:
        yield tmp
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _plan(tmp: Path, root: Path, flag: str) -> list[str]:
    """The relative paths to install; refuse first if any target must not be replaced (a
    foreign file, whatever ``--force`` says, a link or a read-only file)."""
    ledger = _ledger(root) if root.is_dir() else {}
    own = _own_unchanged(root, ledger) if ledger else set()
    files = sorted(p.relative_to(tmp).as_posix() for p in tmp.rglob("*") if p.is_file())
    for rel in files:
        target = root / rel
        for up in [*reversed(Path(rel).parents[:-1]), Path(rel)]:
            try:
                st = os.lstat(root / up)
            except FileNotFoundError:
                break
            is_last = up == Path(rel)
            if (not is_last and not stat.S_ISDIR(st.st_mode)) or (
                    is_last and not stat.S_ISREG(st.st_mode)):
                raise InputError(f"{flag} {shown_path(target)}: exists and is not a "
                                 f"regular {'file' if is_last else 'directory'}; refusing to "
                                 f"replace it")
            if is_last and rel not in own:
                raise InputError(f"{flag} {shown_path(target)}: a file trisearch did not "
                                 f"write (it is not in {LEDGER}, or changed since); refusing "
                                 f"to replace it, even with --force: move it away")
            if is_last and read_only(root / rel, st):
                raise InputError(f"{flag} {shown_path(target)}: exists and is read-only; "
                                 f"refusing to replace it")
    return files


def install_tree(tmp: str | Path, out: str | Path, *, flag: str, force: bool = False,
                 in_place: tuple[str, ...] = ()) -> None:
    """Move every file built in ``tmp`` into ``out``, one atomic rename per file.

    Files of an earlier run that this run does not write are removed only when they are in
    the ledger and unchanged; everything else in ``out`` stays as it is.  The files of
    ``in_place`` that this run wrote directly into ``out`` are recorded in the ledger as they
    are now, and never removed.
    """
    src, root = Path(tmp), Path(out)
    prepare_out_dir(root, flag=flag, force=force, in_place=in_place, written=in_place)
    files = _plan(src, root, flag)
    old = _ledger(root) if root.is_dir() else {}
    stale = _own_unchanged(root, old) - set(files) - set(in_place) if old else set()
    try:
        root.mkdir(mode=default_mode(directory=True), exist_ok=True)
        digests = {}
        for rel in files:
            (root / rel).parent.mkdir(mode=default_mode(directory=True), parents=True,
                                      exist_ok=True)
            os.chmod(src / rel, default_mode())
            digests[rel] = _sha256(src / rel)
            os.replace(src / rel, root / rel)
        for rel in stale:
            with contextlib.suppress(OSError):
                (root / rel).unlink()
        for rel in in_place:
            if stat.S_ISREG(_lstat_mode(root / rel)):
                digests[rel] = _sha256(root / rel)
        ledger = json.dumps({"written_by": "trisearch", "files": digests}, indent=1,
                            sort_keys=True)
        tmp_ledger = src / LEDGER
        tmp_ledger.write_text(ledger + "\n", encoding="utf-8")
        os.chmod(tmp_ledger, default_mode())
        os.replace(tmp_ledger, root / LEDGER)
    except OSError as exc:
        raise InputError(f"{flag} {shown_path(root)}: cannot write "
                         f"({describe_os_error(exc)})") from None
