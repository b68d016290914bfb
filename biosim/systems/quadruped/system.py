"""Registry entry of the C-leg quadruped: initial state, signals, metrics, paper checks, plots."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from biosim.core.checks import PaperCheck
from biosim.core.contact import ContactReader
from biosim.core.randomize import perturbed
from biosim.core.record import RunData
from biosim.core.schema import CameraConfig, SimConfig
from biosim.registry import ControllerEntry, SystemEntry
from biosim.systems.quadruped import kinematics, names
from biosim.systems.quadruped.builder import VARIANTS, build, contact_groups
from biosim.systems.quadruped.builder import legs as model_legs
from biosim.systems.quadruped.controllers import BoundConfig, Phase, make_bound
from biosim.systems.quadruped.params import PSI_RANGE_RAD, QuadrupedInitialState, QuadrupedParams


def initialize(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    params: QuadrupedParams,
    initial: QuadrupedInitialState,
    variant: str,
    rng: np.random.Generator,
) -> None:
    """Home pose on the slope, the back toe at the world origin ([cleg] Sec. 3.3, Table 1)."""
    p, ini = params, perturbed(initial, rng)  # off (unchanged, nothing drawn) unless scale > 0
    normal, tangent = kinematics.slope_frame(p.incline_rad)
    com = p.half_spacing_m * tangent + (p.leg_length_m + ini.clearance_m) * normal
    pitch = p.incline_rad + ini.pitch_rad
    vel = ini.forward_speed_m_per_s * tangent
    if variant == "planar":
        for j, q, v in (
            (names.ROOT_X, com[0], vel[0]),
            (names.ROOT_Z, com[2], vel[2]),
            (names.ROOT_PITCH, pitch, ini.pitch_rate_rad_per_s),
        ):
            data.qpos[model.joint(j).qposadr[0]] = q
            data.qvel[model.joint(j).dofadr[0]] = v
    else:
        j = model.joint(names.ROOT_FREE)
        a, v0 = int(j.qposadr[0]), int(j.dofadr[0])
        data.qpos[a : a + 3] = com
        data.qpos[a + 3 : a + 7] = [math.cos(pitch / 2), 0.0, -math.sin(pitch / 2), 0.0]
        data.qvel[v0 : v0 + 3] = vel
        data.qvel[v0 + 4] = -ini.pitch_rate_rad_per_s  # body-frame angular velocity about +y
    for leg in model_legs(variant):
        back = names.GROUP_OF[leg] == "back"
        data.qpos[model.joint(names.hip(leg)).qposadr[0]] = (
            ini.back_hip_rad if back else ini.front_hip_rad
        )
        data.qpos[model.joint(names.knee(leg)).qposadr[0]] = (
            ini.back_knee_rad if back else ini.front_knee_rad
        )


def _leg_ids(model: mujoco.MjModel, leg: str) -> tuple[int, int]:
    return model.site(names.rim_site(leg)).id, model.site(names.centre_site(leg)).id


def signals(model: mujoco.MjModel, params: QuadrupedParams, variant: str) -> dict[str, Any]:
    """Body pose in slope coordinates, per-leg psi/chord/contact, body contact, motor power,
    chord-spring stiffness and power."""
    p = params
    legs = model_legs(variant)
    normal, tangent = kinematics.slope_frame(p.incline_rad)
    trunk = model.body(names.TRUNK).id
    sites = [_leg_ids(model, leg) for leg in legs]
    slide_q = [int(model.joint(names.chord_slide(leg)).qposadr[0]) for leg in legs]
    reader = ContactReader(model, contact_groups(p, variant))  # rows: legs, then the body
    motors = np.array(
        [model.actuator(names.hip_motor(leg)).id for leg in legs]
        + [model.actuator(names.knee_motor(leg)).id for leg in legs]
    )
    springs = np.array([model.actuator(names.stiffness_actuator(leg)).id for leg in legs])

    def psi(m: mujoco.MjModel, d: mujoco.MjData) -> np.ndarray:
        return np.array(
            [
                kinematics.contact_geometry(
                    d.site_xpos[a], d.site_xpos[b], p.c_leg_radius_m, normal, tangent
                )[0]
                for a, b in sites
            ]
        )

    def chord_compression(m: mujoco.MjModel, d: mujoco.MjData) -> np.ndarray:
        ps = psi(m, d)
        return np.array([d.qpos[q] for q in slide_q]) * np.cos(ps)

    def normal_force(m: mujoco.MjModel, d: mujoco.MjData) -> np.ndarray:
        # Normal ground reaction of each leg's C (along each contact's normal).
        return reader.normal_forces(d)[: len(legs)]

    def body_contact(m: mujoco.MjModel, d: mujoco.MjData) -> float:
        # any non-foot geom (trunk box, link-1 capsules) on the floor
        return float(reader.in_contact(d)[len(legs)])

    spring_gain = -model.actuator_gainprm[springs, 1]  # n k (N/m) per unit ctrl

    def pitch(m: mujoco.MjModel, d: mujoco.MjData) -> float:
        R = d.xmat[trunk].reshape(3, 3)
        return math.atan2(R[2, 0], R[0, 0]) - p.incline_rad

    return {
        "body_pos_m": lambda m, d: d.xipos[trunk].copy(),
        "body_along_slope_m": lambda m, d: float(d.xipos[trunk] @ tangent),
        "body_height_m": lambda m, d: float(d.xipos[trunk] @ normal),
        "pitch_rad": pitch,
        "psi_geometric_rad": psi,
        "chord_compression_m": chord_compression,
        "foot_normal_force_n": normal_force,
        "body_floor_contact": body_contact,
        "motor_power_w": lambda m, d: d.actuator_force[motors] * d.actuator_velocity[motors],
        "spring_power_w": lambda m, d: d.actuator_force[springs] * d.actuator_velocity[springs],
        # slide stiffness of each model leg's chord spring as set by ctrl (N/m, the pair's in
        # the planar model): the quantity whose changes cost work, see stiffness_modulation_work
        "chord_slide_stiffness_n_per_m": lambda m, d: spring_gain * d.ctrl[springs],
        "chord_slide_m": lambda m, d: np.array([d.qpos[q] for q in slide_q]),
    }


# --- run analysis ------------------------------------------------------------------------

PHASE_NAMES = tuple(ph.name.lower() for ph in Phase)


def phase_segments(run: RunData) -> list[tuple[int, float, float]]:
    """``(phase, start time, duration)`` of every stretch of constant controller phase."""
    t = run.time
    ph = np.rint(run.signal("phase")).astype(int)
    cuts = np.flatnonzero(np.diff(ph)) + 1
    starts = np.concatenate([[0], cuts])
    ends = np.concatenate([cuts, [len(t) - 1]])
    return [
        (int(ph[a]), float(t[a]), float(t[b] - t[a])) for a, b in zip(starts, ends, strict=True)
    ]


def phase_order_fraction(run: RunData) -> float:
    """Fraction of phase changes that follow back stance -> flight -> front stance -> flight."""
    segs = phase_segments(run)
    if len(segs) < 2:
        return math.nan
    ok = [(b[0] - a[0]) % 4 == 1 for a, b in zip(segs[:-1], segs[1:], strict=True)]
    return float(np.mean(ok))


def complete_cycles(run: RunData) -> int:
    """Back stances that were followed by the three other phases in order."""
    segs = phase_segments(run)
    n = 0
    for k in range(len(segs) - 3):
        if [s[0] for s in segs[k : k + 4]] == [0, 1, 2, 3]:
            n += 1
    return n


def _groups(run: RunData) -> np.ndarray:
    legs = model_legs(run.config.variant)
    return np.array([0 if names.GROUP_OF[leg] == "back" else 1 for leg in legs])


def stance_table(run: RunData) -> list[dict[str, float]]:
    """Per stance: pair, start, duration, psi at touchdown/lift-off, mean k_eff and appendage."""
    t = run.time
    groups = _groups(run)
    psi = run.signal("psi_rad")
    k_eff = run.signal("k_eff_n_per_m")
    app = run.signal("appendage")
    out = []
    for ph, t0, dur in phase_segments(run):
        if ph not in (Phase.BACK_STANCE, Phase.FRONT_STANCE) or dur <= 0:
            continue
        g = 0 if ph == Phase.BACK_STANCE else 1
        sel = (t >= t0) & (t < t0 + dur)
        cols = groups == g
        out.append(
            {
                "pair": float(g),
                "start_s": t0,
                "duration_s": dur,
                "psi_touchdown_rad": float(psi[sel][0, cols].mean()),
                "psi_lift_off_rad": float(psi[sel][-1, cols].mean()),
                "k_eff_mean_n_per_m": float(k_eff[sel][:, cols].mean()),
                "appendage_mean": float(app[sel][:, cols].mean()),
            }
        )
    return out


def distance_along_slope(run: RunData) -> float:
    s = run.signal("body_along_slope_m")
    return float(s[-1] - s[0])


def max_abs_pitch(run: RunData) -> float:
    return float(np.abs(run.signal("pitch_rad")).max())


def body_touched(run: RunData) -> bool:
    """Any non-foot geom (trunk box or a link 1) touched the floor (contact group ``body``)."""
    return bool(run.signal("body_floor_contact").max() > 0)


def stiffness_modulation_work(run: RunData) -> np.ndarray:
    """Work (J) put into the chord springs by changing their stiffness, (samples, legs).

    A spring of slide stiffness k holding a compression s stores 1/2 k s^2; changing k by dk at
    that s changes the stored energy by 1/2 s^2 dk, which whatever sets the stiffness (the
    sliding appendage, and the psi law of the C) must supply. The controller writes k at each
    recorded state (ctrl of sample i acts from state i), so sample i carries
    1/2 s_i^2 (k_i - k_{i-1}) per leg (k_{-1} = 0: MuJoCo starts with ctrl 0). Each leg's
    mechanism does its own work: charge |.| per leg, not of the sum over legs.
    """
    k = run.signal("chord_slide_stiffness_n_per_m")
    s = run.signal("chord_slide_m")
    dk = np.diff(k, axis=0, prepend=np.zeros((1, k.shape[1])))
    return 0.5 * s * s * dk


def motor_work_abs(run: RunData) -> float:
    """Hip and knee motor work, positive and negative: sum |tau q'| dt (J, trapezoid)."""
    power = np.abs(run.signal("motor_power_w")).sum(axis=1)
    return float(np.sum(0.5 * (power[1:] + power[:-1]) * np.diff(run.time)))


def _weight_times_distance(run: RunData) -> float:
    mass = float(run.model.body_subtreemass[run.model.body(names.TRUNK).id])
    dist = abs(float(run.signal("body_pos_m")[-1, 0] - run.signal("body_pos_m")[0, 0]))
    return mass * run.params.gravity_m_per_s2 * dist


def cost_of_transport(run: RunData, include_stiffness: bool = True) -> float:
    """Mechanical cost of transport: actuator work over (m g horizontal distance) [P: none].

    Actuator work = the motors' sum |tau q'| dt plus, unless ``include_stiffness`` is False,
    the stiffness-modulation work sum |1/2 s^2 dk| (:func:`stiffness_modulation_work`), the
    work of the mechanism that sets the chord stiffness (README "Energy accounting").
    """
    work = motor_work_abs(run)
    if include_stiffness:
        work += float(np.abs(stiffness_modulation_work(run)).sum())
    wd = _weight_times_distance(run)
    return work / wd if wd > 0 else math.nan


def _motor_peaks(run: RunData, joint: str) -> tuple[float, float]:
    """(peak |joint speed| rad/s, peak motoring power tau q' W per physical leg) of hips/knees."""
    legs = model_legs(run.config.variant)
    jname = names.hip if joint == "hip" else names.knee
    mname = names.hip_motor if joint == "hip" else names.knee_motor
    torque = run.arrays["actuator_force"]  # motor force = torque per physical leg
    speed = np.stack([run.qvel_of(jname(leg)) for leg in legs], axis=1)
    tau = torque[:, [run.model.actuator(mname(leg)).id for leg in legs]]
    return float(np.abs(speed).max()), float((tau * speed).max())


def metrics(run: RunData) -> dict[str, Any]:
    t = run.time
    pos = run.signal("body_pos_m")
    along = distance_along_slope(run)
    duration = float(t[-1] - t[0])
    segs = phase_segments(run)
    durations = {
        name: [d for ph, _, d in segs[1:-1] if ph == i] for i, name in enumerate(PHASE_NAMES)
    }
    cycles = complete_cycles(run)
    stances = stance_table(run)
    legs = model_legs(run.config.variant)
    torque = run.arrays["actuator_force"]  # motor force = torque per physical leg
    ids_hip = [run.model.actuator(names.hip_motor(leg)).id for leg in legs]
    ids_knee = [run.model.actuator(names.knee_motor(leg)).id for leg in legs]
    flight = np.isin(
        np.rint(run.signal("phase")).astype(int),
        [Phase.FLIGHT_AFTER_BACK, Phase.FLIGHT_AFTER_FRONT],
    )
    airborne = run.signal("foot_normal_force_n").sum(axis=1) <= 0
    out: dict[str, Any] = {
        "distance_along_slope_m": along,
        "distance_horizontal_m": float(pos[-1, 0] - pos[0, 0]),
        "climb_m": float(pos[-1, 2] - pos[0, 2]),
        "mean_speed_m_per_s": along / duration if duration > 0 else math.nan,
        "pitch_min_rad": float(run.signal("pitch_rad").min()),
        "pitch_max_rad": float(run.signal("pitch_rad").max()),
        "body_height_mean_m": float(run.signal("body_height_m").mean()),
        "body_height_min_m": float(run.signal("body_height_m").min()),
        "body_touched_ground": body_touched(run),
        "complete_cycles": cycles,
        "phase_order_fraction": phase_order_fraction(run),
        "stride_frequency_hz": cycles / duration if duration > 0 else math.nan,
        "airborne_fraction_of_flight_phases": float(airborne[flight].mean())
        if flight.any()
        else math.nan,
        "peak_hip_torque_n_m_per_leg": float(np.abs(torque[:, ids_hip]).max()),
        "peak_knee_torque_n_m_per_leg": float(np.abs(torque[:, ids_knee]).max()),
        "cost_of_transport": cost_of_transport(run),
        "cost_of_transport_motors_only": cost_of_transport(run, include_stiffness=False),
        "motor_work_abs_j": motor_work_abs(run),
        "stiffness_modulation_work_net_j": float(stiffness_modulation_work(run).sum()),
        "stiffness_modulation_work_abs_j": float(np.abs(stiffness_modulation_work(run)).sum()),
        "peak_hip_speed_rad_per_s": _motor_peaks(run, "hip")[0],
        "peak_knee_speed_rad_per_s": _motor_peaks(run, "knee")[0],
        "peak_hip_power_w_per_leg": _motor_peaks(run, "hip")[1],
        "peak_knee_power_w_per_leg": _motor_peaks(run, "knee")[1],
        "spring_net_work_j": float(
            np.sum(run.signal("spring_power_w").sum(axis=1)[:-1] * np.diff(t))
        ),
    }
    for name, ds in durations.items():
        out[f"{name}_duration_mean_s"] = float(np.mean(ds)) if ds else math.nan
    for g, pair in ((0, "back"), (1, "front")):
        rows = [s for s in stances if s["pair"] == g]
        if rows:
            out[f"{pair}_psi_touchdown_mean_rad"] = float(
                np.mean([r["psi_touchdown_rad"] for r in rows])
            )
            out[f"{pair}_psi_lift_off_mean_rad"] = float(
                np.mean([r["psi_lift_off_rad"] for r in rows])
            )
            out[f"{pair}_k_eff_stance_mean_n_per_m"] = float(
                np.mean([r["k_eff_mean_n_per_m"] for r in rows])
            )
            out[f"{pair}_appendage_stance_mean"] = float(
                np.mean([r["appendage_mean"] for r in rows])
            )
    out["stances"] = stances
    return out


# --- paper checks ------------------------------------------------------------------------

#: [cleg] Sec. 3.3: "the body travels about 15 m in 10 s"; our hard floor is 12 m [C].
PAPER_DISTANCE_M = 15.0
DISTANCE_FLOOR_M = 12.0
#: A fall: body pitch beyond +-0.6 rad relative to the slope [C], or body-ground contact.
FALL_PITCH_RAD = 0.6
#: Loose check [C]: body height about 0.65 m above the stance toe ([cleg] Sec. 3.3), +-0.05 m.
HEIGHT_TOL_M = 0.05


def _bounding_run(cfg: Any) -> bool:
    return cfg.controller_name == "bound"


def _paper_scenario(cfg: Any) -> bool:
    return (
        _bounding_run(cfg)
        and abs(cfg.params.incline_rad - 0.1) < 1e-9
        and cfg.sim.duration_s >= 10.0 - 1e-9
    )


def _home_start(cfg: Any) -> bool:
    i = cfg.initial
    return all(
        v == 0.0
        for v in (i.pitch_rad, i.back_hip_rad, i.front_hip_rad, i.back_knee_rad, i.front_knee_rad)
    )


def _home_offset(run: RunData, axis: int) -> float:
    """Body COM minus back toe at t = 0, along the slope (axis 0) or its normal (axis 1)."""
    p = run.params
    normal, tangent = kinematics.slope_frame(p.incline_rad)
    leg = model_legs(run.config.variant)[0]
    data = mujoco.MjData(run.model)
    data.qpos[:] = run.arrays["qpos"][0]
    mujoco.mj_kinematics(run.model, data)
    _, _, toe = kinematics.contact_geometry(
        data.site_xpos[run.model.site(names.rim_site(leg)).id],
        data.site_xpos[run.model.site(names.centre_site(leg)).id],
        p.c_leg_radius_m,
        normal,
        tangent,
    )
    rel = data.xipos[run.model.body(names.TRUNK).id] - toe
    # The toe is the C's lowest point, so a start clearance lifts toe and body together.
    return float(rel @ (tangent if axis == 0 else normal))


def _mean_psi_sweep(run: RunData) -> float:
    rows = stance_table(run)
    return (
        float(np.mean([r["psi_lift_off_rad"] - r["psi_touchdown_rad"] for r in rows]))
        if rows
        else math.nan
    )


PAPER_CHECKS = (
    PaperCheck(
        name="home_com_along_slope",
        source="[cleg] Sec. 3.3 / Table 2 (X = L = 0.4 m from the back toe)",
        description="body COM ahead of the back toe at the home pose, along the slope",
        unit="m",
        paper_value=0.4,
        tolerance=1e-3,
        tolerance_kind="abs",
        measure=lambda run: _home_offset(run, 0),
        applies=_home_start,
    ),
    PaperCheck(
        name="home_com_height",
        source="[cleg] Sec. 3.3 / Table 2 (Y = l1 + 2 r_l = 0.65 m)",
        description="body COM above the back toe (the C's lowest point) at the home pose",
        unit="m",
        paper_value=0.65,
        tolerance=1e-3,
        tolerance_kind="abs",
        measure=lambda run: _home_offset(run, 1),
        applies=_home_start,
    ),
    PaperCheck(
        name="distance_10s",
        source="[cleg] Sec. 3.3 (about 15 m in 10 s up 0.1 rad); floor 12 m (choice)",
        description="body travel along the slope in the run",
        unit="m",
        paper_value=PAPER_DISTANCE_M,
        tolerance=PAPER_DISTANCE_M - DISTANCE_FLOOR_M,
        tolerance_kind="abs",
        comparison="at_least",
        metric="distance_along_slope_m",
        applies=_paper_scenario,
    ),
    PaperCheck(
        name="no_fall_pitch",
        source="(choice) no fall: pitch within +-0.6 rad; see README",
        description="largest |body pitch| relative to the slope",
        unit="rad",
        paper_value=0.0,
        tolerance=FALL_PITCH_RAD,
        tolerance_kind="abs",
        comparison="at_most",
        measure=max_abs_pitch,
        applies=_bounding_run,
    ),
    PaperCheck(
        name="no_body_ground_contact",
        source="(choice) no fall: no body-ground contact; see README",
        description="1 if any non-foot geom (trunk box, link 1) ever touched the ground",
        unit="-",
        paper_value=0.0,
        tolerance=0.0,
        tolerance_kind="abs",
        comparison="at_most",
        metric="body_touched_ground",
        applies=_bounding_run,
    ),
    PaperCheck(
        name="phase_order",
        source="[cleg] Sec. 2.1 (back stance, flight, front stance, flight)",
        description="fraction of phase changes in the thesis's cyclic order",
        unit="-",
        paper_value=1.0,
        tolerance=0.0,
        tolerance_kind="abs",
        comparison="at_least",
        metric="phase_order_fraction",
        applies=_bounding_run,
    ),
    PaperCheck(
        name="climb_10s",
        source="[cleg] Sec. 3.3 (derived: 15 sin 0.1 = 1.50 m)",
        description="elevation gain of the body",
        unit="m",
        paper_value=PAPER_DISTANCE_M * math.sin(0.1),
        tolerance=0.2,
        kind="report",
        metric="climb_m",
        applies=_paper_scenario,
    ),
    PaperCheck(
        name="mean_speed",
        source="[cleg] Sec. 3.3 (15 m / 10 s)",
        description="mean speed along the slope",
        unit="m/s",
        paper_value=1.5,
        tolerance=0.2,
        kind="report",
        metric="mean_speed_m_per_s",
        applies=_paper_scenario,
    ),
    PaperCheck(
        name="body_height",
        source="[cleg] Sec. 3.3 (derived: about 0.65 m above the stance toe)",
        description="mean body COM height above the slope",
        unit="m",
        paper_value=0.65,
        tolerance=HEIGHT_TOL_M,
        tolerance_kind="abs",
        kind="report",
        metric="body_height_mean_m",
        applies=_bounding_run,
    ),
    PaperCheck(
        name="psi_sweep_per_stance",
        source="[cleg] Table 2 (psi -0.8722 .. +0.8722 each cycle)",
        description="mean psi(lift-off) - psi(touchdown) per stance",
        unit="rad",
        paper_value=2 * PSI_RANGE_RAD,
        tolerance=0.25,
        kind="report",
        measure=_mean_psi_sweep,
        applies=_bounding_run,
    ),
)


def plots(run: RunData, out_dir: Path) -> None:
    """Figures like [cleg] Figs. 3.8-3.15 plus the phase timeline and per-stance psi/k_eff."""
    from biosim.core.plots import Panel, time_series_png, xy_path_png

    t = run.time
    legs = model_legs(run.config.variant)
    pos = run.signal("body_pos_m")
    time_series_png(
        out_dir / "quadruped_body.png",
        t,
        [
            Panel("pitch theta", "rad", {"theta": run.signal("pitch_rad")}),
            Panel("height above slope", "m", {"h": run.signal("body_height_m")}),
            Panel("body X", "m", {"X": pos[:, 0]}),
            Panel("body Y", "m", {"Y": pos[:, 2]}),
        ],
        title=f"quadruped body ({run.config.variant}), [cleg] Figs. 3.8, 3.13-3.14",
    )
    time_series_png(
        out_dir / "quadruped_leg_angles.png",
        t,
        [
            Panel("hip", "rad", {leg: run.qpos_of(names.hip(leg)) for leg in legs}),
            Panel("knee", "rad", {leg: run.qpos_of(names.knee(leg)) for leg in legs}),
            Panel("psi", "rad", {leg: run.signal("psi_rad")[:, i] for i, leg in enumerate(legs)}),
            Panel(
                "k_eff",
                "N/m",
                {leg: run.signal("k_eff_n_per_m")[:, i] for i, leg in enumerate(legs)},
            ),
        ],
        title="leg angles, psi and stiffness used, [cleg] Figs. 3.9-3.12",
    )
    xy_path_png(
        out_dir / "quadruped_path.png",
        {"body COM": (pos[:, 0], pos[:, 2])},
        xlabel="X",
        ylabel="Y",
        unit="m",
        title="body path on the incline, [cleg] Fig. 3.15",
        equal_aspect=False,
    )
    levels = ", ".join(f"{i} {n}" for i, n in enumerate(PHASE_NAMES))
    time_series_png(
        out_dir / "quadruped_phases.png",
        t,
        [
            Panel(
                "controller phase",
                "",
                {"phase": run.signal("phase")},
                shade=[(t0, t0 + dur, PHASE_NAMES[ph]) for ph, t0, dur in phase_segments(run)],
            )
        ],
        title=f"phase timeline ({levels})",
    )


SYSTEM = SystemEntry(
    name="quadruped",
    summary="C-leg quadruped bounding up 0.1 rad, variable-stiffness C legs ([cleg])",
    params_cls=QuadrupedParams,
    initial_cls=QuadrupedInitialState,
    variants=VARIANTS,
    build=build,
    initialize=initialize,
    controllers={
        "bound": ControllerEntry(
            BoundConfig, make_bound, "four-phase bound, foot-placement speed control"
        ),
    },
    default_controller="bound",
    sim_defaults=SimConfig(
        duration_s=10.0, timestep_s=1e-3, ctrl_dt_s=2e-3, integrator="implicitfast"
    ),
    camera=CameraConfig(
        mode="track", body=names.TRUNK, distance=3.0, azimuth_deg=90.0, elevation_deg=-5.0
    ),
    signals=signals,
    metrics=metrics,
    contact_groups=contact_groups,
    paper_checks=PAPER_CHECKS,
    plots=plots,
)
