"""Who holds a store's lock (io/sqlite.holders_in): the ``/proc/locks`` lines are read the
same on every machine, whatever other processes lock meanwhile (the coverage of this code
used to depend on them)."""

from __future__ import annotations

from trisearch.io.sqlite import holders_in

DB = "fd:01:1234"
LINES = [
    "1: POSIX  ADVISORY  READ  300 fd:01:1234 0 EOF",
    "2: POSIX  ADVISORY  WRITE 500 fd:01:1234 1073741824 1073741824",
    "2: -> POSIX  ADVISORY  WRITE 600 fd:01:1234 0 EOF",  # a waiter, not a holder
    "3: FLOCK  ADVISORY  WRITE 700 fd:01:9999 0 EOF",  # another file
    "4: POSIX  ADVISORY  READ  x12 fd:01:1234 0 EOF",  # a pid that is not a number
    "5: POSIX  ADVISORY",  # cut short
    "6: POSIX  ADVISORY  READ  500 fd:01:1234 0 EOF",  # the writer again, reading too
    "7: POSIX  ADVISORY  WRITE 42 fd:01:1234 0 EOF",  # this process
    "8: POSIX  ADVISORY  READ  200 fd:01:1234 0 EOF",
]


def test_writers_first_then_readers_by_pid() -> None:
    assert holders_in(LINES, {DB}, own_pid=42) == [500, 200, 300]


def test_this_process_waiters_and_other_files_are_left_out() -> None:
    assert holders_in(LINES, {"fd:01:9999"}, own_pid=42) == [700]
    assert holders_in(LINES, {DB}, own_pid=500) == [42, 200, 300]
    assert holders_in(LINES, set(), own_pid=42) == []
    assert holders_in([], {DB}, own_pid=42) == []
