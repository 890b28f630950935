"""S1, S2, S3 (and two deliberately different forms of S3) as choices of the choose rule.

=================  ==========  =====  =======  ===========================================
name               repulsion   BFS    ordered  notes
=================  ==========  =====  =======  ===========================================
``s1``             no          no     yes      [Yang, 2016]: unvisited first, else c_v
``s2``             Def. 2.3    no     yes      [Yang, 2017d]: S1 + repulsion
``s3``             Def. 2.3    §3.2   yes      the paper's algorithm, head-on wait "fixed"
``s3-literal``     Def. 2.3    §3.2   yes      head-on wait as written: wait for the route
``s3-unordered``   Def. 2.3    §3.2   NO       broken on purpose: robots choose without
                                               seeing earlier choices (property suites must
                                               catch the collisions)
=================  ==========  =====  =======  ===========================================

``head_on`` says what a robot on a BFS route does when the next route vertex is not free
(occupied by a robot it senses, or chosen by a higher-priority neighbour):

* ``"literal"``: it waits (stays, keeps the route and f = 1), as eq. (1) reads: the route is
  complete, |V_r| != 0, but c_r,i cannot be taken.  Two robots meeting head-on in a
  one-vertex-wide passage may then wait for each other forever.  When no unvisited vertex is
  reachable it stays.
* ``"fixed"`` (default): it plans again from its *free* sensing neighbours; if no unvisited
  vertex is reachable that way it takes a uniformly random free visited neighbour (c_v), which
  breaks symmetric deadlocks with probability 1.
"""

from __future__ import annotations

from dataclasses import dataclass

from trisearch.errors import InputError

__all__ = ["HEAD_ON_MODES", "VARIANTS", "Variant", "get_variant"]

HEAD_ON_MODES = ("fixed", "literal")


@dataclass(frozen=True)
class Variant:
    """Options of the choose rule and the loop (see module docstring)."""

    name: str
    repulsion: bool = True  # Def. 2.3 when there are communication neighbours
    bfs: bool = True  # §3.2 escape from visited areas
    ordered: bool = True  # §3.1 step 4: wait for higher-priority choices (False = broken)
    head_on: str = "fixed"

    def __post_init__(self) -> None:
        if self.head_on not in HEAD_ON_MODES:
            raise InputError(f"variant head_on must be one of {HEAD_ON_MODES}, "
                             f"got {self.head_on!r}")


VARIANTS: dict[str, Variant] = {
    "s1": Variant("s1", repulsion=False, bfs=False),
    "s2": Variant("s2", repulsion=True, bfs=False),
    "s3": Variant("s3", repulsion=True, bfs=True),
    "s3-literal": Variant("s3-literal", repulsion=True, bfs=True, head_on="literal"),
    "s3-unordered": Variant("s3-unordered", repulsion=True, bfs=True, ordered=False),
}


def get_variant(algorithm: str | Variant) -> Variant:
    """A :class:`Variant` by name (``s1``, ``s2``, ``s3``, ...), or the variant itself."""
    if isinstance(algorithm, Variant):
        return algorithm
    try:
        return VARIANTS[str(algorithm).lower()]
    except KeyError:
        raise InputError(f"unknown algorithm {algorithm!r}; choose one of "
                         f"{', '.join(VARIANTS)}") from None
