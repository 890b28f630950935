"""``trisearch params``: print the parameters, their defaults and where they come from."""

from __future__ import annotations

import argparse
import json
import math

from trisearch.algorithm.motion import profile_time
from trisearch.cli.common import add_param_arguments, params_from_args
from trisearch.cli.progress import add_quiet_argument
from trisearch.params import PARAM_DOCS, PARAM_SOURCES, Params

__all__ = ["budget_rule", "register", "sources"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("params", help="show the parameters (defaults, or after --config/flags)",
                       description="Print every parameter with its value and meaning. "
                       "With --toml, print a file usable as --config.")
    add_param_arguments(p)
    p.add_argument("--json", action="store_true", help="machine-readable output")
    add_quiet_argument(p, help="accepted by every command; params draws no progress")
    p.add_argument("--toml", action="store_true", help="print as a TOML [params] table")
    p.set_defaults(func=run)


def sources(args: argparse.Namespace) -> dict[str, str]:
    """For each parameter, where its value comes from: a flag, ``--config FILE`` or the
    default (and the default's source)."""
    from trisearch.io import loads_toml, read_text, shown_path

    from_config: set[str] = set()
    if getattr(args, "config", None):
        data = loads_toml(read_text(args.config, what="parameter file"), source=str(args.config))
        table = data.get("params") if isinstance(data.get("params"), dict) else data
        from_config = set(table)
    out = {}
    for k in PARAM_DOCS:
        if getattr(args, f"param_{k}", None) is not None:
            out[k] = f"flag --{k.replace('_', '-')}"
        elif k in from_config:
            out[k] = f"--config {shown_path(args.config)}"
        else:
            out[k] = f"default: {PARAM_SOURCES.get(k, 'trisearch.params')}"
    return out


def budget_rule(params: Params) -> dict[str, object]:
    """The BFS budget these parameters give (§3.2, Def. 2.4): the rule, its figures, its source."""
    choose = params.bfs_budget
    edge = profile_time(params.a, params.v_max, params.acc_max)
    turn = profile_time(math.pi / 3, params.omega_max, params.alpha_max)
    if params.max_bfs_checks is None:
        rule = "unbounded: every search finishes in the loop it starts (max_bfs_checks = none)"
    elif params.max_bfs_checks != "auto":
        rule = (f"{choose} checks per loop in all, none in the movement phase "
                f"(max_bfs_checks = {choose} overrides the paper's rule)")
    else:
        rule = (f"{choose} checks in the choose phase (floor((t_c - t_p) * check_rate)); a robot "
                f"whose search is unfinished stays and goes on with floor(T * check_rate) "
                f"checks in the loop's movement phase of T s: {params.move_checks(edge)} when "
                f"the slowest robot only translates one edge, {params.move_checks(edge + turn)} "
                f"with a 60-degree turn, 0 when every robot stays (variant s3-choose-budget: "
                f"the choose phase only)")
    return {"choose_phase_checks": choose, "movement_phase_checks_per_s":
            params.check_rate if params.max_bfs_checks == "auto" else 0, "rule": rule,
            "source": SOURCE}


#: where the budget rule comes from
SOURCE = ("§3.2: 'the current time in making choice for rob_i will be compared with t_c - t_p "
          "... will choose to stay at p_i(k) at the end of t_c. Then in the movement step it "
          "will continue its calculation until the next loop k+1'; Def. 2.4")


def run(args: argparse.Namespace) -> int:
    params = params_from_args(args)
    where = sources(args)
    budget = budget_rule(params)
    if args.json:
        out: dict[str, object] = {k: {"value": v, "source": where[k]}
                                  for k, v in params.to_dict().items()}
        out["bfs_budget_rule"] = budget
        print(json.dumps(out, indent=2))
    elif args.toml:
        print(params.to_toml(), end="")
    else:
        print(f"{'parameter':15} {'value':>22}  {'meaning':52}  source")
        for k, v in params.to_dict().items():
            print(f"{k:15} {v!s:>22}  {PARAM_DOCS[k]:52}  {where[k]}")
        print(f"BFS budget: {budget['rule']}.\n  source: {budget['source']}")
    return 0
