"""An animated replay of a run: a GIF (Pillow) or, when ffmpeg is installed, an MP4.

The map is drawn once with matplotlib; each frame then draws, with Pillow, the vertices visited
so far, the robots as discs of radius r_rob *to scale* with a heading tick, their
communication range r_c (faint ring), and the targets (grey until found, then orange).  Frames
are taken at ``substeps`` instants per loop (1: the start of every loop; more: the §3.3 motion
in between, rotations and trapezoidal translations, from :meth:`Movie.pose`), every ``stride``
loops.  The number of frames is capped (``max_frames``): with no stride given, the stride is
chosen to fit the cap; an explicit stride that does not fit is refused with a message.
"""

from __future__ import annotations

import math
import shutil
import subprocess
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from PIL import Image, ImageDraw  # noqa: E402

from trisearch.errors import InputError  # noqa: E402
from trisearch.maps.model import SearchMap  # noqa: E402
from trisearch.plotting.mapview import draw_map  # noqa: E402
from trisearch.plotting.movie import Movie  # noqa: E402

__all__ = ["MAX_FRAMES", "ROBOT_COLOURS", "FramePlan", "animate", "check_view_options",
           "plan_frames"]

#: Default cap on the number of frames of an animation.
MAX_FRAMES = 400
#: Colour of robot i (cycled).
ROBOT_COLOURS = ((31, 119, 180), (255, 127, 14), (44, 160, 44), (148, 103, 189),
                 (140, 86, 75), (227, 119, 194), (23, 190, 207), (188, 189, 34),
                 (214, 39, 40), (127, 127, 127))
_VISITED = (107, 174, 214)
_FOUND = (255, 200, 0)
_UNFOUND = (150, 150, 150)
_TEXT = (0, 0, 0)


@dataclass(frozen=True)
class FramePlan:
    """Which instants become frames: (loop, seconds into the loop) each."""

    stride: int
    substeps: int
    instants: tuple[tuple[int, float], ...]
    note: str = ""


def check_view_options(*, fps: float = 8.0, width_px: int = 560, substeps: int = 1,
                       max_frames: int = MAX_FRAMES, stride: int | None = None) -> None:
    """Refuse, before any work, an animation option out of range (NaN and infinity too)."""
    if not 16 <= width_px <= 4000:
        raise InputError(f"--width must be in 16..4000 pixels, got {width_px}")
    if not (math.isfinite(fps) and 0 < fps <= 1000):
        raise InputError(f"--fps must be a number in (0, 1000], got {fps}")
    if substeps < 1:
        raise InputError(f"--substeps must be >= 1, got {substeps}")
    if max_frames < 2:
        raise InputError(f"--max-frames must be >= 2, got {max_frames}")
    if stride is not None and stride < 1:
        raise InputError(f"--stride must be >= 1, got {stride}")


def plan_frames(movie: Movie, *, stride: int | None = None, substeps: int = 1,
                max_frames: int = MAX_FRAMES) -> FramePlan:
    """The frames of an animation; :class:`InputError` when an explicit stride overflows."""
    if substeps < 1:
        raise InputError(f"--substeps must be >= 1, got {substeps}")
    if max_frames < 2:
        raise InputError(f"--max-frames must be >= 2, got {max_frames}")
    if stride is not None and stride < 1:
        raise InputError(f"--stride must be >= 1, got {stride}")
    n = len(movie.loops)
    note = ""
    if stride is None:
        stride = max(1, math.ceil(n * substeps / (max_frames - 1)))
        if stride > 1:
            note = (f"{n} loops x {substeps} substep(s) exceed {max_frames} frames: drawing "
                    f"every {stride}th loop (set --stride or --max-frames)")
    frames = math.ceil(n / stride) * substeps + 1
    if frames > max_frames:
        raise InputError(f"--stride {stride}: {frames} frames ({n} loops, {substeps} "
                         f"substep(s)) exceed the cap of {max_frames}; raise --stride or "
                         f"--max-frames")
    instants: list[tuple[int, float]] = []
    for k in range(0, n, stride):
        dur = movie.loops[k].duration
        instants += [(k, dur * s / substeps) for s in range(substeps)]
    if n:
        instants.append((n - 1, movie.loops[-1].duration))  # the end: everyone arrived
    else:
        instants.append((0, 0.0))
    return FramePlan(stride, substeps, tuple(instants), note)


class _Canvas:
    """The map drawn once, and the mapping from metres to its pixels."""

    def __init__(self, search_map: SearchMap, width_px: int) -> None:
        minx, miny, maxx, maxy = search_map.area.bounds
        aspect = (maxy - miny) / max(maxx - minx, 1e-9)
        dpi = 100
        w = width_px / dpi
        fig = plt.figure(figsize=(w, max(w * aspect, 1.0) + 0.35), dpi=dpi)
        ax = fig.add_axes((0.02, 0.02, 0.96, 0.96 * w * aspect / (w * aspect + 0.35)))
        ax.set_aspect("equal")
        ax.set_axis_off()
        draw_map(ax, search_map.with_(starts=(), targets=()), None)
        fig.canvas.draw()
        self.size = fig.canvas.get_width_height()
        self.image = Image.frombuffer("RGBA", self.size, fig.canvas.buffer_rgba(), "raw",
                                      "RGBA", 0, 1).convert("RGB")
        self._transform = ax.transData
        plt.close(fig)

    def px(self, xy: np.ndarray) -> np.ndarray:
        """Metres (n, 2) -> image pixels (n, 2), y down."""
        d = self._transform.transform(np.asarray(xy, dtype=float).reshape(-1, 2))
        d[:, 1] = self.size[1] - d[:, 1]
        return d

    def scale(self) -> float:
        """Pixels per metre."""
        a, b = self.px(np.array([[0.0, 0.0], [1.0, 0.0]]))
        return float(abs(b[0] - a[0]))


def _pale(rgb: tuple[int, int, int]) -> tuple[int, int, int]:
    r, g, b = rgb
    return ((r + 2 * 255) // 3, (g + 2 * 255) // 3, (b + 2 * 255) // 3)


def _disc(draw: ImageDraw.ImageDraw, c: Sequence[float], r: float, **style: object) -> None:
    draw.ellipse([c[0] - r, c[1] - r, c[0] + r, c[1] + r], **style)  # type: ignore[arg-type]


class _Visited:
    """The map with the visited vertices drawn so far (frames go forward in loops, so each
    vertex is drawn once, onto this layer, not once per frame)."""

    def __init__(self, canvas: _Canvas, movie: Movie) -> None:
        self.layer = canvas.image.copy()
        self._draw = ImageDraw.Draw(self.layer)
        order = sorted(movie.first_visits().items(), key=lambda kv: kv[1])
        self._loops = [k for _, k in order]
        self._px = canvas.px(movie.grid.points([v for v, _ in order])) if order else []
        self._r = max(1.0, 0.09 * movie.params.a * canvas.scale())
        self._done = 0

    def up_to(self, loop: int) -> Image.Image:
        while self._done < len(self._loops) and self._loops[self._done] <= loop:
            _disc(self._draw, self._px[self._done], self._r, fill=_VISITED)
            self._done += 1
        return self.layer


def _frame(canvas: _Canvas, movie: Movie, visited: _Visited, loop: int, t: float,
           target_px: np.ndarray, found_at: dict[int, int]) -> Image.Image:
    img = visited.up_to(loop).copy()
    draw = ImageDraw.Draw(img)
    ppm = canvas.scale()
    for n, (x, y) in enumerate(target_px):
        lit = found_at.get(n, math.inf) <= loop
        _disc(draw, (x, y), max(3.0, 0.22 * movie.params.a * ppm), fill=_FOUND if lit else _UNFOUND,
              outline=_TEXT)
        if lit:
            _disc(draw, (x, y), movie.params.r_st * ppm, outline=_FOUND)
    poses = [movie.pose(i, loop, t) for i in range(movie.robots)]
    centres = canvas.px(np.array([p[:2] for p in poses]))
    for i, ((x, y), pose) in enumerate(zip(centres, poses, strict=True)):
        colour = ROBOT_COLOURS[i % len(ROBOT_COLOURS)]
        _disc(draw, (x, y), movie.params.r_c * ppm, outline=_pale(colour))
        r = max(2.0, movie.params.r_rob * ppm)
        _disc(draw, (x, y), r, fill=colour, outline=_TEXT)
        h = pose[2]
        draw.line([(x, y), (x + r * math.cos(h), y - r * math.sin(h))], fill=_TEXT, width=1)
    clock = movie.loops[loop].start_time + t if movie.loops else 0.0
    done = sum(1 for k in found_at.values() if k <= loop)
    draw.text((6, 4), f"{movie.map_name} {movie.algorithm.upper()}  loop {loop}/"
              f"{len(movie.loops)}  t = {clock:.1f} s  targets {done}/{len(movie.targets)}",
              fill=_TEXT)
    return img


def _palette(base: Image.Image, robots: int) -> Image.Image:
    """One palette for every frame: the map's colours plus every colour drawn on it."""
    cols = ROBOT_COLOURS[:robots]
    extra = [_VISITED, _FOUND, _UNFOUND, _TEXT, *cols, *(_pale(c) for c in cols)]
    pal = base.quantize(colors=256 - len(extra), method=Image.Quantize.MEDIANCUT).getpalette()
    pal = (pal or [])[: 3 * (256 - len(extra))]
    pal += [c for rgb in extra for c in rgb]
    holder = Image.new("P", (1, 1))
    holder.putpalette(pal + [0] * (768 - len(pal)))
    return holder


def animate(movie: Movie, search_map: SearchMap, path: str | Path, *,
            stride: int | None = None, substeps: int = 1, max_frames: int = MAX_FRAMES,
            fps: float = 8.0, width_px: int = 560, progress: bool = True) -> FramePlan:
    """Write the animation of ``movie`` to ``path`` (``.gif``, or ``.mp4`` with ffmpeg).

    Returns the :class:`FramePlan` drawn.  Raises :class:`InputError` for an unknown suffix,
    a missing ffmpeg, bad options or too many frames, before anything is written.
    """
    target = Path(path)
    kind = target.suffix.lower()
    if kind not in (".gif", ".mp4"):
        raise InputError(f"--animate {target}: the file must end in .gif or .mp4")
    if kind == ".mp4" and shutil.which("ffmpeg") is None:
        raise InputError(f"--animate {target}: MP4 needs ffmpeg, which is not installed; "
                         f"write a .gif instead")
    check_view_options(fps=fps, width_px=width_px)
    plan = plan_frames(movie, stride=stride, substeps=substeps, max_frames=max_frames)
    if plan.note and progress:
        print(f"animate: {plan.note}", file=sys.stderr)
    canvas = _Canvas(search_map, width_px)
    visited = _Visited(canvas, movie)
    found_at = {int(f["target"]): int(f["loop"]) for f in movie.found
                if "target" in f and "loop" in f}
    target_px = canvas.px(np.array(movie.targets, dtype=float).reshape(-1, 2))
    from tqdm import tqdm

    frames = [_frame(canvas, movie, visited, k, t, target_px, found_at)
              for k, t in tqdm(plan.instants, desc=f"animate {target.name}", unit="frame",
                               file=sys.stderr, disable=not progress, leave=False)]
    _write(frames, target, fps, movie.robots)
    return plan


def _write(frames: list[Image.Image], target: Path, fps: float, robots: int) -> None:
    """Write the frames atomically (:func:`trisearch.io.atomic_path`)."""
    from trisearch.io import atomic_path

    with atomic_path(target, flag="--animate") as tmp:
        if target.suffix.lower() == ".gif":
            pal = _palette(frames[0], robots)
            quant = [f.quantize(palette=pal, dither=Image.Dither.NONE) for f in frames]
            quant[0].save(tmp, format="GIF", save_all=True, append_images=quant[1:],
                          duration=int(round(1000 / fps)), loop=0, disposal=1)
        else:
            _mp4(frames, str(tmp), fps)


def _mp4(frames: list[Image.Image], tmp: str, fps: float) -> None:
    w, h = frames[0].size
    w2, h2 = w - w % 2, h - h % 2
    cmd = ["ffmpeg", "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgb24",
           "-s", f"{w2}x{h2}", "-r", f"{fps:g}", "-i", "-", "-pix_fmt", "yuv420p",
           "-vcodec", "libx264", "-f", "mp4", tmp]
    proc = subprocess.Popen(cmd, stdin=subprocess.PIPE)
    assert proc.stdin is not None
    for f in frames:
        proc.stdin.write(f.crop((0, 0, w2, h2)).tobytes())
    proc.stdin.close()
    if proc.wait() != 0:
        raise InputError(f"--animate: ffmpeg failed (exit {proc.returncode})")
