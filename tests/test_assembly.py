"""The assembly pass's advice for a crank that cannot turn (Grashof)."""

from __future__ import annotations

import re
from dataclasses import replace

from compiler.ir.mechanism import Mechanism
from compiler.passes.assembly import _four_bar_message
from compiler.passes.topology import decompose
from tests.builders import fourbar

REPEATED_WORD = re.compile(r"\b(\w+) \1\b")


def _renamed(m: Mechanism, names: dict[str, str]) -> Mechanism:
    """The same four-bar with bodies renamed (joints and input follow)."""
    bodies = tuple(replace(b, name=names.get(b.name, b.name)) for b in m.bodies)
    joints = tuple(
        replace(j, body_a=names.get(j.body_a, j.body_a), body_b=names.get(j.body_b, j.body_b))
        for j in m.joints
    )
    inputs = tuple(replace(i, body=names.get(i.body, i.body)) for i in m.inputs)
    return decompose(replace(m, bodies=bodies, joints=joints, inputs=inputs, dyads=()))


def test_grashof_advice_names_each_link_once() -> None:
    for l1, l2, l3 in ((0.4, 0.27, 0.25), (0.2, 0.1, 0.25), (0.2, 0.27, 0.1)):
        m = fourbar(l1=l1, l2=l2, l3=l3)
        msg = _four_bar_message(m, m.dyads[0])
        assert msg is not None
        assert not REPEATED_WORD.search(msg), msg
        assert "crank" in msg and "base" in msg, msg


def test_grashof_advice_keeps_the_body_names_that_differ_from_the_roles() -> None:
    m = _renamed(fourbar(l1=0.4), {"crank": "link1", "coupler": "link2", "rocker": "link3"})
    msg = _four_bar_message(m, m.dyads[0])
    assert msg is not None
    assert "crank link1" in msg and "rocker link3" in msg, msg
    assert not REPEATED_WORD.search(msg), msg


def test_grashof_advice_with_a_shortest_coupler_blames_the_coupler() -> None:
    m = fourbar(l1=0.2, l2=0.1, l3=0.25)
    msg = _four_bar_message(m, m.dyads[0])
    assert msg is not None and "shortest link is the coupler" in msg, msg
