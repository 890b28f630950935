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
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

__all__ = ["MAX_WITNESSES", "AssumptionResult", "Highlight", "fmt_len", "fmt_xy",
           "geometry_json"]

#: Default number of witnesses *printed* per result (``--max-witnesses``); all are kept.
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


def geometries_json(geoms: Sequence[BaseGeometry]) -> list[dict[str, Any]]:
    """:func:`geometry_json` of each of ``geoms``, written and read at once (thousands of
    witnesses on a speckled map)."""
    if not len(geoms):
        return []
    texts = shapely.to_geojson(np.asarray(geoms, dtype=object))
    return json.loads("[" + ",".join(texts.tolist()) + "]")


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
        Where the assumption fails (empty when it holds); all of them (the printed text shows
        the first ``--max-witnesses``).
    detail : str
        One line saying what was measured, how, and why the verdict.
    unit : str
        Unit of ``measured`` and ``required`` (``"m"``, ``"m^2"``, ``"count"`` or ``""``).
    tolerance : float or None
        How far ``measured`` may fall short of ``required`` and still hold (same unit; 0 when
        the comparison is exact, ``None`` when nothing is compared).
    within_tolerance : bool
        True when the verdict holds only thanks to ``tolerance``.
    places : tuple of dict
        JSON-ready facts about each witness, in the order of ``witnesses`` (may be empty).
    to_change : str
        When violated: the parameter range under which it would hold on this map, computed
        (or why no parameter can fix it).
    highlights : tuple of Highlight
        The margins worth drawing even when the assumption holds (the narrowest passage, the
        tightest curve).
    extra : dict
        Further JSON-ready fields of this check (e.g. ``{"V_a": 1930}``).
    """

    id: str
    name: str
    holds: bool
    measured: Number | None
    required: Number | None
    witnesses: tuple[BaseGeometry, ...] = field(default=())
    detail: str = ""
    unit: str = ""
    tolerance: float | None = None
    within_tolerance: bool = False
    places: tuple[dict[str, Any], ...] = field(default=())
    to_change: str = ""
    highlights: tuple[Highlight, ...] = field(default=())
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def witness_geometries(self) -> tuple[BaseGeometry, ...]:
        """The witnesses as shapely geometries (same as ``witnesses``; for plotting)."""
        return self.witnesses

    def to_json(self) -> dict[str, Any]:
        """``{"id", "name", "holds", "measured", "required", "tolerance", "within_tolerance",
        "unit", "witness_count", "witnesses", "places", "to_change", "highlights", "detail"}``
        plus :attr:`extra`, JSON-ready."""
        out: dict[str, Any] = {
            "id": self.id,
            "name": self.name,
            "holds": bool(self.holds),
            "measured": _clean_number(self.measured),
            "required": _clean_number(self.required),
            "tolerance": _clean_number(self.tolerance),
            "within_tolerance": bool(self.within_tolerance),
            "unit": self.unit,
            "witness_count": len(self.witnesses),
            "witnesses": geometries_json(self.witnesses),
            "places": [dict(p) for p in self.places],
            "to_change": self.to_change or None,
            "highlights": [h.to_json() for h in self.highlights],
            "detail": self.detail,
        }
        out.update(self.extra)
        return out

    def with_(self, **changes: Any) -> AssumptionResult:
        """A copy with some fields replaced."""
        return replace(self, **changes)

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
        **more: Any,
    ) -> AssumptionResult:
        """Build a result, dropping empty witnesses (and their ``places``); every witness is
        kept.  ``more`` sets the optional fields (tolerance, within_tolerance, places, ...)."""
        raw = list(witnesses)
        places = list(more.pop("places", ()))
        keep = [k for k, g in enumerate(raw) if g is not None and not g.is_empty]
        ws: Sequence[BaseGeometry] = [raw[k] for k in keep]
        if places:
            more["places"] = tuple(places[k] for k in keep if k < len(places))
        return AssumptionResult(
            id=id,
            name=name,
            holds=bool(holds),
            measured=_clean_number(measured),
            required=_clean_number(required),
            witnesses=tuple(ws),
            detail=detail,
            unit=unit,
            **more,
        )


@dataclass(frozen=True)
class Highlight:
    """A place worth marking on the picture even when the assumption holds.

    Attributes
    ----------
    label : str
        Short text, e.g. ``"narrowest passage 0.85 m"``.
    geometry : shapely geometry
        Where (a chord, a point).
    """

    label: str
    geometry: BaseGeometry

    def to_json(self) -> dict[str, Any]:
        """``{"label", "geometry"}``."""
        return {"label": self.label, "geometry": geometry_json(self.geometry)}
