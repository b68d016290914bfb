"""The shared variable-length segment: a chain of two, statics by hand, DOF count."""

from __future__ import annotations

import mujoco
import numpy as np

from biosim.common.segments import SegmentNames, SegmentSpec, add_variable_length_segment
from biosim.core import spec_utils

G = 9.81
# A segment that carries others needs a real end mass and a short coupling time constant
# (see biosim.common.segments): 0.01 kg and 2 timesteps here.
_CHAIN = {"end_mass_kg": 0.01, "coupling_timeconst_s": 2e-4}
SEGS = (
    SegmentSpec(0.45, 0.43, 8.0, 0.12, stiffness_n_per_m=2.0e4, damping_n_s_per_m=400.0, **_CHAIN),
    SegmentSpec(0.40, 0.44, 3.5, 0.05, stiffness_n_per_m=1.5e4, damping_n_s_per_m=200.0, **_CHAIN),
)


def _names(i: int) -> SegmentNames:
    return SegmentNames(
        body=f"seg{i}",
        hinge=f"phi{i}",
        com_body=f"seg{i}_com",
        com_slide=f"seg{i}_com_slide",
        end_body=f"seg{i}_end",
        slide=f"len{i}",
        coupling=f"seg{i}_coupling",
        tip_site=f"seg{i}_tip",
    )


def _chain(deformable: bool = True) -> mujoco.MjModel:
    spec = spec_utils.new_spec("chain")
    parent = spec.worldbody
    pos = [0.0, 0.0, 2.0]
    for i, seg in enumerate(SEGS, start=1):
        parent = add_variable_length_segment(
            spec, parent, _names(i), seg, deformable=deformable, pos=pos
        ).distal
        pos = [0.0, 0.0, -seg.rest_length_m] if not deformable else [0.0, 0.0, 0.0]
    spec.option.timestep = 1e-4
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_RK4
    return spec_utils.compile_spec(spec)


def test_independent_dofs_are_two_per_segment() -> None:
    model = _chain()
    assert model.nv == 6 and model.neq == 2
    assert model.nv - model.neq == 2 * len(SEGS)
    assert _chain(deformable=False).nv == len(SEGS)


def test_hanging_chain_stretches_by_the_load_it_carries() -> None:
    """Static hang: dl_i = (n_i m_i g + (mass below the segment's end) g) / k_i."""
    model = _chain()
    data = mujoco.MjData(model)
    for _ in range(20000):  # 2 s: the damped length modes settle
        mujoco.mj_step(model, data)
    (s1, s2) = SEGS
    below1 = s2.mass_kg + s2.end_mass_kg + s2.body_mass_kg + s1.end_mass_kg
    expected = [
        (s1.com_ratio * s1.mass_kg + below1) * G / s1.stiffness_n_per_m,
        (s2.com_ratio * s2.mass_kg + s2.end_mass_kg) * G / s2.stiffness_n_per_m,
    ]
    got = [data.qpos[model.joint(f"len{i}").qposadr[0]] for i in (1, 2)]
    np.testing.assert_allclose(got, expected, rtol=1e-3)
    # The COM stays at n*l of each segment.
    for i, seg in enumerate(SEGS, start=1):
        a = data.xpos[model.body(f"seg{i}").id]
        com = data.xipos[model.body(f"seg{i}_com").id]
        tip = data.site_xpos[model.site(f"seg{i}_tip").id]
        ratio = np.linalg.norm(com - a) / np.linalg.norm(tip - a)
        assert abs(ratio - seg.com_ratio) < 1e-5
    # A rigid chain does not stretch at all (the baseline the stretch is measured against).
    assert min(got) > 1e-4
