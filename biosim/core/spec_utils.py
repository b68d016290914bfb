"""MjSpec helpers shared by the builders.

Every helper sets the element's ``info`` string where MuJoCo supports it, so a compile error
names the Python builder and element that caused it.
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np

from biosim.core.schema import SimConfig
from biosim.errors import BuildError


def new_spec(model_name: str, gravity: Sequence[float] = (0.0, 0.0, -9.81)) -> mujoco.MjSpec:
    """An empty spec with the suite's visual defaults (skybox, headlight, offscreen size)."""
    spec = mujoco.MjSpec()
    spec.modelname = model_name
    spec.compiler.degree = False
    spec.option.gravity = list(gravity)
    spec.visual.global_.offwidth = 1280
    spec.visual.global_.offheight = 960
    # Software (Mesa EGL) rendering spends most of a frame on the 4096^2 default shadow map.
    spec.visual.quality.shadowsize = 1024
    spec.visual.headlight.ambient = [0.35, 0.35, 0.35]
    spec.visual.headlight.diffuse = [0.6, 0.6, 0.6]
    spec.add_texture(
        name="skybox",
        type=mujoco.mjtTexture.mjTEXTURE_SKYBOX,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT,
        rgb1=[0.55, 0.7, 0.85],
        rgb2=[0.05, 0.08, 0.12],
        width=256,
        height=256,
    )
    spec.add_texture(
        name="grid",
        type=mujoco.mjtTexture.mjTEXTURE_2D,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
        rgb1=[0.22, 0.26, 0.3],
        rgb2=[0.3, 0.34, 0.38],
        width=300,
        height=300,
        mark=mujoco.mjtMark.mjMARK_EDGE,
        markrgb=[0.6, 0.6, 0.6],
    )
    mat = spec.add_material(name="grid", texrepeat=[1, 1], texuniform=True, reflectance=0.1)
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "grid"
    return spec


def add_light(spec: mujoco.MjSpec, pos: Sequence[float], name: str = "key_light") -> None:
    """A directional light pointing down from ``pos``."""
    spec.worldbody.add_light(
        name=name, pos=list(pos), dir=[0, 0, -1], type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL
    )


def add_floor(
    spec: mujoco.MjSpec,
    size: float = 20.0,
    tilt_about_y_rad: float = 0.0,
    friction: float = 1.0,
    name: str = "floor",
) -> mujoco.MjsGeom:
    """A checkered ground plane, optionally tilted about +y (an incline rising along +x)."""
    quat = np.zeros(4)
    mujoco.mju_axisAngle2Quat(quat, np.array([0.0, -1.0, 0.0]), tilt_about_y_rad)
    g = spec.worldbody.add_geom(
        name=name,
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[size, size, 0.05],
        quat=quat.tolist(),
        material="grid",
        friction=[friction, 0.005, 0.0001],
    )
    g.info = f"biosim floor '{name}'"
    return g


def add_joint_motor(
    spec: mujoco.MjSpec, name: str, joint: str, ctrl_min: float, ctrl_max: float, info: str
) -> mujoco.MjsActuator:
    """A torque (or force) motor on one joint, its command limited to [ctrl_min, ctrl_max].

    Every motor a builder adds has stated limits (energy honesty); ``info`` says which
    builder and what the motor stands for, so compile errors point at it.
    """
    act = spec.add_actuator(
        name=name,
        target=joint,
        trntype=mujoco.mjtTrn.mjTRN_JOINT,
        ctrlrange=[ctrl_min, ctrl_max],
        ctrllimited=True,
    )
    act.info = info
    return act


def set_inertia(
    body: mujoco.MjsBody,
    mass: float,
    com: Sequence[float],
    diag_inertia: Sequence[float],
) -> None:
    """Give a body explicit mass, COM and principal inertia (no inference from geoms)."""
    if mass <= 0 or min(diag_inertia) <= 0:
        raise BuildError(
            f"body '{body.name}': mass {mass} and inertia {list(diag_inertia)} must be > 0"
        )
    body.mass = mass
    body.ipos = list(com)
    body.inertia = list(diag_inertia)
    body.explicitinertial = True


def apply_sim_options(spec: mujoco.MjSpec, sim: SimConfig) -> None:
    """Write the config's timestep and integrator into a spec before compiling."""
    spec.option.timestep = sim.timestep_s
    spec.option.integrator = {
        "Euler": mujoco.mjtIntegrator.mjINT_EULER,
        "RK4": mujoco.mjtIntegrator.mjINT_RK4,
        "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
        "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
    }[sim.integrator]


def compile_spec(spec: mujoco.MjSpec) -> mujoco.MjModel:
    """Compile, turning MuJoCo's compiler errors into :class:`BuildError`."""
    try:
        return spec.compile()
    except ValueError as exc:
        raise BuildError(f"MuJoCo could not compile model '{spec.modelname}': {exc}") from None


def unnamed_elements(model: mujoco.MjModel) -> list[str]:
    """Elements without a name (bodies except world, joints, actuators, tendons, sites, eqs)."""
    missing = []
    kinds = {
        "body": (model.nbody, mujoco.mjtObj.mjOBJ_BODY, 1),
        "joint": (model.njnt, mujoco.mjtObj.mjOBJ_JOINT, 0),
        "actuator": (model.nu, mujoco.mjtObj.mjOBJ_ACTUATOR, 0),
        "tendon": (model.ntendon, mujoco.mjtObj.mjOBJ_TENDON, 0),
        "site": (model.nsite, mujoco.mjtObj.mjOBJ_SITE, 0),
        "equality": (model.neq, mujoco.mjtObj.mjOBJ_EQUALITY, 0),
        "sensor": (model.nsensor, mujoco.mjtObj.mjOBJ_SENSOR, 0),
    }
    for kind, (count, obj, start) in kinds.items():
        for i in range(start, count):
            if not mujoco.mj_id2name(model, obj, i):
                missing.append(f"{kind} {i}")
    return missing
