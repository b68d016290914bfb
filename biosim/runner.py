"""One experiment from a validated config to a complete run directory.

Order matters for "nothing is lost, nothing half-written": everything that can be rejected
(config, output path, model build) is checked before the run directory is created; the run
directory is assembled in a temporary sibling and renamed into place at the end, including
for a diverged run, whose data up to the divergence is kept.
"""

from __future__ import annotations

import dataclasses
import datetime as _dt
import platform
import subprocess
import sys
import time as _time
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from biosim.core import contact
from biosim.core.checks import evaluate_checks
from biosim.core.controller import Controller
from biosim.core.inverse import PrescribedMotion
from biosim.core.loop import simulate
from biosim.core.record import (
    Recorder,
    RunData,
    RunDirectory,
    derive,
    write_csv,
    write_json,
    write_npz,
)
from biosim.core.schema import ExperimentConfig
from biosim.core.spec_utils import apply_sim_options, compile_spec
from biosim.errors import BuildError, ConfigError, SimulationDiverged
from biosim.registry import SYSTEMS, SystemEntry


@dataclasses.dataclass
class RunResult:
    """What :func:`run_experiment` returns.

    Attributes:
        run_dir: the complete run directory (``None`` when ``write=False``).
        run: recorded data, model and config.
        metrics: content of ``metrics.json``.
        diverged: the divergence, if the run stopped early.
    """

    run_dir: Path | None
    run: RunData
    metrics: dict[str, Any]
    diverged: SimulationDiverged | None

    @property
    def checks(self) -> list[dict[str, Any]]:
        return self.metrics["paper_checks"]


def build_model(cfg: ExperimentConfig) -> tuple[str, mujoco.MjModel]:
    """Build ``cfg``'s system/variant with its sim options; return the MJCF and its model.

    The model is compiled from the MJCF text, not from the spec: MuJoCo writes floats with 6
    significant digits, so this is what makes ``model.xml`` the exact model that ran.
    """
    entry = SYSTEMS[cfg.system]
    spec = entry.build(cfg.params, cfg.variant)
    apply_sim_options(spec, cfg.sim)
    compile_spec(spec)  # compiler errors point at the builder's .info strings
    xml = spec.to_xml()
    return xml, mujoco.MjModel.from_xml_string(xml)


def system_signals(entry: SystemEntry, model: mujoco.MjModel, cfg: ExperimentConfig) -> dict:
    """The system's own derived signals plus, where it declares contact groups, GRF/COP/ZMP."""
    out = dict(entry.signals(model, cfg.params, cfg.variant))
    if entry.contact_groups is not None:
        groups = entry.contact_groups(cfg.params, cfg.variant)
        for name, fn in contact.signals(model, groups).items():
            if name in out:
                raise BuildError(
                    f"{cfg.system}: signal {name!r} is both a system and a contact signal"
                )
            out[name] = fn
    return out


def prepare(
    cfg: ExperimentConfig, model: mujoco.MjModel
) -> tuple[mujoco.MjData, Controller, np.random.Generator]:
    """Initial state, ``mj_forward``, and a reset controller for ``model``."""
    entry = SYSTEMS[cfg.system]
    rng = np.random.default_rng(cfg.seed)
    data = mujoco.MjData(model)
    entry.initialize(model, data, cfg.params, cfg.initial, cfg.variant, rng)
    mujoco.mj_forward(model, data)
    controller = entry.controllers[cfg.controller_name].make(
        cfg.controller, cfg.params, cfg.variant, model
    )
    controller.reset(model, data, rng)
    return data, controller, rng


def default_run_dir(cfg: ExperimentConfig) -> Path:
    stem = Path(cfg.source).stem if cfg.source else cfg.system
    stamp = _dt.datetime.now().strftime("%Y%m%d-%H%M%S")
    base = Path(cfg.output.dir) / f"{stem}-{stamp}"
    path, k = base, 1
    while path.exists():
        k += 1
        path = base.with_name(f"{base.name}-{k}")
    return path


def run_experiment(
    cfg: ExperimentConfig,
    out_dir: str | Path | None = None,
    video: bool | None = None,
    progress: bool = False,
    write: bool = True,
) -> RunResult:
    """Simulate ``cfg`` and write its run directory.

    Args:
        cfg: validated experiment.
        out_dir: run directory to create (must not exist); default
            ``<output.dir>/<config stem>-<timestamp>``.
        video: override ``cfg.output.video``.
        progress: tqdm bar on stderr.
        write: ``False`` returns the data without writing anything (tests, sweeps).

    Returns:
        RunResult. A divergence does not raise: it is in ``RunResult.diverged`` and in
        ``metrics.json`` (``"status": "diverged"``).

    Raises:
        ConfigError: the output path exists.
        BuildError: the model does not compile.
    """
    entry = SYSTEMS[cfg.system]
    final = Path(out_dir) if out_dir is not None else default_run_dir(cfg)
    if write and final.exists():
        raise ConfigError("--out", str(final), "a run directory that does not exist yet")
    t_start = _time.perf_counter()
    xml, model = build_model(cfg)
    data, controller, _ = prepare(cfg, model)
    prescribed = isinstance(controller, PrescribedMotion)
    recorder = Recorder(model, cfg.sim.n_control_steps + 1, record_qacc=prescribed)
    outcome = simulate(model, data, controller, cfg.sim, recorder, progress=progress)

    arrays = recorder.arrays()
    arrays.update(derive(model, arrays, system_signals(entry, model, cfg)))
    groups = entry.contact_groups(cfg.params, cfg.variant) if entry.contact_groups else None
    if groups is not None:
        arrays.update(contact.stance_signals(arrays, groups))
    run = RunData(
        config=cfg,
        params=cfg.params,
        model=model,
        arrays=arrays,
        status="diverged" if outcome.diverged else "ok",
        diverged=str(outcome.diverged) if outcome.diverged else None,
    )
    metrics = _metrics(entry, run, outcome)
    result = RunResult(None, run, metrics, outcome.diverged)
    if not write:
        return result

    with RunDirectory(final) as tmp:
        (tmp / "config.yaml").write_text(cfg.to_yaml())
        (tmp / "model.xml").write_text(xml)
        write_npz(tmp / "timeseries.npz", arrays)
        write_csv(tmp / "timeseries.csv", model, arrays)
        write_json(tmp / "metrics.json", metrics)
        if cfg.output.plots and entry.plots is not None and len(run.time) > 1:
            entry.plots(run, tmp)
        if entry.extras is not None:
            entry.extras(run, tmp)
        want_video = cfg.output.video if video is None else video
        n_frames = 0
        if want_video:
            from biosim.core.render import render_frames, write_video

            cam = cfg.output.camera or entry.camera
            o = cfg.output
            frames = render_frames(
                model, arrays, cam, o.width, o.height, o.fps, o.playback_speed, o.shadows
            )
            n_frames = write_video(tmp / "video.mp4", frames, o.fps)
        wall = _time.perf_counter() - t_start
        write_json(tmp / "provenance.json", _provenance(cfg, outcome, wall, n_frames))
    result.run_dir = final
    return result


def _metrics(entry: SystemEntry, run: RunData, outcome: Any) -> dict[str, Any]:
    cfg = run.config
    out: dict[str, Any] = {
        "status": run.status,
        "system": cfg.system,
        "variant": cfg.variant,
        "sim_time_s": float(run.time[-1]) if len(run.time) else 0.0,
        "n_samples": len(run.time),
        "control_steps": outcome.n_control_steps,
        "physics_steps": outcome.n_control_steps * cfg.sim.n_substeps,
    }
    if outcome.diverged:
        out["diverged"] = {
            "time_s": outcome.diverged.time,
            "what": outcome.diverged.what,
            "message": str(outcome.diverged),
        }
    try:
        out["results"] = dict(entry.metrics(run))
    except Exception as exc:  # noqa: BLE001 - partial (diverged) data may not support a metric
        if run.status == "ok":
            raise
        out["results"] = {"error": f"metrics not computable on partial data: {exc}"}
    out["paper_checks"] = evaluate_checks(entry.paper_checks, run, out["results"])
    gates = [c for c in out["paper_checks"] if c["kind"] == "gate"]
    out["gates_passed"] = all(c["passed"] for c in gates)
    return out


def _git_revision() -> str | None:
    here = Path(__file__).resolve().parent
    try:
        rev = subprocess.run(
            ["git", "-C", str(here), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=5,
            check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(here), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=5,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return rev + ("-dirty" if dirty else "")


def _dist_version(version: Any, missing: type[Exception], dist: str) -> str | None:
    try:
        return version(dist)
    except missing:
        return None


def _provenance(cfg: ExperimentConfig, outcome: Any, wall_s: float, n_frames: int) -> dict:
    from importlib.metadata import PackageNotFoundError, version

    import scipy

    from biosim._version import __version__

    phys = outcome.n_control_steps * cfg.sim.n_substeps
    return {
        "biosim": __version__,
        "mujoco": mujoco.__version__,
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "dm_control": _dist_version(version, PackageNotFoundError, "dm-control"),
        "python": sys.version.split()[0],
        "platform": platform.platform(),
        "machine": platform.machine(),
        "git_revision": _git_revision(),
        "seed": cfg.seed,
        "config_hash": cfg.config_hash(),
        "config_source": cfg.source,
        "argv": sys.argv,
        "created_utc": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"),
        "loop_wall_time_s": outcome.wall_time_s,
        "total_wall_time_s": wall_s,
        "physics_steps_per_s": phys / outcome.wall_time_s if outcome.wall_time_s > 0 else None,
        "realtime_factor": (phys * cfg.sim.timestep_s) / outcome.wall_time_s
        if outcome.wall_time_s > 0
        else None,
        "video_frames": n_frames,
    }
