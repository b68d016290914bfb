"""Eq. 3 kinematics, its Jacobian, the paper's IK (vs dm_control) and the fork (Sec. 4-5)."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from biosim.systems.centipede import kinematics, names, statics
from biosim.systems.centipede.builder import PAPER_TO_WORLD, build
from biosim.systems.centipede.controllers import load_gait_points
from biosim.systems.centipede.params import CentipedeParams

#: MuJoCo's chain vs Eq. 3 [C]: 1e-9 mm.
FK_TOL_MM = 1e-9
#: Closed-form Jacobian vs mj_jacSite: both exact, double rounding only.
JAC_MJ_TOL = 1e-9
#: Closed-form Jacobian vs central differences, relative [C]: 1e-6.
JAC_FD_RTOL = 1e-6
#: IK: relative tip error within 20 iterations ([C]; [centipede] Sec. 5.1 criterion).
IK_TOL = 1e-6
IK_MAX_ITER = 20
#: Paper IK and dm_control IK reach the same 3-joint solution (dm_control tol 1e-10 m-units).
IK_CROSS_TOL_RAD = 1e-5
N_POSES = 50

P = CentipedeParams()


@pytest.fixture(scope="module")
def limb() -> tuple[mujoco.MjModel, mujoco.MjData]:
    m = build(P, "limb").compile()
    return m, mujoco.MjData(m)


def _random_poses(n: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(-0.8, 0.8, n), rng.uniform(-1.6, 1.6, (n, 4))])


def test_rest_tip_is_the_limb_length() -> None:
    # [centipede] Eq. 3 + Table 2: (0, 0, l1+l2+l3+l4) = (0, 0, 4.5310) mm at Phi = 0.
    np.testing.assert_allclose(
        kinematics.forward(np.zeros(5), P.links_mm), [0, 0, 4.5310], atol=FK_TOL_MM
    )


def test_mujoco_tip_equals_eq3(limb) -> None:
    m, d = limb
    worst = 0.0
    for phi in _random_poses(N_POSES):
        d.qpos[:] = phi
        mujoco.mj_kinematics(m, d)
        tip = statics.tip_in_paper_frame(m, d)
        worst = max(worst, float(np.abs(tip - kinematics.forward(phi, P.links_mm)).max()))
        assert np.linalg.norm(tip) <= P.limb_length_mm + FK_TOL_MM
    assert worst < FK_TOL_MM, worst


def test_jacobian_equals_mj_jacsite_and_differences(limb) -> None:
    m, d = limb
    sid = m.site(names.TIP).id
    jacp = np.zeros((3, m.nv))
    for phi in _random_poses(N_POSES, seed=1):
        d.qpos[:] = phi
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        mujoco.mj_jacSite(m, d, jacp, None, sid)
        J = kinematics.jacobian(phi, P.links_mm)
        np.testing.assert_allclose(PAPER_TO_WORLD.T @ jacp, J, atol=JAC_MJ_TOL)
        h = 1e-6
        fd = np.column_stack(
            [
                (
                    kinematics.forward(phi + h * e, P.links_mm)
                    - kinematics.forward(phi - h * e, P.links_mm)
                )
                / (2 * h)
                for e in np.eye(5)
            ]
        )
        assert np.abs(fd - J).max() <= JAC_FD_RTOL * np.abs(J).max()


@pytest.mark.parametrize("target", [(1.0, -1.5, 3.0), *map(tuple, load_gait_points())])
def test_paper_ik_converges(target) -> None:
    # An example target (1, -1.5, 3) from (0, .1, .1, .1, .1), and the loop points.
    p = np.array(target)
    r = kinematics.solve_ik(p, np.array([0.0, 0.1, 0.1, 0.1, 0.1]), P.links_mm, IK_TOL, IK_MAX_ITER)
    assert r.converged and r.iterations <= IK_MAX_ITER, r
    assert np.linalg.norm(kinematics.forward(r.phi, P.links_mm) - p) / np.linalg.norm(p) < IK_TOL


def test_paper_ik_matches_dm_control(limb) -> None:
    """Same targets, same 3 free joints (phi0, phi1, phi2; distal fixed): the same angles."""
    from dm_control import mujoco as dm_mujoco
    from dm_control.utils import inverse_kinematics as ik

    m, _ = limb
    physics = dm_mujoco.Physics.from_xml_string(build(P, "limb").to_xml())
    rng = np.random.default_rng(3)
    for _ in range(5):
        # |phi2| >= 0.4 keeps the two elbow branches apart, so both solvers find the same one.
        elbow = rng.choice([-1.0, 1.0]) * rng.uniform(0.4, 1.0)
        truth = np.r_[rng.uniform(-0.5, 0.5), rng.uniform(-0.8, 0.8), elbow, 0.0, 0.0]
        p_ref = kinematics.forward(truth, P.links_mm)
        start = truth + np.r_[rng.normal(0, 0.05, 3), 0, 0]
        # The paper's recursion on the 3 free columns of J (Phi_{t+1} = Phi_t + J^+ e).
        phi = start.copy()
        for _ in range(50):
            e = p_ref - kinematics.forward(phi, P.links_mm)
            if np.linalg.norm(e) / np.linalg.norm(p_ref) < 1e-12:
                break
            J = kinematics.jacobian(phi, P.links_mm)[:, :3]
            phi[:3] += kinematics.damped_pinv(J, 0.0) @ e
        physics.data.qpos[:] = start
        world_target = PAPER_TO_WORLD @ p_ref + physics.named.data.xpos[names.TRUNK]
        res = ik.qpos_from_site_pose(
            physics,
            names.TIP,
            target_pos=world_target,
            joint_names=list(names.PHI[:3]),
            tol=1e-12,
            max_steps=200,
            inplace=False,
        )
        assert res.success
        np.testing.assert_allclose(res.qpos[:3], phi[:3], atol=IK_CROSS_TOL_RAD)
        np.testing.assert_allclose(phi[:3], truth[:3], atol=IK_CROSS_TOL_RAD)


def test_fork_q_matrix_is_singular_and_closed_form_inverts() -> None:
    # Derived: Q = d(x, y, theta)/d(l1, l2, l_xi) has rank 2 (theta = atan2(y, x)).
    f = kinematics.fork_rest(2.26536, 2.07793, 0.16343, 1.2)
    assert abs(f.d_s - 0.2151) < 1e-4  # derived: d_s = 0.2151 mm
    q = kinematics.fork_q_matrix(f)
    assert np.linalg.matrix_rank(q, tol=1e-9) == 2
    x, y = f.point
    l1, l2, l_xi = kinematics.fork_lengths(x, y, f.d_s, f.l_xi)
    np.testing.assert_allclose([l1, l2, l_xi], [f.l1, f.l2, f.l_xi], atol=1e-12)
    # Partials of (f) vs differences.
    h = 1e-7
    for j, dl in enumerate(np.eye(3) * h):
        a = kinematics.Fork(f.d_s, f.l1 + dl[0], f.l2 + dl[1], f.l_xi + dl[2])
        b = kinematics.Fork(f.d_s, f.l1 - dl[0], f.l2 - dl[1], f.l_xi - dl[2])
        fd = np.r_[(a.point - b.point), a.theta - b.theta] / (2 * h)
        np.testing.assert_allclose(q[:, j], fd, rtol=1e-5, atol=1e-6)


def test_reduced_network_eq34_differs_from_printed_57c() -> None:
    # Derived: the printed closed form (Eq. 57c) does not follow from Eq. 34.
    x = dict(
        b1=1.0,
        b2=1.2,
        c1=0.9,
        c2=1.1,
        d=0.8,
        e1=0.7,
        e2=0.9,
        f1=1.3,
        f2=1.1,
        g=0.6,
        h1=1.0,
        h2=0.9,
        h3=1.1,
    )
    lb, le, lf = 1.1, 0.8, 1.2
    la = lb + le + lf
    printed = (2 * lb * le + lb * lf + le * lf) / (2 * la) + (
        x["d"] + x["e1"] + x["e2"] + 2 * x["g"] + 2 * 1.0
    ) / 4
    eq34 = kinematics.reduced_network_length(x)
    ldeg = (x["d"] + le + x["g"]) / 2
    expected = lb * le / la + (lb * lf / la + ldeg) / 2 + (le * lf / la + 1.0) / 2
    assert math.isclose(eq34, expected, rel_tol=1e-12)
    assert abs(eq34 - printed) > 1e-3


def test_paper_ik_and_dm_control_reach_the_gait_points() -> None:
    """All five joints free: both solvers put the tip on each loop point (solutions may differ)."""
    from dm_control import mujoco as dm_mujoco
    from dm_control.utils import inverse_kinematics as ik

    physics = dm_mujoco.Physics.from_xml_string(build(P, "limb").to_xml())
    origin = physics.named.data.xpos[names.TRUNK].copy()
    for p_ref in load_gait_points():
        ours = kinematics.solve_ik(p_ref, np.zeros(5) + 0.05, P.links_mm, IK_TOL, IK_MAX_ITER)
        assert ours.converged
        physics.data.qpos[:] = 0.05
        res = ik.qpos_from_site_pose(
            physics, names.TIP, target_pos=PAPER_TO_WORLD @ p_ref + origin, tol=1e-10, inplace=False
        )
        assert res.success
        theirs = kinematics.forward(res.qpos, P.links_mm)
        assert np.linalg.norm(theirs - p_ref) / np.linalg.norm(p_ref) < IK_TOL


def test_ik_solver_and_fast_spline_equal_the_reference_functions_bit_for_bit() -> None:
    """The controller's IKSolver is solve_ik + forward to the bit (same iterations, same
    angles, same error), with and without the null-space posture; the periodic spline's
    one-point evaluation is the spline's own; solve2 is np.linalg.solve's."""
    from biosim.systems.centipede.controllers import GaitReference

    links = CentipedeParams().links_mm
    H = np.array([[0.1, -0.2], [0.05, 0.3], [-0.1, 0.02]])

    def posture(phi: np.ndarray) -> np.ndarray:
        out = np.array(phi, dtype=float)
        out[2:] = H @ out[:2]
        return out

    rng = np.random.default_rng(7)
    for post in (None, posture):
        solver = kinematics.IKSolver(links, 1e-6, 50, 1e-3, post)
        for _ in range(200):
            start = rng.uniform(-0.3, 0.3, 5)
            target = kinematics.forward(rng.uniform(-0.3, 0.3, 5), links)
            want = kinematics.solve_ik(target, start, links, 1e-6, 50, 1e-3, post)
            got, tip = solver.solve(target, start)
            assert np.array_equal(got.phi, want.phi) and got.iterations == want.iterations
            assert got.relative_error == want.relative_error
            assert np.array_equal(tip, kinematics.forward(want.phi, links))
    ref = GaitReference(load_gait_points(), 8.0, links, H)
    for t in np.r_[rng.uniform(-20.0, 20.0, 200), 0.0, 8.0, ref.knots]:
        want = posture(np.r_[ref._spline(t % ref.cycle_s), 0.0, 0.0, 0.0])
        assert np.array_equal(ref.pose(float(t)), want)
    a, b = rng.standard_normal((2, 2)), rng.standard_normal(2)
    assert np.array_equal(kinematics.solve2(a, b), np.linalg.solve(a, b))
    with pytest.raises(np.linalg.LinAlgError):
        kinematics.solve2(np.zeros((2, 2)), b)
