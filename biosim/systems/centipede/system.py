"""Registry entry of the centipede limb ([centipede]): signals, metrics, checks."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from biosim.core.checks import PaperCheck
from biosim.core.controller import NoGains, make_zero_controller
from biosim.core.plots import Panel, XYView, time_series_png, xy_path_png
from biosim.core.randomize import perturbed
from biosim.core.record import RunData, write_json
from biosim.core.schema import CameraConfig, SimConfig
from biosim.errors import ConfigError
from biosim.registry import ControllerEntry, SystemEntry
from biosim.systems.centipede import controllers, kinematics, names, statics
from biosim.systems.centipede.builder import VARIANTS, build
from biosim.systems.centipede.controllers import GaitConfig, InputLengthsConfig, InputStepConfig
from biosim.systems.centipede.params import SEGMENT_KEYS, CentipedeInitialState, CentipedeParams

#: Gait tracking is gated against a tip parked (motionless) at the loop's centroid, computed
#: from the run's own reference ([C]; [centipede] Fig. 14 shows the loop tracked): the RMS
#: tip error after the first cycle at most this fraction of the parked tip's RMS error (the
#: RMS distance of the reference from its centroid) ...
GAIT_RMS_TO_PARKED = 0.3
#: ... and the worst error at the 9 loop points (when the reference passes them, last cycle)
#: at most this fraction of the parked tip's worst point (the farthest point from the centroid).
GAIT_POINT_TO_PARKED = 0.5
#: A joint "moves" when its peak-to-peak angle over the run exceeds this (rad): 0.06 deg.
JOINT_MOVES_RAD = 1e-3
#: Critically damped element: l(0.1 s) within 1 % of W e^(0.1 lambda) (derived, [C]).
ELEMENT_DECAY_TOL = 0.01
#: Over-damped step: overshoot beyond the settled value, fraction of the step size.
OVERSHOOT_TOL = 0.01
#: Input-length tracking (Figs. 9-10 runs): RMS error / commanded shortening.
INPUT_LENGTH_TOL = 0.05
#: Time of the element check, l(0.1 s) [C].
ELEMENT_CHECK_TIME_S = 0.1


def initialize(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    params: CentipedeParams,
    initial: CentipedeInitialState,
    variant: str,
    rng: np.random.Generator,
) -> None:
    """Joint angles and rates (limb) or W and lambda_i W of every element (elements)."""
    initial = perturbed(initial, rng)  # off (unchanged, nothing drawn) unless scale > 0
    if variant == "elements":
        for seg in SEGMENT_KEYS:
            j = model.joint(names.element_slide(seg))
            w = initial.element_elongation_mm
            data.qpos[j.qposadr[0]] = w
            data.qvel[j.dofadr[0]] = (
                params.decay_rate(seg) * w if initial.element_rate_from_lambda else 0.0
            )
        return
    for k, name in enumerate(names.PHI):
        j = model.joint(name)
        data.qpos[j.qposadr[0]] = initial.phi_rad[k]
        data.qvel[j.dofadr[0]] = initial.phi_rate_rad_per_s[k]


def signals(model: mujoco.MjModel, params: CentipedeParams, variant: str) -> dict[str, Any]:
    """Tendon lengths and passive tensions; on the limb also the tip and the input lengths."""
    stiff, damp = model.tendon_stiffness.copy(), model.tendon_damping.copy()
    rest = model.tendon_lengthspring[:, 0].copy()
    out: dict[str, Any] = {
        "tendon_length_mm": lambda m, d: d.ten_length.copy(),
        # Passive spring-damper force along each muscle (positive = pulling), g mm/s^2.
        "tendon_passive_tension": lambda m, d: (
            stiff * (d.ten_length - rest) + damp * d.ten_velocity
        ),
    }
    if variant == "limb":
        out["tip_mm"] = statics.tip_in_paper_frame
        ids = [model.tendon(t).id for t in names.INPUTS]
        out["input_length_mm"] = lambda m, d: d.ten_length[ids].copy()
        out["input_rate_mm_per_s"] = lambda m, d: d.ten_velocity[ids].copy()
    return out


def _phi(run: RunData) -> np.ndarray:
    return np.stack([run.qpos_of(n) for n in names.PHI], axis=1)


def _is_gait(run: RunData) -> bool:
    return run.config.controller_name == "gait_tracking"


def loop_errors(
    t: np.ndarray, tip: np.ndarray, ref: np.ndarray, points: np.ndarray, cycle: float
) -> dict[str, Any]:
    """Tip tracking of a loop after the first cycle, and the same for a tip parked at the centre.

    Args:
        t, tip, ref: sample times (s), tip and reference (n, 3) mm.
        points: the loop points (k, 3) mm; the reference passes through each.
        cycle: loop period (s); at least two cycles are needed.

    Returns:
        ``rms_mm``, ``max_mm`` (tip - reference after the first cycle); ``point_error_mm``
        (|tip - p_k| in the last cycle when the reference is closest to p_k, i.e. passes it);
        ``point_miss_mm`` (closest pass of each point in the last cycle); ``loop_size_mm``
        (largest distance between two points); ``parked_rms_mm`` (RMS distance of the
        reference from its centroid: the RMS error of the best motionless tip) and
        ``parked_point_mm`` (farthest point from that centroid: its worst point error).
    """
    after = t >= cycle - 1e-9
    if after.sum() < 2 or t[-1] < 2 * cycle - 1e-9:
        raise ValueError("gait metrics need at least two full cycles")
    err = np.linalg.norm(tip[after] - ref[after], axis=1)
    last = t >= t[-1] - cycle - 1e-9
    at = [int(np.argmin(np.linalg.norm(ref[last] - p, axis=1))) for p in points]
    centre = ref[after].mean(axis=0)
    return {
        "rms_mm": float(np.sqrt(np.mean(err**2))),
        "max_mm": float(err.max()),
        "point_error_mm": [
            float(np.linalg.norm(tip[last][i] - p)) for i, p in zip(at, points, strict=True)
        ],
        "point_miss_mm": [float(np.linalg.norm(tip[last] - p, axis=1).min()) for p in points],
        "loop_size_mm": float(
            np.linalg.norm(points[:, None, :] - points[None, :, :], axis=2).max()
        ),
        "parked_rms_mm": float(np.sqrt(np.mean(np.sum((ref[after] - centre) ** 2, axis=1)))),
        "parked_point_mm": float(np.linalg.norm(points - centre, axis=1).max()),
    }


def gait_errors(run: RunData) -> dict[str, Any]:
    """:func:`loop_errors` of a ``gait_tracking`` run."""
    points = controllers.load_gait_points(run.config.controller.points_file)
    return loop_errors(
        run.time,
        run.signal("tip_mm"),
        run.signal("tip_ref_mm"),
        points,
        run.config.controller.cycle_s,
    )


def element_response(run: RunData) -> dict[str, dict[str, float]]:
    """l(0.1 s), its critical-damping prediction, the fitted rate and the minimum, per segment."""
    t = run.time
    i = int(np.argmin(np.abs(t - ELEMENT_CHECK_TIME_S)))
    out = {}
    for seg in SEGMENT_KEYS:
        ell = run.qpos_of(names.element_slide(seg))
        lam = run.params.decay_rate(seg)
        early = (t > 0) & (t <= 0.5)
        fit = float(np.polyfit(t[early], np.log(np.abs(ell[early])), 1)[0])
        out[seg] = {
            "l_at_check_mm": float(ell[i]),
            "l_expected_mm": float(kinematics.critical_response(t[i], ell[0], lam)),
            "rate_fit_per_s": fit,
            "rate_paper_per_s": lam,
            "min_mm": float(ell.min()),
        }
    return out


def step_overshoot(run: RunData, joints: bool = False) -> float:
    """Largest overshoot beyond the final value, as a fraction of the step, after the step.

    Args:
        run: an ``input_step`` run.
        joints: measure phi0..phi4 instead of the tip's x, y, z ([centipede] Fig. 11 shows the tip).
    """
    t0 = run.config.controller.step_time_s
    series = _phi(run) if joints else run.signal("tip_mm")
    after = run.time >= t0
    if after.sum() < 2:
        raise ValueError(_before_step(run))
    start, final = series[after][0], series[-1]
    worst = 0.0
    for k in range(series.shape[1]):
        step = final[k] - start[k]
        if abs(step) < 1e-6:
            continue
        beyond = (series[after, k] - final[k]) * math.copysign(1.0, step)
        worst = max(worst, float(beyond.max()) / abs(step))
    return worst


def _before_step(run: RunData) -> str:
    t_end = float(run.time[-1]) if len(run.time) else 0.0
    t0 = run.config.controller.step_time_s
    return f"the run ends at t = {t_end:.4g} s, before the step at t = {t0:.4g} s"


def input_length_error(run: RunData) -> float:
    """RMS of l - l_ref of both inputs after the first half period / largest shortening."""
    c = run.config.controller
    after = run.time >= 0.5 / c.frequency_hz
    if not after.any():
        raise ValueError(f"the run ends before the first half period, {0.5 / c.frequency_hz:.4g} s")
    err = run.signal("input_length_mm")[after] - run.signal("input_length_ref_mm")[after]
    return float(np.sqrt(np.mean(err**2)) / max(c.shortening_a_mm, c.shortening_b_mm, 1e-12))


def metrics(run: RunData) -> dict[str, Any]:
    """Joint ranges, input use, and per scenario: gait errors, step overshoot, length tracking."""
    if run.config.variant == "elements":
        return {"elements": element_response(run)}
    phi = _phi(run)
    ptp = np.ptp(phi, axis=0)
    out: dict[str, Any] = {
        "joint_peak_to_peak_rad": dict(zip(names.PHI, ptp.tolist(), strict=True)),
        "joints_moving": int((ptp > JOINT_MOVES_RAD).sum()),
        "tip_range_mm": np.ptp(run.signal("tip_mm"), axis=0).tolist(),
        "input_tension_max": run.arrays["actuator_force"].max(axis=0).tolist()
        if run.model.nu
        else [],
        "input_shortening_max_mm": (
            run.signal("input_length_mm")[0] - run.signal("input_length_mm").min(axis=0)
        ).tolist(),
    }
    if _is_gait(run) and run.time[-1] >= 2 * run.config.controller.cycle_s - 1e-9:
        g = gait_errors(run)
        limb = run.params.limb_length_mm
        worst = max(g["point_error_mm"])
        out.update(
            {
                "tip_rms_error_mm": g["rms_mm"],
                "tip_rms_error_fraction_of_loop": g["rms_mm"] / g["loop_size_mm"],
                "tip_rms_error_to_parked": g["rms_mm"] / g["parked_rms_mm"],
                "tip_rms_error_fraction_of_limb": g["rms_mm"] / limb,
                "tip_max_error_mm": g["max_mm"],
                "point_error_mm": g["point_error_mm"],
                "point_error_max_mm": worst,
                "point_error_max_fraction_of_loop": worst / g["loop_size_mm"],
                "point_error_max_to_parked": worst / g["parked_point_mm"],
                "point_miss_mm": g["point_miss_mm"],
                "point_miss_max_fraction_of_limb": max(g["point_miss_mm"]) / limb,
                "loop_size_mm": g["loop_size_mm"],
                "parked_tip_rms_error_mm": g["parked_rms_mm"],
                "parked_tip_point_error_mm": g["parked_point_mm"],
                "ik_iterations_max": float(run.signal("ik_iterations").max()),
                "ik_relative_error_max": float(run.signal("ik_relative_error").max()),
            }
        )
    if run.config.controller_name == "input_step":
        if (run.time >= run.config.controller.step_time_s).sum() >= 2:
            out["step_overshoot_fraction_tip"] = step_overshoot(run)
            out["step_overshoot_fraction_joints"] = step_overshoot(run, joints=True)
        else:  # a run shorter than the step time has no step response
            keys = ("step_overshoot_fraction_tip", "step_overshoot_fraction_joints")
            out["not_applicable"] = dict.fromkeys(keys, _before_step(run))
    if run.config.controller_name == "input_lengths":
        half = 0.5 / run.config.controller.frequency_hz
        if run.time[-1] >= half:
            out["input_length_rms_error_fraction"] = input_length_error(run)
        else:  # the error is measured after the first half period only
            out.setdefault("not_applicable", {})["input_length_rms_error_fraction"] = (
                f"the run ends at t = {run.time[-1]:.4g} s, before the first half period "
                f"({half:.4g} s)"
            )
        short = out["input_shortening_max_mm"]
        out["input_b_to_a_shortening_ratio"] = short[1] / max(short[0], 1e-12)
    return out


def check_config(cfg: Any) -> None:
    """The tracking controllers drive the limb's input tendons; the elements have none."""
    if cfg.variant == "elements" and cfg.controller_name in ("gait_tracking", "input_lengths"):
        raise ConfigError(
            "controller.name", cfg.controller_name, "passive or input_step for 'elements'"
        )


def _limb(cfg: Any) -> bool:
    return cfg.variant == "limb"


def _gait(cfg: Any) -> bool:
    return (
        _limb(cfg)
        and cfg.controller_name == "gait_tracking"
        and cfg.sim.duration_s >= 2 * cfg.controller.cycle_s
    )


def _element_check(seg: str) -> PaperCheck:
    return PaperCheck(
        name=f"element_decay_{seg}",
        source="[centipede] Def. 2, Table 2 (C, m) [D: K* = C^2/4m]; decay at 0.1 s (derived)",
        description=f"{seg} element l(0.1 s) from W, vs W exp(-C t / 2m)",
        unit="mm",
        tolerance=ELEMENT_DECAY_TOL,
        metric=f"elements.{seg}.l_at_check_mm",
        expected=lambda run: element_response(run)[seg]["l_expected_mm"],
        applies=lambda cfg: (
            cfg.variant == "elements"
            and cfg.controller_name == "passive"
            and cfg.initial.element_rate_from_lambda
            and cfg.sim.duration_s >= ELEMENT_CHECK_TIME_S
        ),
    )


PAPER_CHECKS = (
    *(_element_check(s) for s in SEGMENT_KEYS),
    PaperCheck(
        name="gait_tip_rms",
        source="[centipede] Sec. 6, Fig. 14 (gait loop tracked); <= 0.3 of a parked tip (choice)",
        description="RMS tip error after the first cycle / that of a tip parked at the centroid",
        unit="-",
        paper_value=0.0,
        tolerance=GAIT_RMS_TO_PARKED,
        tolerance_kind="abs",
        comparison="at_most",
        metric="tip_rms_error_to_parked",
        applies=_gait,
    ),
    PaperCheck(
        name="gait_points_passed",
        source="[centipede] Sec. 6, Figs. 13-14 (9 digitised points); <= 0.5 of a parked tip",
        description="worst tip error at the 9 points (last cycle) / parked tip's worst point",
        unit="-",
        paper_value=0.0,
        tolerance=GAIT_POINT_TO_PARKED,
        tolerance_kind="abs",
        comparison="at_most",
        metric="point_error_max_to_parked",
        applies=_gait,
    ),
    PaperCheck(
        name="ik_converged",
        source="[centipede] Sec. 5.1 (relative-error stop); < 1e-6 (choice)",
        description="largest relative tip error the IK recursion ended with, over the run",
        unit="-",
        paper_value=0.0,
        tolerance=1e-6,
        tolerance_kind="abs",
        comparison="at_most",
        metric="ik_relative_error_max",
        applies=lambda cfg: _limb(cfg) and cfg.controller_name == "gait_tracking",
    ),
    PaperCheck(
        name="underactuated_joints_move",
        source="[centipede] Sec. 3, Figs. 9-10 (2 inputs move the 5-joint limb)",
        description="joints with peak-to-peak angle above 1e-3 rad",
        unit="joints",
        paper_value=4.0,
        tolerance=0.0,
        tolerance_kind="abs",
        comparison="at_least",
        metric="joints_moving",
        applies=lambda cfg: (
            _limb(cfg) and cfg.controller_name in ("gait_tracking", "input_lengths")
        ),
    ),
    PaperCheck(
        name="step_over_damped",
        source="[centipede] Def. 2, Fig. 11 (no oscillation after a step)",
        description="largest overshoot of the tip's x, y, z past the settled value / step",
        unit="-",
        paper_value=0.0,
        tolerance=OVERSHOOT_TOL,
        tolerance_kind="abs",
        comparison="at_most",
        metric="step_overshoot_fraction_tip",
        applies=lambda cfg: _limb(cfg) and cfg.controller_name == "input_step",
    ),
    PaperCheck(
        name="input_lengths_tracked",
        source="[centipede] Sec. 5.2 (forces from length and speed references), Figs. 9-10",
        description="RMS input-length error / commanded shortening after the first half period",
        unit="-",
        paper_value=0.0,
        tolerance=INPUT_LENGTH_TOL,
        tolerance_kind="abs",
        comparison="at_most",
        metric="input_length_rms_error_fraction",
        applies=lambda cfg: _limb(cfg) and cfg.controller_name == "input_lengths",
    ),
    PaperCheck(
        name="input_b_to_a_shortening",
        source="[centipede] Figs. 9-10 (lev.tr.a dominant / both similar)",
        description="measured max shortening of lev.tr.b / lev.tr.a vs the commanded ratio",
        unit="-",
        tolerance=0.1,
        kind="report",
        metric="input_b_to_a_shortening_ratio",
        expected=lambda run: (
            run.config.controller.shortening_b_mm
            / max(run.config.controller.shortening_a_mm, 1e-12)
        ),
        applies=lambda cfg: _limb(cfg) and cfg.controller_name == "input_lengths",
    ),
)


def plots(run: RunData, out_dir: Path) -> None:
    t = run.time
    if run.config.variant == "elements":
        panels = [
            Panel(
                "elongation",
                "mm",
                {s: run.qpos_of(names.element_slide(s)) for s in SEGMENT_KEYS},
            ),
            Panel(
                "rate",
                "mm/s",
                {s: run.qvel_of(names.element_slide(s)) for s in SEGMENT_KEYS},
            ),
        ]
        time_series_png(
            out_dir / "centipede_elements.png",
            t,
            panels,
            title="muscle elements ([centipede] Def. 2)",
        )
        return
    tip = run.signal("tip_mm")
    panels = [
        Panel("tip", "mm", {a: tip[:, i] for i, a in enumerate("xyz")}),
        Panel("joint angle", "rad", {n: run.qpos_of(n) for n in names.PHI}),
        Panel(
            "input length",
            "mm",
            {n: run.signal("input_length_mm")[:, i] for i, n in enumerate(names.INPUTS)},
        ),
        Panel(
            "input tension",
            "g mm/s^2",
            {n: run.arrays["actuator_force"][:, i] for i, n in enumerate(names.INPUTS)},
        ),
    ]
    if _is_gait(run):
        ref = run.signal("tip_ref_mm")
        panels[0] = Panel(
            "tip",
            "mm",
            {
                **{a: tip[:, i] for i, a in enumerate("xyz")},
                **{f"{a} ref": ref[:, i] for i, a in enumerate("xyz")},
            },
        )
        _loop_png(run, out_dir / "centipede_gait_loop.png")
    time_series_png(
        out_dir / "centipede_timeseries.png",
        t,
        panels,
        title=f"centipede ({run.config.controller_name})",
    )


def _loop_png(run: RunData, path: Path) -> None:
    tip, ref = run.signal("tip_mm"), run.signal("tip_ref_mm")
    after = run.time >= run.config.controller.cycle_s
    pts = controllers.load_gait_points(run.config.controller.points_file)
    views = [
        XYView(
            paths={
                "reference": ref[:, [i, j]],
                "tip (after cycle 1)": tip[after][:, [i, j]],
            },
            reference_points={"9 loop points": pts[:, [i, j]]},
            xlabel="xyz"[i],
            ylabel="y",
            title=lab,
        )
        for i, j, lab in [(0, 1, "top: x-y"), (2, 1, "side: z-y")]
    ]
    xy_path_png(path, views, unit="mm", styles={"reference": "k--", "tip (after cycle 1)": "C0"})


def extras(run: RunData, out_dir: Path) -> None:
    """The Fig. 8 workspace: static tips over a grid of the two input tensions (CSV + PNG)."""
    if run.config.variant != "limb":
        return
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    w = statics.workspace_map(run.model, WORKSPACE_MAX_TENSION, WORKSPACE_GRID)
    table = np.column_stack([w["tension_a"], w["tension_b"], w["tip"], w["phi"]])
    header = "tension_a,tension_b,x_mm,y_mm,z_mm," + ",".join(f"{n}_rad" for n in names.PHI)
    np.savetxt(
        out_dir / "workspace.csv", table, delimiter=",", header=header, comments="", fmt="%.9g"
    )
    ok = np.isfinite(w["tip"][:, 0])
    write_json(
        out_dir / "workspace.json",
        {
            "max_tension": WORKSPACE_MAX_TENSION,
            "grid": WORKSPACE_GRID,
            "equilibria_found": int(ok.sum()),
        },
    )
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.5))
    for ax, (i, lab) in zip(axes, [(0, "x (mm)"), (2, "z (mm)")], strict=True):
        sc = ax.scatter(
            w["tip"][ok, i],
            w["tip"][ok, 1],
            c=w["tension_a"][ok] - w["tension_b"][ok],
            s=12,
            cmap="coolwarm",
        )
        if _is_gait(run):
            pts = controllers.load_gait_points(run.config.controller.points_file)
            ax.plot(
                np.r_[pts[:, i], pts[:1, i]], np.r_[pts[:, 1], pts[:1, 1]], "k.-", label="gait loop"
            )
            ax.legend(fontsize=8)
        ax.set_xlabel(lab)
        ax.set_ylabel("y (mm)")
        ax.grid(alpha=0.3)
    fig.colorbar(sc, ax=axes, label="T_a - T_b (g mm/s^2)")
    fig.suptitle("static tips reachable with lev.tr.a, lev.tr.b ([centipede] Fig. 8)")
    fig.savefig(out_dir / "workspace.png", dpi=110)
    plt.close(fig)


#: Workspace grid: tensions in [0, 35]^2 g mm/s^2 (the pull-only limb snaps through its fold
#: beyond T_a + T_b of about 65), 15 x 15 equilibria.
WORKSPACE_MAX_TENSION = 35.0
WORKSPACE_GRID = 15


SYSTEM = SystemEntry(
    name="centipede",
    summary="centipede limb, 5 joints, 45 tendon muscles, 2 inputs ([centipede])",
    params_cls=CentipedeParams,
    initial_cls=CentipedeInitialState,
    variants=VARIANTS,
    build=build,
    initialize=initialize,
    controllers={
        "gait_tracking": ControllerEntry(
            GaitConfig,
            controllers.make_gait,
            "[centipede] Sec. 5 pipeline on the 9-point gait loop",
        ),
        "input_lengths": ControllerEntry(
            InputLengthsConfig, controllers.make_inputs, "prescribed input shortenings (Figs. 9-10)"
        ),
        "input_step": ControllerEntry(
            InputStepConfig, controllers.make_step, "open-loop tension step (Fig. 11)"
        ),
        "passive": ControllerEntry(NoGains, make_zero_controller, "no input: free response"),
    },
    default_controller="input_step",
    sim_defaults=SimConfig(
        duration_s=4.0, timestep_s=1e-4, ctrl_dt_s=1e-2, integrator="implicitfast"
    ),
    camera=CameraConfig(
        mode="fixed", distance=7.0, azimuth_deg=145.0, elevation_deg=-18.0, lookat=(2.0, 0.0, 6.3)
    ),
    signals=signals,
    metrics=metrics,
    paper_checks=PAPER_CHECKS,
    plots=plots,
    check_config=check_config,
    extras=extras,
)
