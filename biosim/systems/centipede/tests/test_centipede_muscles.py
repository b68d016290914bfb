"""Appendix A-E tables and the 45 muscle tendons of the MuJoCo limb (App. A-E, Table 2)."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from biosim.systems.centipede import muscles, names, statics
from biosim.systems.centipede.builder import PAPER_TO_WORLD, build
from biosim.systems.centipede.params import CentipedeParams

#: Appendix A norms vs Appendix B lengths, relative ([C]: < 1e-5; 6 printed digits).
APP_AB_RTOL = 1e-5
#: Appendix A directions vs Appendix C unit vectors ([C]: < 2e-6).
APP_AC_TOL = 2e-6
#: Appendix D angles vs arccos of Appendix C ([C]: 2e-4 rad, printed rounding).
APP_D_TOL = 2e-4
#: Appendix D rows whose printed gamma is pi - arccos(u_z) (derived; README).
N_GAMMA_FLIPPED = 24
#: Tendon rest length vs |r - q|: exact by construction (the builder sets the ends to mid
#: -/+ (r - q)/2), so only float rounding through the frame chain is allowed.
REST_LENGTH_RTOL = 1e-9
#: Tendon rest direction vs Appendix C (printed to 6 digits: APP_AC_TOL).
REST_COSINE_MIN = 1.0 - 1e-9
#: Rest moment arms, MuJoCo ten_J vs the hand formula u . (n x (b - o)) (mm).
HAND_MOMENT_ARM_TOL_MM = 1e-9
#: Moment arms (MuJoCo ten_J) vs central differences of ten_length (h = 1e-6 rad).
MOMENT_ARM_TOL_MM = 1e-7

P = CentipedeParams()
MUSCLES = muscles.load_muscles()


@pytest.fixture(scope="module")
def limb() -> tuple[mujoco.MjModel, mujoco.MjData]:
    m = build(P, "limb").compile()
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    return m, d


def test_tables_are_complete_with_naming_fixes() -> None:
    assert len(MUSCLES) == 45
    printed = {m.name: m.name_as_printed for m in MUSCLES}
    assert (
        printed["dvc"] == "dve"
        and printed["dvc.1"] == "dvc. 1"
        and printed["pr.ta.l"] == "pr.ta. 1"
    )
    assert printed["pr.ta.l_E"] == "pr.ta. 1 E"
    assert sum(m.group == "trunk-coxa" for m in MUSCLES) == 21


def test_appendix_a_reproduces_b_c_d() -> None:
    flipped = 0
    for m in MUSCLES:
        n = np.linalg.norm(m.vector_mm)
        assert abs(n - m.length_mm) <= APP_AB_RTOL * m.length_mm, m.name
        assert np.abs(m.vector_mm / n - m.unit).max() < APP_AC_TOL, m.name
        assert abs(math.acos(m.unit[0]) - m.alpha_rad) < APP_D_TOL, m.name
        assert abs(math.acos(m.unit[1]) - m.beta_rad) < APP_D_TOL, m.name
        g = muscles.gamma_from_unit(m)
        assert abs(g - m.gamma_corrected_rad) < APP_D_TOL, m.name
        if m.gamma_status == "ok":
            assert abs(m.gamma_printed_rad - g) < APP_D_TOL, m.name
        else:
            assert abs(m.gamma_printed_rad - (math.pi - g)) < APP_D_TOL, m.name
            flipped += 1
    assert flipped == N_GAMMA_FLIPPED


def test_appendix_e_sums() -> None:
    # App. E: the printed group sums and total, to the printed rounding.
    rows = muscles.load_torques()
    groups: dict[str, np.ndarray] = {}
    sums = {}
    for r in rows:
        v = np.array([float(r["tau_x"]), float(r["tau_y"]), float(r["tau_z"])])
        if r["muscle"] == "SUM":
            sums[r["group"]] = v
        elif r["muscle"] == "TOTAL":
            total = v
        else:
            groups[r["group"]] = groups.get(r["group"], np.zeros(3)) + v

    def last_digit(x: np.ndarray) -> np.ndarray:
        # One unit in the 4th significant digit: the printed sums are truncated to 4-5 digits.
        return 10.0 ** (np.floor(np.log10(np.maximum(np.abs(x), 1e-9))) - 3)

    for g, v in groups.items():
        assert (np.abs(v - sums[g]) <= last_digit(sums[g])).all(), (g, v, sums[g])
    assert (np.abs(sum(groups.values()) - total) <= last_digit(total)).all()


def test_tendon_rest_vectors_are_the_appendix_vectors(limb) -> None:
    m, d = limb
    worst_len, worst_cos = 0.0, 1.0
    for mu in MUSCLES:
        t = m.tendon(mu.tendon).id
        L = d.ten_length[t]
        worst_len = max(worst_len, abs(L - mu.length_from_vector) / mu.length_from_vector)
        q = d.site(names.origin_site(mu.name)).xpos
        r = d.site(names.insertion_site(mu.name)).xpos
        v_leg = PAPER_TO_WORLD.T @ (r - q)
        v_app = muscles.APPENDIX_TO_LEG.T @ v_leg
        cos = float(v_app @ mu.unit / np.linalg.norm(v_app))
        worst_cos = min(worst_cos, cos)
        # The spring is relaxed at rest.
        assert abs(m.tendon_lengthspring[t, 0] - L) < 1e-9
    assert worst_len < REST_LENGTH_RTOL, worst_len
    assert worst_cos > REST_COSINE_MIN - APP_AC_TOL, worst_cos


def test_rest_moment_arms_by_hand(limb) -> None:
    """What the builder does not guarantee: the lever arm each muscle gets about each joint.

    Independent of MuJoCo: at rest a straight muscle from a (proximal) to b (distal) lengthens
    by u . (n_j x (b - o_j)) per radian of joint j (axis n_j through o_j, u = (b - a)/|b - a|),
    since turning joint j moves b only. Compared with MuJoCo's tendon Jacobian, and with the
    generalised force that a unit input tension applies (qfrc_actuator = -ten_J).
    """
    m, d = limb
    J = np.zeros((m.ntendon, m.nv))
    mujoco.mju_sparse2dense(J, d.ten_J, m.ten_J_rownnz, m.ten_J_rowadr, m.ten_J_colind)
    z = muscles.joint_z_mm(P)
    axes = [np.array([0.0, 1.0, 0.0])] + [np.array([-1.0, 0.0, 0.0])] * 4  # Eq. 3 frame
    largest = 0.0
    for mu in MUSCLES:
        a, b = muscles.attachment_points(mu, P)
        u = (b - a) / np.linalg.norm(b - a)
        hand = np.zeros(5)
        for j in muscles.crossed_joints(mu):
            hand[j] = u @ np.cross(axes[j], b - np.array([0.0, 0.0, z[j]]))
        np.testing.assert_allclose(
            J[m.tendon(mu.tendon).id], hand, atol=HAND_MOMENT_ARM_TOL_MM, err_msg=mu.name
        )
        largest = max(largest, float(np.abs(hand).max()))
    # The lever arms are of the attachment offset's size (1 mm), not zero.
    assert 0.5 * P.attachment_offset_mm < largest < 5.0 * P.attachment_offset_mm
    d2 = mujoco.MjData(m)
    d2.ctrl[:] = [1.0, 0.0]
    mujoco.mj_forward(m, d2)
    np.testing.assert_allclose(
        d2.qfrc_actuator, -J[m.tendon(names.INPUTS[0]).id], atol=HAND_MOMENT_ARM_TOL_MM
    )


def test_draw_passive_tendons_off_hides_only_the_passive_muscles() -> None:
    m = build(CentipedeParams(draw_passive_tendons=False), "limb").compile()
    ref = build(P, "limb").compile()
    opt = mujoco.MjvOption()  # the default scene option draws tendon groups 0-2
    drawn = [t for t in range(m.ntendon) if opt.tendongroup[m.tendon_group[t]]]
    assert {m.tendon(t).name for t in drawn} == set(names.INPUTS)
    np.testing.assert_array_equal(m.tendon_stiffness, ref.tendon_stiffness)
    np.testing.assert_array_equal(m.site_pos, ref.site_pos)


def test_moment_arms_equal_length_differences(limb) -> None:
    m, _ = limb
    d = mujoco.MjData(m)
    J = np.zeros((m.ntendon, m.nv))
    rng = np.random.default_rng(5)
    h = 1e-6
    for _ in range(5):
        phi = np.r_[rng.uniform(-0.5, 0.5), rng.uniform(-0.8, 0.8, 4)]
        d.qpos[:] = phi
        mujoco.mj_forward(m, d)
        mujoco.mju_sparse2dense(J, d.ten_J, m.ten_J_rownnz, m.ten_J_rowadr, m.ten_J_colind)
        fd = np.zeros_like(J)
        for j in range(m.nv):
            for s in (1, -1):
                d.qpos[:] = phi
                d.qpos[j] += s * h
                mujoco.mj_forward(m, d)
                fd[:, j] += s * d.ten_length / (2 * h)
        assert np.abs(fd - J).max() < MOMENT_ARM_TOL_MM


def test_connectivity_and_spans(limb) -> None:
    # Each muscle's moment arms are non-zero only on the joints between its two segments.
    m, d = limb
    J = np.zeros((m.ntendon, m.nv))
    mujoco.mju_sparse2dense(J, d.ten_J, m.ten_J_rownnz, m.ten_J_rowadr, m.ten_J_colind)
    for mu in MUSCLES:
        row = J[m.tendon(mu.tendon).id]
        outside = [j for j in range(5) if j not in muscles.crossed_joints(mu)]
        assert np.abs(row[outside]).max(initial=0.0) < 1e-12, mu.name


def test_table2_springs_and_dampers(limb) -> None:
    m, _ = limb
    for mu in MUSCLES:
        t = m.tendon(mu.tendon).id
        assert m.tendon_stiffness[t] == P.stiffness[mu.letter]
        assert m.tendon_damping[t] == P.dampings[mu.distal]
    assert {mu.letter for mu in MUSCLES} == set("abcdefgh")


def test_only_the_two_inputs_are_actuated(limb) -> None:
    m, _ = limb
    assert m.nu == 2
    targets = {m.tendon(int(m.actuator_trnid[a, 0])).name for a in range(m.nu)}
    assert targets == set(names.INPUTS)
    assert (m.actuator_trntype == mujoco.mjtTrn.mjTRN_TENDON).all()


def test_passive_network_is_over_damped(limb) -> None:
    """[centipede] Def. 2: every mode critically or over-damped: all linearised eigenvalues real."""
    m, d = limb
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, M)
    J = np.zeros((m.ntendon, m.nv))
    mujoco.mju_sparse2dense(J, d.ten_J, m.ten_J_rownnz, m.ten_J_rowadr, m.ten_J_colind)
    K = (J.T * m.tendon_stiffness) @ J
    C = (J.T * m.tendon_damping) @ J
    np.testing.assert_allclose(
        K, statics.stiffness_matrix(m, mujoco.MjData(m), np.zeros(5), np.zeros(2)), atol=1e-5
    )
    A = np.block([[np.zeros((5, 5)), np.eye(5)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    ev = np.linalg.eigvals(A)
    assert (ev.real < 0).all()
    assert np.abs(ev.imag).max() < 1e-9 * np.abs(ev.real).max(), np.sort_complex(ev)


def test_smaller_lever_arms_would_oscillate() -> None:
    # The attachment offset is not in the paper; the over-damping of Def. 2 needs >= ~0.7 mm
    # (zeta grows with the lever arm). At 0.5 mm a mode pair is complex: the test can fail.
    m = build(CentipedeParams(attachment_offset_mm=0.5), "limb").compile()
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, M)
    J = np.zeros((m.ntendon, m.nv))
    mujoco.mju_sparse2dense(J, d.ten_J, m.ten_J_rownnz, m.ten_J_rowadr, m.ten_J_colind)
    A = np.block(
        [
            [np.zeros((5, 5)), np.eye(5)],
            [
                -np.linalg.solve(M, (J.T * m.tendon_stiffness) @ J),
                -np.linalg.solve(M, (J.T * m.tendon_damping) @ J),
            ],
        ]
    )
    assert np.abs(np.linalg.eigvals(A).imag).max() > 1e-3


#: Placement residual at the default envelopes (README "Muscles -> tendons"): muscle ends
#: outside their segment's drawn envelope, of 90; median over all 90 ends and worst (mm).
#: Not 0: the ends hold the validated 1 mm lever arms, the envelopes are capped at a 0.5 mm
#: radius (a 1 mm thick segment) [C]; containing them needs radii of 1.0-2.1 mm.
RESIDUAL_N_OUTSIDE = 72
RESIDUAL_MEDIAN_MM = 0.5333
RESIDUAL_WORST_MM = 1.5712
RESIDUAL_TOL_MM = 1e-4
#: "On or inside" tolerance (mm).
INSIDE_TOL_MM = 1e-6
#: Uncapped radius that holds every coxa and link end (mm): the largest needed, coxa 2.071.
UNCAPPED_RADIUS_MM = 2.1


def _model_residual(m: mujoco.MjModel) -> dict[str, float]:
    """Distance of every muscle site outside the drawn geom of its body, from the compiled
    model's geoms (independent of muscles.outside_distance)."""
    out = {}
    for s in range(m.nsite):
        name = m.site(s).name
        if not (name.endswith("_q") or name.endswith("_r")):
            continue
        b = m.site_bodyid[s]
        (g,) = [g for g in range(m.ngeom) if m.geom_bodyid[g] == b]
        rot = m.geom_quat[g]
        mat = np.zeros(9)
        mujoco.mju_quat2Mat(mat, rot)
        p = mat.reshape(3, 3).T @ (m.site_pos[s] - m.geom_pos[g])  # geom frame
        size = m.geom_size[g]
        if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX:
            d = float(np.linalg.norm(np.maximum(np.abs(p) - size, 0.0)))
        elif m.geom_type[g] == mujoco.mjtGeom.mjGEOM_SPHERE:
            d = max(float(np.linalg.norm(p)) - size[0], 0.0)
        else:
            assert m.geom_type[g] == mujoco.mjtGeom.mjGEOM_CAPSULE
            axis = np.array([0.0, 0.0, np.clip(p[2], -size[1], size[1])])
            d = max(float(np.linalg.norm(p - axis)) - size[0], 0.0)
        out[name] = d
    return out


def test_placement_residual_of_the_drawn_envelopes(limb) -> None:
    m, _ = limb
    res = _model_residual(m)
    assert len(res) == 90
    ref = muscles.placement_residual(P)
    assert set(ref) == set(res)
    for k, v in res.items():
        assert abs(v - ref[k]) < 1e-9, k
    v = np.array(list(res.values()))
    assert int((v > INSIDE_TOL_MM).sum()) == RESIDUAL_N_OUTSIDE
    assert abs(float(np.median(v)) - RESIDUAL_MEDIAN_MM) < RESIDUAL_TOL_MM
    assert abs(float(v.max()) - RESIDUAL_WORST_MM) < RESIDUAL_TOL_MM
    for g in range(m.ngeom):
        if m.geom_bodyid[g] > 0:  # every drawn segment is capped at a 0.5 mm radius or half-height
            assert m.geom_contype[g] == 0 and m.geom_conaffinity[g] == 0
            r = m.geom_size[g][1 if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX else 0]
            assert r <= max(P.envelope_max_radius_mm, muscles.TRUNK_MAX_HALF_HEIGHT_MM) + 1e-12


def test_uncapped_envelopes_contain_every_limb_end() -> None:
    # With the cap lifted the coxa sphere and link capsules hold every end (on or inside); what
    # stays outside are trunk ends beyond the body wall (z > 0) or the 1.5 mm trunk height.
    m = build(CentipedeParams(envelope_max_radius_mm=UNCAPPED_RADIUS_MM), "limb").compile()
    res = _model_residual(m)
    trunk = m.body(names.TRUNK).id
    for s in range(m.nsite):
        name = m.site(s).name
        if name in res and m.site_bodyid[s] != trunk:
            assert res[name] <= INSIDE_TOL_MM, name
    needed = {s: e.needed[0] for s, e in muscles.envelopes(P).items() if s != muscles.TRUNK}
    assert max(needed.values()) < UNCAPPED_RADIUS_MM
    assert min(needed.values()) > 2 * P.envelope_max_radius_mm - 0.1  # > 0.9 mm everywhere


def test_drawn_envelopes_do_not_change_the_physics() -> None:
    ref = build(P, "limb").compile()
    for cap in (0.05, UNCAPPED_RADIUS_MM):
        m = build(CentipedeParams(envelope_max_radius_mm=cap), "limb").compile()
        assert not np.array_equal(m.geom_size, ref.geom_size)
        for field in (
            "body_mass",
            "body_inertia",
            "body_ipos",
            "body_iquat",
            "body_pos",
            "body_quat",
            "site_pos",
            "site_quat",
            "site_bodyid",
            "tendon_stiffness",
            "tendon_damping",
            "tendon_lengthspring",
            "jnt_pos",
            "jnt_axis",
        ):
            np.testing.assert_array_equal(getattr(m, field), getattr(ref, field), err_msg=field)
