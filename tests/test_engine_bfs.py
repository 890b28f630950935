"""§3.2 and Def. 2.4: the breadth-first route, its father nodes and the check budget."""

from __future__ import annotations

import networkx as nx

from trisearch.algorithm.bfs import bfs_route, start_bfs
from trisearch.grid import TriGrid


def grid_adjacency(cols: int, rows: int, holes=()) -> dict:
    verts = {v for v in TriGrid().rectangle(cols, rows) if v not in set(holes)}
    return {v: tuple(w for w in TriGrid.neighbours(v) if w in verts) for v in verts}


def test_route_is_a_shortest_path_to_a_nearest_unvisited_vertex() -> None:
    adj = grid_adjacency(8, 5, holes=[(3, 0), (2, 1), (2, 2), (1, 3)])  # a wall
    g = nx.Graph((v, w) for v, ws in adj.items() for w in ws)
    start = (0, 0)
    unvisited = {(5, 2), (6, 0), (-1, 4)}
    visited = set(adj) - unvisited
    res = bfs_route(start, adj[start], visited, adj)
    assert res.status == "found"
    route = res.route
    assert route[-1] in unvisited
    # consecutive, along accessible edges, through visited vertices only
    chain = (start, *route)
    assert all(b in adj[a] for a, b in zip(chain, chain[1:], strict=False))
    assert all(v in visited for v in route[:-1])
    # fewest steps: equal to the graph distance to the nearest unvisited vertex
    lengths = nx.single_source_shortest_path_length(g, start)
    assert len(route) == min(lengths[u] for u in unvisited)


def test_father_nodes_one_per_vertex_and_route_follows_them() -> None:
    adj = grid_adjacency(5, 3)
    start = (0, 0)
    visited = set(adj) - {(4, 0)}
    res = bfs_route(start, adj[start], visited, adj)
    assert res.route == ((1, 0), (2, 0), (3, 0), (4, 0))
    progress = start_bfs(start, adj[start])
    assert progress.father[start] is None
    assert all(progress.father[w] == start for w in adj[start])


def test_breadth_one_is_the_free_neighbours_only() -> None:
    adj = grid_adjacency(5, 1)
    visited = set(adj) - {(4, 0)}
    # the only way east is through (1, 0); if it is not free there is no route
    assert bfs_route((0, 0), (), visited, adj).status == "none"
    assert bfs_route((2, 0), ((1, 0),), visited, adj).status == "none"
    assert bfs_route((2, 0), ((3, 0),), visited, adj).route == ((3, 0), (4, 0))


def test_budget_incomplete_then_resumed_gives_the_same_route() -> None:
    adj = grid_adjacency(10, 4)
    start = (0, 0)
    visited = set(adj) - {(9, 0)}
    full = bfs_route(start, adj[start], visited, adj)
    assert full.status == "found"
    progress, loops, total = None, 0, 0
    while True:
        loops += 1
        res = bfs_route(start, adj[start], visited, adj, budget=4, progress=progress)
        total += res.checks
        assert res.checks <= 4
        if res.status == "found":
            break
        assert res.status == "incomplete" and res.route == ()  # Def. 2.4: |V_r| = 0
        progress = res.progress
    assert res.route == full.route
    assert total == full.checks and loops == -(-full.checks // 4)


def test_no_unvisited_vertex_means_no_route() -> None:
    adj = grid_adjacency(3, 3)
    assert bfs_route((0, 0), adj[(0, 0)], set(adj), adj).status == "none"


def test_resumed_search_restarts_when_the_free_first_steps_changed() -> None:
    """Def. 2.4 resume vs §3.2 shortest route: a search started while a neighbour was blocked
    is not resumed once that neighbour is free again (it could miss the shortest route)."""
    from trisearch.algorithm.choose import ChoiceView, choose
    from trisearch.algorithm.variants import get_variant

    adj = grid_adjacency(8, 1)  # a path (0,0)..(7,0)
    start = (3, 0)
    visited = set(adj) - {(0, 0), (7, 0)}
    # started when only (4, 0) was free: the search heads right
    stale = bfs_route(start, ((4, 0),), visited, adj, budget=1).progress
    assert stale is not None and stale.first == ((4, 0),)
    view = ChoiceView(position=start, free=((4, 0), (2, 0)), visited=visited, adjacency=adj,
                      flag=True, progress=stale)
    c = choose(view, get_variant("s3"))
    assert c.branch == "route" and c.support == ((2, 0),)  # (0,0) is 3 steps, (7,0) is 4
