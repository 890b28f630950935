"""Benchmark: ``trisearch check`` on maps that were slow (issues 14, 23); prints time and memory.

    python benchmarks/hostile_maps.py              # every map
    python benchmarks/hostile_maps.py yaml480 png4000 speckle   # the goals of issue 23
    python benchmarks/hostile_maps.py circle       # one of them: circle, speckle, yaml480,
                                                   # png4000, starts10000

* ``circle``: a GeoJSON disc of radius 20 m drawn as a polygon of 10 000 vertices (about 1.3 cm
  apart, so thousands of neighbouring segments of one ring lie within a + 2 r_safe of each other).
* ``speckle``: a 200 x 200 px ROS map_server map (PGM + YAML, 0.05 m/pixel) with 15 % of its
  interior pixels occupied at random (seed 0): thousands of one-pixel obstacles.
* ``yaml480``: a small free ROS map whose YAML carries an ignored key of about 480 KB (a list
  of 70 000 integers), which map_server skips and trisearch must parse quickly.
* ``png4000``: a 4000 x 4000 px ROS map (PNG, 0.05 m/pixel, 200 m square) free inside a
  one-pixel wall, checked with a 10 m grid (``--a 10``, the robot's sizes scaled with it).
* ``starts10000``: the ``yaml480`` image with a ``trisearch:`` block of 10 000 starts and
  10 000 targets (the block's caps), on a 0.1 m grid.

Each map is checked by ``trisearch check MAP --json --quiet`` in a fresh subprocess; the figures
are the child's wall time, CPU time (user + system) and peak resident memory (``ru_maxrss`` of
``RUSAGE_CHILDREN``, which is the child's own peak because only one child runs at a time), and
the machine's 1-minute load average just before the run (a loaded machine inflates CPU time).  A
first line names the environment variables that change the child's CPU time (an unbuffered stdout
makes every write a system call; without byte-code caches every run compiles).  The
verdicts (which checks hold) are printed too, so a faster run that changes them shows at once.
"""

from __future__ import annotations

import json
import math
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from PIL import Image

CIRCLE_VERTICES = 10_000
CIRCLE_RADIUS = 20.0
SPECKLE_PX = 200
SPECKLE_FRACTION = 0.15
RES = 0.05


def circle_map(folder: Path, n: int = CIRCLE_VERTICES, radius: float = CIRCLE_RADIUS) -> Path:
    """A GeoJSON disc drawn as a regular ``n``-gon; returns its path."""
    t = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
    ring = [[radius * math.cos(a), radius * math.sin(a)] for a in t]
    ring.append(ring[0])
    doc = {"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {"role": "area"},
         "geometry": {"type": "Polygon", "coordinates": [ring]}}]}
    path = folder / f"circle_{n}.geojson"
    path.write_text(json.dumps(doc))
    return path


def speckle_map(folder: Path, px: int = SPECKLE_PX, fraction: float = SPECKLE_FRACTION,
                seed: int = 0) -> Path:
    """A ``px`` x ``px`` ROS map: free inside a one-pixel wall, ``fraction`` random speckle."""
    rng = np.random.default_rng(seed)
    img = np.full((px, px), 254, dtype=np.uint8)
    img[0, :] = img[-1, :] = img[:, 0] = img[:, -1] = 0
    inner = img[1:-1, 1:-1]
    inner[rng.random(inner.shape) < fraction] = 0
    Image.fromarray(img).save(folder / "speckle.pgm")
    path = folder / "speckle.yaml"
    path.write_text(f"image: speckle.pgm\nresolution: {RES}\norigin: [0.0, 0.0, 0.0]\n"
                    "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
    return path


def _free_image(folder: Path, px: int, name: str, suffix: str) -> str:
    img = np.full((px, px), 254, dtype=np.uint8)
    img[0, :] = img[-1, :] = img[:, 0] = img[:, -1] = 0
    Image.fromarray(img).save(folder / f"{name}{suffix}")
    return f"image: {name}{suffix}\nresolution: {RES}\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n" \
           "occupied_thresh: 0.65\nfree_thresh: 0.196\n"


def yaml480_map(folder: Path) -> Path:
    """A 100 x 100 px free map whose YAML has an ignored key of about 480 KB."""
    head = _free_image(folder, 100, "small", ".pgm")
    path = folder / "yaml480.yaml"
    path.write_text(head + "ignored: [" + ", ".join(str(i) for i in range(70_000)) + "]\n")
    return path


def png4000_map(folder: Path) -> Path:
    """A 4000 x 4000 px free PNG map (200 m square at 0.05 m/pixel)."""
    path = folder / "png4000.yaml"
    path.write_text(_free_image(folder, 4000, "free4000", ".png"))
    return path


def starts10000_map(folder: Path) -> Path:
    """The small free map with a ``trisearch:`` block at its caps (10^4 starts and targets)."""
    head = _free_image(folder, 100, "small", ".pgm")
    starts = ", ".join(f"[{0.3 + 0.04 * (i % 100):.2f}, {0.3 + 0.04 * (i // 100):.2f}]"
                       for i in range(10_000))
    targets = ", ".join(f"[{0.3 + 0.04 * (i % 100):.2f}, {0.32 + 0.04 * (i // 100):.2f}]"
                        for i in range(10_000))
    path = folder / "starts10000.yaml"
    path.write_text(head + f"trisearch:\n  starts: [{starts}]\n  targets: [{targets}]\n")
    return path


MAPS = {"circle": circle_map, "speckle": speckle_map, "yaml480": yaml480_map,
        "png4000": png4000_map, "starts10000": starts10000_map}
#: Extra ``check`` arguments per map (a grid that fits the map's size).
ARGS = {"png4000": ["--a", "10", "--r-rob", "2.5", "--e", "0.5", "--r-safe", "3",
                    "--r-st", "13", "--r-so", "13", "--r-c", "20.5"],
        "starts10000": ["--a", "0.1", "--r-rob", "0.02", "--e", "0.005", "--r-safe", "0.03",
                        "--r-st", "0.13", "--r-so", "0.13", "--r-c", "0.205"]}


#: Environment variables that change the child's CPU time, printed before the figures.
_ENV_SHOWN = ("PYTHONUNBUFFERED", "PYTHONDONTWRITEBYTECODE", "PYTHONPYCACHEPREFIX")


def measure(path: Path, extra: list[str] | None = None) -> dict[str, object]:
    """Run ``trisearch check`` on ``path`` in a subprocess; wall, CPU, peak RSS, verdicts."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "trisearch.cli.main", "check", str(path),
                           "--json", "--quiet", *(extra or [])], capture_output=True,
                          text=True, check=False)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if proc.returncode not in (0, 1):
        raise SystemExit(f"check failed on {path.name}: {proc.stderr.strip()[-500:]}")
    verdicts = {r["id"]: r["holds"] for r in json.loads(proc.stdout)}
    return {"wall_s": wall, "cpu_s": cpu, "peak_mb": after.ru_maxrss / 1024.0,
            "verdicts": verdicts, "exit": proc.returncode}


def main(argv: list[str]) -> int:
    names = argv or list(MAPS)
    unknown = [n for n in names if n not in MAPS]
    if unknown:
        print(f"unknown map {unknown[0]!r}; choose from {', '.join(MAPS)}", file=sys.stderr)
        return 2
    # the child inherits these; PYTHONUNBUFFERED makes every write to stdout a system call
    flags = " ".join(f"{k}={os.environ.get(k, '')!r}" for k in _ENV_SHOWN)
    print(f"# python {sys.version.split()[0]}, {flags}", flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            path = MAPS[name](Path(tmp))
            load = os.getloadavg()[0]  # the machine's 1-minute load before the run
            r = measure(path, ARGS.get(name))
            bad = ",".join(k for k, v in r["verdicts"].items() if not v) or "-"  # type: ignore[union-attr]
            print(f"{name:8} wall {r['wall_s']:6.2f} s  cpu {r['cpu_s']:6.2f} s  "
                  f"peak {r['peak_mb']:7.1f} MB  exit {r['exit']}  violated {bad}  "
                  f"load {load:.2f}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
