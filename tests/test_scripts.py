"""The scripts' own logic, with their simulations replaced by known answers."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import pytest

SCRIPTS = Path(__file__).resolve().parents[1] / "scripts"


def _load(name: str):
    spec = importlib.util.spec_from_file_location(name, SCRIPTS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_push_limit_bisection_brackets_the_threshold(monkeypatch, capsys) -> None:
    limit = _load("human_push_limit")
    calls: list[tuple[float, float]] = []

    def survives(force_n: float, duration_s: float, sets: tuple[str, ...]) -> bool:
        calls.append((force_n, duration_s))
        return force_n <= 137.3

    monkeypatch.setattr(limit, "survives", survives)
    assert limit.main(["--low", "50", "--high", "400", "--tol", "1"]) == 0
    out = capsys.readouterr().out.splitlines()[-1]
    m = re.fullmatch(r"largest push survived: (\S+) N for 0.2 s \(\S+ N s\); (\S+) N is not", out)
    assert m, out
    lo, hi = float(m[1]), float(m[2])
    assert lo <= 137.3 < hi and hi - lo <= 1.0, out
    assert {d for _, d in calls} == {0.2}


@pytest.mark.parametrize("low, high", [(200.0, 400.0), (10.0, 100.0)])
def test_push_limit_refuses_a_bracket_that_does_not_bracket(monkeypatch, low, high) -> None:
    limit = _load("human_push_limit")
    monkeypatch.setattr(limit, "survives", lambda f, d, s: f <= 137.3)
    assert limit.main(["--low", str(low), "--high", str(high)]) == 2
