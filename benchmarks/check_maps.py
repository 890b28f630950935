"""Benchmark: load and check ROS maps of buildings; prints seconds per phase (wall), the CPU
seconds of each map and the peak RSS.

    python benchmarks/check_maps.py            # tb3-sandbox and three synthetic floor plans
    python benchmarks/check_maps.py MAP.yaml   # your own maps (default parameters)

Issue 20's goals: a ~1000 x 1700 px warehouse <= 10 s CPU (navigation2's
``nav2_bringup/maps/warehouse.yaml`` + ``.pgm``, Apache-2.0, not shipped here: pass its path),
a ~550 x 600 px building with ~23 000 accessible vertices <= 20 s CPU (a stand-in, the map
the issue timed not being at hand: the synthetic ``building`` below, a 25 x 27 m office floor,
540 x 587 px, with 1 % of its free pixels occupied at random (seed 0) like a SLAM map's clutter,
on a 0.16 m grid: |V_a| 22 884, 2 375 obstacles), peak RSS <= 1 GB.

The synthetic floor plans are ROS map_server maps (PGM, 0.05 m/pixel) of an office floor:
rooms on both sides of corridors, 0.2 m walls, doors 1.0 m (narrower than a + 2 r_safe, so
Ass. 2.4 is violated at every door, as in most real buildings) and some rooms with 2.0 m
openings. The goal (issue 2): every map checked, exit 0 or 1, in under 60 s.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from PIL import Image

from trisearch.accessibility import accessibility
from trisearch.assumptions import check_all
from trisearch.maps import load_builtin, load_map
from trisearch.params import Params

RES = 0.05
#: A small robot on a fine grid for the building (M.1 holds: sqrt(3)/2 a >= 2 r_rob).
BUILDING = Params(a=0.16, r_rob=0.06, e=0.02, r_safe=0.08, r_st=0.24, r_so=0.24, r_c=0.34)


def floor_plan(width_m: float, height_m: float, room: float, seed: int = 0) -> np.ndarray:
    """An office floor: 254 free, 0 wall, 205 unknown outside the building."""
    rng = np.random.default_rng(seed)
    w, h = int(width_m / RES), int(height_m / RES)
    img = np.full((h + 40, w + 40), 205, dtype=np.uint8)
    img[20:-20, 20:-20] = 254
    wall = int(0.2 / RES)

    def hwall(y: float, x0: float, x1: float) -> None:
        r = 20 + int(y / RES)
        img[r:r + wall, 20 + int(x0 / RES):20 + int(x1 / RES)] = 0

    def vwall(x: float, y0: float, y1: float) -> None:
        c = 20 + int(x / RES)
        img[20 + int(y0 / RES):20 + int(y1 / RES), c:c + wall] = 0

    # outer walls
    hwall(0, 0, width_m)
    hwall(height_m - 0.2, 0, width_m)
    vwall(0, 0, height_m)
    vwall(width_m - 0.2, 0, height_m)
    corridor = 2.4
    y = room
    while y + corridor + room <= height_m:
        for wy in (y, y + corridor):
            x = 0.0
            while x < width_m:
                door = 2.0 if rng.random() < 0.3 else 1.0
                hwall(wy, x, min(x + room - door - 0.5, width_m))
                hwall(wy, min(x + room - 0.5, width_m), min(x + room, width_m))
                x += room
        y += corridor + room
    x = room
    while x < width_m - 0.5:
        vwall(x, 0, height_m)
        x += room
    # corridors cut through the room-dividing walls
    y = room
    while y + corridor + room <= height_m:
        img[20 + int((y + 0.2) / RES):20 + int((y + corridor) / RES), 20 + wall:-20 - wall] = 254
        y += corridor + room
    return img


def cluttered(img: np.ndarray, fraction: float, seed: int = 0) -> np.ndarray:
    """``img`` with ``fraction`` of its free pixels occupied at random (a SLAM map's clutter)."""
    rng = np.random.default_rng(seed)
    out = img.copy()
    out[(img == 254) & (rng.random(img.shape) < fraction)] = 0
    return out


def write_map(img: np.ndarray, folder: Path, name: str) -> Path:
    Image.fromarray(img).save(folder / f"{name}.pgm")
    (folder / f"{name}.yaml").write_text(
        f"image: {name}.pgm\nresolution: {RES}\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    return folder / f"{name}.yaml"


def _peak_rss_mb() -> float:
    """Peak resident set size of this process so far (MB; Linux reports KiB)."""
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def bench(label: str, load: object, params: Params | None = None) -> None:
    """One map: wall seconds per phase, the CPU seconds of the whole (issue 20 sets its goals
    in CPU time, the machine being shared), |V_a|, obstacles, the violated checks, peak RSS."""
    params = params or Params()
    c0 = time.process_time()
    t0 = time.perf_counter()
    m = load()  # type: ignore[operator]
    t1 = time.perf_counter()
    acc = accessibility(m, params)
    t2 = time.perf_counter()
    results = check_all(m, params, acc=acc)
    t3 = time.perf_counter()
    cpu = time.process_time() - c0
    failed = [r.id for r in results if not r.holds]
    print(f"{label:28} load {t1 - t0:6.2f} s  accessibility {t2 - t1:6.2f} s  "
          f"check {t3 - t2:6.2f} s  total {t3 - t0:6.2f} s wall, {cpu:6.2f} s CPU  "
          f"|V_a| {len(acc.V_a):6}  obstacles {len(m.obstacles):5}  "
          f"violated {','.join(failed) or '-'}  peak RSS {_peak_rss_mb():.0f} MB")


def main(argv: list[str]) -> int:
    if argv:
        for path in argv:
            bench(Path(path).name, lambda p=path: load_map(p))
        return 0
    bench("tb3-sandbox (384 x 384 px)", lambda: load_builtin("tb3-sandbox"))
    burger = Path(__file__).resolve().parent.parent / "examples" / "tb3_burger.toml"
    bench("tb3-sandbox, TurtleBot3 params", lambda: load_builtin("tb3-sandbox"),
          Params.from_toml(burger))
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        for w, h, room in ((80.0, 50.0, 6.0), (200.0, 150.0, 8.0)):
            img = floor_plan(w, h, room)
            path = write_map(img, folder, f"floor_{int(w)}x{int(h)}")
            bench(f"floor {int(w)} x {int(h)} m ({img.shape[1]} x {img.shape[0]} px)",
                  lambda p=path: load_map(p))
        img = cluttered(floor_plan(25.0, 27.35, 5.0), 0.01)
        path = write_map(img, folder, "building")
        bench(f"building ({img.shape[1]} x {img.shape[0]} px), a 0.16", lambda: load_map(path),
              BUILDING)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
