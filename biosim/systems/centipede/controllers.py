"""Controllers of the centipede limb: the paper's recursive pipeline ([centipede] Sec. 5) and the
open-loop input experiments of Figs. 9-11.

All of them drive only the two input tendons (tension >= 0, g mm/s^2). Each tick of the
tracking controllers (every ctrl_dt, the paper's dt = 0.01 s):

1. IK by the paper's recursion Phi <- Phi + J^+ (p_ref - FK(Phi)) with the closed-form
   Jacobian of Eq. 3 (:func:`kinematics.solve_ik`), stopped by the relative-error criterion.
   Its two redundant directions are resolved toward the passive equilibrium: the distal
   joints of a real limb settle where the network puts them (phi_2..4 = H (phi0, phi1)), so
   the null-space posture is that manifold. Forward prediction FK(Phi_ref) of the tip.
2. The reduced three-muscle fork (Definition 4) gives (l1, l2, l_xi) for the predicted tip by
   the closed form (derived, README); the paper's Newton step with Q^-1 is singular (Q has
   rank 2), see :func:`kinematics.fork_lengths`. It is logged with the tangential tip force
   f_T = I theta''/(l2 + l_xi) (Sec. 5.2). The fork is the paper's abstract map, not the
   MuJoCo tendon geometry, so the forces use the lengths of the model's own input tendons at
   Phi_ref (the same quantity the fork approximates).
3. Forces (Sec. 5.2): f = f_model - m l''_ref + kp (l - l_ref) + kd (l' - l'_ref), with the
   speeds and accelerations of the references by finite differences, f_model the tensions
   that hold the limb on its reference against the passive network and inertia
   (``mj_inverse`` on a scratch copy of the model, projected on phi0, phi1, where the inputs
   act), clipped to the pull-only range.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import mujoco
import numpy as np
from scipy.interpolate import CubicSpline

from biosim.core.schema import Bool, Str, bounded, bounded_int, params_dataclass
from biosim.systems.centipede import kinematics, muscles, names, statics
from biosim.systems.centipede.params import CentipedeParams

# --- controller settings (the ``controller:`` section of a config) ----------------------

# Physically meaningful ranges (mm, g, s).
FdStep = bounded(1e-6, 10.0)  # s
Shortening = bounded(0.0, 100.0)  # mm
Tension = bounded(0.0, 1e12)  # g mm/s^2


@params_dataclass
class ForceLawConfig:
    """Section 5.2 force law on the two inputs, shared by the tracking controllers.

    f = f_model + m_in (-l''_ref) + kp (l - l_ref) + kd (l' - l'_ref), clipped to the
    actuators' ctrlrange ([0, max_tension] unless ``inputs_push``).
    f_model holds the limb against its passive network and inertia at the reference
    (``mj_inverse`` on a scratch copy of the model); m_in l'' is the paper's muscle-mass law
    with m1 = m2 = m0 [C] (Theorem 1 attaches both inputs to m0).

    Attributes:
        kp_per_s2: length feedback, g mm/s^2 per mm = g/s^2.
        kd_per_s: rate feedback, g/s.
        muscle_mass_g: m1 = m2 of the force law.
        model_feedforward: add f_model.
    """

    kp_per_s2: bounded(0.0, 1e12) = 3000.0
    kd_per_s: bounded(0.0, 1e12) = 60.0
    muscle_mass_g: bounded(0.0, 1e4) = 2.0
    model_feedforward: Bool = True


@params_dataclass
class GaitConfig:
    """The paper's recursive pipeline ([centipede] Sec. 5) tracking the 9-point gait loop.

    Attributes:
        cycle_s: duration of one gait cycle [C] (the paper does not state it). 8 s: pulling
            muscles cannot return the over-damped limb faster than its slow passive roots
            (~0.33 /s); the paper's signed force law tracks a 2 s cycle (README "Pull-only").
        points_file: CSV of the 9 loop points in the package's ``data/`` folder.
        ik_tolerance: relative tip error that stops the IK recursion (eps_p) [C].
        ik_max_iterations: cap per control tick.
        ik_damping_mm: mu of the damped pseudo-inverse J^T (J J^T + mu^2 I)^-1.
        fd_step_s: step h of the finite differences of the references ([centipede] Table 2: dt).
        timing: when the reference reaches each loop point [C] (the paper gives no timing).
            ``uniform``: point k at k cycle / 9. ``pull_feasible``: the 9 intervals are chosen
            to minimise the pushing the reference would need (the mean square of the negative
            part of its feed-forward tensions, :func:`pull_feasible_knots`): pull-only muscles
            cannot return the over-damped limb fast, so the release strokes get more time.
            ``auto`` (default): ``pull_feasible`` when the inputs only pull, else ``uniform``.
        force: the section 5.2 force law.
    """

    cycle_s: bounded(1e-3, 1e5) = 8.0
    points_file: Str = "gait_loop_points.csv"
    ik_tolerance: bounded(1e-15, 1.0) = 1e-6
    ik_max_iterations: bounded_int(1, 10_000) = 50
    ik_damping_mm: bounded(0.0, 1e3) = 1e-3
    fd_step_s: FdStep = 0.01
    timing: Str = "auto"
    force: ForceLawConfig = ForceLawConfig()

    def __post_init__(self) -> None:
        if self.timing not in GAIT_TIMINGS:
            raise ValueError(f"controller.timing={self.timing!r} one of {', '.join(GAIT_TIMINGS)}")
        # A file name in data/, not a path: the loop points are package data.
        name = self.points_file
        if "/" in name or "\\" in name or not (DATA / name).is_file():
            known = sorted(p.name for p in DATA.glob("*.csv"))
            raise ValueError(
                f"controller.points_file={name!r} the name of a CSV file in the package's "
                f"data folder: {', '.join(known)}"
            )


@params_dataclass
class InputLengthsConfig:
    """Prescribed input shortenings (Figs. 9-10): l_ref = l_rest - A (1 - cos 2 pi f t)/2.

    Attributes:
        shortening_a_mm, shortening_b_mm: peak shortening A of lev.tr.a and lev.tr.b.
        phase_b_rad: phase lag of lev.tr.b.
        frequency_hz: f.
        fd_step_s: step h of the finite differences of the references.
        force: the section 5.2 force law.
    """

    shortening_a_mm: Shortening = 0.06
    shortening_b_mm: Shortening = 0.01
    phase_b_rad: bounded(-100.0, 100.0) = 1.5707963267948966
    frequency_hz: bounded(1e-6, 1e3) = 0.5
    fd_step_s: FdStep = 0.01
    force: ForceLawConfig = ForceLawConfig()


@params_dataclass
class InputStepConfig:
    """Open-loop tension step on the inputs ([centipede] Fig. 11).

    Attributes:
        step_time_s: when the step is applied.
        tension_a, tension_b: tensions after the step (g mm/s^2).
    """

    step_time_s: bounded(0.0, 1e5) = 0.1
    tension_a: Tension = 30.0
    tension_b: Tension = 0.0


DATA = Path(__file__).parent / "data"
GAIT_TIMINGS = ("auto", "uniform", "pull_feasible")
#: pull_feasible timing: samples of the cycle and optimiser iterations [C] (about 2 s).
_TIMING_SAMPLES = 100
_TIMING_MAX_ITER = 60
#: Cylinder radius r of the input muscles in I = r^2 m [C], mm.
MUSCLE_RADIUS_MM = 0.05
_LENGTH_NEWTON_TOL_MM = 1e-12


def load_gait_points(filename: str = "gait_loop_points.csv") -> np.ndarray:
    """The 9 gait-loop tip points (mm, paper frame) from ``data/``."""
    rows = [
        ln for ln in (DATA / filename).read_text().splitlines() if ln and not ln.startswith("#")
    ]
    header = rows[0].split(",")
    cols = [header.index(c) for c in ("x_mm", "y_mm", "z_mm")]
    return np.array([[float(r.split(",")[c]) for c in cols] for r in rows[1:]])


class _PeriodicSpline:
    """A periodic ``CubicSpline`` at one point, as ``spline(x)`` computes it (the periodic
    wrap, then scipy's compiled piecewise-polynomial evaluation, so the same bits) without
    the per-call array handling of ``PPoly.__call__``."""

    def __init__(self, spline: CubicSpline) -> None:
        self._spline = spline
        self._knots = np.ascontiguousarray(spline.x)
        c = spline.c
        self._coef = np.ascontiguousarray(c.reshape(c.shape[0], c.shape[1], -1))
        self._x0 = float(self._knots[0])
        self._period = float(self._knots[-1] - self._knots[0])
        self._at = np.empty(1)
        self._out = np.empty((1, self._coef.shape[2]))

    def __call__(self, x: float) -> np.ndarray:
        """(m,) value at x (a view of a buffer reused by the next call)."""
        if _ppoly is None:  # pragma: no cover - other scipy layouts
            return self._spline(x)
        # PPoly's periodic wrap, in Python floats (the same IEEE operations as numpy's).
        self._at[0] = self._x0 + (x - self._x0) % self._period
        _ppoly.evaluate(self._coef, self._knots, self._at, 0, False, self._out)
        return self._out[0]


try:  # scipy's compiled evaluation behind PPoly.__call__
    from scipy.interpolate import _ppoly
except ImportError:  # pragma: no cover
    _ppoly = None


class GaitReference:
    """Smooth closed tip path through the 9 loop points, point k at t = k cycle / 9 [C].

    The loop lies within about 1 um of full extension (the passive network keeps the distal
    joints nearly straight), so a Cartesian spline bulges outside the reach sphere and
    straight segments have corners the slow, over-damped limb cannot follow. The points are
    therefore interpolated on the limb's own reachable surface: each point's IK solution
    (with the passive-manifold posture) gives (phi0, phi1); a periodic cubic spline of those
    and the distal joints at H (phi0, phi1) give a pose whose Eq. 3 tip is the reference.
    The reference passes through every point (to the IK tolerance) and is always reachable.
    ``knots`` (n,) are the times of the points in [0, cycle_s) (default k cycle / n).
    """

    def __init__(
        self,
        points: np.ndarray,
        cycle_s: float,
        links: tuple[float, ...],
        H: np.ndarray,
        knots: np.ndarray | None = None,
    ) -> None:
        self.points = points
        self.cycle_s = cycle_s
        self.links = links
        self.H = H
        n = len(points)
        phi = np.zeros(5)
        proximal = []
        for p in points:
            phi = kinematics.solve_ik(p, phi, links, posture=self.posture).phi
            proximal.append(phi[:2])
        self.proximal = np.array(proximal)
        self.retime(np.arange(n) * cycle_s / n if knots is None else knots)

    def retime(self, knots: np.ndarray) -> None:
        """Pass point k at time knots[k] (increasing, knots[0] = 0, knots[-1] < cycle_s)."""
        self.knots = np.asarray(knots, dtype=float)
        t = np.r_[self.knots, self.cycle_s]
        self._spline = CubicSpline(
            t, np.vstack([self.proximal, self.proximal[:1]]), bc_type="periodic"
        )
        self._eval = _PeriodicSpline(self._spline)

    def posture(self, phi: np.ndarray) -> np.ndarray:
        """The passive-manifold pose with phi's proximal angles: (phi0, phi1, H (phi0, phi1))."""
        out = np.array(phi, dtype=float)
        out[2:] = self.H @ out[:2]
        return out

    def pose(self, t: float) -> np.ndarray:
        """(5,) pose whose tip is the reference at time t."""
        out = np.zeros(5)
        out[:2] = self._eval(t % self.cycle_s)
        out[2:] = self.H @ out[:2]  # self.posture(out) without its copy
        return out

    def __call__(self, t: float) -> np.ndarray:
        return kinematics.forward(self.pose(t), self.links)


def reference_tensions(
    model: mujoco.MjModel, ref: GaitReference, muscle_mass_g: float, n: int
) -> np.ndarray:
    """(n, 2) feed-forward input tensions the reference needs over one cycle (signed).

    f_model (``mj_inverse`` of the reference pose, rate and acceleration, solved on the
    phi0, phi1 rows) - m l''_ref, with l'' = J q'' (the J' q' term is dropped): the Sec. 5.2
    law without feedback, evaluated on the spline's exact derivatives.
    """
    d = mujoco.MjData(model)
    tendons = [model.tendon(t).id for t in names.INPUTS]
    J = np.zeros((model.ntendon, model.nv))
    lift = np.vstack([np.eye(2), ref.H])
    ts = np.arange(n) * ref.cycle_s / n
    q, v, a = (ref._spline(ts, k) @ lift.T for k in range(3))
    out = np.empty((n, 2))
    for k in range(n):
        d.qpos[:], d.qvel[:], d.qacc[:] = q[k], v[k], a[k]
        mujoco.mj_inverse(model, d)
        mujoco.mju_sparse2dense(
            J, d.ten_J, model.ten_J_rownnz, model.ten_J_rowadr, model.ten_J_colind
        )
        moment = -J[tendons, :2].T
        out[k] = np.linalg.solve(moment, d.qfrc_inverse[:2]) - muscle_mass_g * (J[tendons] @ a[k])
    return out


def push_demand(tensions: np.ndarray) -> float:
    """Mean square of the negative part of the tensions ((g mm/s^2)^2): 0 = pull-feasible."""
    return float(np.mean(np.minimum(tensions, 0.0) ** 2))


def pull_feasible_knots(model: mujoco.MjModel, ref: GaitReference, muscle_mass_g: float) -> None:
    """Retime ``ref`` so that its feed-forward tensions push as little as possible [C].

    The 9 intervals (positive, summing to the cycle: softmax of 9 free numbers) minimise
    :func:`push_demand` of :func:`reference_tensions` (L-BFGS-B from uniform timing). The path
    is unchanged; only when the reference passes each point.
    """
    from scipy.optimize import minimize

    cycle, n = ref.cycle_s, len(ref.proximal)

    def knots(z: np.ndarray) -> np.ndarray:
        w = np.exp(z - z.max())
        return np.r_[0.0, np.cumsum(w / w.sum() * cycle)[:-1]]

    def cost(z: np.ndarray) -> float:
        ref.retime(knots(z))
        return push_demand(reference_tensions(model, ref, muscle_mass_g, _TIMING_SAMPLES))

    best = minimize(cost, np.zeros(n), method="L-BFGS-B", options={"maxiter": _TIMING_MAX_ITER})
    ref.retime(knots(best.x) if best.fun <= cost(np.zeros(n)) else knots(np.zeros(n)))


class _InputForceLaw:
    """Section 5.2 force law on lev_tr_a / lev_tr_b around a joint-space reference."""

    def __init__(self, cfg: ForceLawConfig, params: CentipedeParams, model: mujoco.MjModel) -> None:
        self.cfg = cfg
        self.params = params
        self._scratch = mujoco.MjData(model)
        self._tendons = np.array([model.tendon(t).id for t in names.INPUTS])
        self._J = np.zeros((model.ntendon, model.nv))
        self._ctrl = np.zeros(model.nu)
        self._lo = model.actuator_ctrlrange[:, 0].copy()
        self._hi = model.actuator_ctrlrange[:, 1].copy()
        self.feedforward = np.zeros(2)

    def lengths(self, model: mujoco.MjModel, phi: np.ndarray) -> np.ndarray:
        """Input tendon lengths at joint angles phi (MuJoCo's own tendon geometry)."""
        d = self._scratch
        d.qpos[:] = phi
        mujoco.mj_kinematics(model, d)
        mujoco.mj_comPos(model, d)
        mujoco.mj_tendon(model, d)
        return d.ten_length[self._tendons].copy()

    def __call__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        phi: tuple[np.ndarray, np.ndarray, np.ndarray],
        length: tuple[np.ndarray, np.ndarray, np.ndarray],
        dt: float,
    ) -> np.ndarray:
        """Tensions from references at t - dt, t, t + dt (central differences)."""
        c = self.cfg
        l_ref = length[1]
        l_dot = (length[2] - length[0]) / (2 * dt)
        l_ddot = (length[2] - 2 * length[1] + length[0]) / (dt * dt)
        f = -c.muscle_mass_g * l_ddot
        if c.model_feedforward:
            d = self._scratch
            d.qpos[:] = phi[1]
            d.qvel[:] = (phi[2] - phi[0]) / (2 * dt)
            d.qacc[:] = (phi[2] - 2 * phi[1] + phi[0]) / (dt * dt)
            mujoco.mj_inverse(model, d)
            mujoco.mju_sparse2dense(
                self._J, d.ten_J, model.ten_J_rownnz, model.ten_J_rowadr, model.ten_J_colind
            )
            moment = -self._J[self._tendons, :2].T  # generalised force per unit tension
            self.feedforward = kinematics.solve2(moment, d.qfrc_inverse[:2])
            f = f + self.feedforward
        meas = data.ten_length[self._tendons]
        rate = data.ten_velocity[self._tendons]
        f = f + c.kp_per_s2 * (meas - l_ref) + c.kd_per_s * (rate - l_dot)
        np.clip(f, self._lo, self._hi, out=self._ctrl)
        return self._ctrl


class GaitTracker:
    """The paper's recursive pipeline tracking the 9-point gait loop (Sec. 5, Fig. 14)."""

    def __init__(self, cfg: GaitConfig, params: CentipedeParams, model: mujoco.MjModel) -> None:
        self.cfg = cfg
        self.params = params
        self.links = params.links_mm
        self.points = load_gait_points(cfg.points_file)
        self.law = _InputForceLaw(cfg.force, params, model)
        self.H = statics.distal_coupling(model)
        self.ref = GaitReference(self.points, cfg.cycle_s, self.links, self.H)
        self._ik = kinematics.IKSolver(
            self.links, cfg.ik_tolerance, cfg.ik_max_iterations, cfg.ik_damping_mm, self._posture
        )
        pull_only = bool((model.actuator_ctrlrange[:, 0] >= 0.0).all())
        if cfg.timing == "pull_feasible" or (cfg.timing == "auto" and pull_only):
            pull_feasible_knots(model, self.ref, cfg.force.muscle_mass_g)
        lev_a, lev_b = muscles.muscle("lev.tr.a"), muscles.muscle("lev.tr.b")
        theta_rest = math.acos(float(lev_a.unit @ lev_b.unit))
        self._fork_rest = kinematics.fork_rest(lev_a.length_mm, lev_b.length_mm, theta_rest, 0.0)
        reach = params.limb_length_mm
        self._l_xi = reach - lev_b.length_mm  # fork tip at the rest reach (see README)
        self._theta_rest = theta_rest
        # m_xi = m1 + m2 + m3 + m4 (segments) [C]; the fork's inertia r^2 m_xi, once.
        m_xi = params.m1_g + params.m2_g + params.m3_g + params.m4_g
        self._inertia_xi = MUSCLE_RADIUS_MM**2 * m_xi

    def _posture(self, phi: np.ndarray) -> np.ndarray:
        return self.ref.posture(phi)

    def reset(self, model: mujoco.MjModel, data: mujoco.MjData, rng: np.random.Generator) -> None:
        self._model = model
        self._cache: dict[int, _Sample] = {}
        self._warm = self._posture(np.array(data.qpos[:5]))
        self._now = self._sample(0.0)
        self._f_t = 0.0

    def _fork_of(self, p: np.ndarray) -> tuple[np.ndarray, float]:
        # The fork plane is the leg plane: horizontal reach and elevation of the predicted tip,
        # turned so that the rest pose sits at the fork's rest angle (README, "Fork").
        reach = math.hypot(p[0], p[2])
        r, ang = math.hypot(reach, p[1]), math.atan2(p[1], reach) + self._theta_rest
        l1, l2, l_xi = kinematics.fork_lengths(
            r * math.cos(ang), r * math.sin(ang), self._fork_rest.d_s, self._l_xi
        )
        return np.array([l1, l2, l_xi]), ang

    def _sample(self, t: float) -> _Sample:
        """Reference, IK, prediction, input lengths and fork at time t (cached by time).

        With fd_step_s equal to ctrl_dt, Phi(t + h) of one tick is Phi(t) of the next, so each
        tick solves one new IK (warm-started from the latest solution).
        """
        key = round(t * 1e9)
        hit = self._cache.get(key)
        if hit is not None:
            return hit
        p_ref = self._ik.forward(self.ref.pose(t))  # self.ref(t)
        # kinematics.solve_ik(p_ref, warm, links, tolerance, max_iterations, damping, posture)
        # and FK of its solution, the same bits (kinematics.IKSolver).
        sol, tip = self._ik.solve(p_ref, self._warm)
        self._warm = sol.phi
        fork, ang = self._fork_of(tip)
        out = _Sample(p_ref, sol, tip, self.law.lengths(self._model, sol.phi), fork, ang)
        if len(self._cache) > 8:
            self._cache.pop(next(iter(self._cache)))
        self._cache[key] = out
        return out

    def __call__(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        t, h = float(data.time), self.cfg.fd_step_s
        before, now, after = (self._sample(t + k * h) for k in (-1, 0, 1))
        self._now = now
        th_dd = (after.theta - 2 * now.theta + before.theta) / (h * h)
        self._f_t = self._inertia_xi * th_dd / (now.fork[1] + now.fork[2])
        phi = (before.ik.phi, now.ik.phi, after.ik.phi)
        lengths = (before.lengths, now.lengths, after.lengths)
        return self.law(model, data, phi, lengths, h)

    def telemetry(self) -> dict[str, np.ndarray | float]:
        now = self._now
        return {
            "tip_ref_mm": now.p_ref,
            "tip_predicted_mm": now.tip,
            "phi_ref_rad": now.ik.phi,
            "fork_lengths_mm": now.fork,
            "tangential_force": self._f_t,
            "ik_iterations": float(now.ik.iterations),
            "ik_relative_error": now.ik.relative_error,
            "tension_feedforward": self.law.feedforward.copy(),
        }


@dataclasses.dataclass(frozen=True)
class _Sample:
    p_ref: np.ndarray
    ik: kinematics.IKResult
    tip: np.ndarray
    lengths: np.ndarray
    fork: np.ndarray
    theta: float


class InputLengthTracker:
    """Prescribed input-muscle shortenings ([centipede] Figs. 9-10) through the same force law.

    l_ref,a(t) = l_rest,a - A_a (1 - cos 2 pi f t)/2 and the same for b, started later by
    phase_b / (2 pi f). The joint reference is the passive-equilibrium pose with those input
    lengths (Newton on (phi0, phi1), distal joints on H (phi0, phi1)), solved once per
    reference time and warm-started from the latest solution (:meth:`_reference`).
    """

    def __init__(
        self, cfg: InputLengthsConfig, params: CentipedeParams, model: mujoco.MjModel
    ) -> None:
        self.cfg = cfg
        self.law = _InputForceLaw(cfg.force, params, model)
        self.H = statics.distal_coupling(model)
        self._rest = self.law.lengths(model, np.zeros(model.nq))
        self._model = model
        # Newton's central-difference probes: 1e-7 rad along phi_j with the distal joints on H.
        self._probes = []
        for j in range(2):
            e = np.zeros(5)
            e[j] = 1e-7
            e[2:] = self.H[:, j] * 1e-7
            self._probes.append(e)

    def lengths_ref(self, t: float) -> np.ndarray:
        c = self.cfg
        w = 2 * math.pi * c.frequency_hz
        amp = np.array([c.shortening_a_mm, c.shortening_b_mm])
        # lev.tr.b starts phase_b / w later; before its start a muscle stays at rest length.
        local = np.maximum(0.0, t - np.array([0.0, c.phase_b_rad]) / w)
        return self._rest - amp * (1 - np.cos(w * local)) / 2

    def _pose(self, target: np.ndarray, start: np.ndarray) -> np.ndarray:
        phi = start.copy()
        for _ in range(20):
            res = self.law.lengths(self._model, phi) - target
            if np.abs(res).max() < _LENGTH_NEWTON_TOL_MM:
                break
            jac = np.empty((2, 2))
            for j, e in enumerate(self._probes):
                jac[:, j] = (
                    self.law.lengths(self._model, phi + e) - self.law.lengths(self._model, phi - e)
                ) / 2e-7
            dp = np.linalg.solve(jac, -res)
            phi[:2] += dp
            phi[2:] = self.H @ phi[:2]
        return phi

    def reset(self, model: mujoco.MjModel, data: mujoco.MjData, rng: np.random.Generator) -> None:
        h = self.cfg.fd_step_s
        self._cache: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self._warm = np.zeros(5)
        self._phi = [self._reference(k * h)[1] for k in (-1, 0, 1)]
        self._t = 0.0

    def _reference(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(input lengths, pose) of the reference at time t, cached by time: with fd_step_s
        equal to ctrl_dt, the stencil t - h, t, t + h of one tick is t, t + h, t + 2 h of the
        next, so each tick solves one new pose (warm-started from the latest one)."""
        key = round(t * 1e9)
        hit = self._cache.get(key)
        if hit is None:
            target = self.lengths_ref(t)
            self._warm = self._pose(target, self._warm)
            hit = (target, self._warm)
            if len(self._cache) > 8:
                self._cache.pop(next(iter(self._cache)))
            self._cache[key] = hit
        return hit

    def __call__(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        t, h = float(data.time), self.cfg.fd_step_s
        self._t = t
        refs = [self._reference(t + k * h) for k in (-1, 0, 1)]
        self._phi = [phi for _, phi in refs]
        return self.law(model, data, tuple(self._phi), tuple(g for g, _ in refs), h)

    def telemetry(self) -> dict[str, np.ndarray]:
        return {"input_length_ref_mm": self.lengths_ref(self._t), "phi_ref_rad": self._phi[1]}


class InputStep:
    """Open-loop tension step on the inputs at ``step_time_s`` ([centipede] Fig. 11)."""

    def __init__(
        self, cfg: InputStepConfig, params: CentipedeParams, model: mujoco.MjModel
    ) -> None:
        self.cfg = cfg
        self._on = np.array([cfg.tension_a, cfg.tension_b])

    def reset(self, model: mujoco.MjModel, data: mujoco.MjData, rng: np.random.Generator) -> None:
        self._off = np.zeros(model.nu)

    def __call__(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        if model.nu == 0:
            return self._off
        return self._on if data.time >= self.cfg.step_time_s - 1e-12 else self._off


def _need_limb(variant: str, what: str) -> None:
    if variant != "limb":
        from biosim.errors import ConfigError

        raise ConfigError("controller.name", what, "a controller for the 'limb' variant")


def make_gait(
    cfg: GaitConfig, params: CentipedeParams, variant: str, model: mujoco.MjModel
) -> GaitTracker:
    _need_limb(variant, "gait_tracking")
    return GaitTracker(cfg, params, model)


def make_inputs(
    cfg: InputLengthsConfig, params: CentipedeParams, variant: str, model: mujoco.MjModel
) -> InputLengthTracker:
    _need_limb(variant, "input_lengths")
    return InputLengthTracker(cfg, params, model)


def make_step(
    cfg: InputStepConfig, params: CentipedeParams, variant: str, model: mujoco.MjModel
) -> InputStep:
    return InputStep(cfg, params, model)
