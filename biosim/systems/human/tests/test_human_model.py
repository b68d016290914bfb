"""Structure, mass properties and zero pose of the 34-DOF human ([human34] Tables 1-2)."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from biosim.common.anthropometry import load_table, scale_to_subject
from biosim.core import spec_utils
from biosim.systems.human import names
from biosim.systems.human.builder import build
from biosim.systems.human.params import (
    DELEVA_ROWS,
    HumanParams,
    body_table,
    limb_placements,
    table2,
    total_mass_kg,
)

P = HumanParams()


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return spec_utils.compile_spec(build(P))


def test_dof_bookkeeping_and_joint_names(model: mujoco.MjModel) -> None:
    assert model.nq == 41 and model.nv == 40
    assert model.joint(0).name == "pelvis" and model.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE
    assert tuple(model.joint(j).name for j in range(1, model.njnt)) == names.JOINTS
    assert len(names.JOINTS) == 34
    assert model.nu == 28  # 8 orthosis motors + 20 upper-body servos


def test_17_segments_and_total_mass(model: mujoco.MjModel) -> None:
    assert model.nbody - 1 == 17
    assert model.body_subtreemass[1] == pytest.approx(62.993, abs=1e-9)
    assert total_mass_kg(P) == pytest.approx(62.993, abs=1e-9)


def test_table2_masses_are_deleva_female_times_63_kg() -> None:
    seg = scale_to_subject(load_table("deleva_female"), 1.70, 63.0)
    for row, parts in DELEVA_ROWS.items():
        assert sum(seg[s].mass_kg for s in parts) == pytest.approx(table2()[row].mass_kg, abs=6e-4)


def test_inertias_equal_table2_with_the_long_axis_on_the_segment(model: mujoco.MjModel) -> None:
    t = table2()
    for b, row in (("pelvis", "Pelvis"), ("torso", "Thorax_Abdomen"), ("thigh_r", "Thigh"),
                   ("shank_l", "Shank"), ("forearm_r", "Forearm")):  # fmt: skip
        i = model.body_inertia[model.body(b).id]
        np.testing.assert_allclose(i, [t[row].ixx, t[row].iyy, t[row].izz], atol=1e-4)
    # Hindfoot + toes: the smallest (longitudinal) moment lies along the foot.
    for seg in ("foot_r", "toes_r"):
        i = model.body_inertia[model.body(seg).id]
        assert np.argmin(i) == 0
    f = t["Foot"]
    both = sum(model.body_inertia[model.body(s).id] for s in ("foot_r", "toes_r"))
    np.testing.assert_allclose(both, [f.izz, f.ixx, f.iyy], atol=1e-4)
    # Table 2: I = m r^2 within rounding.
    for row in t.values():
        assert row.mass_kg * row.r_l_m**2 == pytest.approx(row.izz, abs=2e-4)


def test_zero_pose_geometry_from_table1(model: mujoco.MjModel) -> None:
    d = mujoco.MjData(model)
    mujoco.mj_forward(model, d)
    z0 = P.standing_pelvis_height_m
    hip = d.xanchor[model.joint("hip_flexion_r").id]
    np.testing.assert_allclose(hip, [0.0, -0.085, z0 - 0.0914], atol=1e-9)
    knee = d.xanchor[model.joint("knee_angle_l").id]
    np.testing.assert_allclose(knee, [0.0, 0.085, z0 - 0.0914 - 0.3616], atol=1e-9)
    ankle = d.xanchor[model.joint("ankle_angle_r").id]
    assert ankle[2] == pytest.approx(0.15 * math.sin(math.radians(20)) + 0.025, abs=1e-9)
    toe = d.site_xpos[model.site(names.toe_tip("r")).id]
    assert toe[0] == pytest.approx(0.15 * math.cos(math.radians(20)) + 0.05, abs=1e-9)
    heel = d.site_xpos[model.site(names.heel_site("l")).id]
    assert toe[0] - heel[0] == pytest.approx(table2()["Foot"].length_m, abs=1e-9)
    # Soles on the floor at the zero pose.
    for g in names.foot_geoms("r"):
        gid = model.geom(g).id
        assert d.geom_xpos[gid][2] - model.geom_size[gid][2] == pytest.approx(0.0, abs=1e-9)


ANATOMICAL = {  # OpenSim positive direction -> axis in the zero pose (x fwd, y left, z up)
    "r": {"hip_flexion": (0, -1, 0), "hip_adduction": (1, 0, 0), "hip_rotation": (0, 0, 1),
          "knee_angle": (0, 1, 0), "ankle_angle": (0, -1, 0), "mtp_angle": (0, -1, 0),
          "arm_flex": (0, -1, 0), "arm_add": (1, 0, 0), "elbow_flex": (0, -1, 0)},
    "l": {"hip_flexion": (0, -1, 0), "hip_adduction": (-1, 0, 0), "hip_rotation": (0, 0, -1),
          "knee_angle": (0, 1, 0), "ankle_angle": (0, -1, 0), "mtp_angle": (0, -1, 0),
          "arm_flex": (0, -1, 0), "arm_add": (-1, 0, 0), "elbow_flex": (0, -1, 0)},
}  # fmt: skip


@pytest.mark.parametrize("side", names.SIDES)
def test_axes_are_table1_axes_with_opensim_signs(model: mujoco.MjModel, side: str) -> None:
    d = mujoco.MjData(model)
    mujoco.mj_forward(model, d)
    for kind in ("leg", "arm"):
        for jp in limb_placements(P, side, kind):
            axis = d.xaxis[model.joint(jp.name).id]
            assert abs(abs(axis @ jp.dh_axis) - 1.0) < 1e-9, jp.name  # Table 1's z_i line
            base = jp.name[:-2]
            if base in ANATOMICAL[side]:
                np.testing.assert_allclose(axis, ANATOMICAL[side][base], atol=1e-9)
    sub = d.xaxis[model.joint(names.sided("subtalar_angle", side)).id]
    g = math.radians(P.gamma_deg)
    sign = 1.0 if side == "r" else -1.0
    np.testing.assert_allclose(sub, sign * np.array([math.cos(g), 0, -math.sin(g)]), atol=1e-9)


def test_flexion_moves_the_segments_as_opensim(model: mujoco.MjModel) -> None:
    d = mujoco.MjData(model)
    for j, body, axis, sign in (("hip_flexion_r", "shank_r", 0, 1), ("knee_angle_l", "foot_l",
                                0, -1), ("ankle_angle_r", "toes_r", 2, 1),
                                ("elbow_flex_l", "hand_l", 0, 1)):  # fmt: skip
        d.qpos[:] = model.qpos0
        mujoco.mj_forward(model, d)
        before = d.xpos[model.body(body).id].copy()
        d.qpos[model.joint(j).qposadr[0]] = 0.3
        mujoco.mj_forward(model, d)
        assert sign * (d.xpos[model.body(body).id][axis] - before[axis]) > 0.01, j


def test_left_right_mirror_symmetry(model: mujoco.MjModel) -> None:
    d = mujoco.MjData(model)
    mujoco.mj_forward(model, d)
    for seg in ("thigh", "shank", "foot", "toes", "upper_arm", "forearm", "hand"):
        r, left = model.body(f"{seg}_r").id, model.body(f"{seg}_l").id
        np.testing.assert_allclose(d.xipos[r] * [1, -1, 1], d.xipos[left], atol=1e-12)
        assert model.body_mass[r] == model.body_mass[left]


def test_orthosis_and_afo(model: mujoco.MjModel) -> None:
    for s in names.SIDES:
        for j in names.orthosis_joints(s):
            a = model.actuator(names.motor(j))
            lim = 120.0 if j.startswith("knee") else 150.0
            np.testing.assert_allclose(a.ctrlrange, [-lim, lim])
        for j, k in zip(names.afo_joints(s), (115.0, 57.0, 17.0), strict=True):
            assert model.jnt_stiffness[model.joint(j).id] == k
            assert not any(model.actuator(i).trnid[0] == model.joint(j).id
                           for i in range(model.nu))  # fmt: skip
    assert body_table(P)["toes_r"].mass_kg == pytest.approx(0.15 * 0.813)
