"""The ``inside`` muscle placement (params.muscle_placement): every muscle's Appendix A vector
translated so that its ends lie on or inside its two segments' drawn envelopes (README
"Muscle placement"); ``lever`` stays the default."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from scipy.optimize import minimize

from biosim.systems.centipede import muscles, names
from biosim.systems.centipede.builder import PAPER_TO_WORLD, build
from biosim.systems.centipede.params import CentipedeParams
from biosim.systems.centipede.tests.test_centipede_muscles import (
    APP_AC_TOL,
    INSIDE_TOL_MM,
    _model_residual,
)

P = CentipedeParams()
INSIDE = CentipedeParams(muscle_placement="inside")
MUSCLES = muscles.load_muscles()
#: Muscles whose vector is longer than their two capped envelopes allow (feasibility of a free
#: translation, README): they keep their least residual, the others fit.
LONG = {"pr.tr.co.a", "pr.tr.co.b", "ret.cos", "dvc", "fl.un.p.fe", "fl.ta", "fl.un.fe", "pr.ta.l"}
#: Placement residual under ``inside`` (README "Muscle placement"): ends outside of 90, median
#: over all 90, worst (mm; pr_tr_co_b, both ends).
INSIDE_N_OUTSIDE = 16
INSIDE_WORST_MM = 0.7539
RESIDUAL_TOL_MM = 1e-4
#: The least residual of a long muscle, SLSQP (muscles) vs Nelder-Mead on the test's own
#: distances from the compiled geoms (mm): the optimisers' tolerances.
OPTIMUM_TOL_MM = 1e-5
#: Rest vector r - q of the compiled tendon vs Appendix A (mm): float rounding only.
VECTOR_TOL_MM = 1e-9
#: Rest direction vs Appendix C: exact to Appendix A (1e-9), Appendix A to C is printed to
#: 6 digits (APP_AC_TOL of test_centipede_muscles, 2e-6).
DIRECTION_TOL = 1e-9
#: Fitting muscles whose inside placements all have the other lever-arm sign than ``lever``
#: (then the largest lever arm of that sign is taken).
FLIPPED = {"co.fe_E"}
#: Complex mode pairs of the linearised ``inside`` network (README "Muscle placement").
INSIDE_COMPLEX_PAIRS = 2
#: Random translations per muscle checked against the solved largest lever arm.
SAMPLES = 20000


@pytest.fixture(scope="module")
def inside() -> tuple[mujoco.MjModel, mujoco.MjData]:
    m = build(INSIDE, "limb").compile()
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    return m, d


def test_lever_is_the_default_and_unchanged() -> None:
    assert P.muscle_placement == "lever"
    for mu in MUSCLES:
        a, b = muscles.attachment_points(mu, P)
        la, lb = muscles.lever_points(mu, P)
        assert np.array_equal(a, la) and np.array_equal(b, lb), mu.name


def test_inside_keeps_appendix_vectors(inside) -> None:
    m, d = inside
    for mu in MUSCLES:
        q = d.site(names.origin_site(mu.name)).xpos
        r = d.site(names.insertion_site(mu.name)).xpos
        v_app = muscles.APPENDIX_TO_LEG.T @ (PAPER_TO_WORLD.T @ (r - q))
        np.testing.assert_allclose(v_app, mu.vector_mm, atol=VECTOR_TOL_MM, err_msg=mu.name)
        u = v_app / np.linalg.norm(v_app)
        assert np.abs(u - mu.vector_mm / np.linalg.norm(mu.vector_mm)).max() < DIRECTION_TOL
        assert np.abs(u - mu.unit).max() < APP_AC_TOL + DIRECTION_TOL, mu.name
        t = m.tendon(mu.tendon).id
        assert abs(d.ten_length[t] - mu.length_from_vector) < VECTOR_TOL_MM, mu.name
        assert abs(m.tendon_lengthspring[t, 0] - mu.length_from_vector) < VECTOR_TOL_MM
        # Same segments as the lever placement: q and r on the same bodies.
        assert muscles.is_origin_proximal(mu, INSIDE) == muscles.is_origin_proximal(mu, P)


def _nelder_mead_optimum(m: mujoco.MjModel, mu: muscles.Muscle) -> float:
    """min over translations c of the larger outside distance of the two ends, from the
    compiled geoms (own distance code, Nelder-Mead on the non-smooth max: independent of the
    SLSQP epigraph solve in muscles)."""
    geoms = {}
    for seg in (mu.proximal, mu.distal):
        b = m.body(seg).id
        (g,) = [g for g in range(m.ngeom) if m.geom_bodyid[g] == b]
        geoms[seg] = (int(m.geom_type[g]), m.geom_pos[g].copy(), m.geom_size[g].copy())
    z0 = muscles.segment_origin_z(P)
    a, b = muscles.attachment_points(mu, INSIDE)
    w = b - a

    def dist(seg: str, x: np.ndarray) -> float:
        kind, pos, size = geoms[seg]
        p = x - np.array([0.0, 0.0, z0[seg]])
        if kind == mujoco.mjtGeom.mjGEOM_BOX:  # trunk box, axis-aligned in the trunk frame
            return float(np.linalg.norm(np.maximum(np.abs(p - pos) - size, 0.0)))
        if kind == mujoco.mjtGeom.mjGEOM_SPHERE:
            return max(float(np.linalg.norm(p - pos)) - size[0], 0.0)
        # capsule along the body z axis, centred at pos with half-length size[1]
        zc = np.clip(p[2], pos[2] - size[1], pos[2] + size[1])
        return max(float(np.linalg.norm(p - np.array([pos[0], pos[1], zc]))) - size[0], 0.0)

    def f(c: np.ndarray) -> float:
        return max(dist(mu.proximal, c), dist(mu.distal, c + w))

    lever_a, _ = muscles.lever_points(mu, P)
    best = np.inf
    for c0 in (lever_a, a, np.array([0.0, 0.0, z0[mu.proximal]])):
        for _ in range(3):  # restarts: Nelder-Mead can stall on the non-smooth max
            r = minimize(
                f,
                c0,
                method="Nelder-Mead",
                options={"xatol": 1e-10, "fatol": 1e-12, "maxiter": 20000},
            )
            c0 = r.x
        best = min(best, float(r.fun))
    return best


def test_inside_ends_are_within_their_envelopes(inside) -> None:
    m, _ = inside
    res = _model_residual(m)
    assert len(res) == 90
    ref = muscles.placement_residual(INSIDE)
    for k, v in res.items():
        assert abs(v - ref[k]) < 1e-9, k
    placed = muscles.inside_points(INSIDE)
    for mu in MUSCLES:
        worst = max(res[names.origin_site(mu.name)], res[names.insertion_site(mu.name)])
        assert abs(worst - placed[mu.name].residual_mm) < 1e-9, mu.name
        if mu.name not in LONG:
            assert worst <= INSIDE_TOL_MM, mu.name
            assert placed[mu.name].fits
        else:
            optimum = _nelder_mead_optimum(m, mu)
            assert optimum > 0.01, mu.name  # it really does not fit
            assert abs(worst - optimum) < OPTIMUM_TOL_MM, (mu.name, worst, optimum)
    v = np.array(list(res.values()))
    assert int((v > INSIDE_TOL_MM).sum()) == INSIDE_N_OUTSIDE
    assert float(np.median(v)) == 0.0
    assert abs(float(v.max()) - INSIDE_WORST_MM) < RESIDUAL_TOL_MM
    # The drawn envelopes are sized from these ends and never exceed the caps.
    caps = muscles.capped_envelopes(INSIDE)
    for seg, e in muscles.envelopes(INSIDE).items():
        assert (e.size <= caps[seg].size + 1e-12).all(), seg


def test_inside_lever_arms(inside) -> None:
    """Lever arm about the first crossed joint: MuJoCo's tendon Jacobian equals the solved
    value, with the sign of the ``lever`` placement (the same torque direction)."""
    m, d = inside
    J = np.zeros((m.ntendon, m.nv))
    mujoco.mju_sparse2dense(J, d.ten_J, m.ten_J_rownnz, m.ten_J_rowadr, m.ten_J_colind)
    ref = build(P, "limb").compile()
    dr = mujoco.MjData(ref)
    mujoco.mj_forward(ref, dr)
    Jr = np.zeros((ref.ntendon, ref.nv))
    mujoco.mju_sparse2dense(Jr, dr.ten_J, ref.ten_J_rownnz, ref.ten_J_rowadr, ref.ten_J_colind)
    placed = muscles.inside_points(INSIDE)
    flipped = set()
    for mu in MUSCLES:
        j = muscles.crossed_joints(mu)[0]
        t = m.tendon(mu.tendon).id
        assert abs(J[t, j] - placed[mu.name].lever_arm_mm) < 1e-9, mu.name
        assert abs(J[t, j]) <= INSIDE.envelope_max_radius_mm + 0.2, mu.name
        if placed[mu.name].fits and mu.tendon not in names.INPUTS:
            if np.sign(J[t, j]) != np.sign(Jr[t, j]):
                flipped.add(mu.name)
            _assert_no_sampled_placement_beats(mu, placed[mu.name], np.sign(J[t, j]))
    assert flipped == FLIPPED


def _assert_no_sampled_placement_beats(mu, placement, sign: float) -> None:
    """No random translation with both ends inside has a larger lever arm of that sign."""
    rng = np.random.default_rng(0)
    a, b = placement.ends
    w = b - a
    env = muscles.capped_envelopes(INSIDE)
    z0 = muscles.segment_origin_z(INSIDE)
    c = a + rng.uniform(-1.2, 1.2, (SAMPLES, 3))
    dz = lambda seg: np.array([0.0, 0.0, z0[seg]])  # noqa: E731
    ok = (muscles.outside_distance(env[mu.proximal], c - dz(mu.proximal)) == 0.0) & (
        muscles.outside_distance(env[mu.distal], c + w - dz(mu.distal)) == 0.0
    )
    assert ok.any(), mu.name
    j = muscles.crossed_joints(mu)[0]
    n = np.array([0.0, 1.0, 0.0]) if j == 0 else np.array([-1.0, 0.0, 0.0])
    o = np.array([0.0, 0.0, muscles.joint_z_mm(INSIDE)[j]])
    u = w / np.linalg.norm(w)
    lever = np.cross(n, c[ok] + w - o) @ u
    assert (sign * lever <= sign * placement.lever_arm_mm + 1e-9).all(), mu.name


def test_input_insertion_moves_only_because_it_is_outside() -> None:
    # The stated insertion (0.6, 0.3, 0.2) mm lies 0.67 mm from the prefemur axis, outside the
    # 0.5 mm capsule, so lev.tr.a/b are placed inside, nearest it.
    lat, dors, _ = P.input_insertion_mm
    assert np.hypot(lat, dors) > P.envelope_max_radius_mm
    placed = muscles.inside_points(INSIDE)
    for name in ("lev.tr.a", "lev.tr.b"):
        assert placed[name].fits
        _, ins = placed[name].ends
        assert np.hypot(ins[0], ins[1]) <= P.envelope_max_radius_mm + 1e-9
    # A stated insertion that fits (0.49 mm from the axis, trunk end inside the box) is kept.
    fits = CentipedeParams(muscle_placement="inside", input_insertion_mm=(0.2, 0.45, 0.2))
    for name in ("lev.tr.a", "lev.tr.b"):
        ends = muscles.inside_points(fits)[name].ends
        lever_ends = muscles.lever_points(muscles.muscle(name), fits)
        assert all(np.array_equal(a, b) for a, b in zip(ends, lever_ends, strict=True)), name


def test_inside_is_deterministic() -> None:
    a = muscles.inside_points(INSIDE)
    muscles.inside_points.cache_clear()
    b = muscles.inside_points(INSIDE)
    for k in a:
        assert np.array_equal(a[k].ends[0], b[k].ends[0]), k


def test_inside_network_is_not_over_damped(inside) -> None:
    """README "Muscle placement": with lever arms capped by the 0.5 mm segments the linearised
    network has complex modes (Def. 2's over-damping needs lever arms >= ~0.7 mm)."""
    m, d = inside
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, M)
    J = np.zeros((m.ntendon, m.nv))
    mujoco.mju_sparse2dense(J, d.ten_J, m.ten_J_rownnz, m.ten_J_rowadr, m.ten_J_colind)
    K = (J.T * m.tendon_stiffness) @ J
    C = (J.T * m.tendon_damping) @ J
    A = np.block([[np.zeros((5, 5)), np.eye(5)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    ev = np.linalg.eigvals(A)
    assert (ev.real < 0).all()
    assert int((np.abs(ev.imag) > 1e-3).sum()) == 2 * INSIDE_COMPLEX_PAIRS
    assert np.abs(J).max(axis=0).max() < 2 * INSIDE.envelope_max_radius_mm
