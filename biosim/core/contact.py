"""Contact and ground reaction: named contact groups, world wrenches, COP, ZMP, stance events.

A system declares which of its geoms make up each contact group (``foot_l``, ``foot_r``,
``trunk`` ...) and which geoms are the ground, in a :class:`ContactGroups`. From that,
:class:`ContactReader` reads, for one ``MjData``:

* ``in_contact(data)``: which groups touch the ground (one vectorised array read; cheap enough
  for a controller that runs every physics step);
* ``wrenches(data)``: per group, the net ground-reaction wrench *on the group*, in the world
  frame: force (N) and moment about the world origin (N m). Each contact's force comes from
  ``mj_contactForce`` (contact frame: normal first, then the two tangents; for condim 4/6 also
  torsional/rolling torques) rotated into the world by the contact frame, with the sign set
  by whether the group's geom is ``geom1`` or ``geom2`` of the contact (MuJoCo's contact
  normal points from geom1 to geom2, and the force in the contact frame acts on geom2);
* ``cops(data)``: per group, the centre of pressure: the normal-force-weighted mean of the
  contact points. For point contacts on a plane this is exactly the point of the plane about
  which the ground wrench has no tangential moment (derivation in :func:`cop_from_wrench`);
* ``zmp(data)``: the whole-body zero-moment point, the same construction over every ground
  contact of every group (on flat ground the ZMP and the net COP coincide).

:func:`signals` turns a reader into the derived signals a run records (``grf_<group>_n``,
``grf_moment_<group>_n_m``, ``grf_normal_<group>_n``, ``cop_<group>_m``, ``zmp_m``), and
:func:`stance_signals` adds ``stance_<group>`` from the recorded normal force with
hysteresis, so every run of a system that declares groups has GRF, COP, ZMP and
stance/swing per group in its run directory.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import mujoco
import numpy as np

from biosim.errors import BuildError

#: Normal force (N) above which a group enters stance, and below which it leaves it. Two
#: thresholds (hysteresis) keep a chattering contact at touchdown from toggling the phase.
STANCE_ON_N = 5.0
STANCE_OFF_N = 1.0


@dataclasses.dataclass(frozen=True)
class ContactGroups:
    """A declared map from geoms to named contact groups.

    Attributes:
        groups: group name -> geom names of that group (a geom belongs to one group at most).
        ground: names of the geoms that are the ground (the floor plane, steps, a treadmill).
        cop_groups: groups that get a centre of pressure (feet); default: every group.
        stance_on_n, stance_off_n: hysteresis thresholds of :func:`stance_signals` (N).
    """

    groups: Mapping[str, Sequence[str]]
    ground: Sequence[str] = ("floor",)
    cop_groups: Sequence[str] | None = None
    stance_on_n: float = STANCE_ON_N
    stance_off_n: float = STANCE_OFF_N

    def __post_init__(self) -> None:
        if not self.groups:
            raise ValueError("ContactGroups needs at least one group")
        if not 0 <= self.stance_off_n < self.stance_on_n:
            raise ValueError(
                f"stance thresholds need 0 <= off < on, got off={self.stance_off_n}, "
                f"on={self.stance_on_n}"
            )
        unknown = set(self.cop_groups or ()) - set(self.groups)
        if unknown:
            raise ValueError(f"cop_groups {sorted(unknown)} are not groups")

    @property
    def names(self) -> tuple[str, ...]:
        """Group names in declaration order (the row order of every per-group array)."""
        return tuple(self.groups)


class ContactReader:
    """Per-group contact quantities of one compiled model (see the module docstring).

    Args:
        model: the compiled model.
        groups: the declared groups; every geom name must exist in ``model``.

    Raises:
        BuildError: a declared geom is not in the model, or is in two groups.
    """

    def __init__(self, model: mujoco.MjModel, groups: ContactGroups) -> None:
        self._model = model
        self.groups = groups
        self.names = groups.names
        self.geom_group = np.full(model.ngeom, -1, dtype=int)
        for g, name in enumerate(self.names):
            for geom in groups.groups[name]:
                gid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, geom)
                if gid < 0:
                    raise BuildError(f"contact group {name!r}: no geom named {geom!r}")
                if self.geom_group[gid] >= 0:
                    raise BuildError(f"geom {geom!r} is in two contact groups")
                self.geom_group[gid] = g
        self.is_ground = np.zeros(model.ngeom, dtype=bool)
        for geom in groups.ground:
            gid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, geom)
            if gid < 0:
                raise BuildError(f"contact groups: no ground geom named {geom!r}")
            self.is_ground[gid] = True
        cop = groups.cop_groups if groups.cop_groups is not None else self.names
        self.cop_index = [self.names.index(n) for n in cop]

    def _ground_contacts(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(contact index, group, sign) of every contact between a group geom and the ground.

        ``sign`` is +1 when the group's geom is geom2 (the contact-frame force acts on it)
        and -1 when it is geom1.
        """
        pairs = data.contact.geom[: data.ncon]
        g1_ground = self.is_ground[pairs[:, 0]]
        g2_ground = self.is_ground[pairs[:, 1]]
        other = np.where(g1_ground, pairs[:, 1], pairs[:, 0])
        group = self.geom_group[other]
        keep = (g1_ground | g2_ground) & (group >= 0)
        idx = np.flatnonzero(keep)
        sign = np.where(g1_ground[idx], 1.0, -1.0)
        return idx, group[idx], sign

    def in_contact(self, data: mujoco.MjData) -> np.ndarray:
        """Bool ``(n_groups,)``: the group has at least one contact with the ground."""
        out = np.zeros(len(self.names), dtype=bool)
        if data.ncon == 0:
            return out
        _, group, _ = self._ground_contacts(data)
        out[group] = True
        return out

    def contact_forces(self, data: mujoco.MjData) -> tuple[np.ndarray, ...]:
        """Every group-ground contact, as arrays over those contacts.

        Returns:
            ``(group (k,), point (k, 3) m, force (k, 3) N, torque (k, 3) N m, normal (k, 3))``:
            the force and pure torque on the group's geom in the world frame at the contact
            point, and the contact normal pointing from the ground into the group.
        """
        if data.ncon == 0:
            empty = np.zeros((0, 3))
            return np.zeros(0, dtype=int), empty, empty, empty, empty
        idx, group, sign = self._ground_contacts(data)
        f6 = np.zeros((len(idx), 6))
        for j, c in enumerate(idx):
            mujoco.mj_contactForce(self._model, data, int(c), f6[j])
        # Contact frames: rows normal, tangent 1, tangent 2 (world); frame^T f is the world force.
        frames = data.contact.frame[: data.ncon][idx].reshape(-1, 3, 3)
        s = sign[:, None]
        force = s * np.einsum("kji,kj->ki", frames, f6[:, :3])
        torque = s * np.einsum("kji,kj->ki", frames, f6[:, 3:])
        normal = s * frames[:, 0]
        point = data.contact.pos[: data.ncon][idx].copy()
        return group.astype(int), point, force, torque, normal

    def read(self, data: mujoco.MjData) -> dict[str, np.ndarray]:
        """Everything at once from one pass over the contacts (what :func:`signals` records).

        Returns:
            ``{"wrench": (n_groups, 6), "normal": (n_groups,), "cop": (n_cop_groups, 3),
            "zmp": (3,)}`` as :meth:`wrenches`, :meth:`normal_forces`, :meth:`cops`,
            :meth:`zmp`.
        """
        forces = self.contact_forces(data)
        return {
            "wrench": self._wrenches(*forces),
            "normal": self._normal_forces(*forces),
            "cop": self._cops(*forces),
            "zmp": self._zmp(*forces),
        }

    def wrenches(self, data: mujoco.MjData) -> np.ndarray:
        """``(n_groups, 6)``: net ground force (N) and moment about the world origin (N m)."""
        return self._wrenches(*self.contact_forces(data))

    def _wrenches(self, group, point, force, torque, normal) -> np.ndarray:
        out = np.zeros((len(self.names), 6))
        np.add.at(out[:, :3], group, force)
        np.add.at(out[:, 3:], group, np.cross(point, force) + torque)
        return out

    def normal_forces(self, data: mujoco.MjData) -> np.ndarray:
        """``(n_groups,)`` total normal force (N): each contact's force along its own normal.

        This is the sum of ``mj_contactForce``'s first component over the group's contacts,
        independent of how the ground is tilted.
        """
        return self._normal_forces(*self.contact_forces(data))

    def _normal_forces(self, group, point, force, torque, normal) -> np.ndarray:
        out = np.zeros(len(self.names))
        np.add.at(out, group, np.einsum("ij,ij->i", force, normal))
        return out

    def cops(self, data: mujoco.MjData) -> np.ndarray:
        """``(n_cop_groups, 3)`` centre of pressure (m) per COP group; NaN off the ground."""
        return self._cops(*self.contact_forces(data))

    def _cops(self, group, point, force, torque, normal) -> np.ndarray:
        out = np.full((len(self.cop_index), 3), np.nan)
        fn = np.einsum("ij,ij->i", force, normal)
        for r, g in enumerate(self.cop_index):
            sel = group == g
            out[r] = _weighted_point(point[sel], fn[sel])
        return out

    def zmp(self, data: mujoco.MjData) -> np.ndarray:
        """``(3,)`` whole-body ZMP (m): the COP of every ground contact; NaN when airborne."""
        return self._zmp(*self.contact_forces(data))

    def _zmp(self, group, point, force, torque, normal) -> np.ndarray:
        return _weighted_point(point, np.einsum("ij,ij->i", force, normal))


def _weighted_point(points: np.ndarray, weights: np.ndarray) -> np.ndarray:
    total = float(weights.sum()) if len(weights) else 0.0
    if total <= 0.0:
        return np.full(3, np.nan)
    return (weights @ points) / total


def cop_from_wrench(
    wrench: np.ndarray, plane_point: np.ndarray, plane_normal: np.ndarray
) -> np.ndarray:
    """Point of a plane about which a wrench has no moment component in the plane.

    With force F and moment M about the origin, the moment about a point c is
    M_c = M - c x F. Writing c = p0 + u with u in the plane, the in-plane part of M_c vanishes
    when n x (M - p0 x F - u x F) = 0; for F.n != 0 the solution is
    u = (n x (M - p0 x F)) / (F.n) projected into the plane. This is the classical
    force-plate COP formula (x = -M_y / F_z, y = M_x / F_z on a plate at z = 0), used here to
    check the contact-point average of :class:`ContactReader` independently.

    Args:
        wrench: ``(6,)`` force (N) and moment about the world origin (N m).
        plane_point: a point of the ground plane (m).
        plane_normal: the plane's normal (any length).

    Returns:
        ``(3,)`` the COP (m); NaN when the force has no normal component.
    """
    n = np.asarray(plane_normal, dtype=float)
    n = n / np.linalg.norm(n)
    p0 = np.asarray(plane_point, dtype=float)
    F, M = np.asarray(wrench[:3], dtype=float), np.asarray(wrench[3:], dtype=float)
    fn = float(F @ n)
    if abs(fn) < 1e-12:
        return np.full(3, np.nan)
    m0 = M - np.cross(p0, F)  # moment about p0
    u = np.cross(n, m0) / fn
    u -= (u @ n) * n
    return p0 + u


def signals(
    model: mujoco.MjModel, groups: ContactGroups
) -> dict[str, Callable[[mujoco.MjModel, mujoco.MjData], Any]]:
    """Derived signals of a system's contact groups, for :func:`biosim.core.record.derive`.

    Returns:
        ``grf_<group>_n`` (3,), ``grf_moment_<group>_n_m`` (3,) and ``grf_normal_<group>_n``
        (scalar, along each contact's normal) per group, ``cop_<group>_m``
        (3,) per COP group (NaN off the ground) and ``zmp_m`` (3,).
    """
    reader = ContactReader(model, groups)
    cache: dict[str, Any] = {"key": None}

    def _state(d: mujoco.MjData) -> dict[str, Any]:
        # derive() calls every signal on the same replayed state: read the contacts once.
        key = (float(d.time), d.ncon, d.qpos.tobytes())
        if cache["key"] != key:
            cache.update(key=key, **reader.read(d))
        return cache

    out: dict[str, Callable[[mujoco.MjModel, mujoco.MjData], Any]] = {}
    for g, name in enumerate(reader.names):
        out[f"grf_{name}_n"] = lambda m, d, g=g: _state(d)["wrench"][g, :3].copy()
        out[f"grf_moment_{name}_n_m"] = lambda m, d, g=g: _state(d)["wrench"][g, 3:].copy()
        out[f"grf_normal_{name}_n"] = lambda m, d, g=g: float(_state(d)["normal"][g])
    for r, g in enumerate(reader.cop_index):
        out[f"cop_{reader.names[g]}_m"] = lambda m, d, r=r: _state(d)["cop"][r].copy()
    out["zmp_m"] = lambda m, d: _state(d)["zmp"].copy()
    return out


def stance_from_force(normal_force_n: np.ndarray, on_n: float, off_n: float) -> np.ndarray:
    """Stance (True) / swing (False) per sample from a normal-force series, with hysteresis.

    A swing sample turns to stance when the force exceeds ``on_n``; a stance sample turns to
    swing when it falls below ``off_n``. The first sample is stance when its force exceeds
    ``on_n``.

    Args:
        normal_force_n: ``(n,)`` normal ground force (N).
        on_n, off_n: thresholds, ``0 <= off_n < on_n``.

    Returns:
        ``(n,)`` bool.
    """
    f = np.asarray(normal_force_n, dtype=float)
    out = np.zeros(len(f), dtype=bool)
    state = False
    for i, v in enumerate(f):
        state = v > off_n if state else v > on_n
        out[i] = state
    return out


def stance_events(time: np.ndarray, stance: np.ndarray) -> list[dict[str, float]]:
    """Touchdown and lift-off times of a stance series.

    Returns:
        One ``{"touchdown_s", "lift_off_s", "duration_s"}`` per stance; a stance cut by the
        start or end of the run has NaN at the missing side.
    """
    s = np.asarray(stance, dtype=bool)
    t = np.asarray(time, dtype=float)
    out = []
    edges = np.flatnonzero(np.diff(s.astype(int))) + 1
    starts = [0] if len(s) and s[0] else []
    starts += [int(i) for i in edges if s[i]]
    for i0 in starts:
        later = [int(i) for i in edges if i > i0 and not s[i]]
        td = float(t[i0]) if i0 > 0 else np.nan
        lo = float(t[later[0]]) if later else np.nan
        out.append({"touchdown_s": td, "lift_off_s": lo, "duration_s": lo - td})
    return out


def stance_signals(
    arrays: Mapping[str, np.ndarray], groups: ContactGroups
) -> dict[str, np.ndarray]:
    """``signals/stance_<group>`` (1 stance, 0 swing) from recorded ``grf_normal_<group>_n``.

    Args:
        arrays: run arrays holding the :func:`signals` outputs.
        groups: the declared groups (thresholds).
    """
    out = {}
    for name in groups.names:
        fn = arrays[f"signals/grf_normal_{name}_n"]
        out[f"signals/stance_{name}"] = stance_from_force(
            fn, groups.stance_on_n, groups.stance_off_n
        ).astype(float)
    return out
