"""``trisearch params``: print the parameters, their defaults and where they come from."""

from __future__ import annotations

import argparse
import json

from trisearch.cli.common import add_param_arguments, params_from_args
from trisearch.cli.progress import add_quiet_argument
from trisearch.params import PARAM_DOCS, PARAM_SOURCES

__all__ = ["register", "sources"]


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


def run(args: argparse.Namespace) -> int:
    params = params_from_args(args)
    where = sources(args)
    if args.json:
        print(json.dumps({k: {"value": v, "source": where[k]}
                          for k, v in params.to_dict().items()}, indent=2))
    elif args.toml:
        print(params.to_toml(), end="")
    else:
        print(f"{'parameter':15} {'value':>22}  {'meaning':52}  source")
        for k, v in params.to_dict().items():
            print(f"{k:15} {v!s:>22}  {PARAM_DOCS[k]:52}  {where[k]}")
    return 0
