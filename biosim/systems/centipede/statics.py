"""Static equilibria of the passive muscle network under the two input tensions.

With gravity off, the limb at rest under input tensions T = (T_a, T_b) satisfies
qfrc_spring(Phi) + qfrc_actuator(Phi, T) = 0. The inputs act on phi0 and phi1 only, so the
distal joints always settle where the passive network alone balances them; the set of tips
reachable with T >= 0 is a 2-D surface ([centipede] Fig. 8's workspace).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from biosim.systems.centipede import names

#: Newton tolerance on the joint-space force residual (g mm^2/s^2): 1e-9 of typical torques.
RESIDUAL_TOL = 1e-9
_FD_STEP_RAD = 1e-6
_MAX_STEP_RAD = 0.05  # Newton step cap, keeps the solution on the branch it starts on


def _residual(
    model: mujoco.MjModel, data: mujoco.MjData, phi: np.ndarray, tension: np.ndarray
) -> np.ndarray:
    data.qpos[:] = phi
    data.qvel[:] = 0.0
    data.ctrl[:] = tension
    mujoco.mj_forward(model, data)
    return data.qfrc_spring + data.qfrc_actuator


def stiffness_matrix(
    model: mujoco.MjModel, data: mujoco.MjData, phi: np.ndarray, tension: np.ndarray
) -> np.ndarray:
    """-d(residual)/d(Phi) by central differences (5x5, g mm^2/s^2 per rad)."""
    K = np.empty((model.nv, model.nv))
    for j in range(model.nv):
        e = np.zeros(model.nv)
        e[j] = _FD_STEP_RAD
        K[:, j] = -(
            _residual(model, data, phi + e, tension) - _residual(model, data, phi - e, tension)
        )
    return K / (2 * _FD_STEP_RAD)


def equilibrium(
    model: mujoco.MjModel,
    tension: np.ndarray,
    phi_start: np.ndarray | None = None,
    max_iter: int = 60,
) -> np.ndarray:
    """Joint angles at which the passive network balances the input tensions (Newton).

    Args:
        model: the ``limb`` model.
        tension: (2,) input tensions, g mm/s^2.
        phi_start: first guess (default zeros).
        max_iter: Newton cap.

    Raises:
        RuntimeError: no convergence.
    """
    data = mujoco.MjData(model)
    phi = np.zeros(model.nq) if phi_start is None else np.array(phi_start, dtype=float)
    t = np.asarray(tension, dtype=float)
    for _ in range(max_iter):
        r = _residual(model, data, phi, t)
        if np.abs(r).max() < RESIDUAL_TOL:
            return phi
        step = np.linalg.solve(stiffness_matrix(model, data, phi, t), r)
        phi = phi + step * min(1.0, _MAX_STEP_RAD / max(np.abs(step).max(), 1e-300))
        if np.abs(phi).max() > math.pi / 2:  # past the fold: the pull-only limb snaps through
            break
    raise RuntimeError(f"no static equilibrium found for tensions {t}")


def distal_coupling(model: mujoco.MjModel) -> np.ndarray:
    """H (3x2): linearised passive equilibrium phi_2..4 = H (phi0, phi1) at the rest pose.

    H = -K_dd^-1 K_dp of the network's joint stiffness, since the inputs load phi0, phi1 only.
    """
    data = mujoco.MjData(model)
    K = stiffness_matrix(model, data, np.zeros(model.nq), np.zeros(model.nu))
    return -np.linalg.solve(K[2:, 2:], K[2:, :2])


def tip_in_paper_frame(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    """Tip position in the trunk (paper) frame, mm."""
    trunk = model.body(names.TRUNK).id
    return data.xmat[trunk].reshape(3, 3).T @ (data.site(names.TIP).xpos - data.xpos[trunk])


def workspace_map(model: mujoco.MjModel, max_tension: float, n: int = 15) -> dict[str, np.ndarray]:
    """Static tips over an n x n grid of input tensions in [0, max_tension]^2 ([centipede] Fig. 8).

    Where no equilibrium continues from the neighbouring grid point (the pull-only limb snaps
    through a fold once T_a + T_b exceeds about 65 g mm/s^2), the row holds NaN.

    Returns:
        ``tension_a``, ``tension_b`` (n*n,), ``phi`` (n*n, 5), ``tip`` (n*n, 3) in mm.
    """
    grid = np.linspace(0.0, max_tension, n)
    data = mujoco.MjData(model)
    ta, tb, phis, tips = [], [], [], []
    nan = np.full(model.nq, np.nan)
    for i, a in enumerate(grid):
        phi = np.zeros(model.nq) if i == 0 else phis[(i - 1) * n]
        for b in grid:
            if np.isfinite(phi).all():
                try:
                    phi = equilibrium(model, np.array([a, b]), phi)
                except RuntimeError:
                    phi = nan
            ta.append(a)
            tb.append(b)
            phis.append(phi)
            if np.isfinite(phi).all():
                data.qpos[:] = phi
                mujoco.mj_kinematics(model, data)
                tips.append(tip_in_paper_frame(model, data))
            else:
                tips.append(np.full(3, np.nan))
    return {
        "tension_a": np.array(ta),
        "tension_b": np.array(tb),
        "phi": np.array(phis),
        "tip": np.array(tips),
    }


def gait_loop_tensions(
    n_points: int = 9, base: float = 32.0, lift: float = 24.0, swing: float = 30.0
) -> np.ndarray:
    """Input tensions of the 9 gait points [C]: the paper digitised 9 points but did not print them.

    For k = 0..8, s = 2 pi k / 9: difference T_a - T_b = swing cos s (protraction/retraction
    through phi0) and sum T_a + T_b = base + lift max(0, sin s) (the swing phase lifts the
    tip, the stance phase keeps it low). base > swing keeps both tensions positive, so every
    point is inside the pull-only workspace.
    """
    s = 2.0 * math.pi * np.arange(n_points) / n_points
    diff = swing * np.cos(s)
    total = base + lift * np.maximum(0.0, np.sin(s))
    return np.stack([(total + diff) / 2, (total - diff) / 2], axis=1)
