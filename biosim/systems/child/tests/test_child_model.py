"""Structure of the children's chain: [child] Sec. III.D lengths, joint order, signs, masses."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from biosim.core import spec_utils
from biosim.systems.child import names
from biosim.systems.child.builder import build
from biosim.systems.child.params import ChildParams, body_mass_kg, cycle_period_s, height_m

#: [child] Sec. III.D as printed (mm), typed here independently of params.LENGTHS_MM.
PAPER_MM = [70, 65, 65, 200, 5, 225, 5, 5, 220, 5, 5, 225, 5, 200, 65, 65, 70]


def _model(age: int = 4, **kw: float) -> mujoco.MjModel:
    return spec_utils.compile_spec(build(ChildParams(age_years=age, **kw)))


def _points(m: mujoco.MjModel, d: mujoco.MjData) -> list[np.ndarray]:
    """O_T, A..P (joint anchors) and R, in chain order."""
    pts = [d.site(names.TOE_TIP_L).xpos.copy()]
    pts += [d.xanchor[m.joint(j).id].copy() for j in names.JOINTS]
    pts.append(d.site(names.TOE_TIP_R).xpos.copy())
    return pts


def test_sixteen_hinges_in_one_chain_from_the_left_foot() -> None:
    m = _model()
    assert m.njnt == 16 and m.nq == 16 and m.nv == 16
    for k, j in enumerate(names.JOINTS):
        jnt = m.joint(j)
        assert jnt.type[0] == mujoco.mjtJoint.mjJNT_HINGE
        parent = m.body_parentid[jnt.bodyid[0]]
        expected_parent = 0 if k == 0 else m.joint(names.JOINTS[k - 1]).bodyid[0]
        assert parent == expected_parent, j
    # The first body under the world carries joint A (no jointless welded base).
    first = [b for b in range(1, m.nbody) if m.body_parentid[b] == 0]
    assert len(first) == 1 and m.body_jntnum[first[0]] == 1
    assert m.joint(names.joint("A")).bodyid[0] == first[0]
    # 3 joints per foot/ankle, 2 per knee, 3 per hip.
    assert names.joint("C") == "ankle_angle_l" and names.joint("E") == "knee_angle_l"
    assert names.joint("H") == "hip_flexion_l" and names.joint("I") == "hip_flexion_r"
    assert names.joint("L") == "knee_angle_r" and names.joint("N") == "ankle_angle_r"


def test_consecutive_axes_are_orthogonal_except_across_the_pelvis() -> None:
    """[child] Sec. III: consecutive axes twisted by 90 deg; H and I are both sagittal."""
    m = _model()
    axes = [m.jnt_axis[m.joint(j).id] for j in names.JOINTS]
    for k in range(15):
        dot = abs(float(np.dot(axes[k], axes[k + 1])))
        if names.LETTERS[k] == "H":
            assert dot == pytest.approx(1.0)
        else:
            assert dot == pytest.approx(0.0, abs=1e-12), names.LETTERS[k]


def test_segment_lengths_are_the_papers_in_metres() -> None:
    m = _model()
    d = mujoco.MjData(m)
    mujoco.mj_kinematics(m, d)
    pts = _points(m, d)
    lengths_mm = [1e3 * np.linalg.norm(b - a) for a, b in zip(pts, pts[1:], strict=False)]
    np.testing.assert_allclose(lengths_mm, PAPER_MM, rtol=0, atol=1e-9)
    # Upright zero pose: both feet on the floor, hips 0.505 m up.
    assert pts[0][2] == pytest.approx(0.0) and pts[-1][2] == pytest.approx(0.0)
    assert pts[8][2] == pytest.approx(0.505) and pts[9][2] == pytest.approx(0.505)


def test_subject_rule_and_masses() -> None:
    """21 kg / 0.95 m at 4 y, 36 kg / 1.36 m at 7 y; shank + foot = 6.5/100.2 of the body."""
    assert body_mass_kg(4) == 21.0 and body_mass_kg(7) == 36.0
    assert height_m(4) == pytest.approx(0.95) and height_m(7) == pytest.approx(1.36)
    assert body_mass_kg(5) == pytest.approx(26.0) and cycle_period_s(7) == pytest.approx(0.85)
    for age, mass in ((4, 21.0), (7, 36.0)):
        m = _model(age)
        markers = 9 * 1e-5  # hindfoot, 2 knee, 4 hip, midfoot, toes markers
        assert m.body_subtreemass[0] == pytest.approx(mass + markers, abs=1e-9)
        shank_r = m.body("shank_r").id
        assert m.body_subtreemass[shank_r] == pytest.approx(
            (4.6 + 1.9) / 100.2 * mass + 2e-5, rel=1e-9
        )
        # HAT: head-neck + trunk + 2 x (upper arm + forearm + hand) of 100.2 %.
        assert m.body("pelvis").mass[0] == pytest.approx((18.2 + 43.0 + 9.0) / 100.2 * mass)


def test_mass_scale_scales_every_segment() -> None:
    a, b = _model(7), _model(7, segment_mass_scale=1.1)
    seg = a.body_mass > 1e-3
    np.testing.assert_allclose(b.body_mass[seg], 1.1 * a.body_mass[seg], rtol=1e-12)


def _in_frame(d: mujoco.MjData, body: str, vec: np.ndarray) -> np.ndarray:
    return d.body(body).xmat.reshape(3, 3).T @ vec


@pytest.mark.parametrize("leg", ["l", "r"])
def test_sagittal_signs_are_flexion_and_plantarflexion_positive(leg: str) -> None:
    """+ hip: knee ahead of the hip in the pelvis frame; + knee: ankle behind the knee in the
    thigh frame; + ankle: toes below the ankle in the shank frame (README "Signs")."""
    m = _model()
    d = mujoco.MjData(m)
    a = math.radians(20.0)
    hip = {"l": ("H", "E"), "r": ("I", "L")}[leg]
    knee = {"l": ("E", "C"), "r": ("L", "N")}[leg]
    ankle = {"l": ("C", "A"), "r": ("N", "P")}[leg]

    def vec(p: str, q: str) -> np.ndarray:
        x = {jj: d.xanchor[m.joint(names.joint(jj)).id] for jj in (p, q)}
        return x[q] - x[p]

    for joint, (p, q), frame, comp, sign in (
        (names.hip(leg), hip, "pelvis", 0, +1),
        (names.knee(leg), knee, f"thigh_{leg}", 0, -1),
        (names.ankle(leg), ankle, f"shank_{leg}", 2, -1),
    ):
        d.qpos[:] = 0
        d.qpos[m.joint(joint).qposadr[0]] = a
        mujoco.mj_kinematics(m, d)
        v = _in_frame(d, frame, vec(p, q))
        assert sign * v[comp] > 0.3 * np.linalg.norm(v) * math.sin(a), joint


def test_left_foot_stays_fixed_whatever_the_leg_angles() -> None:
    m = _model()
    d = mujoco.MjData(m)
    rng = np.random.default_rng(3)
    for _ in range(5):
        d.qpos[:] = 0
        for j in (*names.sagittal("l"), *names.sagittal("r")):
            d.qpos[m.joint(j).qposadr[0]] = rng.uniform(-0.8, 0.8)
        mujoco.mj_kinematics(m, d)
        np.testing.assert_allclose(d.body("foot_l").xpos, [-0.070, 0.11, 0.0], atol=1e-15)
        np.testing.assert_allclose(d.xanchor[m.joint("ankle_angle_l").id], [-0.135, 0.11, 0.065])
