"""Corners of Ass. 2.4's code that the map tests do not reach (issue 23: passage.py's branch
coverage): the explicit form with no chord, a passage exactly 2 r_safe wide, and an erosion
neck listed twice."""

from __future__ import annotations

import pytest
from shapely.geometry import LineString, box

from trisearch.assumptions import passage
from trisearch.maps.model import SearchMap
from trisearch.params import Params


def test_the_explicit_form_on_a_map_without_facing_parts() -> None:
    """A square: its corners (90 degrees) never face each other, no chord in either form."""
    fs = box(0, 0, 10, 10)
    for form in (passage.facing_chords, passage._facing_chords_reference):
        p, q, rings = form(fs, 1.0, 2.0)
        assert p.shape == q.shape == rings.shape == (0, 2)


def test_a_passage_exactly_two_r_safe_wide_is_passable_but_no_grid_size_helps() -> None:
    """A corridor 1 m wide with r_safe = 0.5 m: a robot fits (the passage is not shut), yet
    a + 2 r_safe > 1 m for every a > 0, so no grid size makes 2.4 hold."""
    params = Params().replace(a=0.5, r_safe=0.5)
    res = passage.check_2_4(SearchMap(area=box(0, 0, 10, 1)), params)
    assert not res.holds and res.measured == pytest.approx(1.0)
    assert all(pl["passable"] for pl in res.places if pl["kind"] == "passage")
    assert res.to_change.startswith("no grid size helps: a passage is narrower than 2 r_safe")


def test_a_neck_found_twice_is_listed_once(monkeypatch: pytest.MonkeyPatch) -> None:
    """The erosion test may name one cut twice (the same line, either way round): one place."""
    neck = LineString([(1, 18), (1.5, 18.5)])
    twice = [(neck, "neck one"), (LineString(neck.coords[::-1]), "neck again")]
    monkeypatch.setattr(passage, "_erosion_necks", lambda fs, w: twice)
    res = passage.check_2_4(SearchMap(area=box(0, 0, 20, 20), obstacles=(box(3, 3, 17, 17),)),
                            Params())
    assert [pl["text"] for pl in res.places] == ["neck one"] and len(res.witnesses) == 1
