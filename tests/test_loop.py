"""The loop and recorder on a tiny inline model: sample timing, state copy, divergence guard."""

from __future__ import annotations

import mujoco
import numpy as np

from biosim.core.loop import simulate
from biosim.core.record import Recorder
from biosim.core.schema import SimConfig

XML = """
<mujoco>
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81"/>
  <worldbody>
    <body name="bob">
      <joint name="swing" type="hinge" axis="0 1 0"/>
      <geom name="rod" type="capsule" fromto="0 0 0 0 0 -1" size="0.02" mass="1"/>
    </body>
  </worldbody>
  <actuator><motor name="torque" joint="swing" ctrlrange="-1 1"/></actuator>
</mujoco>
"""


class _Echo:
    """ctrl = qpos(t) scaled, so each sample's ctrl must match its own qpos."""

    def __init__(self, bad_after: int | None = None) -> None:
        self.bad_after = bad_after

    def reset(self, model: mujoco.MjModel, data: mujoco.MjData, rng: np.random.Generator) -> None:
        self.calls = 0

    def __call__(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        self.calls += 1
        if self.bad_after is not None and self.calls > self.bad_after:
            return np.array([np.nan])
        return np.array([0.1 * data.qpos[0]])

    def telemetry(self) -> dict[str, float]:
        return {"calls": float(self.calls)}


def _setup(duration: float = 0.1) -> tuple[mujoco.MjModel, mujoco.MjData, SimConfig, Recorder]:
    model = mujoco.MjModel.from_xml_string(XML)
    data = mujoco.MjData(model)
    data.qpos[0] = 0.5
    mujoco.mj_forward(model, data)
    sim = SimConfig(duration_s=duration, timestep_s=0.001, ctrl_dt_s=0.005, integrator="RK4")
    return model, data, sim, Recorder(model, sim.n_control_steps + 1)


def test_samples_hold_state_and_the_control_computed_from_it() -> None:
    model, data, sim, rec = _setup()
    ctrl = _Echo()
    ctrl.reset(model, data, np.random.default_rng(0))
    out = simulate(model, data, ctrl, sim, rec)
    assert out.diverged is None and out.n_control_steps == 20
    a = rec.arrays()
    np.testing.assert_allclose(a["time"], np.arange(21) * 0.005, atol=1e-12)
    np.testing.assert_array_equal(a["ctrl"][:-1, 0], 0.1 * a["qpos"][:-1, 0])
    assert a["qpos"][-1, 0] == data.qpos[0] and a["qvel"][-1, 0] == data.qvel[0]
    np.testing.assert_array_equal(a["telemetry/calls"][:-1], np.arange(1, 21))
    assert a["telemetry/calls"][-1] == 20  # the final sample repeats, never re-queries


def test_non_finite_control_stops_the_run_and_keeps_the_data() -> None:
    model, data, sim, rec = _setup()
    ctrl = _Echo(bad_after=7)
    ctrl.reset(model, data, np.random.default_rng(0))
    out = simulate(model, data, ctrl, sim, rec)
    assert out.diverged is not None
    assert "mjWARN_BADCTRL" in out.diverged.what
    assert rec.n == 8  # 7 good samples + the one whose control was bad
    assert np.isfinite(rec.arrays()["qpos"]).all()
    assert out.diverged.time == rec.arrays()["time"][-1]
