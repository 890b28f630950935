"""The one draw scheme: every random choice is a pure function of (seed, loop, robot, stream).

Both engines (the reference :mod:`trisearch.algorithm` and :mod:`trisearch.baselines`, and the
compiled :mod:`trisearch.kernel`) take their randomness from here, so that "the same run" can be
checked loop by loop, and a run does not depend on the machine, the process count, the order in
which robots are simulated or on how many draws another robot made.

The scheme (counter-based, SplitMix64 finaliser of Steele, Lea and Flood 2014):

    h = mix(seed);  h = mix(h ^ loop);  h = mix(h ^ robot);  h = mix(h ^ stream)

with ``mix(z) = splitmix64(z)`` on unsigned 64-bit integers.  From ``h``:

* :func:`draw_index` ``(…, n)`` = ``h mod n``, a uniform index in ``range(n)`` (bias below
  ``n / 2**64``); no draw is needed when ``n == 1`` (the function then returns 0 without hashing);
* :func:`draw_uniform` = ``(h >> 11) * 2**-53``, a uniform float in [0, 1) with 53 random bits.

``stream`` separates the draws of one robot in one loop (for S1-S3 only stream 0 is used: one
draw per robot and loop, over the options of eq. (1); the baselines use streams for direction
and flight length).  Faults (:mod:`trisearch.algorithm.faults`, off by default) draw from
streams at and above 2**32: robot i's failure in loop k from ``2**32``, the loss of its
position, map and choice messages to robot j from ``2 * 2**32 + j``, ``3 * 2**32 + j`` and
``4 * 2**32 + j`` -- so a run with faults draws its choices exactly as the same run without.
``seed`` must be an integer in [0, 2**63).

>>> draw_index(1, 0, 0, 6) == draw_index(1, 0, 0, 6)
True
>>> 0 <= draw_uniform(7, 3, 2, 1) < 1
True
"""

from __future__ import annotations

from trisearch.errors import InputError

__all__ = ["MAX_SEED", "check_seed", "draw_hash", "draw_index", "draw_uniform", "splitmix64"]

_M = (1 << 64) - 1
MAX_SEED = (1 << 63) - 1  #: the largest seed accepted


def splitmix64(z: int) -> int:
    """The SplitMix64 output function of ``z`` (unsigned 64-bit arithmetic)."""
    z = (z + 0x9E3779B97F4A7C15) & _M
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _M
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _M
    return z ^ (z >> 31)


def draw_hash(seed: int, loop: int, robot: int, stream: int = 0) -> int:
    """The 64-bit hash ``h`` of (seed, loop, robot, stream) (module docstring)."""
    h = splitmix64(seed & _M)
    h = splitmix64(h ^ (loop & _M))
    h = splitmix64(h ^ (robot & _M))
    return splitmix64(h ^ (stream & _M))


def draw_index(seed: int, loop: int, robot: int, n: int, stream: int = 0) -> int:
    """A uniform index in ``range(n)`` for robot ``robot`` in loop ``loop``."""
    if n <= 1:
        return 0
    return draw_hash(seed, loop, robot, stream) % n


def draw_uniform(seed: int, loop: int, robot: int, stream: int = 0) -> float:
    """A uniform float in [0, 1) for robot ``robot`` in loop ``loop``."""
    return (draw_hash(seed, loop, robot, stream) >> 11) * (1.0 / 9007199254740992.0)


def check_seed(seed: object, *, name: str = "seed") -> int:
    """``seed`` as an int in [0, 2**63), or :class:`InputError` naming it."""
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed <= MAX_SEED:
        shown = repr(seed) if len(repr(seed)) <= 40 else repr(seed)[:40] + "..."
        raise InputError(f"{name} must be an integer in [0, 2**63), got {shown}")
    return seed
