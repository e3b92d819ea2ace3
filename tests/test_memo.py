"""geomgen.memo: builders kept by their inputs' values give what a cold build gives (#32)."""

from __future__ import annotations

import json
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest

from geomgen import api, memo

ROOT = Path(__file__).resolve().parent.parent
NUDGE = {"planter": ("arm", "L4"), "seedmeter": ("needles", "L"), "pickup": ("linkage", "l5")}


@dataclass(frozen=True)
class _Thing:
    xy: np.ndarray
    label: str = ""
    note: dict = field(default_factory=dict, compare=False)


def test_key_of_is_by_value() -> None:
    a = _Thing(np.array([[0.0, 1.0], [2.0, 3.0]]), "a", {"x": 1})
    same = _Thing(np.array([[0.0, 1.0], [2.0, 3.0]]), "a", {"y": object()})
    assert memo.key_of(a) == memo.key_of(same)                 # the uncompared field is left out
    assert memo.key_of(a) != memo.key_of(_Thing(np.array([[0.0, 1.0], [2.0, 3.0000001]]), "a"))
    assert memo.key_of(a) != memo.key_of(_Thing(a.xy.astype(np.float32), "a"))
    assert memo.key_of((1, 2.0)) != memo.key_of([1, 2.0])
    assert memo.key_of(1) != memo.key_of(1.0)
    assert memo.key_of(-0.0) != memo.key_of(0.0)                  # their results' zeros differ
    assert memo.key_of(np.float64(2.5)) == memo.key_of(np.float64(2.5)) != memo.key_of(np.float32(2.5))
    with pytest.raises(TypeError):
        memo.key_of(object())


def test_memo_keeps_a_read_only_result_and_is_bounded() -> None:
    calls = []

    @memo.memo(maxsize=2)
    def build(xy: np.ndarray, scale: float) -> _Thing:
        calls.append(scale)
        return _Thing(xy * scale)

    xy = np.arange(4.0).reshape(2, 2)
    first = build(xy, 2.0)
    assert build(xy.copy(), 2.0) is first and calls == [2.0]
    with pytest.raises(ValueError):
        first.xy[0, 0] = 9.0                                     # a kept result cannot be changed
    build(xy, 3.0)
    build(xy, 4.0)                                               # 2.0 is the least recently used: out
    build(xy, 2.0)
    assert calls == [2.0, 3.0, 4.0, 2.0]


def test_by_identity_recomputes_for_another_array() -> None:
    calls = []

    @memo.by_identity(maxsize=4)
    def total(v: np.ndarray, k: float) -> float:
        calls.append(k)
        return float(v.sum()) * k

    v = np.ones(3)
    assert total(v, 2.0) == total(v, 2.0) == 6.0 and calls == [2.0]
    assert total(v.copy(), 2.0) == 6.0 and calls == [2.0, 2.0]
    assert total(v, 3.0) == 9.0 and calls == [2.0, 2.0, 3.0]


@pytest.mark.parametrize("name", sorted(NUDGE))
def test_a_warm_evaluation_equals_a_cold_one(name: str) -> None:
    """Evaluate a nudged set, then the template: every figure equals the template's cold evaluation."""
    data = tomllib.loads((ROOT / "templates" / f"{name}.toml").read_text(encoding="utf-8"))
    table, key = NUDGE[name]
    memo.clear()
    cold = api.evaluate_json(api.parse(data))
    nudged = json.loads(json.dumps(data))
    nudged[table][key] = data[table][key] * 1.001
    other = api.evaluate_json(api.parse(nudged))
    warm = api.evaluate_json(api.parse(data))
    assert warm == cold
    assert other != cold                                          # the nudge reached the figures
