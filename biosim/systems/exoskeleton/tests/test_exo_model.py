"""Structure and mechanics of the twelve-link exoskeleton ([exo12] Fig. 4, Eqs. 31-40)."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from biosim.common.segments import SegmentSpec, add_variable_length_segment
from biosim.core import inverse, spec_utils
from biosim.systems.exoskeleton import names
from biosim.systems.exoskeleton.builder import build, segment_names
from biosim.systems.exoskeleton.params import ExoParams, link_table, total_mass_kg
from biosim.systems.exoskeleton.reference import StepReference, absolute_angles

P = ExoParams()


def _model(variant: str) -> mujoco.MjModel:
    return spec_utils.compile_spec(build(P, variant))


def test_dof_count_is_24_in_single_support() -> None:
    """12 angles + 12 lengths ([exo12] Sec. III): nv minus the scalar equalities."""
    m = _model("deformable")
    assert m.nv == 36 and m.neq == 12 and m.nv - m.neq == 24
    assert _model("rigid").nv == 12
    for i in range(1, 13):
        assert m.joint(names.hinge(i)).type == mujoco.mjtJoint.mjJNT_HINGE
        assert m.joint(names.length_slide(i)).type == mujoco.mjtJoint.mjJNT_SLIDE
        assert m.actuator(names.motor(i)).trnid[0] == m.joint(names.hinge(i)).id


def test_masses_are_de_leva_male_at_70_kg() -> None:
    """Segment masses = [deleva1996] male fractions x 70 kg; they add up to the subject."""
    table = {lk.index: lk for lk in link_table(P)}
    expected = {1: 1.37, 2: 4.33, 3: 14.16, 8: 2.71, 9: 1.62 + 0.61, 7: (43.46 + 6.94) / 2}
    for i, pct in expected.items():
        assert table[i].mass_kg == pytest.approx(pct / 100 * 70.0, rel=1e-12)
    assert total_mass_kg(P) == pytest.approx(70.0, abs=1e-9)
    rigid = _model("rigid")
    assert rigid.body_subtreemass[0] == pytest.approx(70.0, abs=1e-9)
    # Thigh COM 40.95 % from the hip: n = 0.5905 from the knee (support), 0.4095 from the hip
    # in the swing thigh's MuJoCo direction.
    assert table[3].n == pytest.approx(0.5905) and table[4].n_mujoco == pytest.approx(0.4095)


def test_straight_chain_sites_sit_at_sums_of_lengths() -> None:
    """All hinges at 0: every link along +x, so each end is at the sum of the lengths."""
    for variant in ("rigid", "deformable"):
        m = _model(variant)
        d = mujoco.MjData(m)
        mujoco.mj_kinematics(m, d)
        l0 = P.rest_lengths_m
        ends = {
            1: l0[0],
            2: l0[0] + l0[1],
            3: sum(l0[:3]),
            6: sum(l0[:6]),
            12: sum(l0[:3]) + l0[11],
            11: sum(l0[:3]) + l0[11] + l0[9] + l0[10],
        }
        for i, x in ends.items():
            np.testing.assert_allclose(
                d.site_xpos[m.site(names.end_site(i)).id], [x, 0, 0], atol=1e-12
            )


def _closed_form_mass_matrix(links, phi: np.ndarray) -> np.ndarray:
    """Corrected [exo12] Eqs. 31-40 for an unbranched chain, in absolute angles.

    mu_ii = m_i n_i^2 + sum_{k>i} m_k,  mu_ij = m_j' n_j' + sum_{k>j'} m_k (j' = max(i, j)),
    a_ij = delta_ij I_i + l_i l_j mu_ij cos(phi_i - phi_j).
    """
    n = len(links)
    a = np.zeros((n, n))
    for i in range(n):
        for j in range(n):
            jp = max(i, j)
            beyond = sum(lk.mass_kg for lk in links[jp + 1 :])
            if i == j:
                mu = links[i].mass_kg * links[i].n ** 2 + beyond
            else:
                mu = links[jp].mass_kg * links[jp].n + beyond
            a[i, j] = (links[i].inertia_com_kg_m2 if i == j else 0.0) + links[
                i
            ].rest_length_m * links[j].rest_length_m * mu * math.cos(phi[i] - phi[j])
    return a


def test_mass_matrix_of_the_support_leg_matches_the_corrected_closed_form() -> None:
    """mj_fullM of links 1-3 (rigid) = T^T A(phi) T with phi = T q (T lower-triangular ones)."""
    links = link_table(P)[:3]
    spec = spec_utils.new_spec("sub_chain")
    parent, pos = spec.worldbody, (0.0, 0.0, 0.0)
    for lk in links:
        seg = add_variable_length_segment(
            spec,
            parent,
            segment_names(lk.index),
            SegmentSpec(lk.rest_length_m, lk.n, lk.mass_kg, lk.inertia_com_kg_m2),
            deformable=False,
            pos=list(pos),
            direction=(1.0, 0.0, 0.0),
        )
        parent, pos = seg.distal, seg.distal_pos
    m = spec_utils.compile_spec(spec)
    d = mujoco.MjData(m)
    rng = np.random.default_rng(3)
    T = np.tril(np.ones((3, 3)))
    for _ in range(5):
        q = rng.uniform(-math.pi, math.pi, 3)
        d.qpos[:] = q
        mujoco.mj_forward(m, d)
        full = np.zeros((3, 3))
        mujoco.mj_fullM(m, d, full)
        expected = T.T @ _closed_form_mass_matrix(links, T @ q) @ T
        np.testing.assert_allclose(full, expected, atol=1e-9)


def test_absolute_angles_match_the_site_geometry() -> None:
    """phi_abs from the hinge sums equals the direction of each link's end from its start."""
    m = _model("rigid")
    d = mujoco.MjData(m)
    q, _, _ = StepReference(P).evaluate(0.17)
    hq = [m.joint(names.hinge(i)).qposadr[0] for i in range(1, 13)]
    d.qpos[hq] = q
    mujoco.mj_kinematics(m, d)
    phi = absolute_angles(q)
    for i in range(1, 13):
        a = d.site_xpos[m.site(names.start_site(i)).id]
        b = d.site_xpos[m.site(names.end_site(i)).id]
        v = b - a if i not in names.REVERSED else a - b  # paper's direction
        assert math.atan2(v[2], v[0]) == pytest.approx(
            math.remainder(phi[i - 1], 2 * math.pi), abs=1e-9
        )


def test_reference_posture_is_the_documented_one() -> None:
    """t = 0 (12 % of the cycle): support hip 20, knee 18 deg, trunk vertical."""
    ref = StepReference(P)
    a, _, _ = ref.anatomical(0.0)
    np.testing.assert_allclose(np.degrees(a[:2]), [20.0, 18.0], atol=1e-9)
    q, _, _ = ref.evaluate(0.0)
    phi = np.degrees(absolute_angles(q))
    assert phi[6] == pytest.approx(90.0) and phi[11] == pytest.approx(90.0)


def test_pin_reaction_carries_the_whole_body() -> None:
    """Prescribed step: the toe pin's reaction = total mass x (COM acceleration - g)."""
    m = _model("rigid")
    d = mujoco.MjData(m)
    ref = StepReference(P)
    hq = [m.joint(names.hinge(i)).qposadr[0] for i in range(1, 13)]
    hv = [m.joint(names.hinge(i)).dofadr[0] for i in range(1, 13)]

    def com(t: float) -> np.ndarray:
        q, _, _ = ref.evaluate(t)
        dd = mujoco.MjData(m)
        dd.qpos[hq] = q
        mujoco.mj_kinematics(m, dd)
        mujoco.mj_comPos(m, dd)
        return dd.subtree_com[0].copy()

    t, h = 0.21, 1e-4
    acc = (com(t + h) - 2 * com(t) + com(t - h)) / h**2
    q, qd, qdd = ref.evaluate(t)
    qpos, qvel, qacc = np.zeros(m.nq), np.zeros(m.nv), np.zeros(m.nv)
    qpos[hq], qvel[hv], qacc[hv] = q, qd, qdd
    inverse.set_motion(m, d, qpos, qvel, qacc)
    world, _ = inverse.joint_reactions(m, d)
    mass = m.body_subtreemass[0]
    expected = mass * (acc - m.opt.gravity)
    np.testing.assert_allclose(
        world[m.joint(names.hinge(1)).id, :3], expected, rtol=1e-5, atol=1e-3
    )
    # Not a trivially static case: the COM accelerates noticeably.
    assert np.linalg.norm(acc[[0, 2]]) > 0.5
