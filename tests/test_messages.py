"""What a user reads: plain-word input errors, the check table's summary line, the gates
``--strict`` names, and the rendering message."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import pytest

import biosim.runner
from biosim.cli import main
from biosim.config import load_config
from biosim.core.checks import PaperCheck, failed_gates, format_table, summary_line
from biosim.errors import ConfigError
from biosim.registry import SYSTEMS


@pytest.mark.parametrize(
    "override,expected",
    [
        ("output.camera.distance=-1", "a positive number"),  # gt=0
        ("params.mass_kg=-1", "a number from 1e-06 to 10000"),  # ge/le range
        ("sim.duration_s=0", "a positive number of at most 100000"),  # gt and le
        ("output.fps=0", "an integer from 1 to 240"),
        ("params.mass_kg=abc", "a number"),
        ("output.width=1.5", "an integer"),
        ("output.video=3", "true or false"),
        ("output.dir=3", "text"),
        ("output.camera=3", "a mapping of CameraConfig fields"),
        ("output.camera.lookat=[1,2]", "a list of 3 items"),
        ("output.camera.lookat=[1,2,3,4]", "a list of 3 items"),
        # __post_init__ rules lose their "must be": "expected a whole multiple of ...".
        ("sim.ctrl_dt_s=0.00015", "a whole multiple of sim.timestep_s=0.0005"),
        ("sim.duration_s=1e-5", "at least sim.ctrl_dt_s=0.001"),
    ],
)
def test_input_errors_are_plain_words(override: str, expected: str) -> None:
    with pytest.raises(ConfigError) as info:
        load_config("configs/link_swing.yaml", [override])
    text = str(info.value)
    assert text.endswith(f": expected {expected}"), text
    for jargon in ("Input should", "must be", "valid ", "greater than or equal", "Field required"):
        assert jargon not in text, text


def test_list_error_names_the_list_not_its_missing_item() -> None:
    with pytest.raises(ConfigError) as info:
        load_config("configs/link_swing.yaml", ["output.camera.lookat=[1,2]"])
    assert info.value.key == "output.camera.lookat" and info.value.value == [1, 2]


def _row(name: str, kind: str, passed: bool, evaluated: bool = True) -> dict:
    return {
        "name": name,
        "source": "(derived)",
        "kind": kind,
        "comparison": "within",
        "paper_value": 1.0,
        "simulated_value": 1.0 if passed else 2.0,
        "unit": "-",
        "tolerance": 0.1,
        "tolerance_kind": "rel",
        "passed": passed,
        "note": "" if evaluated else "not evaluated: run diverged",
        "evaluated": evaluated,
    }


def test_check_table_ends_with_the_summary_and_the_off_legend() -> None:
    rows = [
        _row("g1", "gate", True),
        _row("g2", "gate", False),
        _row("g3", "gate", True),
        _row("r1", "report", True),
        _row("r2", "report", False),
        _row("r3", "report", False),
    ]
    last = format_table(rows).splitlines()[-1]
    assert last == (
        "gates: 2 passed, 1 failed; reports: 1 matched, 2 off "
        "(off = a report outside its tolerance; reports are shown, never tuned)"
    )
    assert failed_gates(rows) == ["g2"]
    # Not evaluated (diverged) rows are counted apart, and still block --strict.
    na = [_row("g1", "gate", False, evaluated=False), _row("r1", "report", False, False)]
    assert summary_line(na).startswith(
        "gates: 0 passed, 0 failed, 1 not evaluated; reports: 0 matched, 0 off, 1 not evaluated"
    )
    assert failed_gates(na) == ["g1"]


def _impossible_gate(name: str) -> PaperCheck:
    return PaperCheck(
        name=name,
        source="(choice)",
        description="a gate no run can pass",
        unit="-",
        tolerance=0.0,
        tolerance_kind="abs",
        measure=lambda run: 1.0,
        paper_value=0.0,
    )


def test_strict_quiet_names_the_failing_gates(
    tmp_path: Path, capsys: pytest.CaptureFixture, monkeypatch: pytest.MonkeyPatch
) -> None:
    entry = SYSTEMS["link"]
    checks = (*entry.paper_checks, _impossible_gate("never_a"), _impossible_gate("never_b"))
    monkeypatch.setattr(
        biosim.runner, "SYSTEMS", {"link": dataclasses.replace(entry, paper_checks=checks)}
    )
    argv = ["run", "configs/link_swing.yaml", "--set", "sim.duration_s=0.2", "--no-video"]
    assert main([*argv, "--out", str(tmp_path / "a"), "--strict", "--quiet"]) == 1
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and "never_a, never_b" in lines[0], captured.err
    assert "gates:" not in captured.out  # --quiet: no table
    # Without --strict the same failure is shown in the table, and the exit status is 0.
    assert main([*argv, "--out", str(tmp_path / "b")]) == 0
    captured = capsys.readouterr()
    assert "gates:" in captured.out and "never_a" in captured.out and not captured.err


def test_rendering_says_how_many_frames_unless_quiet(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    argv = [
        "run",
        "configs/link_rigid.yaml",
        "--set",
        "sim.duration_s=0.2",
        "output.width=64",
        "output.height=64",
        "output.fps=10",
        "output.plots=false",
    ]
    assert main([*argv, "--out", str(tmp_path / "a")]) == 0
    n = math.floor(0.2 * 10 + 1e-9) + 1  # frames at t = 0, 0.1, 0.2
    assert f"rendering {n} frames…" in capsys.readouterr().err
    assert main([*argv, "--out", str(tmp_path / "b"), "--quiet"]) == 0
    assert "rendering" not in capsys.readouterr().err
