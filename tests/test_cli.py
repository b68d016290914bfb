"""The CLI in-process through main(argv): success, bad input (exit 2), divergence (exit 3)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from biosim.cli import main

SHORT = ["--set", "sim.duration_s=0.3"]


def _run(tmp_path: Path, *extra: str, config: str = "configs/link_swing.yaml") -> tuple[int, Path]:
    out = tmp_path / "run"
    code = main(["run", config, "--out", str(out), "--quiet", *extra])
    return code, out


def test_run_writes_a_complete_run_directory(tmp_path: Path) -> None:
    code, out = _run(tmp_path, *SHORT)
    assert code == 0
    for f in (
        "config.yaml",
        "model.xml",
        "timeseries.npz",
        "timeseries.csv",
        "metrics.json",
        "provenance.json",
        "video.mp4",
    ):
        assert (out / f).is_file() and (out / f).stat().st_size > 0, f
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["status"] == "ok"
    assert metrics["n_samples"] == 301
    ts = np.load(out / "timeseries.npz")
    assert {"time", "qpos", "qvel", "ctrl", "actuator_force", "signals/link_length_m"} <= set(
        ts.files
    )
    assert ts["qpos"].shape == (301, 3)
    header = (out / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert header[:2] == ["time", "qpos/link_hinge"]
    assert len(header) == sum(np.asarray(ts[k]).reshape(301, -1).shape[1] for k in ts.files)
    prov = json.loads((out / "provenance.json").read_text())
    for key in ("biosim", "mujoco", "numpy", "platform", "git_revision", "seed", "config_hash"):
        assert key in prov
    assert not list(tmp_path.glob(".*partial*"))


def test_run_prints_the_paper_check_table(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    out = tmp_path / "r"
    assert main(["run", "configs/link_rigid.yaml", "--out", str(out), "--no-video"]) == 0
    text = capsys.readouterr().out
    assert "rigid_period" in text and "pass" in text
    assert not (out / "video.mp4").exists()


def test_same_seed_gives_byte_identical_timeseries(tmp_path: Path) -> None:
    a = main(
        [
            "run",
            "configs/link_swing.yaml",
            "--out",
            str(tmp_path / "a"),
            "--no-video",
            "--quiet",
            *SHORT,
        ]
    )
    b = main(
        [
            "run",
            "configs/link_swing.yaml",
            "--out",
            str(tmp_path / "b"),
            "--no-video",
            "--quiet",
            *SHORT,
        ]
    )
    assert a == b == 0
    assert (tmp_path / "a/timeseries.npz").read_bytes() == (
        tmp_path / "b/timeseries.npz"
    ).read_bytes()


BAD_OVERRIDES = [
    (["--set", "params.mass=1.0"], "params.mass"),
    (["--set", "params.mass_kg=heavy"], "params.mass_kg"),
    (["--set", "params.mass_kg=-2.0"], "params.mass_kg"),
    (["--set", "sim.timestep_s=0"], "sim.timestep_s"),
    (["--set", "sim.ctrl_dt_s=1.5e-4"], "sim.ctrl_dt_s"),
    (["--set", "sim.integrator=leapfrog"], "sim.integrator"),
    (["--set", "variant=soft"], "variant"),
    (["--set", "system=unicorn"], "system"),
    (["--set", "controller.name=magic"], "controller.name"),
    (["--set", "params.com_ratio=1.5"], "params.com_ratio"),
    (["--set", "nonsense"], "--set"),
    (["--set", "bogus.key=1"], "bogus"),
    (["--set", "output.fps=0"], "output.fps"),
]


@pytest.mark.parametrize(("extra", "key"), BAD_OVERRIDES, ids=[k for _, k in BAD_OVERRIDES])
def test_bad_config_exits_2_with_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture, extra: list[str], key: str
) -> None:
    code, out = _run(tmp_path, *extra)
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1, err
    assert f"'{key}'" in err and "expected" in err
    assert "Traceback" not in err
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_missing_and_non_yaml_files_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    assert main(["run", str(tmp_path / "nope.yaml"), "--out", str(tmp_path / "x")]) == 2
    assert "existing YAML" in capsys.readouterr().err
    bad = tmp_path / "bad.yaml"
    bad.write_text("system: link\nparams: {mass_kg: [1, 2\n")
    assert main(["run", str(bad), "--out", str(tmp_path / "x")]) == 2
    assert "valid YAML" in capsys.readouterr().err
    bad.write_bytes(b"\xff\xfe\x00binary")
    assert main(["run", str(bad), "--out", str(tmp_path / "x")]) == 2
    assert not (tmp_path / "x").exists()


def test_existing_output_directory_is_never_overwritten(tmp_path: Path) -> None:
    (tmp_path / "run").mkdir()
    (tmp_path / "run" / "keep.txt").write_text("precious")
    code, out = _run(tmp_path, *SHORT)
    assert code == 2
    assert (out / "keep.txt").read_text() == "precious"


def test_divergence_exits_3_and_keeps_partial_data(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    code, out = _run(
        tmp_path,
        "--set", "params.stiffness_n_per_m=1.0e9",
        "--set", "sim.timestep_s=1.0e-3",
        "--set", "sim.integrator=Euler",
        "--set", "params.coupling_timeconst_s=0.002",
        "--no-video",
    )  # fmt: skip
    err = capsys.readouterr().err
    assert code == 3, err
    assert "diverged after t=" in err and "qpos=" in err
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["status"] == "diverged"
    assert metrics["diverged"]["what"]
    ts = np.load(out / "timeseries.npz")
    assert 0 < len(ts["time"]) < 5001
    assert np.isfinite(ts["qpos"]).all()


def test_build_check_detects_a_hand_edited_model(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    models = tmp_path / "models"
    shutil.copytree("models", models)
    assert main(["build", "--all", "--check", "--models-dir", str(models)]) == 0
    f = models / "link" / "deformable.xml"
    f.write_text(f.read_text().replace('stiffness="', 'stiffness="1', 1))
    assert main(["build", "link", "--check", "--models-dir", str(models)]) == 1
    assert "deformable.xml" in capsys.readouterr().err
    assert main(["build", "link", "--models-dir", str(models)]) == 0
    assert main(["build", "link", "--check", "--models-dir", str(models)]) == 0


def test_list_names_systems_variants_and_configs(capsys: pytest.CaptureFixture) -> None:
    assert main(["list"]) == 0
    text = capsys.readouterr().out
    assert "link:" in text and "rigid" in text and "configs/link_rigid.yaml" in text


def test_unknown_build_system_exits_2(capsys: pytest.CaptureFixture) -> None:
    assert main(["build", "unicorn", "--check"]) == 2


def test_model_xml_is_the_model_that_ran(tmp_path: Path) -> None:
    import mujoco

    from biosim.config import load_config
    from biosim.runner import build_model

    code, out = _run(tmp_path, *SHORT, "--no-video")
    assert code == 0
    _, model = build_model(load_config("configs/link_swing.yaml", ["sim.duration_s=0.3"]))
    again = mujoco.MjModel.from_xml_string((out / "model.xml").read_text())
    for arr in ("body_mass", "body_pos", "jnt_stiffness", "dof_damping", "eq_data"):
        assert getattr(again, arr).tobytes() == getattr(model, arr).tobytes(), arr


def test_interrupted_run_leaves_nothing_that_looks_complete(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import biosim.runner

    def interrupted(*args: object, **kwargs: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(biosim.runner, "write_csv", interrupted)
    code, out = _run(tmp_path, *SHORT, "--no-video")
    assert code == 130
    assert not out.exists()
    assert list(tmp_path.iterdir()) == []


def test_set_takes_several_overrides(tmp_path: Path) -> None:
    code, out = _run(tmp_path, "--set", "sim.duration_s=0.2", "params.mass_kg=5.0", "--no-video")
    assert code == 0
    cfg = (out / "config.yaml").read_text()
    assert "mass_kg: 5.0" in cfg and "duration_s: 0.2" in cfg
