"""Arguments shared by the subcommands: the map, the parameters, output switches."""

from __future__ import annotations

import argparse
from pathlib import Path

from trisearch.accessibility import DEFAULT_MAX_VERTICES
from trisearch.errors import InputError
from trisearch.maps import BUILTIN_MAPS, SearchMap, load_builtin, load_map
from trisearch.params import PARAM_DOCS, Params

__all__ = ["PLOT_SUFFIXES", "add_map_arguments", "add_param_arguments",
           "add_start_target_arguments", "check_output_file", "command_line", "map_from_args",
           "param_flags", "params_from_args", "starts_targets_from_args"]

_FLAG_PARAMS = ("a", "r_rob", "e", "r_safe", "r_st", "r_so", "r_c", "t_c")


def add_map_arguments(parser: argparse.ArgumentParser) -> None:
    """``MAP`` (a .geojson, .wkt or ROS .yaml file) or ``--builtin NAME``."""
    parser.add_argument("map", nargs="?", metavar="MAP",
                        help="map file: .geojson/.json, .wkt, or ROS map_server .yaml")
    parser.add_argument("--builtin", metavar="NAME", choices=sorted(BUILTIN_MAPS),
                        help=f"use a built-in map instead: {', '.join(sorted(BUILTIN_MAPS))}")
    parser.add_argument("--max-vertices", type=int, default=DEFAULT_MAX_VERTICES, metavar="N",
                        help="refuse maps needing more grid vertices than N (an estimate over the "
                        "bounding box; default 2000000, room for 10^6 accessible vertices)")


def add_param_arguments(parser: argparse.ArgumentParser) -> None:
    """``--config FILE.toml`` and one flag per parameter (``--a``, ``--r-rob`` ...)."""
    group = parser.add_argument_group(
        "parameters", "defaults: see `trisearch params`; a flag overrides --config")
    group.add_argument("--config", metavar="FILE.toml", type=Path,
                       help="TOML file of parameters (top-level keys or a [params] table)")
    for name in _FLAG_PARAMS:
        group.add_argument(f"--{name.replace('_', '-')}", dest=f"param_{name}", type=float,
                           metavar="X", help=PARAM_DOCS[name])
    group.add_argument("--bfs-budget", dest="param_max_bfs_checks", metavar="N|auto|none",
                       help="BFS budget (Def. 2.4, §3.2): auto (default, the paper's rule) = "
                       "floor((t_c - t_p) * check_rate) = 10 checks in the choose phase, then "
                       "floor(T * check_rate) more in a movement phase of T s for an unfinished "
                       "search (trisearch params shows it); an integer N >= 1 = N checks per "
                       "loop in all; or none = unbounded")


def _bfs_budget(text: str) -> int | str:
    """``--bfs-budget`` value: a positive integer, ``auto`` or ``none`` (else InputError)."""
    if text.lower() in ("auto", "none"):
        return text.lower()
    try:
        value = int(text)
    except ValueError:
        raise InputError(f"--bfs-budget: expected a positive integer, auto or none, got "
                         f"{text[:40]!r}") from None
    if value < 1:
        raise InputError(f"--bfs-budget must be >= 1, got {value}")
    return value


def map_from_args(args: argparse.Namespace) -> SearchMap:
    """Load the map named by ``MAP`` or ``--builtin`` (exactly one of them)."""
    if bool(args.map) == bool(args.builtin):
        raise InputError("give exactly one of MAP or --builtin NAME")
    if getattr(args, "max_vertices", 1) < 1:
        raise InputError(f"--max-vertices must be >= 1, got {args.max_vertices}")
    return load_builtin(args.builtin) if args.builtin else load_map(args.map)


def param_flags(args: argparse.Namespace) -> list[str]:
    """The parameter arguments given on the command line (``--config`` and per-parameter
    flags), as arguments that reproduce them; empty when none was given."""
    out: list[str] = []
    if getattr(args, "config", None):
        out += ["--config", str(args.config)]
    for name in _FLAG_PARAMS:
        value = getattr(args, f"param_{name}", None)
        if value is not None:
            out += [f"--{name.replace('_', '-')}", f"{value:g}"]
    budget = getattr(args, "param_max_bfs_checks", None)
    if budget is not None:
        out += ["--bfs-budget", str(budget)]
    return out


def params_from_args(args: argparse.Namespace) -> Params:
    """Parameters from ``--config`` then the per-parameter flags."""
    params = Params.from_toml(args.config) if getattr(args, "config", None) else Params()
    overrides = {n: getattr(args, f"param_{n}", None) for n in _FLAG_PARAMS}
    budget = getattr(args, "param_max_bfs_checks", None)
    if budget is not None:
        params = Params.from_mapping({**params.to_dict(),
                                      "max_bfs_checks": _bfs_budget(str(budget))})
    return params.replace(**overrides)


def command_line(args: argparse.Namespace) -> str:
    """The command that was run, as a shell line (for reports)."""
    import shlex

    return "trisearch " + shlex.join(getattr(args, "argv", []) or [])


#: The picture formats every ``--plot`` accepts (what matplotlib writes without extras).
PLOT_SUFFIXES = (".png", ".pdf", ".svg", ".jpg", ".jpeg", ".eps", ".ps", ".tif", ".tiff")


def check_output_file(path: str | Path | None, flag: str, *,
                      suffixes: tuple[str, ...] | None = None) -> None:
    """Refuse, before any work is done, an output file that cannot or must not be written
    (see :func:`trisearch.io.check_output_file`: links, FIFOs and devices are never
    replaced), or whose suffix is not among ``suffixes``."""
    from trisearch.io import check_output_file as _check

    if path is None:
        return
    _check(path, flag)
    if suffixes and Path(path).suffix.lower() not in suffixes:
        raise InputError(f"{flag} {str(path)[:200]}: unknown picture format "
                         f"{Path(path).suffix[:20]!r}; use one of {', '.join(suffixes)}")


# -- starts and targets on any map (issue 12) ------------------------------------------------


def _point(text: str) -> tuple[float, float]:
    """``X,Y`` in metres as a pair of finite floats (argparse type)."""
    import math

    parts = text.split(",")
    try:
        x, y = (float(v) for v in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected X,Y in metres, got {text[:40]!r}") from None
    if not (math.isfinite(x) and math.isfinite(y)):
        raise argparse.ArgumentTypeError(f"X,Y must be finite numbers, got {text[:40]!r}")
    from trisearch.io.limits import MAX_COORDINATE

    if max(abs(x), abs(y)) > MAX_COORDINATE:
        raise argparse.ArgumentTypeError(f"X,Y must lie within {MAX_COORDINATE:g} m, got "
                                         f"{text[:40]!r}")
    return (x, y)


def add_start_target_arguments(parser: argparse.ArgumentParser) -> None:
    """``--start X,Y`` and ``--target X,Y`` (each repeatable, metres, map frame)."""
    parser.add_argument("--start", action="append", type=_point, metavar="X,Y",
                        help="a robot's start in metres (repeatable, robot i takes the i-th); "
                        "replaces the map's starts; each is moved to the nearest grid vertex "
                        "(the first is the grid origin unless the map fixes one); write "
                        "--start=X,Y when X is negative")
    parser.add_argument("--target", action="append", type=_point, metavar="X,Y",
                        help="a target in metres (repeatable; --target=X,Y when X is "
                        "negative); replaces the map's targets")


def starts_targets_from_args(
    args: argparse.Namespace, search_map: SearchMap, params: Params
) -> SearchMap:
    """The map with the starts and targets of ``--start`` / ``--target``, if given.

    Starts are snapped to the nearest vertex of the map's grid of side ``params.a``; on a ROS
    map file the free component holding the first start is the one loaded (so V_a is the
    component of the starts).  Points outside A_d are bad input (:class:`MapError`).
    """
    from trisearch.grid import TriGrid

    starts = getattr(args, "start", None) or []
    targets = getattr(args, "target", None) or []
    if not starts and not targets:
        return search_map
    if starts and search_map.raster_resolution is not None and getattr(args, "map", None):
        from trisearch.maps import load_rosmap

        search_map = load_rosmap(args.map, start=starts[0]).with_(targets=search_map.targets)
    changes: dict[str, object] = {}
    if starts:
        origin = search_map.grid_origin or starts[0]
        grid = TriGrid(a=params.a, origin=(float(origin[0]), float(origin[1])),
                       orientation=search_map.grid_orientation)
        changes["starts"] = tuple(grid.point(grid.nearest_vertex(x, y)) for x, y in starts)
    if targets:
        changes["targets"] = tuple(targets)
    return search_map.with_(**changes).validate()
