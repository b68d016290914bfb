"""Suite-wide invariants, parameterised over the registry: adding a system adds its checks."""

from __future__ import annotations

import dataclasses
from typing import Any

import mujoco
import numpy as np
import pytest

from biosim.config import resolve
from biosim.core.controller import RandomController
from biosim.core.inverse import PrescribedMotion
from biosim.core.loop import simulate
from biosim.core.randomize import perturbation_sd, perturbed
from biosim.core.record import Recorder
from biosim.core.spec_utils import apply_sim_options, compile_spec, unnamed_elements
from biosim.models import model_files
from biosim.registry import SYSTEMS
from biosim.runner import build_model, prepare, run_experiment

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


# --- Seeded initial-state perturbation (biosim.core.randomize) ---------------------------
PERTURBED_RUN_S = 0.2
MAX_SDS = 6.0  # a drawn field lies within 6 standard deviations of its nominal value


def _perturbable(name: str) -> None:
    fields = {f.name for f in dataclasses.fields(SYSTEMS[name].initial_cls)}
    if "perturbation_scale" not in fields:
        pytest.skip(f"{name}: its initial state has no perturbation_scale (biosim.core.randomize)")


class _NoDraw:
    """A generator that fails the test when drawn from."""

    def __getattr__(self, name: str) -> Any:
        raise AssertionError(f"rng.{name} used with the perturbation off")


def _cfg(name: str, variant: str, seed: int, initial: dict | None = None) -> Any:
    data = {"system": name, "variant": variant, "seed": seed, "sim": {"duration_s": 0.01}}
    return resolve(data | ({"initial": initial} if initial is not None else {}))


def _prepared_state(cfg: Any) -> bytes:
    _, model = build_model(cfg)
    data, _, _ = prepare(cfg, model)
    return data.qpos.tobytes() + data.qvel.tobytes()


def _state_from(cfg: Any, initial: Any, rng: Any) -> bytes:
    """The state ``initialize`` writes for ``initial`` (and ``mj_forward``), without prepare."""
    _, model = build_model(cfg)
    data = mujoco.MjData(model)
    SYSTEMS[cfg.system].initialize(model, data, cfg.params, initial, cfg.variant, rng)
    mujoco.mj_forward(model, data)
    return data.qpos.tobytes() + data.qvel.tobytes()


@pytest.mark.parametrize(("name", "variant"), CASES, ids=IDS)
def test_perturbation_off_is_the_nominal_state_for_every_seed(name: str, variant: str) -> None:
    _perturbable(name)
    cfg = _cfg(name, variant, 1)
    assert cfg.initial.perturbation_scale == 0.0  # off by default
    assert perturbed(cfg.initial, _NoDraw()) is cfg.initial
    nominal = _state_from(cfg, cfg.initial, _NoDraw())  # nothing drawn: the nominal state
    assert _prepared_state(cfg) == nominal
    assert _prepared_state(_cfg(name, variant, 2)) == nominal


@pytest.mark.parametrize(("name", "variant"), CASES, ids=IDS)
def test_perturbation_draws_the_documented_fields_from_the_seed(name: str, variant: str) -> None:
    _perturbable(name)
    on = {"perturbation_scale": 1.0}
    one, two = _cfg(name, variant, 1, on), _cfg(name, variant, 2, on)
    assert _prepared_state(one) == _prepared_state(_cfg(name, variant, 1, on))
    assert _prepared_state(one) != _prepared_state(two)
    sds = perturbation_sd(one.initial)
    assert sds, f"{name}: perturbation_scale without a perturbation_sd"
    drawn = perturbed(one.initial, np.random.default_rng(1))
    for field, sd in sds.items():
        d = np.subtract(getattr(drawn, field), getattr(one.initial, field))
        assert np.all(np.abs(d) <= MAX_SDS * sd), (field, d, sd)
        assert np.any(d != 0.0), field
    # The perturbed run starts exactly where the drawn fields, given with the scale off, put it.
    explicit = dataclasses.replace(drawn, perturbation_scale=0.0)
    assert _prepared_state(one) == _state_from(one, explicit, _NoDraw())


@pytest.mark.parametrize("name", list(SYSTEMS))
def test_perturbed_seeds_give_different_and_reproducible_trajectories(name: str) -> None:
    _perturbable(name)

    def cfg(seed: int) -> Any:
        data = {"system": name, "sim": {"duration_s": PERTURBED_RUN_S}, "seed": seed}
        return resolve(data | {"initial": {"perturbation_scale": 1.0}})

    def arrays(seed: int) -> dict[str, np.ndarray]:
        return run_experiment(cfg(seed), write=False).run.arrays

    _, model = build_model(cfg(1))
    if isinstance(prepare(cfg(1), model)[1], PrescribedMotion):
        pytest.skip(
            f"{name}: the default controller prescribes the motion (the state is imposed at "
            "every sample), so an initial-state perturbation cannot change the trajectory"
        )

    a, b, c = arrays(1), arrays(1), arrays(2)
    assert a.keys() == b.keys()
    for k in a:
        assert a[k].tobytes() == b[k].tobytes(), k
    assert a["qpos"][0].tobytes() != c["qpos"][0].tobytes()
    assert not np.allclose(a["qpos"][-1], c["qpos"][-1], rtol=0.0, atol=1e-9)


def test_committed_models_match_builders() -> None:
    from pathlib import Path

    stale = [rel for rel, text in model_files(SYSTEMS) if Path("models", rel).read_text() != text]
    assert stale == [], "run 'biosim build --all'"
