"""Hypothesis profiles: ``ci`` (default, keeps the suite fast) and ``thorough`` (opt-in).

Choose with ``--hypothesis-profile=thorough`` or ``HYPOTHESIS_PROFILE=thorough``.  Also the
``installed_wheel`` fixture of the tests that run trisearch from a non-editable install, and
``speckled_yaml``, a small ROS map with 15 % speckle.  With ``-n 2`` or more, the compiled
kernel is put into numba's cache once before the workers start (tests/warm_kernel.py).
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


def pytest_sessionstart(session: pytest.Session) -> None:
    """Under pytest-xdist (the controller, before xdist's own sessionstart brings the workers
    up): compile the kernel into numba's cache once, its two halves side by side, so the
    workers load it instead of each compiling it (tests/warm_kernel.py)."""
    config = session.config
    workers = config.getoption("numprocesses", None)
    if hasattr(config, "workerinput") or not isinstance(workers, int) or workers < 2:
        return
    import time

    script = Path(__file__).resolve().parent / "tests" / "warm_kernel.py"
    start = time.perf_counter()
    procs = [(part, subprocess.Popen([sys.executable, str(script), part],
                                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True))
             for part in ("search", "others")]
    for part, proc in procs:
        out, _ = proc.communicate(timeout=900)
        if proc.returncode != 0:
            pytest.exit(f"tests/warm_kernel.py {part} failed (exit {proc.returncode}):\n{out}",
                        returncode=1)
    tw = config.get_terminal_writer()
    tw.line(f"kernel compiled into numba's cache in {time.perf_counter() - start:.0f} s "
            "(tests/warm_kernel.py)")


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


@pytest.fixture
def speckled_yaml(tmp_path: Path) -> Path:
    """A 40 x 40 px ROS map (0.05 m/px) in ``tmp_path``: a black border and 15 % of the pixels
    inside black at random (seed 0), the small cousin of issue 23's speckle map."""
    import numpy as np
    from PIL import Image

    rng = np.random.default_rng(0)
    img = np.full((40, 40), 254, dtype=np.uint8)
    img[0, :] = img[-1, :] = img[:, 0] = img[:, -1] = 0
    img[1:-1, 1:-1][rng.random((38, 38)) < 0.15] = 0
    Image.fromarray(img).save(tmp_path / "s.pgm")
    (tmp_path / "s.yaml").write_text("image: s.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\n"
                                     "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
    return tmp_path / "s.yaml"
