"""``biosim compare A B``: comparison directory, metric ratios, overlays, checks, bad input."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path
from typing import Any

import pytest

import biosim.compare
from biosim.cli import main
from biosim.core.checks import ComparisonCheck, evaluate_comparison_checks, format_table
from biosim.registry import SYSTEMS

A, B = "configs/link_rigid.yaml", "configs/link_swing.yaml"  # one system, two variants
FAST = ["--set", "sim.duration_s=0.5", "--no-video"]
DIVERGE_B = [
    "--set-b",
    "params.stiffness_n_per_m=1.0e9",  # the top of its range; diverges with Euler at 1 ms
    "sim.timestep_s=1.0e-3",
    "sim.integrator=Euler",
    "params.coupling_timeconst_s=0.002",
]


def _compare(out: Path, *extra: str, a: str = A, b: str = B) -> int:
    return main(["compare", a, b, "--out", str(out), *FAST, *extra])


def _results(run_dir: Path) -> dict[str, Any]:
    return json.loads((run_dir / "metrics.json").read_text())["results"]


def _with_link(monkeypatch: pytest.MonkeyPatch, **fields: Any) -> None:
    """The link entry with extra comparison fields, seen by the compare command only."""
    entry = dataclasses.replace(SYSTEMS["link"], **fields)
    monkeypatch.setattr(biosim.compare, "SYSTEMS", {"link": entry})


def test_compare_writes_two_runs_metric_ratios_and_overlays(tmp_path: Path) -> None:
    out = tmp_path / "cmp"
    assert _compare(out, "--quiet") == 0
    run_a, run_b = out / "a-link_rigid", out / "b-link_swing"
    for d in (run_a, run_b):
        for f in ("config.yaml", "model.xml", "timeseries.npz", "metrics.json"):
            assert (d / f).is_file(), d / f
        assert not (d / "video.mp4").exists()
    cmp = json.loads((out / "comparison.json").read_text())
    assert cmp["system"] == "link" and cmp["status"] == "ok"
    assert (cmp["a"]["status"], cmp["b"]["status"]) == ("ok", "ok")
    assert (cmp["a"]["variant"], cmp["b"]["variant"]) == ("rigid", "deformable")
    assert (cmp["a"]["run_dir"], cmp["b"]["run_dir"]) == ("a-link_rigid", "b-link_swing")

    # Every ratio is the ratio of the two metrics.json values, read back independently.
    ra, rb = _results(run_a), _results(run_b)
    assert cmp["metrics"]
    for key, row in cmp["metrics"].items():
        assert (row["a"], row["b"]) == (ra[key], rb[key]), key
        if row["a"] in (0, None) or row["b"] is None:
            assert row["b_over_a"] is None, key
        else:
            assert row["b_over_a"] == pytest.approx(rb[key] / ra[key], rel=1e-12), key
    drift = cmp["metrics"]["energy_drift_relative"]
    assert drift["b_over_a"] == pytest.approx(
        rb["energy_drift_relative"] / ra["energy_drift_relative"], rel=1e-12
    )
    assert drift["b_over_a"] > 1.0  # the deformable link stores energy in its spring
    assert cmp["metrics"]["length_change_max_m"]["b_over_a"] is None  # rigid: a == 0
    assert "period_s" not in cmp["metrics"] or cmp["metrics"]["period_s"]["a"] is None

    # Default overlay: the first joint coordinates recorded in both runs (rigid: the hinge).
    assert list(cmp["overlays"]) == ["qpos/link_hinge"]
    png = out / cmp["overlays"]["qpos/link_hinge"]["file"]
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert cmp["comparison_checks"] == [] and cmp["comparison_gates_passed"] is True
    assert not list(tmp_path.glob(".*partial*")) and not list(out.glob(".*partial*"))


def test_compare_prints_summary_and_overlays_named_signals(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    out = tmp_path / "cmp"
    signals = "link_length_m,qvel/link_hinge,signals/tip_pos_m_0"
    assert _compare(out, "--signals", signals, "--set-b", "sim.duration_s=0.3") == 0
    text = capsys.readouterr().out
    assert f"run A: {out / 'a-link_rigid'}" in text and f"run B: {out / 'b-link_swing'}" in text
    assert f"comparison directory: {out}" in text and "comparison checks: none" in text
    cmp = json.loads((out / "comparison.json").read_text())
    assert list(cmp["overlays"]) == signals.split(",")
    for row in cmp["overlays"].values():
        assert (out / row["file"]).is_file()
    assert json.loads((out / "b-link_swing" / "metrics.json").read_text())["n_samples"] == 301


def test_comparison_checks_gate_strict_and_system_signals(
    tmp_path: Path, capsys: pytest.CaptureFixture, monkeypatch: pytest.MonkeyPatch
) -> None:
    more_drift = ComparisonCheck(
        name="deformable_drifts_more",
        source="(derived)",
        description="energy drift of B over A",
        unit="-",
        tolerance=0.0,
        metric="energy_drift_relative",
        ratio=True,
        paper_value=1.0,
        comparison="at_least",
    )
    impossible = dataclasses.replace(more_drift, name="impossible", paper_value=1e30)
    _with_link(
        monkeypatch,
        comparison_checks=(more_drift, impossible),
        compare_signals=("link_length_m", "qpos/link_slide"),  # no slide in the rigid variant
    )
    out = tmp_path / "cmp"
    assert _compare(out, "--strict") == 1
    text = capsys.readouterr().out
    assert "deformable_drifts_more" in text and "pass" in text and "FAIL" in text
    cmp = json.loads((out / "comparison.json").read_text())
    rows = {r["name"]: r for r in cmp["comparison_checks"]}
    ra, rb = _results(out / "a-link_rigid"), _results(out / "b-link_swing")
    ratio = rb["energy_drift_relative"] / ra["energy_drift_relative"]
    assert rows["deformable_drifts_more"]["simulated_value"] == pytest.approx(ratio, rel=1e-12)
    assert rows["deformable_drifts_more"]["passed"] and not rows["impossible"]["passed"]
    assert cmp["comparison_gates_passed"] is False
    assert (out / cmp["overlays"]["link_length_m"]["file"]).is_file()
    assert cmp["overlays"]["qpos/link_slide"]["file"] is None

    # Without --strict a failed comparison gate is reported, not an error.
    assert _compare(tmp_path / "cmp2", "--quiet") == 0


def test_divergence_exits_3_with_checks_not_evaluated(
    tmp_path: Path, capsys: pytest.CaptureFixture, monkeypatch: pytest.MonkeyPatch
) -> None:
    check = ComparisonCheck(
        "same_amplitude", "(derived)", "amplitude B / A", "-", 1e-9, metric="amplitude_deg"
    )
    _with_link(monkeypatch, comparison_checks=(check,))
    out = tmp_path / "cmp"
    code = _compare(out, *DIVERGE_B, a=B)
    captured = capsys.readouterr()
    assert code == 3, captured.err
    assert "run B diverged after t=" in captured.err and "n/a" in captured.out
    cmp = json.loads((out / "comparison.json").read_text())
    assert cmp["status"] == "diverged"
    assert (cmp["a"]["status"], cmp["b"]["status"]) == ("ok", "diverged")
    assert cmp["b"]["diverged"].startswith("diverged after t=")
    (row,) = cmp["comparison_checks"]
    assert row["evaluated"] is False and row["note"] == "not evaluated: run B diverged"
    assert (out / "a-link_swing" / "metrics.json").is_file()
    assert (out / "b-link_swing" / "timeseries.npz").is_file()


def _one_line_error(capsys: pytest.CaptureFixture, key: str) -> str:
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    assert f"'{key}'" in err and "expected" in err and "Traceback" not in err
    return err


def test_configs_of_two_systems_exit_2_and_write_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    code = _compare(tmp_path / "cmp", b="configs/centipede_gait.yaml")
    assert code == 2
    err = _one_line_error(capsys, "system")
    assert "link" in err and "centipede" in err
    assert list(tmp_path.iterdir()) == []


BAD_INPUT = [
    (["--set-b", "params.bogus=1"], "params.bogus"),
    (["--set-a", "sim.timestep_s=0"], "sim.timestep_s"),
    (["--set", "variant=soft"], "variant"),
    (["--set-b", "nonsense"], "--set"),
    (["--signals", "no_such_signal"], "--signals"),
    (["--signals", "qpos/link_slide"], "--signals"),  # the rigid variant (A) has no slide
    (["--signals", ","], "--signals"),
]


@pytest.mark.parametrize(("extra", "key"), BAD_INPUT, ids=[" ".join(e) for e, _ in BAD_INPUT])
def test_bad_input_exits_2_and_writes_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture, extra: list[str], key: str
) -> None:
    assert _compare(tmp_path / "cmp", *extra) == 2
    _one_line_error(capsys, key)
    assert list(tmp_path.iterdir()) == []


def test_existing_out_exits_2_and_is_kept(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    out = tmp_path / "cmp"
    out.mkdir()
    (out / "keep.txt").write_text("precious")
    assert _compare(out) == 2
    _one_line_error(capsys, "--out")
    assert [p.name for p in out.iterdir()] == ["keep.txt"]
    assert (out / "keep.txt").read_text() == "precious"


# --- ComparisonCheck on two metrics.json dicts (no run, no system) ------------------------


def _metrics(status: str = "ok", **results: Any) -> dict[str, Any]:
    return {"status": status, "variant": "v", "results": results}


def test_comparison_check_evaluates_two_metric_dicts() -> None:
    a = _metrics(period_s=2.0, nested={"peak": 4.0}, zero=0.0, missing_in_b=1.0, nan=None)
    b = _metrics(period_s=2.2, nested={"peak": 3.0}, zero=1.0, nan=None)
    base = {"source": "(derived)", "description": "d", "unit": "-", "tolerance": 0.01}
    ratio = ComparisonCheck(name="ratio", metric="period_s", ratio=True, paper_value=1.1, **base)
    row = ratio.evaluate(a, b)
    assert row["simulated_value"] == pytest.approx(1.1) and row["passed"] and row["evaluated"]
    assert row["paper_value"] == 1.1 and row["kind"] == "gate" and row["note"] == ""

    diff = ComparisonCheck(name="diff", metric="nested.peak", paper_value=-1.0, **base)
    assert diff.evaluate(a, b)["simulated_value"] == pytest.approx(-1.0)
    assert diff.evaluate(a, b)["passed"]

    measured = ComparisonCheck(
        name="measured",
        measure=lambda ra, rb: rb["results"]["period_s"] - ra["results"]["period_s"],
        expected=lambda ra, rb: 0.1 * ra["results"]["period_s"],
        comparison="at_most",
        tolerance_kind="abs",
        kind="report",
        **{**base, "tolerance": 1e-9},
    )
    row = measured.evaluate(a, b)
    assert row["paper_value"] == pytest.approx(0.2) and row["passed"] and row["kind"] == "report"
    assert not dataclasses.replace(measured, expected=lambda ra, rb: 0.1).evaluate(a, b)["passed"]

    # Failures are reported in the row, never raised.
    for name, metric in (("zero", "zero"), ("gone", "missing_in_b"), ("nan", "nan")):
        check = ComparisonCheck(name=name, metric=metric, ratio=True, paper_value=1.0, **base)
        row = check.evaluate(a, b)
        assert not row["passed"], name
        if name != "nan":
            assert row["note"].startswith("not measurable"), name
        else:
            assert math.isnan(row["simulated_value"])

    # A diverged run: nothing is evaluated; checks that do not apply are left out.
    only_w = dataclasses.replace(ratio, name="only_w", applies=lambda ra, rb: ra["variant"] == "w")
    rows = evaluate_comparison_checks([ratio, only_w], a, _metrics("diverged"))
    assert [r["name"] for r in rows] == ["ratio"]
    assert rows[0]["evaluated"] is False and not rows[0]["passed"]
    assert "n/a (not evaluated: run B diverged)" in format_table(rows)
    assert [r["name"] for r in evaluate_comparison_checks([ratio, only_w], a, b)] == ["ratio"]

    with pytest.raises(ValueError, match="exactly one of measure or metric"):
        ComparisonCheck(name="neither", **base)
    with pytest.raises(ValueError, match="ratio=True needs metric"):
        ComparisonCheck(name="r", measure=lambda ra, rb: 1.0, ratio=True, **base)


def test_compare_metrics_flattens_and_guards_the_ratio() -> None:
    from biosim.compare import compare_metrics

    got = compare_metrics(
        {"x": 2.0, "n": {"y": 4, "flag": True}, "s": "text", "l": [1, 2], "z": 0.0, "u": None},
        {"x": 3.0, "n": {"y": 2, "flag": False}, "s": "t", "l": [3], "z": 5.0, "u": None},
    )
    assert got == {
        "x": {"a": 2.0, "b": 3.0, "b_over_a": 1.5},
        "n.y": {"a": 4, "b": 2, "b_over_a": 0.5},
        "z": {"a": 0.0, "b": 5.0, "b_over_a": None},
    }
