"""Model checks of the C-leg quadruped ([cleg] Tables 1-2, Sec. 2.2 and 3.3).

Each test compares the MuJoCo model with a closed form of the thesis's geometry or stiffness
law: home pose, chord length, rolling without slip, static compression under load.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from biosim.systems.quadruped import kinematics, names
from biosim.systems.quadruped.builder import build, build_leg_rig, build_roll_rig
from biosim.systems.quadruped.params import (
    PSI_RANGE_RAD,
    QuadrupedInitialState,
    QuadrupedParams,
    motor_torque_limits,
)
from biosim.systems.quadruped.system import initialize

# [cleg] Sec. 3.3 / Table 2: home COM (0.40, 0.65) m from the back toe; forward kinematics of
# the model is exact up to float rounding.
HOME_TOL_M = 1e-9
# [cleg] Table 2 (derived): chord 2 r cos(psi) = 0.3250 / 0.2090 m, printed to 4 digits.
CHORD_DIGITS_TOL_M = 5e-5
# The contact point P on the arc surface: contact penetration plus the capsule polygon's sag.
CHORD_CONTACT_TOL_M = 2e-3
# Acceptance [C]: rolling distance r * delta-angle within 2 %.
ROLL_REL_TOL = 0.02
# Acceptance [C]: static compression within 2 % of load / k_eff(psi).
STATIC_REL_TOL = 0.02
# [cleg] Table 2 (derived): total mass of the planar model, body plus the lumped leg pairs.
TOTAL_MASS_KG = 23.0 + 4 * (0.85 + 0.82)


def _level() -> QuadrupedParams:
    return QuadrupedParams(incline_rad=0.0)


def _home(variant: str, params: QuadrupedParams) -> tuple[mujoco.MjModel, mujoco.MjData]:
    model = build(params, variant).compile()
    data = mujoco.MjData(model)
    initialize(
        model,
        data,
        params,
        QuadrupedInitialState(clearance_m=0.0),
        variant,
        np.random.default_rng(0),
    )
    mujoco.mj_kinematics(model, data)
    return model, data


@pytest.mark.parametrize("variant", ["planar", "spatial"])
def test_home_geometry_com_from_back_toe(variant: str) -> None:
    """Sec. 3.3: all angles zero on level ground, body COM at (0.40, 0.65) m from the back toe."""
    p = _level()
    model, data = _home(variant, p)
    leg = "back" if variant == "planar" else "hl"
    normal, tangent = kinematics.slope_frame(0.0)
    _, _, toe = kinematics.contact_geometry(
        data.site_xpos[model.site(names.rim_site(leg)).id],
        data.site_xpos[model.site(names.centre_site(leg)).id],
        p.c_leg_radius_m,
        normal,
        tangent,
    )
    com = data.xipos[model.body(names.TRUNK).id]
    assert com[0] - toe[0] == pytest.approx(0.40, abs=HOME_TOL_M)
    assert com[2] - toe[2] == pytest.approx(0.65, abs=HOME_TOL_M)
    # the toe is on the ground and the thesis's position formula agrees
    assert toe[2] == pytest.approx(0.0, abs=HOME_TOL_M)
    assert kinematics.home_body_position(p) == pytest.approx((0.40, 0.65), abs=1e-12)


def test_home_pose_on_incline_is_parallel_to_slope() -> None:
    """On the 0.1 rad slope the home pose sits at (0.4, 0.65) in slope coordinates."""
    p = QuadrupedParams()
    model, data = _home("planar", p)
    normal, tangent = kinematics.slope_frame(p.incline_rad)
    com = data.xipos[model.body(names.TRUNK).id]
    assert com @ tangent == pytest.approx(0.40, abs=HOME_TOL_M)
    assert com @ normal == pytest.approx(0.65, abs=HOME_TOL_M)


def test_chord_closed_form() -> None:
    """Chord 0.3250 m at psi = 0 and 0.2090 m at psi = +-0.8722 (Table 2, derived)."""
    p = QuadrupedParams()
    assert kinematics.chord_length(p, 0.0) == pytest.approx(0.3250, abs=CHORD_DIGITS_TOL_M)
    for psi in (-PSI_RANGE_RAD, PSI_RANGE_RAD):
        assert kinematics.chord_length(p, psi) == pytest.approx(0.2090, abs=CHORD_DIGITS_TOL_M)


def _settle_rig(
    psi: float, load_kg: float, steps: int = 3000
) -> tuple[mujoco.MjModel, mujoco.MjData, float]:
    """Leg rig under a load along its chord, spring set from the measured psi every step."""
    p = QuadrupedParams()
    spec = build_leg_rig(p, psi, load_kg)
    spec.option.timestep = 5e-4
    model = spec.compile()
    data = mujoco.MjData(model)
    rim = model.site(names.rim_site("rig")).id
    centre = model.site(names.centre_site("rig")).id
    normal, tangent = kinematics.slope_frame(0.0)
    psi_now = psi
    for _ in range(steps):
        mujoco.mj_forward(model, data)
        psi_now = kinematics.contact_geometry(
            data.site_xpos[rim], data.site_xpos[centre], p.c_leg_radius_m, normal, tangent
        )[0]
        data.ctrl[0] = kinematics.slide_stiffness_factor(p, psi_now, 1.0)
        mujoco.mj_step(model, data)
        assert not data.warning.number.any()
    mujoco.mj_forward(model, data)
    return model, data, psi_now


@pytest.mark.parametrize("psi", [0.0, -PSI_RANGE_RAD, PSI_RANGE_RAD])
def test_chord_in_the_model(psi: float) -> None:
    """The chord in the model: the C stands on its arc at P, and knee-rim to P is 2 r cos psi."""
    p = QuadrupedParams()
    model, data, psi_now = _settle_rig(psi, load_kg=0.5, steps=800)
    rim = data.site_xpos[model.site(names.rim_site("rig")).id]
    centre = data.site_xpos[model.site(names.centre_site("rig")).id]
    toe = centre - p.c_leg_radius_m * np.array([0.0, 0.0, 1.0])
    expected = 0.3250 if psi == 0 else 0.2090
    assert np.linalg.norm(rim - toe) == pytest.approx(expected, abs=CHORD_DIGITS_TOL_M)
    # P is on the arc's surface (capsule polygon) and on the ground, where MuJoCo has contacts
    gap = min(
        _point_capsule_distance(toe, model, data, model.geom(names.arc_geom("rig", i)).id)
        for i in range(p.n_arc_capsules)
    )
    assert abs(gap) < CHORD_CONTACT_TOL_M
    assert data.ncon > 0
    xs = [data.contact[k].pos[0] for k in range(data.ncon)]
    assert min(xs) - CHORD_CONTACT_TOL_M <= toe[0] <= max(xs) + CHORD_CONTACT_TOL_M
    assert abs(toe[2]) < CHORD_CONTACT_TOL_M


def _point_capsule_distance(
    x: np.ndarray, model: mujoco.MjModel, data: mujoco.MjData, gid: int
) -> float:
    half = model.geom_size[gid][1]
    axis = data.geom_xmat[gid].reshape(3, 3)[:, 2]
    c = data.geom_xpos[gid]
    t = float(np.clip((x - c) @ axis, -half, half))
    return float(np.linalg.norm(x - (c + t * axis)) - model.geom_size[gid][0])


def test_c_leg_rolls_without_slip() -> None:
    """A free C rolling on level ground covers r * delta-angle ([C], 2 %)."""
    p = QuadrupedParams()
    spec = build_roll_rig(p)
    spec.option.timestep = 5e-4
    model = spec.compile()
    data = mujoco.MjData(model)
    x, pitch = model.joint(names.RIG_X), model.joint(names.RIG_PITCH)
    omega = -6.0  # clockwise: rolls toward +x
    data.qvel[x.dofadr[0]] = -omega * p.c_leg_radius_m
    data.qvel[pitch.dofadr[0]] = omega
    mujoco.mj_forward(model, data)
    x0, a0 = float(data.qpos[x.qposadr[0]]), float(data.qpos[pitch.qposadr[0]])
    for _ in range(700):  # 0.35 s: the C rolls ~1.1 rad forward, still on its arc
        mujoco.mj_step(model, data)
    dx = float(data.qpos[x.qposadr[0]]) - x0
    da = float(data.qpos[pitch.qposadr[0]]) - a0
    assert da < -0.8
    assert dx == pytest.approx(-p.c_leg_radius_m * da, rel=ROLL_REL_TOL)


@pytest.mark.parametrize("psi", [0.0, 0.4, -0.6, PSI_RANGE_RAD, -PSI_RANGE_RAD])
def test_static_compression_matches_stiffness_law(psi: float) -> None:
    """Load W along the chord: compression along the chord = W / k_eff(psi) ([C], 2 %)."""
    load_kg = 3.0
    p = QuadrupedParams()
    model, data, psi_now = _settle_rig(psi, load_kg)
    assert psi_now == pytest.approx(psi, abs=1e-9)  # psi depends on the C's orientation only
    s = float(data.qpos[model.joint(names.chord_slide("rig")).qposadr[0]])
    compression = s * math.cos(psi_now)
    expected = load_kg * p.gravity_m_per_s2 / kinematics.effective_stiffness(p, psi_now)
    assert compression == pytest.approx(expected, rel=STATIC_REL_TOL)


def test_consistent_law_positive_and_published_law_clamped() -> None:
    """README: the default law [C] stays positive; the printed one is clamped and warns."""
    p = QuadrupedParams()
    psi = np.linspace(-PSI_RANGE_RAD, PSI_RANGE_RAD, 201)
    k = np.array([kinematics.effective_stiffness(p, x) for x in psi])
    assert k.min() > 0
    assert k.max() == pytest.approx(3600.0)
    assert k[0] == pytest.approx(3600.0 * math.cos(PSI_RANGE_RAD))  # 2315 N/m at the ends
    pub = QuadrupedParams(stiffness_law="as_published")
    with pytest.warns(UserWarning, match="negative"):
        lowest = kinematics.check_published_law(pub)
    assert lowest == pytest.approx(-1.0, abs=1e-4)  # derived from Table 2 (C = 10): down to -k
    kp = np.array([kinematics.effective_stiffness(pub, x) for x in psi])
    assert kp.min() == 0.0 and kp.max() == pytest.approx(3600.0)
    # clamped where the printed law is negative: at the sweep ends (raw -0.763 k) and between
    # its zeros pi/20 = 0.157 and 3 pi/20 = 0.471 rad; positive again past 5 pi/20 = 0.785 rad
    assert kinematics.effective_stiffness(pub, PSI_RANGE_RAD) == 0.0
    assert kinematics.effective_stiffness(pub, -0.3) == 0.0
    assert kinematics.effective_stiffness(pub, 0.6) > 0.5 * 3600.0
    assert np.mean(kp == 0.0) == pytest.approx(0.46, abs=0.02)  # README: 46 % of the sweep


def test_motor_line_numbers() -> None:
    """Default motor model (params): 8:1 gear, 320 rad/s rotor no-load -> 40 rad/s at the joint.

    Knee stall 100 N m: at +20 rad/s it can drive 50 N m forward and brake 100 N m; at -20 the
    mirror image; past 40 rad/s it gives no driving torque. ``ideal`` ignores the speed.
    """
    p = QuadrupedParams()
    assert p.motor_model == "torque_speed_line"
    assert p.joint_no_load_speed_rad_per_s == pytest.approx(40.0)
    assert motor_torque_limits(p, 100.0, 20.0) == pytest.approx((-100.0, 50.0))
    assert motor_torque_limits(p, 100.0, -20.0) == pytest.approx((-50.0, 100.0))
    assert motor_torque_limits(p, 100.0, 45.0) == pytest.approx((-100.0, 0.0))
    assert motor_torque_limits(p, 100.0, 0.0) == pytest.approx((-100.0, 100.0))
    ideal = QuadrupedParams(motor_model="ideal")
    assert motor_torque_limits(ideal, 100.0, 45.0) == pytest.approx((-100.0, 100.0))


@pytest.mark.parametrize("variant", ["planar", "spatial"])
@pytest.mark.parametrize("motor_model", ["torque_speed_line", "ideal"])
def test_motor_actuators_apply_the_line_at_any_speed(variant: str, motor_model: str) -> None:
    """The MuJoCo motor (builder._add_motor) reaches exactly the range of the line.

    At joint speeds across +-1.2 omega_0, full positive and negative drive (ctrl +-1) give the
    force range of :func:`motor_torque_limits` wherever |omega| <= omega_0 (1e-9 N m), and any
    drive stays inside it; the force is per physical leg for the lumped planar legs too. The
    ``ideal`` actuator takes the torque as ctrl.
    """
    p = QuadrupedParams(motor_model=motor_model)
    model = build(p, variant).compile()
    data = mujoco.MjData(model)
    leg = "back" if variant == "planar" else "hl"
    w0 = p.joint_no_load_speed_rad_per_s
    for joint, motor, ts in (
        (names.hip(leg), names.hip_motor(leg), p.hip_torque_max_n_m),
        (names.knee(leg), names.knee_motor(leg), p.knee_torque_max_n_m),
    ):
        dof, act = model.joint(joint).dofadr[0], model.actuator(motor).id
        full = 1.0 if motor_model == "torque_speed_line" else ts
        for w in np.linspace(-1.2 * w0, 1.2 * w0, 25):
            lo, hi = motor_torque_limits(p, ts, float(w))
            data.qvel[:] = 0.0
            data.qvel[dof] = w
            forces = []
            for u in np.linspace(-1.0, 1.0, 9):
                data.ctrl[:] = 0.0
                data.ctrl[act] = u * full
                mujoco.mj_forward(model, data)
                forces.append(float(data.actuator_force[act]))
            assert min(forces) >= lo - 1e-9 and max(forces) <= hi + 1e-9
            if abs(w) <= w0:
                assert forces[0] == pytest.approx(lo, abs=1e-9)
                assert forces[-1] == pytest.approx(hi, abs=1e-9)
            # the joint sees the force times the lumped legs
            n = 2.0 if variant == "planar" else 1.0
            assert data.qfrc_actuator[dof] == pytest.approx(n * forces[-1], abs=1e-9)


@pytest.mark.parametrize("variant", ["planar", "spatial"])
def test_structure_and_mass(variant: str) -> None:
    """Table 2 masses; every actuator limited; one spring actuator per leg."""
    model = build(QuadrupedParams(), variant).compile()
    n_legs = 2 if variant == "planar" else 4
    assert model.nu == 3 * n_legs
    assert model.actuator_ctrllimited.all()
    assert float(model.body_subtreemass[0]) == pytest.approx(TOTAL_MASS_KG, abs=0.01)
    assert model.body(names.TRUNK).mass[0] == pytest.approx(23.0)
    assert model.body_inertia[model.body(names.TRUNK).id][1] == pytest.approx(1.091)


@pytest.mark.parametrize("variant", ["planar", "spatial"])
def test_body_contact_group_covers_every_non_foot_geom(variant: str) -> None:
    """A fall is detected on any robot geom that is not a foot: every collidable geom of the
    model is the floor, an arc capsule of a C (a foot group) or in the ``body`` group."""
    from biosim.systems.quadruped.builder import contact_groups, legs

    p = QuadrupedParams()
    model = build(p, variant).compile()
    groups = contact_groups(p, variant)
    feet = {g for leg in legs(variant) for g in groups.groups[leg]}
    body = set(groups.groups[names.BODY_GROUP])
    assert not feet & body
    for gid in range(model.ngeom):
        name = model.geom(gid).name
        if name == names.FLOOR or not (model.geom_contype[gid] or model.geom_conaffinity[gid]):
            continue
        assert name in feet or name in body, name
    assert names.TRUNK_GEOM in body and names.link1_geom(legs(variant)[0]) in body
