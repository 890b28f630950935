"""A kernel run imports only what it needs (issue 21: the cached start).

``trisearch run --engine kernel`` takes the compiled engine and the parts of
``trisearch.algorithm`` it shares (variants, faults, world, result), not the reference engine,
networkx, the baselines or the assumption checker: each is imported on first use
(trisearch/algorithm/__init__.py, trisearch/assumptions/__init__.py, kernel/__init__.py,
grid.py, accessibility.py, cli/run.py).  Undoing one of those makes this test fail.
"""

from __future__ import annotations

import subprocess
import sys

#: modules a kernel run must not import
NOT_NEEDED = ("networkx", "trisearch.algorithm.loop", "trisearch.algorithm.choose",
              "trisearch.algorithm.trace", "trisearch.kernel.baselines", "trisearch.baselines",
              "trisearch.assumptions.checker", "trisearch.assumptions.passage")


def test_a_kernel_runs_imports_leave_out_the_reference_engine() -> None:
    code = ("import sys\n"
            "from trisearch.cli.main import build_parser\n"
            "build_parser('run')\n"
            "from trisearch.cli.run import _warn_if_motion_clearance_fails\n"
            "from trisearch.kernel import KernelWorld, simulate_kernel, compile_notice\n"
            "from trisearch.maps import load_builtin\n"
            "from trisearch.params import Params\n"
            "_warn_if_motion_clearance_fails(Params())\n"
            "KernelWorld.build(load_builtin('paper-fig1'), Params(), robots=3)\n"
            f"print([m for m in {NOT_NEEDED!r} if m in sys.modules])\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "[]"


def test_the_lazy_names_are_still_there() -> None:
    """Every public name of the lazy packages resolves (to its module's object)."""
    import trisearch.algorithm as algorithm
    import trisearch.assumptions as assumptions
    import trisearch.kernel as kernel
    from trisearch.algorithm.loop import simulate
    from trisearch.assumptions.checker import CHECKS
    from trisearch.kernel.baselines import simulate_baseline_kernel

    for package in (algorithm, assumptions):
        for name in package.__all__:
            assert getattr(package, name) is not None
    assert algorithm.simulate is simulate and assumptions.CHECKS is CHECKS
    assert kernel.simulate_baseline_kernel is simulate_baseline_kernel


def test_the_lazy_packages_resolve_every_public_name_and_refuse_others() -> None:
    """Each name of ``__all__`` comes from its module on first use (a wrong home would fail
    only there); a name the package does not have is an AttributeError, as for any module."""
    import importlib

    import pytest

    for package in ("trisearch.algorithm", "trisearch.assumptions", "trisearch.kernel"):
        mod = importlib.import_module(package)
        for name in mod.__all__:
            assert getattr(mod, name) is not None, (package, name)
        with pytest.raises(AttributeError, match="no attribute 'no_such_name'"):
            mod.no_such_name  # noqa: B018
