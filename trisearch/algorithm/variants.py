"""S1, S2, S3 and named variants of S3 as choices of the choose rule.

``s3`` is the paper's algorithm as written (eq. (1), Figure 4, §3.2); every deviation of ours is
a named variant, so that its effect can be measured (``trisearch deviations``):

====================  =========  =====  =======  ========  ======  ================================
name                  repulsion  BFS    ordered  head_on   ties    notes
====================  =========  =====  =======  ========  ======  ================================
``s1``                no         no     yes      --        --      [Yang, 2016]: unvisited first,
                                                                   else c_v
``s2``                Def. 2.3   no     yes      --        --      [Yang, 2017d]: S1 + repulsion
``s3``                Def. 2.3   §3.2   yes      wait      random  **the paper's algorithm**
``s3-replan``         Def. 2.3   §3.2   yes      replan    random  OUR fix of the head-on wait
``s3-first-tie``      Def. 2.3   §3.2   yes      wait      first   BFS ties in lattice order
``s3-v1``             Def. 2.3   §3.2   yes      replan    first   the first version's default
``s3-choose-budget``  Def. 2.3   §3.2   yes      wait      random  our first versions' budget rule:
                                                                   checks only in t_c - t_p, breadth
                                                                   1 counted
``s3-unordered``      Def. 2.3   §3.2   NO       wait      random  broken on purpose: robots
                                                                   choose without seeing earlier
                                                                   choices (suites must catch it)
``s3-robust``         Def. 2.3   §3.2   yes      wait, L   random  OUR extension for robots that
                                                                   stop (algorithm/robust.py):
                                                                   silent obstacles blocked after
                                                                   L loops, waits end after L
====================  =========  =====  =======  ========  ======  ================================

``silent_loops`` (L, 0 = off, the paper) switches on the two rules of :mod:`trisearch.algorithm.
robust` (``s3-robust``, not the paper's): a vertex held by a robot obstacle that has sent no
position for L loops is treated as blocked, and a robot that has waited L loops on its route
replans.  Default :data:`SILENT_LOOPS` (reason there).

``head_on`` says what a robot on a BFS route does when the next route vertex is not free
(occupied by a robot it senses, or chosen by a higher-priority neighbour):

* ``"wait"`` (the paper): it stays, keeps the route and f = 1, as eq. (1) reads: the route is
  complete, |V_r| != 0, but c_r,i cannot be taken this loop.  When no unvisited vertex is
  reachable through its free neighbours it stays (the last case of eq. (1)).  Two robots
  meeting head-on in a one-vertex-wide passage may wait for each other forever: whether such a
  state is *reachable* is the Theorem 3.1 trap hunt (README findings, spec "Theorem 3.1").
* ``"replan"`` (ours): it plans again from its *free* sensing neighbours; if no unvisited
  vertex is reachable that way it takes a uniformly random free visited neighbour (c_v), which
  breaks symmetric head-on waits with probability 1 -- but with a finite BFS budget it can
  livelock: searches restart whenever the free first steps change, and two robots can keep
  changing each other's (reports/counterexamples/markov-s3-replan-livelock, P(absorbed) 0.9913).

``ties`` says how the BFS breaks ties among equally near unvisited vertices (bfs.py):
``"random"`` (the paper's stated preference for random choice among equal options, §3.2) or
``"first"`` (the first one checked, lattice order).

The BFS time budget (Def. 2.4, t_c - t_p) is a parameter, not a variant: ``Params.bfs_budget``.
``move_search`` says whether a robot whose search is unfinished at t_c - t_p goes on checking
during the loop's movement phase at the same rate (§3.2: "in the movement step it will continue
its calculation until the next loop k+1"; ``Params.move_checks``): yes in the paper's ``s3``; no in
``s3-choose-budget``, the budget rule of our first versions: t_c - t_p checks per loop, and the
breadth-1 neighbours counted as checks (``breadth_one_checks``; the paper: "As the sensing
neighbors are visited, the breadth is increased to 2", so they cost nothing in ``s3``).
"""

from __future__ import annotations

from dataclasses import dataclass

from trisearch.errors import InputError

__all__ = ["HEAD_ON_MODES", "S3_DEVIATIONS", "SILENT_LOOPS", "TIE_MODES", "VARIANTS", "Variant",
           "get_variant"]

HEAD_ON_MODES = ("wait", "replan")
TIE_MODES = ("random", "first")
#: L of ``s3-robust`` (algorithm/robust.py): loops of silence before a sensed robot obstacle's
#: vertex is treated as blocked, and loops of waiting on a route before a replan.  Why 5: a
#: working robot within r_so <= r_c is heard every loop, so without message loss no L blocks a
#: working robot; with message loss P a robot standing still beside another looks silent for L
#: loops with probability P^L (0.3^5 = 0.24 %), while each stopped robot costs about L loops of
#: waiting -- small beside the hundreds of loops of a search on the built-in maps.
SILENT_LOOPS = 5


@dataclass(frozen=True)
class Variant:
    """Options of the choose rule and the loop (see module docstring)."""

    name: str
    repulsion: bool = True  # Def. 2.3 when there are communication neighbours
    bfs: bool = True  # §3.2 escape from visited areas
    ordered: bool = True  # §3.1 step 4: wait for higher-priority choices (False = broken)
    head_on: str = "wait"
    ties: str = "random"
    move_search: bool = True  # §3.2: the BFS goes on through the movement phase
    breadth_one_checks: bool = False  # ours, first versions: breadth 1 counted as checks
    silent_loops: int = 0  # L of s3-robust (ours, algorithm/robust.py); 0: off (the paper)

    def __post_init__(self) -> None:
        if self.head_on not in HEAD_ON_MODES:
            raise InputError(f"variant head_on must be one of {HEAD_ON_MODES}, "
                             f"got {self.head_on!r:.40}")
        if self.ties not in TIE_MODES:
            raise InputError(f"variant ties must be one of {TIE_MODES}, got {self.ties!r:.40}")
        L = self.silent_loops
        if isinstance(L, bool) or not isinstance(L, int) or not 0 <= L <= 10_000:
            raise InputError(f"variant silent_loops must be an integer in [0, 10000], got "
                             f"{L!r:.40}")
        if L and (self.head_on != "wait" or not self.bfs):
            raise InputError("variant silent_loops needs the BFS and head_on 'wait'")

    @property
    def robust(self) -> bool:
        """Whether the rules of algorithm/robust.py are on (``silent_loops`` > 0)."""
        return self.silent_loops > 0


VARIANTS: dict[str, Variant] = {
    "s1": Variant("s1", repulsion=False, bfs=False),
    "s2": Variant("s2", repulsion=True, bfs=False),
    "s3": Variant("s3", repulsion=True, bfs=True),
    "s3-replan": Variant("s3-replan", head_on="replan"),
    "s3-first-tie": Variant("s3-first-tie", ties="first"),
    "s3-v1": Variant("s3-v1", head_on="replan", ties="first"),
    "s3-choose-budget": Variant("s3-choose-budget", move_search=False, breadth_one_checks=True),
    "s3-unordered": Variant("s3-unordered", repulsion=True, bfs=True, ordered=False),
    "s3-robust": Variant("s3-robust", silent_loops=SILENT_LOOPS),
}

#: The variants that are not deliberately broken (for sweeps and the deviation table).
S3_DEVIATIONS = ("s3-replan", "s3-first-tie", "s3-v1", "s3-choose-budget")


def get_variant(algorithm: str | Variant) -> Variant:
    """A :class:`Variant` by name (``s1``, ``s2``, ``s3``, ...), or the variant itself."""
    if isinstance(algorithm, Variant):
        return algorithm
    try:
        return VARIANTS[str(algorithm).lower()]
    except KeyError:
        raise InputError(f"unknown algorithm {str(algorithm)[:40]!r}; choose one of "
                         f"{', '.join(VARIANTS)}") from None
