"""Numpy Newton-Euler (``dynamics.rnea``) against MuJoCo's ``mj_inverse`` ([human34] Sec. 3)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from biosim.systems.human import dynamics
from biosim.systems.human.builder import build
from biosim.systems.human.params import HumanParams


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    m = build(HumanParams()).compile()
    # No contacts, joint limits or other constraints: qfrc_inverse = M qdd + bias - passive.
    m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)
    return m


def _states(m: mujoco.MjModel, n: int = 100, seed: int = 0):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        q = m.qpos0.copy()
        q[0:3] = rng.normal(size=3)
        quat = rng.normal(size=4)
        q[3:7] = quat / np.linalg.norm(quat)
        q[7:] = rng.uniform(-1.5, 1.5, size=m.nq - 7)
        yield q, 2.0 * rng.normal(size=m.nv), 5.0 * rng.normal(size=m.nv)


def _mj_inverse(m, q, qd, qdd) -> np.ndarray:
    d = mujoco.MjData(m)
    d.qpos[:], d.qvel[:], d.qacc[:] = q, qd, qdd
    mujoco.mj_inverse(m, d)
    return d.qfrc_inverse.copy()


def test_model_has_the_terms_the_check_needs(model) -> None:
    # The comparison exercises the AFO springs and the joint damping, not a bare tree.
    assert model.jnt_stiffness.max() > 100.0
    assert model.dof_damping[6:].min() > 0.0
    assert model.nv == 40


def test_rnea_equals_mj_inverse_at_100_random_states(model) -> None:
    worst = 0.0
    for q, qd, qdd in _states(model):
        ref = _mj_inverse(model, q, qd, qdd)
        tau = dynamics.rnea(model, q, qd, qdd)
        worst = max(worst, float(np.abs(tau - ref).max() / np.abs(ref).max()))
    assert worst < 1e-6, worst


def test_rnea_without_passive_terms_differs(model) -> None:
    # The passive forces matter: leaving them out breaks the 1e-6 agreement.
    q, qd, qdd = next(_states(model))
    ref = _mj_inverse(model, q, qd, qdd)
    tau = dynamics.rnea(model, q, qd, qdd, passive=False)
    assert np.abs(tau - ref).max() / np.abs(ref).max() > 1e-3


def test_floating_base_root_forces_are_the_external_wrench(model) -> None:
    # The 6 root forces equal the whole-body Newton-Euler wrench (Eqs. 3-4) moved to the
    # pelvis origin, body frame for the moment.
    q, qd, qdd = next(_states(model, seed=3))
    tau = dynamics.rnea(model, q, qd, qdd)
    w = dynamics.grf_estimate(model, q, qd, qdd)
    rot = dynamics.quat_to_mat(q[3:7])
    np.testing.assert_allclose(tau[0:3], w[:3], rtol=1e-10, atol=1e-9)
    np.testing.assert_allclose(tau[3:6], rot.T @ (w[3:] - np.cross(q[0:3], w[:3])), atol=1e-8)


def test_static_gravity_load_at_zero_pose(model) -> None:
    # At rest in the zero pose the root carries the weight and nothing else.
    q = model.qpos0.copy()
    tau = dynamics.rnea(model, q, np.zeros(model.nv), np.zeros(model.nv))
    weight = model.body_subtreemass[1] * 9.81
    assert tau[2] == pytest.approx(weight, rel=1e-12)
