"""Suite-wide invariants, parameterised over the registry: adding a system adds its checks."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from biosim.config import resolve
from biosim.core.controller import RandomController
from biosim.core.loop import simulate
from biosim.core.record import Recorder
from biosim.core.spec_utils import apply_sim_options, compile_spec, unnamed_elements
from biosim.models import model_files
from biosim.registry import SYSTEMS
from biosim.runner import prepare, run_experiment

CASES = [(name, v) for name in SYSTEMS for v in SYSTEMS[name].variants]
IDS = [f"{n}-{v}" for n, v in CASES]
XML_DIGITS_RTOL = 1e-5  # 6 significant digits in MuJoCo's XML writer
RANDOM_CONTROL_S = 1.0  # Menagerie's model test: 1 s of bounded random control


def _compile(name: str, variant: str) -> tuple[mujoco.MjSpec, mujoco.MjModel]:
    entry = SYSTEMS[name]
    spec = entry.build(entry.params_cls(), variant)
    apply_sim_options(spec, entry.sim_defaults)
    return spec, compile_spec(spec)


@pytest.mark.parametrize(("name", "variant"), CASES, ids=IDS)
def test_compiles_and_everything_is_named(name: str, variant: str) -> None:
    _, model = _compile(name, variant)
    assert model.nbody > 1
    assert unnamed_elements(model) == []


@pytest.mark.parametrize(("name", "variant"), CASES, ids=IDS)
def test_exported_xml_reproduces_the_model(name: str, variant: str) -> None:
    # MuJoCo writes MJCF floats with 6 significant digits; runs compile from that text
    # (runner.build_model), so a run's model.xml is exact and differs from the spec only here.
    spec, model = _compile(name, variant)
    again = mujoco.MjModel.from_xml_string(spec.to_xml())
    for field in ("nq", "nv", "nu", "ntendon", "neq", "nsite"):
        assert getattr(again, field) == getattr(model, field), field
    for arr in ("body_mass", "body_inertia", "qpos0", "jnt_stiffness", "dof_damping"):
        np.testing.assert_allclose(
            getattr(again, arr), getattr(model, arr), rtol=XML_DIGITS_RTOL, atol=1e-12, err_msg=arr
        )
    assert again.opt.timestep == model.opt.timestep


@pytest.mark.parametrize(("name", "variant"), CASES, ids=IDS)
def test_random_control_gives_no_warning(name: str, variant: str) -> None:
    entry = SYSTEMS[name]
    cfg = resolve({"system": name, "variant": variant, "sim": {"duration_s": RANDOM_CONTROL_S}})
    _, model = _compile(name, variant)
    data, _, rng = prepare(cfg, model)
    controller = RandomController()
    controller.reset(model, data, rng)
    rec = Recorder(model, cfg.sim.n_control_steps + 1)
    outcome = simulate(model, data, controller, cfg.sim, rec)
    assert outcome.diverged is None, str(outcome.diverged)
    assert data.warning.number.sum() == 0
    assert np.isfinite(rec.arrays()["qpos"]).all()
    assert entry.sim_defaults.timestep_s == model.opt.timestep


@pytest.mark.parametrize("name", list(SYSTEMS))
def test_same_seed_gives_bit_identical_runs(name: str) -> None:
    data = {"system": name, "sim": {"duration_s": 0.5}, "seed": 7}
    a = run_experiment(resolve(data), write=False).run.arrays
    b = run_experiment(resolve(data), write=False).run.arrays
    assert a.keys() == b.keys()
    for k in a:
        assert a[k].tobytes() == b[k].tobytes(), k


def test_committed_models_match_builders() -> None:
    from pathlib import Path

    stale = [rel for rel, text in model_files(SYSTEMS) if Path("models", rel).read_text() != text]
    assert stale == [], "run 'biosim build --all'"
