"""Domain exceptions.  The CLI turns :class:`InputError` into one line on stderr and exit 2."""

from __future__ import annotations

__all__ = ["InputError", "MapError", "TooLargeError"]


class InputError(ValueError):
    """Bad input from a user: a file, a parameter, a flag.  The message says what and where."""


class MapError(InputError):
    """A map file or geometry that cannot be used (unparsable, invalid, empty...)."""


class TooLargeError(InputError):
    """A map that would need more grid vertices than the configured limit."""
