"""One ROS map drawn in several Pillow pixel formats reads as the same free cells (the image
formats map_server accepts: 8-bit grey, 1-bit, palette, 16-bit, with alpha); a float image is
refused with one line."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from trisearch.errors import MapError
from trisearch.maps.rosmap import free_cells, read_rosmap_yaml

FREE, OCC = 254, 0


def _yaml(tmp: Path, image: str) -> Path:
    path = tmp / f"{image}.yaml"
    path.write_text(f"image: {image}\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                    "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    return path


def _room() -> np.ndarray:
    img = np.full((12, 16), FREE, dtype=np.uint8)
    img[0, :] = img[-1, :] = img[:, 0] = img[:, -1] = OCC
    img[4:7, 5:9] = OCC
    return img


@pytest.mark.parametrize("mode", ["1", "P", "I;16", "LA", "RGBA"])
def test_a_map_in_any_pixel_format_has_the_same_free_cells(tmp_path: Path, mode: str) -> None:
    grey = Image.fromarray(_room())
    want = free_cells(read_rosmap_yaml(_yaml_saved(tmp_path, grey, "grey.png")))
    if mode == "I;16":
        img = Image.fromarray(_room().astype(np.uint16) * 257)
    else:
        img = grey.convert(mode)
    got = free_cells(read_rosmap_yaml(_yaml_saved(tmp_path, img, f"m{len(mode)}.png")))
    np.testing.assert_array_equal(got, want)
    assert want.sum() == 10 * 14 - 12


def _yaml_saved(tmp: Path, img: Image.Image, name: str) -> Path:
    img.save(tmp / name)
    return _yaml(tmp, name)


def test_a_float_image_is_refused_in_one_line(tmp_path: Path) -> None:
    Image.fromarray(_room().astype(np.float32)).save(tmp_path / "f.tiff")
    with pytest.raises(MapError, match="unsupported pixel format 'F'"):
        free_cells(read_rosmap_yaml(_yaml(tmp_path, "f.tiff")))
