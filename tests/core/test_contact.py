"""Contact groups, ground reaction, COP, ZMP and stance (biosim.core.contact).

References are statics worked by hand: a resting box carries its weight through its centre, a
box pushed sideways at its COM height b by a force F shifts the COP forward by b F / (m g).
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from biosim.core import contact
from biosim.errors import BuildError

G = 9.81
MASS = 4.0
HALF = (0.1, 0.06, 0.05)  # box half sizes (m)
X0, Y0 = 0.3, -0.2


def _box_model(ground: str = "plane") -> mujoco.MjModel:
    floor = (
        '<geom name="floor" type="plane" size="5 5 0.1" friction="2 0.005 0.0001"/>'
        if ground == "plane"
        else '<geom name="floor" type="box" size="2 2 0.5" pos="0 0 -0.5" '
        'friction="2 0.005 0.0001"/>'
    )
    foot = (
        f'<geom name="foot" type="box" size="{HALF[0]} {HALF[1]} {HALF[2]}" mass="{MASS}"/>'
        if ground == "plane"
        else f'<geom name="foot" type="sphere" size="{HALF[2]}" mass="{MASS}"/>'
    )
    xml = f"""
    <mujoco>
      <option gravity="0 0 -{G}" timestep="0.001"/>
      <worldbody>
        {floor}
        <body name="block" pos="{X0} {Y0} {HALF[2]}">
          <freejoint name="root"/>
          {foot}
        </body>
      </worldbody>
    </mujoco>"""
    return mujoco.MjModel.from_xml_string(xml)


GROUPS = contact.ContactGroups(groups={"foot": ("foot",)}, ground=("floor",))


def _settle(model: mujoco.MjModel, push_n: float = 0.0, seconds: float = 2.0) -> mujoco.MjData:
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    body = model.body("block").id
    for _ in range(int(seconds / model.opt.timestep)):
        data.xfrc_applied[body, 0] = push_n
        mujoco.mj_step(model, data)
    mujoco.mj_forward(model, data)
    return data


def test_resting_box_carries_its_weight_through_its_centre() -> None:
    model = _box_model()
    data = _settle(model)
    reader = contact.ContactReader(model, GROUPS)
    assert reader.in_contact(data).tolist() == [True]
    w = reader.wrenches(data)[0]
    np.testing.assert_allclose(w[:3], [0, 0, MASS * G], rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(reader.normal_forces(data), [MASS * G], rtol=1e-6)
    cop = reader.cops(data)[0]
    np.testing.assert_allclose(cop[:2], [X0, Y0], atol=1e-6)
    # The force-plate formula applied to the net wrench (independent of the point average).
    np.testing.assert_allclose(
        contact.cop_from_wrench(w, np.zeros(3), [0, 0, 1])[:2], [X0, Y0], atol=1e-6
    )
    np.testing.assert_allclose(reader.zmp(data), cop, atol=1e-12)


def test_pushed_box_cop_shifts_by_b_f_over_mg() -> None:
    push = 6.0  # N along +x at the COM; friction mu = 2 holds it, no tipping (6 < m g a / b)
    model = _box_model()
    data = _settle(model, push)
    reader = contact.ContactReader(model, GROUPS)
    w = reader.wrenches(data)[0]
    np.testing.assert_allclose(w[:3], [-push, 0, MASS * G], rtol=1e-4, atol=1e-4)
    x_com = data.xipos[model.body("block").id][0]
    expected = x_com + HALF[2] * push / (MASS * G)
    cop = reader.cops(data)[0]
    assert cop[0] == pytest.approx(expected, abs=2e-4)
    assert contact.cop_from_wrench(w, np.zeros(3), [0, 0, 1])[0] == pytest.approx(
        expected, abs=2e-4
    )
    # The unpushed box's COP is at its centre: the shift is real, not an offset of the method.
    assert abs(cop[0] - x_com) > 0.5 * HALF[2] * push / (MASS * G)


def test_sign_is_right_when_the_group_geom_is_geom1() -> None:
    """A sphere on a box ground: the sphere is geom1 of the pair; GRF must still push up."""
    model = _box_model(ground="box")
    data = _settle(model, seconds=1.0)
    pair = data.contact.geom[0]
    assert pair[0] == model.geom("foot").id  # the case this test is for
    reader = contact.ContactReader(model, GROUPS)
    np.testing.assert_allclose(reader.wrenches(data)[0, :3], [0, 0, MASS * G], rtol=1e-5)


def test_airborne_gives_zero_force_and_nan_cop() -> None:
    model = _box_model()
    data = mujoco.MjData(model)
    data.qpos[2] = 1.0
    mujoco.mj_forward(model, data)
    reader = contact.ContactReader(model, GROUPS)
    assert not reader.in_contact(data).any()
    assert np.all(reader.wrenches(data) == 0)
    assert np.isnan(reader.cops(data)).all() and np.isnan(reader.zmp(data)).all()


def test_unknown_geoms_are_build_errors() -> None:
    model = _box_model()
    with pytest.raises(BuildError, match="no geom named 'heel'"):
        contact.ContactReader(model, contact.ContactGroups(groups={"foot": ("heel",)}))
    with pytest.raises(BuildError, match="ground geom"):
        contact.ContactReader(
            model, contact.ContactGroups(groups={"foot": ("foot",)}, ground=("ice",))
        )
    with pytest.raises(ValueError, match="off < on"):
        contact.ContactGroups(groups={"f": ("foot",)}, stance_on_n=1.0, stance_off_n=2.0)


def test_stance_hysteresis_ignores_chatter() -> None:
    t = np.arange(12) * 0.01
    f = np.array([0, 3, 6, 4, 2, 1.5, 0.5, 0.2, 6, 0.9, 0, 0], dtype=float)
    stance = contact.stance_from_force(f, on_n=5.0, off_n=1.0)
    # on at 6 N, stays on through 4, 2, 1.5 (above off), off at 0.5; on at 6, off at 0.9.
    assert stance.tolist() == [0, 0, 1, 1, 1, 1, 0, 0, 1, 0, 0, 0]
    events = contact.stance_events(t, stance)
    assert [e["touchdown_s"] for e in events] == pytest.approx([0.02, 0.08])
    assert [e["lift_off_s"] for e in events] == pytest.approx([0.06, 0.09])


def test_run_directories_carry_grf_cop_and_stance() -> None:
    """A system that declares groups gets GRF/COP/ZMP/stance per group in every run."""
    from biosim.config import load_config
    from biosim.runner import run_experiment

    cfg = load_config("configs/quadruped_bound.yaml", ["sim.duration_s=1.0"])
    run = run_experiment(cfg, write=False).run
    for leg in ("back", "front", "body"):
        assert run.signal(f"grf_{leg}_n").shape == (len(run.time), 3)
        assert set(np.unique(run.signal(f"stance_{leg}"))) <= {0.0, 1.0}
    legs_n = run.signal("grf_normal_back_n") + run.signal("grf_normal_front_n")
    np.testing.assert_allclose(legs_n, run.signal("foot_normal_force_n").sum(axis=1), atol=1e-9)
    assert run.signal("stance_back").any() and run.signal("stance_front").any()
    # Averaged over the bound, the ground carries the robot's weight along the slope normal.
    mass = float(run.model.body_subtreemass[0])
    mean_n = float(np.mean(legs_n))
    assert 0.7 * mass * 9.81 < mean_n < 1.3 * mass * 9.81


def test_prescribed_rest_on_the_ground_needs_no_residual() -> None:
    """Inverse dynamics at the settled state: contacts carry the weight, the root needs 0."""
    from biosim.core import inverse

    model = _box_model()
    settled = _settle(model)
    data = mujoco.MjData(model)
    inverse.set_motion(model, data, settled.qpos.copy(), np.zeros(model.nv), np.zeros(model.nv))
    reader = contact.ContactReader(model, GROUPS)
    np.testing.assert_allclose(reader.wrenches(data)[0, :3], [0, 0, MASS * G], rtol=1e-4)
    _, residual = inverse.actuator_solution(model, data)
    assert np.abs(residual).max() < 1e-3 * MASS * G
    # Lifted 1 cm at rest, nothing touches: the root must supply the whole weight itself.
    lifted = settled.qpos.copy()
    lifted[2] += 0.01
    inverse.set_motion(model, data, lifted, np.zeros(model.nv), np.zeros(model.nv))
    _, residual = inverse.actuator_solution(model, data)
    np.testing.assert_allclose(residual[:3], [0, 0, MASS * G], rtol=1e-9)
    world, _ = inverse.joint_reactions(model, data)
    np.testing.assert_allclose(world[0, :3], [0, 0, MASS * G], rtol=1e-9)
