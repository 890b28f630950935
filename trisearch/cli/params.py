"""``trisearch params``: print the parameters, their defaults and where they come from."""

from __future__ import annotations

import argparse
import json

from trisearch.cli.common import add_param_arguments, params_from_args
from trisearch.params import PARAM_DOCS

__all__ = ["register"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("params", help="show the parameters (defaults, or after --config/flags)",
                       description="Print every parameter with its value and meaning. "
                       "With --toml, print a file usable as --config.")
    add_param_arguments(p)
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.add_argument("--toml", action="store_true", help="print as a TOML [params] table")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    params = params_from_args(args)
    if args.json:
        print(json.dumps(params.to_dict(), indent=2))
    elif args.toml:
        print(params.to_toml(), end="")
    else:
        for k, v in params.to_dict().items():
            print(f"{k:15} {v!s:>22}  {PARAM_DOCS[k]}")
    return 0
