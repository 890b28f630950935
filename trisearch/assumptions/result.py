"""The result of one assumption check, and its JSON form.

Every check returns an :class:`AssumptionResult`.  ``witnesses`` holds shapely geometries (for
plotting: points, segments or regions where the assumption fails); :meth:`AssumptionResult.to_json`
turns them into GeoJSON geometry dictionaries.  ``measured`` and ``required`` are numbers or
``None`` (not applicable / nothing measured); infinite or NaN values become ``null`` in JSON.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import shapely
from shapely.geometry.base import BaseGeometry

__all__ = ["MAX_WITNESSES", "AssumptionResult", "fmt_len", "fmt_xy", "geometry_json"]

#: At most this many witnesses are kept per result (the detail says how many there were).
MAX_WITNESSES = 100

Number = int | float


def _clean_number(value: Number | None) -> Number | None:
    if value is None:
        return None
    if isinstance(value, bool):
        return int(value)
    if isinstance(value, int):
        return value
    v = float(value)
    return v if math.isfinite(v) else None


def geometry_json(geom: BaseGeometry) -> dict[str, Any]:
    """A GeoJSON geometry dictionary (lists, not tuples; no NaN) for a shapely geometry."""
    return json.loads(shapely.to_geojson(geom))


def fmt_xy(x: float, y: float) -> str:
    """Short coordinate text, e.g. ``(1.25, -3)``."""
    return f"({x:.4g}, {y:.4g})"


def fmt_len(x: float) -> str:
    """Short number text, e.g. ``1.6``."""
    return f"{x:.4g}"


@dataclass(frozen=True)
class AssumptionResult:
    """The verdict on one assumption (or on the coverage certificate).

    Attributes
    ----------
    id : str
        ``"2.1"`` ... ``"2.8"`` or ``"coverage"``.
    name : str
        A few words naming what is checked.
    holds : bool
        Whether the assumption holds on this map with these parameters.
    measured, required : int, float or None
        The measured value and the value it is compared with (see ``unit`` and ``detail``).
    witnesses : tuple of shapely geometries
        Where the assumption fails (empty when it holds), at most :data:`MAX_WITNESSES`.
    detail : str
        One line saying what was measured, how, and why the verdict.
    unit : str
        Unit of ``measured`` and ``required`` (``"m"``, ``"m^2"``, ``"count"`` or ``""``).
    """

    id: str
    name: str
    holds: bool
    measured: Number | None
    required: Number | None
    witnesses: tuple[BaseGeometry, ...] = field(default=())
    detail: str = ""
    unit: str = ""

    @property
    def witness_geometries(self) -> tuple[BaseGeometry, ...]:
        """The witnesses as shapely geometries (same as ``witnesses``; for plotting)."""
        return self.witnesses

    def to_json(self) -> dict[str, Any]:
        """``{"id", "holds", "measured", "required", "witnesses", "detail"}``, JSON-ready."""
        return {
            "id": self.id,
            "holds": bool(self.holds),
            "measured": _clean_number(self.measured),
            "required": _clean_number(self.required),
            "witnesses": [geometry_json(g) for g in self.witnesses],
            "detail": self.detail,
        }

    @staticmethod
    def make(
        id: str,
        name: str,
        holds: bool,
        measured: Number | None,
        required: Number | None,
        witnesses: Iterable[BaseGeometry] = (),
        detail: str = "",
        unit: str = "",
    ) -> AssumptionResult:
        """Build a result, dropping empty witnesses and keeping the first :data:`MAX_WITNESSES`."""
        ws: Sequence[BaseGeometry] = [g for g in witnesses if g is not None and not g.is_empty]
        if len(ws) > MAX_WITNESSES:
            detail = f"{detail} (first {MAX_WITNESSES} of {len(ws)} places shown)"
            ws = ws[:MAX_WITNESSES]
        return AssumptionResult(
            id=id,
            name=name,
            holds=bool(holds),
            measured=_clean_number(measured),
            required=_clean_number(required),
            witnesses=tuple(ws),
            detail=detail,
            unit=unit,
        )
