"""``trisearch init-tests DIR``: the example test file of the pytest plugin, from the package.

Writes ``DIR/test_my_map.py`` (package data ``trisearch/cli/templates/test_my_map.py``, the
same file as the repository's ``examples/test_my_map.py``), so that a user of an installed
package gets it without a checkout.  An existing file is never replaced.
"""

from __future__ import annotations

import argparse
from importlib import resources
from pathlib import Path

from trisearch.errors import InputError

__all__ = ["TEMPLATE", "register", "run", "template_text"]

#: The file written, and its name in the package data.
TEMPLATE = "test_my_map.py"

EPILOG = """\
examples:
  trisearch init-tests my_tests
  pytest my_tests --trisearch-map builtin:tb3-sandbox --trisearch-config examples/tb3_burger.toml
"""


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("init-tests", help="write the plugin's example test file into DIR",
                       description="Write DIR/test_my_map.py: property tests of the search "
                       "on your map (completeness, collision-freedom, absorption) for the "
                       "pytest plugin, to run as pytest DIR --trisearch-map MAP "
                       "--trisearch-config ROBOT.toml.  DIR is created with its parents; an "
                       "existing test_my_map.py is never replaced.",
                       epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("dir", metavar="DIR", type=Path, help="directory for test_my_map.py")
    p.add_argument("--quiet", action="store_true", help="print nothing on success")
    p.set_defaults(func=run)


def template_text() -> str:
    """The example test file, as shipped in the package."""
    return resources.files("trisearch.cli").joinpath("templates", TEMPLATE).read_text(
        encoding="utf-8")


def run(args: argparse.Namespace) -> int:
    from trisearch.io import atomic_write, make_parents, shown_path

    target = args.dir / TEMPLATE
    if target.exists() or target.is_symlink():
        raise InputError(f"{shown_path(target)}: exists; refusing to replace it (move it away "
                         f"or choose another DIR)")
    make_parents(args.dir, flag="DIR")
    atomic_write(target, template_text(), flag="DIR")
    if not args.quiet:
        print(f"wrote {target}; run it with: pytest {args.dir} --trisearch-map MAP "
              f"--trisearch-config ROBOT.toml")
    return 0
