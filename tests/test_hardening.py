"""Hostile and careless input through the CLI (in-process ``main(argv)``), one class each.

Invalid input is exit 2 with one short line before anything runs and nothing written;
divergence is exit 3 with every paper check "not evaluated"; SIGTERM is exit 143 and leaves
nothing; concurrent runs never collide.
"""

from __future__ import annotations

import dataclasses
import json
import os
import shutil
import signal
import threading
import typing
from pathlib import Path
from typing import Any

import annotated_types as at
import mujoco
import numpy as np
import pytest

import biosim.runner
from biosim.cli import main
from biosim.core.record import RunDirectory, reserve_run_dir
from biosim.errors import ConfigError, SimulationDiverged
from biosim.registry import SYSTEMS

LINK = "configs/link_swing.yaml"
FAST = ["--set", "sim.duration_s=0.05", "--no-video", "--quiet"]
DIVERGE = [
    "--set",
    "params.stiffness_n_per_m=1.0e9",
    "sim.timestep_s=1.0e-3",
    "sim.integrator=Euler",
    "params.coupling_timeconst_s=0.002",
]


def _run(out: Path, *extra: str, config: str = LINK) -> int:
    return main(["run", config, "--out", str(out), *extra])


def _one_line_exit_2(code: int, err: str, *needles: str) -> str:
    err = err.strip()
    assert code == 2, err
    assert len(err.splitlines()) == 1, err
    assert err.startswith("biosim: error: ") and "Traceback" not in err
    for n in needles:
        assert n in err, (n, err)
    return err


@pytest.fixture
def no_simulation(monkeypatch: pytest.MonkeyPatch) -> None:
    """Fail the test if a run gets as far as simulating."""

    def simulate(*args: object, **kwargs: object) -> None:
        raise AssertionError("the run was simulated before its input was rejected")

    monkeypatch.setattr(biosim.runner, "simulate", simulate)


def _patch_link(monkeypatch: pytest.MonkeyPatch, **fields: Any) -> None:
    """Replace fields of the registered link entry for one test."""
    entry = dataclasses.replace(SYSTEMS["link"], **fields)
    monkeypatch.setitem(SYSTEMS._loaded, "link", entry)  # type: ignore[attr-defined]


# --- 1. YAML bombs, oversized input, echo truncation --------------------------------------

BILLION_LAUGHS = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{c}: &{c} [{', '.join(['*' + p] * 9)}]\n" for p, c in zip("abcdefgh", "bcdefghi", strict=True)
)

BAD_TEXT = {
    "billion_laughs": (BILLION_LAUGHS, "alias"),
    "anchor_only": ("system: &s link\n", "anchor"),
    "merge_key": ("system: link\nsim: {<<: {duration_s: 1.0}}\n", "merge"),
    "deep_nesting": ("params: " + "[" * 5000 + "]" * 5000 + "\n", "nested"),
    "huge_integer": ("seed: " + "9" * 5000 + "\n", "numbers"),
}


@pytest.mark.parametrize("name", list(BAD_TEXT))
def test_yaml_bombs_and_oddities_in_files_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture, no_simulation: None, name: str
) -> None:
    text, needle = BAD_TEXT[name]
    assert len(text) < 30_000
    cfg = tmp_path / "bomb.yaml"
    cfg.write_text(text)
    code = _run(tmp_path / "out", config=str(cfg))
    err = _one_line_exit_2(code, capsys.readouterr().err, needle)
    assert len(err) < 300
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bomb.yaml"]


@pytest.mark.parametrize(
    ("value", "needle"),
    [
        ("params={a: &x [1, 2], b: *x}", "anchor"),
        ("params=*x", "alias"),
        ("params={<<: {mass_kg: 2.0}}", "merge"),
        ("params=" + "[" * 100 + "]" * 100, "nested"),
    ],
    ids=["anchor_alias", "alias", "merge", "deep"],
)
def test_yaml_bombs_in_set_values_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture, no_simulation: None, value: str, needle: str
) -> None:
    code = _run(tmp_path / "out", "--set", value)
    _one_line_exit_2(code, capsys.readouterr().err, "'params'", needle)
    assert list(tmp_path.iterdir()) == []


def test_oversized_config_file_and_set_value_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture, no_simulation: None
) -> None:
    big = tmp_path / "big.yaml"
    big.write_text("system: link\n" + "# padding\n" * 120_000)  # 1.2 MB
    _one_line_exit_2(_run(tmp_path / "out", config=str(big)), capsys.readouterr().err, "1048576")
    code = _run(tmp_path / "out", "--set", "params.mass_kg=" + "1" * 10_000)
    err = _one_line_exit_2(code, capsys.readouterr().err, "'--set'", "4096")
    assert len(err) < 200
    assert sorted(p.name for p in tmp_path.iterdir()) == ["big.yaml"]


def test_values_echoed_in_errors_are_cut_to_80_characters(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    code = _run(tmp_path / "out", "--set", "params.mass_kg=" + "y" * 3000)
    err = _one_line_exit_2(code, capsys.readouterr().err, "'params.mass_kg'", "...")
    assert len(err) < 200
    msg = str(ConfigError("k" * 500, {"a": "v" * 500}, "something\nelse"))
    assert "\n" not in msg and len(msg) < 220


# --- 2. duplicate keys ----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "key"),
    [
        ("system: link\nsystem: link\n", "system"),
        ("system: link\nsim:\n  duration_s: 0.1\n  duration_s: 0.2\n", "sim.duration_s"),
        ("system: link\ncontroller: {name: zero, name: hinge_pd}\n", "controller.name"),
        (
            "system: quadruped\ncontroller: {back: {knee_kp_n_m_per_rad: 1.0, "
            "knee_kp_n_m_per_rad: 2.0}}\n",
            "controller.back.knee_kp_n_m_per_rad",
        ),
        (
            "system: link\noutput: {camera: {lookat: [1, {a: 1, a: 2}]}}\n",
            "output.camera.lookat.1.a",
        ),
    ],
    ids=["top", "sim", "controller", "nested", "in_list"],
)
def test_duplicate_keys_at_any_level_exit_2_naming_the_dotted_key(
    tmp_path: Path, capsys: pytest.CaptureFixture, no_simulation: None, text: str, key: str
) -> None:
    cfg = tmp_path / "dup.yaml"
    cfg.write_text(text)
    code = _run(tmp_path / "out", config=str(cfg))
    _one_line_exit_2(code, capsys.readouterr().err, f"'{key}'", "once")
    code = _run(tmp_path / "out", "--set", "sim={duration_s: 0.1, duration_s: 0.2}")
    _one_line_exit_2(code, capsys.readouterr().err, "'sim.duration_s'")
    assert not (tmp_path / "out").exists()


# --- 3. resource limits -----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("override", "key"),
    [
        ("sim.timestep_s=1e-300", "sim.timestep_s"),
        ("sim.timestep_s=1e-12", "sim.timestep_s"),
        ("sim.timestep_s=0.5", "sim.timestep_s"),
        ("sim.ctrl_dt_s=1e-300", "sim.ctrl_dt_s"),
        ("sim.ctrl_dt_s=10.0", "sim.ctrl_dt_s"),
        ("sim.duration_s=1e9", "sim.duration_s"),
        ("sim.duration_s=.inf", "sim.duration_s"),
    ],
)
def test_sim_rates_outside_their_range_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture, no_simulation: None, override: str, key: str
) -> None:
    _one_line_exit_2(_run(tmp_path / "out", "--set", override), capsys.readouterr().err, key)
    assert list(tmp_path.iterdir()) == []


def test_physics_steps_and_recorded_memory_are_capped_up_front(
    tmp_path: Path,
    capsys: pytest.CaptureFixture,
    no_simulation: None,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # 1e5 s at 1e-4 s: 1e9 physics steps > 5e8.
    code = _run(tmp_path / "out", "--set", "sim.duration_s=1e5", "sim.timestep_s=1e-4")
    _one_line_exit_2(code, capsys.readouterr().err, "'sim.duration_s'", "5e+08", "1e+09")

    # 4e8 steps (allowed) but 4e8 samples of the link's state: ~33 GiB > 2 GiB. Rejected
    # from the model's state size before the recorder allocates anything.
    def no_recorder(*args: object, **kwargs: object) -> None:
        raise AssertionError("the recorder was allocated")

    monkeypatch.setattr(biosim.runner.Recorder, "__init__", no_recorder)
    over = ["--set", "sim.duration_s=400", "sim.timestep_s=1e-6", "sim.ctrl_dt_s=1e-6"]
    code = _run(tmp_path / "out", *over)
    _one_line_exit_2(code, capsys.readouterr().err, "'sim.duration_s'", "GiB", "samples")
    assert list(tmp_path.iterdir()) == []


# --- 4. absurd parameters ---------------------------------------------------------------------

ABSURD = [
    ("configs/link_swing.yaml", "params.stiffness_n_per_m=1e12"),
    ("configs/link_swing.yaml", "params.mass_kg=1e300"),
    ("configs/link_swing.yaml", "params.rest_length_m=1e-300"),
    ("configs/link_swing.yaml", "params.com_ratio=1e-300"),
    ("configs/link_swing.yaml", "initial.hinge_angle_deg=1e300"),
    ("configs/centipede_step.yaml", "params.l1_mm=1e9"),
    ("configs/centipede_step.yaml", "params.k_a=1e300"),
    ("configs/centipede_step.yaml", "controller.tension_a=1e300"),
    ("configs/centipede_gait.yaml", "controller.force.kp_per_s2=1e300"),
    ("configs/centipede_gait.yaml", "controller.points_file=../../../etc/passwd"),
    ("configs/quadruped_bound.yaml", "params.friction=1e9"),
    ("configs/quadruped_bound.yaml", "params.body_mass_kg=1e-300"),
    ("configs/quadruped_bound.yaml", "controller.back.knee_kp_n_m_per_rad=1e300"),
    ("configs/quadruped_bound.yaml", "controller.debounce_steps=0"),
]


@pytest.mark.parametrize(("config", "override"), ABSURD, ids=[o for _, o in ABSURD])
def test_absurd_parameters_exit_2_naming_the_key(
    tmp_path: Path, capsys: pytest.CaptureFixture, no_simulation: None, config: str, override: str
) -> None:
    code = _run(tmp_path / "out", "--set", override, config=config)
    _one_line_exit_2(code, capsys.readouterr().err, f"'{override.split('=')[0]}'")
    assert list(tmp_path.iterdir()) == []


def _bounds(tp: Any) -> tuple[float | None, float | None]:
    lo = hi = None
    for m in getattr(tp, "__metadata__", ()):
        for c in [m, *getattr(m, "metadata", [])]:
            if isinstance(c, at.Ge | at.Gt):
                lo = getattr(c, "ge", getattr(c, "gt", None))
            if isinstance(c, at.Le | at.Lt):
                hi = getattr(c, "le", getattr(c, "lt", None))
    return lo, hi


def _unbounded_fields(cls: type, prefix: str) -> list[str]:
    out = []
    for name, tp in typing.get_type_hints(cls, include_extras=True).items():
        base = typing.get_origin(tp) is typing.Annotated and typing.get_args(tp)[0]
        if dataclasses.is_dataclass(tp):
            out += _unbounded_fields(tp, f"{prefix}.{name}")
        elif typing.get_origin(tp) is tuple:
            out += [f"{prefix}.{name}" for a in typing.get_args(tp) if None in _bounds(a)]
        elif base in (int, float) and None in _bounds(tp):
            out.append(f"{prefix}.{name}")
    return out


@pytest.mark.parametrize("system", list(SYSTEMS))
def test_every_parameter_and_gain_has_a_range(system: str) -> None:
    entry = SYSTEMS[system]
    missing = _unbounded_fields(entry.params_cls, "params")
    missing += _unbounded_fields(entry.initial_cls, "initial")
    for name, c in entry.controllers.items():
        missing += _unbounded_fields(c.config_cls, f"controller[{name}]")
    assert missing == []


@pytest.mark.parametrize(
    "exc",
    [
        OverflowError("math range error"),
        ZeroDivisionError("float division by zero"),
        ValueError(
            "Error: mass and inertia of moving bodies must be larger than mjMINVAL\n"
            "Element name 'link', id 2\n" + "x" * 2000
        ),
    ],
    ids=["overflow", "zero_division", "multiline_compile_error"],
)
def test_builder_failures_are_one_line_exit_2(
    tmp_path: Path,
    capsys: pytest.CaptureFixture,
    monkeypatch: pytest.MonkeyPatch,
    no_simulation: None,
    exc: Exception,
) -> None:
    def build(params: Any, variant: str) -> mujoco.MjSpec:
        raise exc

    _patch_link(monkeypatch, build=build)
    code = _run(tmp_path / "out", "--set", "params.mass_kg=3.5")
    err = _one_line_exit_2(code, capsys.readouterr().err, "params.mass_kg=3.5", type(exc).__name__)
    assert len(err) < 500
    assert list(tmp_path.iterdir()) == []


def test_real_compile_error_is_one_line_naming_the_parameter(
    tmp_path: Path, capsys: pytest.CaptureFixture, no_simulation: None
) -> None:
    # A 10 t trunk with the thesis's pitch inertia violates the triangle inequality.
    code = _run(
        tmp_path / "out", "--set", "params.body_mass_kg=1e4", config="configs/quadruped_bound.yaml"
    )
    _one_line_exit_2(code, capsys.readouterr().err, "params.body_mass_kg=10000.0", "compile")


def test_link_coupling_must_span_two_timesteps(
    tmp_path: Path, capsys: pytest.CaptureFixture, no_simulation: None
) -> None:
    code = _run(tmp_path / "out", "--set", "params.coupling_timeconst_s=1.5e-4")
    _one_line_exit_2(code, capsys.readouterr().err, "'params.coupling_timeconst_s'", "2 timesteps")


# --- 5. output paths --------------------------------------------------------------------------


def test_out_under_a_file_or_existing_exits_2_before_simulating(
    tmp_path: Path, capsys: pytest.CaptureFixture, no_simulation: None
) -> None:
    f = tmp_path / "file.txt"
    f.write_text("keep")
    for out in (f / "run", f / "a" / "b" / "run", f, tmp_path):
        _one_line_exit_2(_run(out, *FAST), capsys.readouterr().err, "'--out'")
    assert f.read_text() == "keep" and sorted(p.name for p in tmp_path.iterdir()) == ["file.txt"]


@pytest.mark.skipif(not Path("/sys").is_dir(), reason="needs a read-only /sys")
def test_unwritable_output_dir_exits_2_before_simulating(
    tmp_path: Path, capsys: pytest.CaptureFixture, no_simulation: None
) -> None:
    code = main(["run", LINK, *FAST, "--set", "output.dir=/sys/biosim-runs"])
    _one_line_exit_2(code, capsys.readouterr().err, "'output.dir'", "created")
    code = _run(Path("/sys/biosim-runs/deeper/run"), *FAST)
    _one_line_exit_2(code, capsys.readouterr().err, "'--out'")


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_read_only_parent_exits_2(
    tmp_path: Path, capsys: pytest.CaptureFixture, no_simulation: None
) -> None:
    ro = tmp_path / "ro"
    ro.mkdir(mode=0o500)
    try:
        _one_line_exit_2(_run(ro / "run", *FAST), capsys.readouterr().err, "writable")
    finally:
        ro.chmod(0o700)


# --- 6. cameras -------------------------------------------------------------------------------


def test_unknown_named_camera_exits_2_listing_the_models_cameras(
    tmp_path: Path,
    capsys: pytest.CaptureFixture,
    monkeypatch: pytest.MonkeyPatch,
    no_simulation: None,
) -> None:
    named = ["--set", "output.camera={mode: named, name: nope}"]
    _one_line_exit_2(_run(tmp_path / "a", *named), capsys.readouterr().err, "has none")
    build = SYSTEMS["link"].build

    def with_cameras(params: Any, variant: str) -> mujoco.MjSpec:
        spec = build(params, variant)
        spec.worldbody.add_camera(name="side", pos=[0, -2, 1])
        spec.worldbody.add_camera(name="top", pos=[0, 0, 3])
        return spec

    _patch_link(monkeypatch, build=with_cameras)
    code = _run(tmp_path / "b", *named, "--no-video")  # checked even without a video
    _one_line_exit_2(code, capsys.readouterr().err, "'output.camera.name'", "side, top")
    code = _run(tmp_path / "c", "--set", "output.camera={mode: track, body: nobody}")
    _one_line_exit_2(code, capsys.readouterr().err, "'output.camera.body'", "link")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("config", "override", "keys", "not_keys"),
    [
        (LINK, "output.camera.foo=1", "mode, body, name, distance", "fps"),
        ("configs/centipede_gait.yaml", "controller.force.bar=1", "kp_per_s2, kd_per_s", "cycle_s"),
        ("configs/quadruped_bound.yaml", "controller.swing.x=1", "hip_kp_n_m_per_rad", "back"),
    ],
)
def test_unknown_nested_keys_list_the_nested_sections_keys(
    tmp_path: Path,
    capsys: pytest.CaptureFixture,
    config: str,
    override: str,
    keys: str,
    not_keys: str,
) -> None:
    err = _one_line_exit_2(
        _run(tmp_path / "out", "--set", override, config=config),
        capsys.readouterr().err,
        f"'{override.split('=')[0]}'",
        keys,
    )
    assert not_keys not in err.split("known keys:")[1]


# --- 7. video sizes ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("override", "needle"),
    [
        ("output.width=63", "64"),
        ("output.height=16", "64"),
        ("output.width=641", "even"),
        ("output.height=481", "even"),
    ],
)
def test_video_sizes_are_even_and_at_least_64_px(
    tmp_path: Path, capsys: pytest.CaptureFixture, override: str, needle: str
) -> None:
    err = _one_line_exit_2(_run(tmp_path / "out", "--set", override), capsys.readouterr().err)
    assert f"'{override.split('=')[0]}'" in err and needle in err


def test_video_is_h264_yuv420p(tmp_path: Path) -> None:
    import imageio_ffmpeg

    from biosim.core.render import write_video

    frames = (np.full((64, 96, 3), 40 * i, np.uint8) for i in range(4))
    assert write_video(tmp_path / "v.mp4", frames, 10) == 4
    reader = imageio_ffmpeg.read_frames(str(tmp_path / "v.mp4"))
    meta = next(reader)
    reader.close()
    assert meta["codec"] == "h264" and meta["pix_fmt"].startswith("yuv420p")
    assert meta["size"] == (96, 64)


# --- 8. metrics on short runs -----------------------------------------------------------------


def test_short_run_reports_checks_not_applicable(tmp_path: Path) -> None:
    out = tmp_path / "r"
    code = _run(out, *FAST, config="configs/centipede_step.yaml")
    assert code == 0
    metrics = json.loads((out / "metrics.json").read_text())
    assert "step_overshoot_fraction_tip" in metrics["results"]["not_applicable"]
    (row,) = [r for r in metrics["paper_checks"] if r["name"] == "step_over_damped"]
    assert row["note"].startswith("not applicable") and "before the step" in row["note"]
    assert row["evaluated"] is False and row["passed"] is False


def test_a_failing_metric_or_plot_never_loses_the_run(
    tmp_path: Path, capsys: pytest.CaptureFixture, monkeypatch: pytest.MonkeyPatch
) -> None:
    def metrics(run: Any) -> dict:
        return {}["missing"]

    def plots(run: Any, folder: Path) -> None:
        raise IndexError("index 0 is out of bounds for axis 0 with size 0")

    _patch_link(monkeypatch, metrics=metrics, plots=plots)
    out = tmp_path / "r"
    assert _run(out, *FAST) == 0
    err = capsys.readouterr().err
    assert "Traceback" not in err and "plots not written" in err
    metrics_json = json.loads((out / "metrics.json").read_text())
    assert "KeyError" in metrics_json["results"]["not_applicable"]
    from_metrics = {c.name for c in SYSTEMS["link"].paper_checks if c.metric is not None}
    rows = [r for r in metrics_json["paper_checks"] if r["name"] in from_metrics]
    assert rows
    for r in rows:
        assert r["note"].startswith("not applicable") and r["evaluated"] is False


# --- 9. concurrent runs -----------------------------------------------------------------------


def _in_threads(*argvs: list[str]) -> list[int]:
    codes: list[int] = [-1] * len(argvs)
    barrier = threading.Barrier(len(argvs))

    def work(i: int) -> None:
        barrier.wait()
        codes[i] = main(argvs[i])

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(argvs))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return codes


def test_two_runs_into_the_same_out_never_collide(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    argv = ["run", LINK, "--out", str(tmp_path / "run"), *FAST]
    codes = _in_threads(argv, argv)
    err = capsys.readouterr().err
    assert sorted(codes) == [0, 2], err
    assert "Traceback" not in err and "does not exist yet" in err
    assert json.loads((tmp_path / "run" / "metrics.json").read_text())["status"] == "ok"
    assert [p.name for p in tmp_path.iterdir()] == ["run"]


def test_default_named_runs_in_the_same_second_get_distinct_directories(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    same = tmp_path / "runs" / "link_swing-20250101-000000"
    monkeypatch.setattr(biosim.runner, "default_run_dir", lambda cfg: same)
    argv = ["run", LINK, *FAST, "--set", f"output.dir={tmp_path / 'runs'}"]
    assert _in_threads(argv, argv, argv) == [0, 0, 0]
    assert main(argv) == 0
    names = sorted(p.name for p in same.parent.iterdir())
    assert names == [same.name, *(f"{same.name}-{k}" for k in (2, 3, 4))]
    for n in names:
        assert (same.parent / n / "metrics.json").is_file()


def test_claims_and_partial_folders_are_unique(tmp_path: Path) -> None:
    a, _ = reserve_run_dir(tmp_path / "x" / "run", unique=True)
    b, _ = reserve_run_dir(tmp_path / "x" / "run", unique=True)
    assert (a.name, b.name) == ("run", "run-2")
    with pytest.raises(FileExistsError):
        reserve_run_dir(tmp_path / "x" / "run")
    one, two = RunDirectory(a), RunDirectory(a)
    assert one.tmp != two.tmp and str(os.getpid()) in one.tmp.name


# --- 10. SIGTERM ------------------------------------------------------------------------------


@pytest.mark.parametrize("when", ["simulate", "write_csv"])
def test_sigterm_cleans_up_and_exits_143(
    tmp_path: Path, capsys: pytest.CaptureFixture, monkeypatch: pytest.MonkeyPatch, when: str
) -> None:
    original = getattr(biosim.runner, when)

    def terminated(*args: object, **kwargs: object) -> Any:
        os.kill(os.getpid(), signal.SIGTERM)
        return original(*args, **kwargs)

    monkeypatch.setattr(biosim.runner, when, terminated)
    before = signal.getsignal(signal.SIGTERM)
    out = tmp_path / "nested" / "run"
    assert _run(out, *FAST) == 143
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "terminated" in err, err
    assert list(tmp_path.iterdir()) == []  # no run, no partial folder, no created parent
    assert signal.getsignal(signal.SIGTERM) == before


# --- 11. diverged runs ------------------------------------------------------------------------


def test_diverged_run_warns_once_evaluates_no_check_and_prints_a_compact_state(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    out = tmp_path / "run"
    assert _run(out, *DIVERGE, "--no-video", "--quiet") == 3
    err = capsys.readouterr().err.splitlines()
    warnings = [ln for ln in err if ln.startswith("mujoco: warning")]
    assert 1 <= len(warnings) <= 2, err
    (line,) = [ln for ln in err if "diverged after" in ln]
    assert "qpos=[" in line and "qvel=[" in line and len(line) < 400
    metrics = json.loads((out / "metrics.json").read_text())
    rows = metrics["paper_checks"]
    assert rows and {r["kind"] for r in rows} <= {"gate", "report"}
    for r in rows:
        assert r["note"] == "not evaluated: run diverged"
        assert r["passed"] is False and r["evaluated"] is False
    assert metrics["gates_passed"] is False


def test_divergence_message_is_compact_for_long_states() -> None:
    state = {"qpos": np.linspace(-1e12, 1e12, 60), "qvel": np.arange(3.0)}
    msg = str(SimulationDiverged(0.25, "MuJoCo mjWARN_BADQACC x3\nmore", state))
    assert "\n" not in msg and "(n=60)" in msg and "..." in msg and len(msg) < 400


# --- 12. build --check --------------------------------------------------------------------------


def test_build_check_says_missing_and_uses_the_repository_models(
    tmp_path: Path, capsys: pytest.CaptureFixture, monkeypatch: pytest.MonkeyPatch
) -> None:
    models = tmp_path / "models"
    shutil.copytree(Path("models") / "link", models / "link")
    (models / "link" / "rigid.xml").unlink()
    assert main(["build", "link", "--check", "--models-dir", str(models)]) == 1
    err = capsys.readouterr().err
    assert "missing" in err and "rigid.xml" in err and "differ" not in err
    monkeypatch.chdir(tmp_path / "models")  # no ./models here: the repository's is used
    assert main(["build", "link", "--check"]) == 0
    assert "models up to date: link" in capsys.readouterr().out
