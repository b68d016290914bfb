"""The reference step: normal-gait joint angles mapped onto the twelve hinges.

The support leg plays [perry]'s sagittal hip/knee/ankle angles from the end of loading
response (12 % of the cycle, contralateral toe-off) for ``duration`` seconds; at the default
stride period of 1.05 s, 0.40 s reaches 50 % (contralateral heel strike): the single-support
phase of one step. The swing leg plays the same table half a cycle later (62 % -> 100 %).
Arms swing against their ipsilateral leg (arm 1 with the support side). Both trunk links
stay vertical (phi7 = phi12 = 90 deg, no torsion).

Anatomical angles a map to hinge angles q by a constant affine map (derived below; the
trunk vertical, x forward, angles counter-clockwise from +x as in [exo12] Eq. 2):

    support:  theta3 = 90 + hip_s,  theta2 = 90 + hip_s - knee_s,
              theta1 = 180 + hip_s - knee_s + ankle_s - alpha   (toe -> ankle)
    swing:    theta4 = -90 + hip_w,  theta5 = theta4 - knee_w,
              theta6 = theta5 + 90 + ankle_w - alpha            (ankle -> toe, MuJoCo)
    arms:     theta8 = -90 + shoulder_1, theta9 = theta8 + elbow_1 (same for 10, 11)

with alpha = asin(ankle height / foot link) the angle between the toe->ankle link and the
sole; q_i = theta_i - theta_parent(i).
"""

from __future__ import annotations

import functools
import math
from pathlib import Path

import numpy as np

from biosim.common.gait import GaitTable, GaitTrajectory
from biosim.systems.exoskeleton.params import ExoParams

DATA = Path(__file__).parent / "data"
GAIT_FILE = DATA / "normal_gait_perry.csv"
GAIT_SOURCE = "[perry] sagittal angles at the gait-phase boundaries (README)"

#: Start of the simulated step in the support leg's gait cycle (end of loading response).
START_PERCENT = 12.0


@functools.lru_cache(maxsize=4)
def gait_table() -> GaitTable:
    """The normal-gait angle table ([perry]; arms a stated choice)."""
    return GaitTable.from_csv(GAIT_FILE, source=GAIT_SOURCE)


class StepReference:
    """Hinge-angle reference of the twelve links during one single-support step.

    Args:
        params: the mechanism (foot lengths and ankle height set alpha).
        period_s: stride period (cadence) of the gait table.
    """

    def __init__(self, params: ExoParams, period_s: float = 1.05) -> None:
        self.period_s = period_s
        shift = START_PERCENT / 100.0
        table = gait_table()
        self._support = GaitTrajectory(table, period_s, phase_shift=shift)
        self._swing = GaitTrajectory(table, period_s, phase_shift=shift + 0.5)
        self._col = {name: table.joint_index(name) for name in table.joints}
        l_s, l_w = params.rest_lengths_m[0], params.rest_lengths_m[5]
        self.alpha_support = math.asin(params.ankle_height_m / l_s)
        self.alpha_swing = math.asin(params.ankle_height_m / l_w)
        # q = A a + b with a = (hip_s, knee_s, ankle_s, hip_w, knee_w, ankle_w,
        #                       shoulder_1, elbow_1, shoulder_2, elbow_2) in rad.
        A = np.zeros((12, 10))
        b = np.zeros(12)
        pi = math.pi
        A[0, [0, 1, 2]] = [1, -1, 1]
        b[0] = pi - self.alpha_support
        A[1, 2] = -1
        b[1] = -pi / 2 + self.alpha_support
        A[2, 1] = 1
        A[3, [0, 3]] = [-1, 1]
        b[3] = -pi
        A[4, 4] = -1
        A[5, 5] = 1
        b[5] = pi / 2 - self.alpha_swing
        A[6, 0] = -1
        A[7, 6] = 1
        b[7] = -pi
        A[8, 7] = 1
        A[9, 8] = 1
        b[9] = -pi
        A[10, 9] = 1
        A[11, 0] = -1
        self.A, self.b = A, b

    def anatomical(self, t: float | np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Anatomical angles a(t) (10,) or (n, 10), their rates and accelerations, in rad."""
        s = self._support.evaluate(t)
        w = self._swing.evaluate(t)
        c = self._col
        leg = [c["hip"], c["knee"], c["ankle"]]
        arm = [c["shoulder"], c["elbow"]]
        # Arm 1 is on the support side and swings with the support leg's cycle.
        return tuple(
            np.concatenate([sk[..., leg], wk[..., leg], sk[..., arm], wk[..., arm]], axis=-1)
            for sk, wk in zip(s, w, strict=True)
        )  # type: ignore[return-value]

    def evaluate(self, t: float | np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Hinge angles q (12,) or (n, 12) rad, rates (rad/s), accelerations (rad/s^2)."""
        a, ad, add = self.anatomical(t)
        return a @ self.A.T + self.b, ad @ self.A.T, add @ self.A.T


def absolute_angles(q: np.ndarray) -> np.ndarray:
    """The paper's absolute angles phi_i (rad) from the relative hinges q (..., 12).

    phi_i is the sum of the hinges from the root to link i; the swing links 4-6, built from
    the hip down, point opposite to the paper's definition (+ pi).
    """
    q = np.asarray(q, dtype=float)
    th = np.zeros_like(q)
    parent = {1: 0, 2: 1, 3: 2, 4: 3, 5: 4, 6: 5, 7: 3, 8: 7, 9: 8, 10: 12, 11: 10, 12: 3}
    for i in (1, 2, 3, 4, 5, 6, 7, 12, 8, 9, 10, 11):
        p = parent[i]
        th[..., i - 1] = q[..., i - 1] + (th[..., p - 1] if p else 0.0)
    th[..., 3:6] += math.pi
    return th


class GridReference:
    """:class:`StepReference` evaluated in vectorised chunks on a time grid (a speed-up).

    A controller calls the reference once per control period; evaluating the splines one time
    at a time costs more than the physics. This evaluates ``chunk`` grid times at once and
    serves calls at grid times from the table; any other time falls back to
    :meth:`StepReference.evaluate`. The values are the same spline evaluations.
    """

    def __init__(self, reference: StepReference, step_s: float, chunk: int = 2048) -> None:
        self.reference = reference
        self.step_s = step_s
        self.chunk = chunk
        self._start = 0
        self._table: tuple[np.ndarray, ...] | None = None

    def evaluate(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(q, qd, qdd)`` at ``t`` (s), from the table when ``t`` is a grid time."""
        k = round(t / self.step_s)
        if abs(k * self.step_s - t) > 1e-9 * max(1.0, abs(t)):
            return self.reference.evaluate(t)
        if self._table is None or not self._start <= k < self._start + self.chunk:
            self._start = k
            times = (k + np.arange(self.chunk)) * self.step_s
            self._table = self.reference.evaluate(times)
        j = k - self._start
        q, qd, qdd = self._table
        return q[j], qd[j], qdd[j]
