"""The spec's `mechanism.inputs: [{joint, angle, speed}, ...]` (several driven joints),
besides the one-input `mechanism.input`: loading, and located errors."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from compiler.errors import SpecError
from compiler.spec.loader import load_text
from tests.test_loader import FOURBAR_TEXT, edit

F = "specs/x.yaml"
FIVEBAR_TEXT = (Path(__file__).parent / "data" / "fivebar.yaml").read_text(encoding="utf-8")


def errors(text: str) -> list[str]:
    with pytest.raises(SpecError) as info:
        load_text(text, F)
    return [str(d) for d in info.value.diagnostics]


def test_two_inputs_load_into_the_ir() -> None:
    m = load_text(FIVEBAR_TEXT, F).mechanism
    assert [(i.joint, i.body) for i in m.inputs] == [("O1", "crank1"), ("O2", "crank2")]
    assert m.inputs[0].speed == pytest.approx(4 * math.pi)
    assert m.inputs[1].speed == pytest.approx(6 * math.pi)
    assert m.inputs[1].angle0 == pytest.approx(math.radians(60))


def test_one_input_in_list_form_equals_the_mapping_form() -> None:
    listed = edit(
        FOURBAR_TEXT,
        "  input:\n    joint: O\n    angle: 0 deg\n    speed: 10 rev/s\n",
        "  inputs:\n    - {joint: O, angle: 0 deg, speed: 10 rev/s}\n",
    )
    assert load_text(listed, F).mechanism.inputs == load_text(FOURBAR_TEXT, F).mechanism.inputs


def test_input_and_inputs_are_exclusive() -> None:
    both = edit(FIVEBAR_TEXT, "  inputs:\n", "  input: {joint: O1, speed: 1 rev/s}\n  inputs:\n")
    (msg,) = errors(both)
    assert (
        "mechanism.inputs: give exactly one of input, inputs or drive, not input and inputs" in msg
    )
    neither = FIVEBAR_TEXT.split("  inputs:\n")[0] + FIVEBAR_TEXT.split("rev/s}\n")[-1]
    assert any("give exactly one of input, inputs or drive" in e for e in errors(neither))


def test_bad_input_in_the_list_is_located() -> None:
    text = edit(FIVEBAR_TEXT, "{joint: O2, angle", "{joint: A2, angle")
    (msg,) = errors(text)
    line = FIVEBAR_TEXT.splitlines().index("    - {joint: O2, angle: 60 deg, speed: 3 rev/s}") + 1
    assert msg.startswith(f"{F}:{line}:"), msg
    assert "mechanism.inputs.1.joint: the input joint must connect ground, A2 connects" in msg


def test_a_joint_driven_twice_is_an_error() -> None:
    text = edit(FIVEBAR_TEXT, "{joint: O2, angle", "{joint: O1, angle")
    msgs = errors(text)
    assert any(
        "mechanism.inputs.1.joint: joint O1 is already driven by mechanism.inputs.0" in m
        for m in msgs
    ), msgs


def test_zero_speed_in_the_list_is_located() -> None:
    text = edit(FIVEBAR_TEXT, "speed: 3 rev/s", "speed: 0 rev/s")
    (msg,) = errors(text)
    assert "mechanism.inputs.1.speed" in msg and "nonzero" in msg, msg
