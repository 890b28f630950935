"""Hypothesis profiles: ``ci`` (default, keeps the suite fast) and ``thorough`` (opt-in).

Choose with ``--hypothesis-profile=thorough`` or ``HYPOTHESIS_PROFILE=thorough``.  Also the
``installed_wheel`` fixture of the tests that run trisearch from a non-editable install.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

settings.register_profile("ci", max_examples=50, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow], derandomize=True)
settings.register_profile("thorough", max_examples=2000, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


@pytest.fixture
def installed_wheel(tmp_path: Path) -> tuple[Path, Path]:
    """trisearch built as a wheel and installed under a prefix in ``tmp_path`` (no checkout on
    the path): returns (prefix, its site-packages)."""
    pip = [sys.executable, "-m", "pip"]
    root = Path(__file__).resolve().parent
    subprocess.run([*pip, "wheel", str(root), "--no-deps", "-q", "-w", str(tmp_path / "whl")],
                   check=True, capture_output=True, timeout=600)
    wheel = next((tmp_path / "whl").glob("*.whl"))
    prefix = tmp_path / "pfx"
    # --ignore-installed: without it pip uninstalls this session's own (editable) trisearch
    subprocess.run([*pip, "install", "-q", "--no-deps", "--ignore-installed", "--prefix",
                    str(prefix), str(wheel)], check=True, capture_output=True, timeout=600)
    return prefix, next(prefix.glob("lib/python*/site-packages"))
