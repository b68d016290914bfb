"""Prescribed motion and inverse dynamics (biosim.core.inverse) against hand calculations.

Every reference value below is worked out by hand in the test from the chain's masses and
lengths (statics of a hanging chain, a uniformly rotating and a uniformly accelerating
segment), never read back from the function under test.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from biosim.core import inverse
from biosim.core.loop import prescribe
from biosim.core.record import Recorder, derive
from biosim.core.schema import SimConfig

G = 9.81
M1, M2 = 3.0, 2.0  # kg
L1 = 0.5  # m, hinge 1 to hinge 2
C1, C2 = 0.2, 0.15  # m, COM below each hinge
I1, I2 = 0.04, 0.02  # kg m^2 about each COM (hinge axis)

# Two links hanging from world hinges about y; z up, links along -z at q = 0.
CHAIN = f"""
<mujoco>
  <option gravity="0 0 -{G}"/>
  <worldbody>
    <body name="upper" pos="0 0 2">
      <joint name="hip" type="hinge" axis="0 1 0"/>
      <inertial pos="0 0 -{C1}" mass="{M1}" diaginertia="{I1} {I1} {I1}"/>
      <body name="lower" pos="0 0 -{L1}">
        <joint name="knee" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 -{C2}" mass="{M2}" diaginertia="{I2} {I2} {I2}"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="hip_motor" joint="hip"/>
    <motor name="knee_motor" joint="knee"/>
  </actuator>
</mujoco>
"""

R_COM = 0.3  # m, COM radius of the spinning segment
M_ROT = 1.5  # kg
I_ROT = 0.01  # kg m^2 about its COM (vertical axis)

# One segment spinning about the vertical z axis, COM at R_COM along its x axis.
SPINNER = f"""
<mujoco>
  <option gravity="0 0 -{G}"/>
  <worldbody>
    <body name="arm" pos="0 0 1">
      <joint name="spin" type="hinge" axis="0 0 1"/>
      <inertial pos="{R_COM} 0 0" mass="{M_ROT}" diaginertia="{I_ROT} {I_ROT} {I_ROT}"/>
    </body>
  </worldbody>
  <actuator><motor name="spin_motor" joint="spin"/></actuator>
</mujoco>
"""


def _at(xml: str, q: list[float], v: list[float], a: list[float]):
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    inverse.set_motion(model, data, np.array(q), np.array(v), np.array(a))
    return model, data


@pytest.mark.parametrize("q1,q2", [(0.0, 0.0), (0.4, -0.3), (-1.0, 0.7)])
def test_static_two_segment_chain(q1: float, q2: float) -> None:
    """Held still at (q1, q2): hinge forces carry the weight below, moments its lever arm."""
    model, data = _at(CHAIN, [q1, q2], [0, 0], [0, 0])
    world, body = inverse.joint_reactions(model, data)
    # A hinge about +y through angle q swings the -z hanging link toward -x: COM x = -c sin q.
    x1 = -C1 * math.sin(q1)
    x_knee = -L1 * math.sin(q1)
    x2 = x_knee - C2 * math.sin(q1 + q2)
    # Moment about y the parent must supply = -(moment of the weights about the hinge):
    # weight W at horizontal offset dx from the hinge has moment (dx) x (-W z) about y = +dx W.
    hip_moment = -(M1 * G * (x1 - 0.0) + M2 * G * (x2 - 0.0))
    knee_moment = -(M2 * G * (x2 - x_knee))
    np.testing.assert_allclose(world[0, :3], [0, 0, (M1 + M2) * G], atol=1e-9)
    np.testing.assert_allclose(world[1, :3], [0, 0, M2 * G], atol=1e-9)
    np.testing.assert_allclose(world[0, 3:], [0, hip_moment, 0], atol=1e-9)
    np.testing.assert_allclose(world[1, 3:], [0, knee_moment, 0], atol=1e-9)
    # The same wrench in the child's frame: the force rotated by -q about y.
    a = q1 + q2
    np.testing.assert_allclose(
        body[1, :3], [-M2 * G * math.sin(a), 0, M2 * G * math.cos(a)], atol=1e-9
    )
    # Torques the motors need = the moments about the axes; nothing left over.
    u, residual = inverse.actuator_solution(model, data)
    np.testing.assert_allclose(u, [hip_moment, knee_moment], atol=1e-9)
    np.testing.assert_allclose(residual, 0, atol=1e-9)


def test_uniform_rotation_centripetal_force() -> None:
    """Spinning at constant omega: the hinge pulls the COM inward with m omega^2 r."""
    omega, phase = 4.0, 0.7
    model, data = _at(SPINNER, [phase], [omega], [0.0])
    world, body = inverse.joint_reactions(model, data)
    centripetal = M_ROT * omega**2 * R_COM
    # In the segment's frame (x toward the COM): -x inward, +z carrying the weight.
    np.testing.assert_allclose(body[0, :3], [-centripetal, 0, M_ROT * G], atol=1e-9)
    # The weight's lever arm R_COM needs a moment about the body's -y; none about the axis.
    np.testing.assert_allclose(body[0, 3:], [0, -M_ROT * G * R_COM, 0], atol=1e-9)
    expected_world = centripetal * np.array([-math.cos(phase), -math.sin(phase), 0])
    np.testing.assert_allclose(world[0, :2], expected_world[:2], atol=1e-9)
    u, residual = inverse.actuator_solution(model, data)
    np.testing.assert_allclose(u, [0.0], atol=1e-9)
    np.testing.assert_allclose(residual, 0, atol=1e-9)


def test_uniform_angular_acceleration() -> None:
    """From rest with alpha: torque (I + m r^2) alpha, tangential force m alpha r."""
    alpha = 3.0
    model, data = _at(SPINNER, [0.0], [0.0], [alpha])
    _, body = inverse.joint_reactions(model, data)
    np.testing.assert_allclose(body[0, :3], [0, M_ROT * alpha * R_COM, M_ROT * G], atol=1e-9)
    u, _ = inverse.actuator_solution(model, data)
    np.testing.assert_allclose(u, [(I_ROT + M_ROT * R_COM**2) * alpha], atol=1e-9)


def test_inverse_then_forward_reproduces_the_acceleration() -> None:
    """Feeding the inverse torques to forward dynamics gives back the imposed qacc."""
    q, v, a = [0.3, -0.5], [1.2, -0.4], [2.0, 5.0]
    model, data = _at(CHAIN, q, v, a)
    u, _ = inverse.actuator_solution(model, data)
    fwd = mujoco.MjData(model)
    fwd.qpos[:], fwd.qvel[:], fwd.ctrl[:] = q, v, u
    mujoco.mj_forward(model, fwd)
    np.testing.assert_allclose(fwd.qacc, a, atol=1e-9)


class _Sinusoid:
    """q(t) = A sin(w t) on both chain joints, with analytic derivatives."""

    def __init__(self, amp: float = 0.5, w: float = 3.0) -> None:
        self.amp, self.w = amp, w

    def reset(self, model, data, rng) -> None:
        pass

    def prescribed_state(self, model, t):
        s, c = math.sin(self.w * t), math.cos(self.w * t)
        q = self.amp * np.array([s, -s])
        return q, self.amp * self.w * np.array([c, -c]), -self.amp * self.w**2 * np.array([s, -s])


def _assert_torques_reproduce_qacc(model, arrays, derived, samples) -> None:
    """Forward dynamics with the derived actuator forces gives back each sample's qacc."""
    fwd = mujoco.MjData(model)
    for i in samples:
        fwd.qpos[:], fwd.qvel[:] = arrays["qpos"][i], arrays["qvel"][i]
        fwd.ctrl[:] = derived["actuator_force"][i]
        mujoco.mj_forward(model, fwd)
        np.testing.assert_allclose(fwd.qacc, arrays["qacc"][i], atol=1e-8)


def test_prescribed_run_mode_records_qacc_and_rederives() -> None:
    """The loop imposes every sample; derive() recomputes torques from the recorded qacc."""
    model = mujoco.MjModel.from_xml_string(CHAIN)
    data = mujoco.MjData(model)
    motion = _Sinusoid()
    sim = SimConfig(duration_s=1.0, timestep_s=1e-3, ctrl_dt_s=1e-2)
    rec = Recorder(model, sim.n_control_steps + 1, record_qacc=True)
    outcome = prescribe(model, data, motion, sim, rec)
    assert outcome.diverged is None
    arrays = rec.arrays()
    assert arrays["qacc"].shape == (101, 2)
    np.testing.assert_allclose(arrays["time"], np.arange(101) * 1e-2, atol=1e-12)
    derived = derive(model, arrays, {})
    # Independent: the same torques by forward dynamics M(q) qacc + bias = tau at each sample.
    _assert_torques_reproduce_qacc(model, arrays, derived, (0, 37, 100))
    assert derived["joint_reaction_world"].shape == (101, 2, 6)
    # A do-nothing baseline (zero torques) would not produce this motion.
    assert np.abs(derived["actuator_force"]).max() > 1.0


def test_reference_derivatives_are_consistent() -> None:
    model = mujoco.MjModel.from_xml_string(CHAIN)
    dq, dv = inverse.finite_difference_motion(_Sinusoid(), model, 0.3)
    _, v, a = _Sinusoid().prescribed_state(model, 0.3)
    np.testing.assert_allclose(dq, v, rtol=1e-7)
    np.testing.assert_allclose(dv, a, rtol=1e-7)


def test_non_finite_reference_is_a_divergence() -> None:
    class Bad(_Sinusoid):
        def prescribed_state(self, model, t):
            q, v, a = super().prescribed_state(model, t)
            return (q * np.nan, v, a) if t > 0.25 else (q, v, a)

    model = mujoco.MjModel.from_xml_string(CHAIN)
    sim = SimConfig(duration_s=1.0, timestep_s=1e-3, ctrl_dt_s=1e-2)
    rec = Recorder(model, sim.n_control_steps + 1, record_qacc=True)
    outcome = prescribe(model, mujoco.MjData(model), Bad(), sim, rec)
    assert outcome.diverged is not None and "not finite" in outcome.diverged.what
    assert rec.n == 26  # samples up to t = 0.25 s kept


def test_gait_table_playback_through_inverse_dynamics() -> None:
    """A periodic gait-table trajectory drives the chain; torques reproduce it forward."""
    from biosim.common.gait import GaitTable, GaitTrajectory

    table = GaitTable.from_csv_text(
        "phase,percent,hip,knee\nIC,0,20,5\nMSt,20,0,5\nTSt,40,-15,3\nISw,66.5,10,55\n"
        "TSw,93.5,16,4\n",
        name="test",
        source="test data",
    )
    traj = GaitTrajectory(table, period_s=1.0)
    model = mujoco.MjModel.from_xml_string(CHAIN)
    data = mujoco.MjData(model)
    motion = inverse.JointTrajectoryMotion(model, ["hip", "knee"], traj.evaluate, sign=[1, -1])
    motion.reset(model, data, np.random.default_rng(0))
    sim = SimConfig(duration_s=1.0, timestep_s=1e-3, ctrl_dt_s=1e-2)
    rec = Recorder(model, sim.n_control_steps + 1, record_qacc=True)
    prescribe(model, data, motion, sim, rec)
    arrays = rec.arrays()
    # Table points are hit exactly (IC at t = 0, MSt at 0.2 s), with the knee's sign flipped.
    np.testing.assert_allclose(np.degrees(arrays["qpos"][0]), [20, -5], atol=1e-9)
    np.testing.assert_allclose(np.degrees(arrays["qpos"][20]), [0, -5], atol=1e-9)
    derived = derive(model, arrays, {})
    _assert_torques_reproduce_qacc(model, arrays, derived, (5, 50, 93))
    with pytest.raises(ValueError, match="no joint named 'ankle'"):
        inverse.JointTrajectoryMotion(model, ["ankle"], traj.evaluate)


def test_actuator_solution_counts_applied_cartesian_forces() -> None:
    """A 5 N push at the COM of a hanging segment (0.3 m below the hinge) needs 1.5 N m."""
    xml = """
    <mujoco><option gravity="0 0 -9.81"/><worldbody>
      <body name="b" pos="0 0 1"><joint name="j" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 -0.3" mass="2" diaginertia="0.01 0.01 0.01"/></body>
    </worldbody><actuator><motor name="m" joint="j"/></actuator></mujoco>"""
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    data.xfrc_applied[model.body("b").id, 0] = 5.0
    inverse.set_motion(model, data, np.zeros(1), np.zeros(1), np.zeros(1))
    u, residual = inverse.actuator_solution(model, data)
    # Push +x at 0.3 m below the axis: moment about +y is r x F = (0,0,-0.3) x (5,0,0) = -1.5
    # about +y, so about the hinge axis +y the motor must supply +1.5 N m.
    np.testing.assert_allclose(u, [1.5], atol=1e-9)
    np.testing.assert_allclose(residual, 0.0, atol=1e-9)
    fwd = mujoco.MjData(model)
    fwd.xfrc_applied[:] = data.xfrc_applied
    fwd.ctrl[:] = u
    mujoco.mj_forward(model, fwd)
    np.testing.assert_allclose(fwd.qacc, 0.0, atol=1e-9)


def test_prescribed_run_dir_rederives_from_its_own_files(tmp_path) -> None:
    """A prescribed run's model.xml + timeseries.npz (with qacc) give back every derived array."""
    from biosim.config import load_config
    from biosim.runner import run_experiment

    cfg = load_config("configs/link_prescribed.yaml", ["sim.duration_s=0.3"])
    out = tmp_path / "run"
    run_experiment(cfg, out_dir=out, video=False)
    model = mujoco.MjModel.from_xml_path(str(out / "model.xml"))
    saved = dict(np.load(out / "timeseries.npz"))
    assert "qacc" in saved
    raw = {k: saved[k] for k in ("time", "qpos", "qvel", "act", "ctrl", "qfrc_applied", "qacc")}
    again = derive(model, raw, {})
    for key in ("actuator_force", "qfrc_inverse", "qfrc_residual", "joint_reaction_world"):
        np.testing.assert_array_equal(again[key], saved[key])


def test_finite_differences_of_a_buffer_reusing_reference() -> None:
    """JointTrajectoryMotion reuses its arrays; the consistency check must still see motion."""
    from biosim.common.gait import GaitTable, GaitTrajectory

    table = GaitTable.from_csv_text(
        "phase,percent,hip,knee\nA,0,20,5\nB,30,0,5\nC,60,-15,40\nD,80,10,55\n",
        name="t",
        source="test data",
    )
    model = mujoco.MjModel.from_xml_string(CHAIN)
    data = mujoco.MjData(model)
    motion = inverse.JointTrajectoryMotion(
        model, ["hip", "knee"], GaitTrajectory(table, 1.0).evaluate
    )
    motion.reset(model, data, np.random.default_rng(0))
    dq, dv = inverse.finite_difference_motion(motion, model, 0.4)
    _, v, a = (np.array(x) for x in motion.prescribed_state(model, 0.4))
    assert np.abs(v).max() > 0.1
    np.testing.assert_allclose(dq, v, rtol=1e-6)
    np.testing.assert_allclose(dv, a, rtol=1e-5)
