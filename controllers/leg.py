"""Leg-level control: a foot reference and a foot impedance, realised by two HDU controllers.

The leg has one HDU per joint, each with its own cylinder-space controller
of the table of modes (`controllers.modes`, selected by ``controller.mode``).
This module sits above them and does two things.

**References.** A foot-position reference ``p_r = (x, z)`` relative to the hip
axis becomes two piston-position references through the inverse kinematics
of the leg and of its cylinders (`legsim.kinematics.leg.piston_positions_for_foot`):
``x_r,i = L_i(q_i(p_r)) - L_min,i``.

**Impedance mapping.** With the moment arms ``r_i = dL_i/dq_i`` the foot moves
with the cylinder lengths through ``J_c = J diag(1/r)`` (``J`` the foot
Jacobian, shape (2, 2), rows x, z). A foot stiffness ``K_f = diag(k_x, k_z)``
and damping ``D_f = diag(c_x, c_z)`` are, in cylinder space,

    K_c = J_c^T K_f J_c,      D_c = J_c^T D_f J_c          (2 x 2, symmetric)

and a cylinder force ``F`` (load-cell reading, positive pressing) belongs to
the foot force ``f = -J_c^{-T} F``. The HDU controllers realise each
``x_D,i = x_r,i - F_i / K_D,i`` (plus damping) on their own signals only, so
a full 2 x 2 ``K_c`` is realised as follows:

* ``impedance_space = "foot"``: the compliance ``C = K_c^{-1}`` is split
  into its diagonal, given to each HDU as ``K_D,i = 1 / C_ii``, and its
  off-diagonal part, applied here by shifting each HDU's reference by the
  other HDU's force: ``x_r,i <- x_r,i - C_ij F_j``. Then
  ``x_D = x_r - C F`` exactly, so the static foot stiffness is ``K_f``.
* ``impedance_space = "cylinder"``: each HDU gets ``K_D,i = (K_c)_ii`` and
  no coupling: the textbook diagonal of ``J_c^T K_f J_c``. Each cylinder has
  the stiffness the foot stiffness asks of it when the other cylinder is held;
  the foot ends up stiffer than ``K_f``.

Damping is diagonal in both: ``C_D,i = (D_c)_ii`` (the paper's damping law
acts on one HDU's own velocity). The mapping is evaluated once, at the
reference posture (gains are frozen, as the controllers' are).

**Preload.** Under the supported weight a compliant leg sinks by ``C F_hold``
(``F_hold`` the cylinder forces that hold the reference posture with the foot
carrying the weight). With ``preload`` the references are lengthened by that
much, so the loaded leg stands at the reference posture, as a gravity
feed-forward would. Only modes that realise a spring (`controllers.base.Mode.spring`) are
compliant; position control has ``C = 0``.

**The force school** (``Mode.reference = "force"``: ``force``, ``force-impedance``):
each HDU runs its calibrated force loop on its rod load cell (or its chamber
pressures) and this controller gives it the desired force of the leg's
impedance (`controllers.leg_force`): in foot space through ``J(q)^T`` and the
moment arms at the measured posture, or per cylinder with the mapped
diagonal gains. The supported weight is compensated by a feedforward of the
holding forces ``F_d += F_hold`` instead of a preload (the same static
posture: ``K_c C F_hold = F_hold``); ``force`` alone tracks that feedforward.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from controllers.base import Controller, ForceReference, HduMeasurement, Mode
from controllers.leg_force import foot_space_forces
from controllers.leg_impedance import CylinderImpedance, FootImpedance, map_foot_impedance
from legsim.hydraulics.params import HduParams
from legsim.kinematics import leg as lk
from legsim.kinematics.leg import LegGeometry

HDUS = ("hip", "knee")


def preloads(mode: Mode) -> bool:
    """The mode's leg compensates the supported weight by a reference preload.

    The paper's modes that realise a spring do; the force school's compensate it
    by a force feedforward instead (`LegController`).
    """
    return mode.spring and mode.reference == "position"


def leg_preload(impedance: CylinderImpedance, spring: bool,
                holding_forces: tuple[float, float] | None) -> tuple[float, float]:
    """Reference offsets ``C F_hold`` for the supported weight (hip, knee) [m].

    Zero for a mode that realises no spring, or without holding forces (no preload).
    """
    c = impedance.compliance if spring else np.zeros((2, 2))
    f = np.zeros(2) if holding_forces is None else np.asarray(holding_forces, float)
    p = c @ f
    return float(p[0]), float(p[1])


def piston_references(geom: LegGeometry, foot: tuple[float, float],
                      preload: tuple[float, float]) -> tuple[float, float]:
    """Piston references for a foot position relative to the hip axis, preload added [m]."""
    h, k = lk.piston_positions_for_foot(geom, foot[0], foot[1])
    return h + preload[0], k + preload[1]


class LegController(Controller):
    """Two HDU controllers driven from one foot reference and one foot impedance.

    Implements `Controller` with one entry per HDU (hip, knee): the reference
    is the pair of piston references without coupling (`references`) [m], the
    measurement a pair of `HduMeasurement`, the command a pair of valve
    commands [V].

    Attributes:
        geom: Leg geometry.
        mode: The table entry of both HDUs' mode.
        hdus: The cylinder-space controllers (hip, knee).
        impedance: The mapped impedance (gains used by ``hdus``).
        compliant: The mode realises a spring (its preload and coupling apply).
        preload: Reference offsets for the supported weight, per HDU [m].
        x_r: Piston references of the last sample, coupling included [m].
    """

    def __init__(
        self,
        geom: LegGeometry,
        mode: Mode,
        settings: object,
        models: Sequence[HduParams],
        dt: float,
        foot_ref: tuple[float, float],
        imp: FootImpedance,
        space: str,
        holding_forces: tuple[float, float] | None,
        air_force: float = 10.0,
    ):
        """Build both HDU controllers.

        Args:
            geom: Leg geometry.
            mode: The mode of both HDUs (`controllers.modes.MODES` entry).
            settings: The mode's settings record; ``stiffness`` and ``damping`` are
                replaced per HDU by the mapped values.
            models: Each controller's model of its HDU (hip, knee).
            dt: Control period [s].
            foot_ref: Reference foot position relative to the hip axis [m]; the mapping
                is evaluated at this posture.
            imp: Desired foot impedance.
            space: ``"foot"`` or ``"cylinder"`` (``leg.impedance_space``).
            holding_forces: Cylinder forces [N] that hold the reference posture under
                the supported weight; None for no preload.
            air_force: Measured vertical foot force [N] below which the foot is in the
                air (the force school's compensation low-pass acts only there).

        Raises:
            ValueError: a foot reference out of reach.
        """
        self.geom = geom
        self.mode = mode
        self.air_force = air_force
        q = lk.foot_ik(geom, *foot_ref)
        self.q_ref = q
        self.impedance = map_foot_impedance(geom, q[0], q[1], imp, space)
        self.compliant = mode.spring
        self.force_school = mode.reference == "force"
        self.imp, self.foot_ref, self.space = imp, foot_ref, space
        ff = holding_forces if (self.force_school and holding_forces is not None) else (0, 0)
        self.feedforward = (float(ff[0]), float(ff[1]))
        self.F_d = (math.nan, math.nan)  # the force school's per-HDU F_d [N]
        self._foot_key: tuple[float, float] | None = None
        self._foot = foot_ref
        self.hdus: tuple[Controller, ...] = tuple(
            mode.build(settings.replace(stiffness=self.impedance.stiffness[i],
                                        damping=self.impedance.damping[i]), models[i], dt)
            for i in range(2)
        )
        self.cross = self.impedance.cross if preloads(mode) else np.zeros((2, 2))
        self.preload = leg_preload(self.impedance, preloads(mode), holding_forces)
        self.x_r = self.references(*foot_ref)

    def references(self, foot_x: float, foot_z: float) -> tuple[float, float]:
        """Piston references for a foot position, preload included (no coupling) [m]."""
        return piston_references(self.geom, (foot_x, foot_z), self.preload)

    def rest_pistons(self, forces: Sequence[float]) -> tuple[float, float]:
        """Piston positions at which the leg's law balances cylinder loads ``forces`` [N] [m].

        ``x_r + C (F_ff - F)`` at the reference posture (linearised; the paper's
        modes have ``F_ff = 0`` and the preload in ``x_r``); ``x_r`` for a mode
        without a spring.
        """
        comp = self.impedance.compliance if self.compliant else np.zeros((2, 2))
        x = np.asarray(self.x_r) + comp @ (np.asarray(self.feedforward) - np.asarray(forces))
        return float(x[0]), float(x[1])

    def _force_references(self, reference: Sequence[float]) -> tuple[ForceReference, ...]:
        ff = self.feedforward
        return tuple(ForceReference(reference[i], 0.0, ff[i]) for i in range(2))

    def reset(self, reference: Sequence[float], measurement: Sequence[HduMeasurement],
              foot_force_z: float = 0.0) -> None:
        """Initialise both HDU controllers from the first measurement.

        ``foot_force_z``, the measured vertical foot force [N], is not used here
        (`controllers.leg_switch.SwitchingLegController` switches on it).
        """
        if self.force_school:
            for c, r, m in zip(self.hdus, self._force_references(reference), measurement,
                               strict=True):
                c.reset(r, m)
                c.preset_holding(m)  # type: ignore[attr-defined]
            self.F_d = (self.hdus[0].F_d, self.hdus[1].F_d)
            return
        F = np.array([m.F for m in measurement])
        for i, c in enumerate(self.hdus):
            c.reset(reference[i] - self.cross[i] @ F, measurement[i])

    def update(self, reference: Sequence[float], measurement: Sequence[HduMeasurement],
               foot_force_z: float = 0.0) -> tuple[float, float]:
        """One control sample for both HDUs.

        Args:
            reference: Piston references without coupling (from `references`) [m].
            measurement: What each HDU's sensors read (hip, knee).
            foot_force_z: Measured vertical foot force [N]: below ``air_force`` the
                force school's compensation low-pass acts (the links are a free load).

        Returns:
            Valve commands ``U_s`` (hip, knee) [V].
        """
        if self.force_school:
            air = foot_force_z < self.air_force
            for c in self.hdus:
                c.free_load = air  # type: ignore[attr-defined]
            return self._update_force(reference, measurement)
        cr = self.cross
        mh, mk = measurement
        r0 = reference[0] - cr[0, 1] * mk.F
        r1 = reference[1] - cr[1, 0] * mh.F
        self.x_r = (r0, r1)
        h, k = self.hdus
        return h.update(r0, mh), k.update(r1, mk)

    def _foot_of(self, reference: Sequence[float]) -> tuple[float, float]:
        """The foot reference [m] the piston references (no preload in force modes) put."""
        key = (reference[0], reference[1])
        if key != self._foot_key:
            q = tuple(lk.joint_angle(self.geom, n, x + self.geom.retracted_length(n))
                      for n, x in zip(HDUS, key, strict=True))
            self._foot_key, self._foot = key, lk.foot_position(self.geom, *q)
        return self._foot

    def _update_force(self, reference: Sequence[float],
                      measurement: Sequence[HduMeasurement]) -> tuple[float, float]:
        """The force school: each HDU's force loop on the leg impedance's force (module doc)."""
        mh, mk = measurement
        self.x_r = (reference[0], reference[1])
        h, k = self.hdus
        if self.space == "foot" and self.compliant:
            f = foot_space_forces(self.geom, self.imp, self._foot_of(reference),
                                  (mh.x_p, mk.x_p), (mh.v_p, mk.v_p))
            ff = self.feedforward
            h.x_D, k.x_D = reference[0], reference[1]
            u = (h.track(float(f[0]) + ff[0], mh), k.track(float(f[1]) + ff[1], mk))
        else:
            rh, rk = self._force_references(reference)
            u = (h.update(rh, mh), k.update(rk, mk))
        self.F_d = (h.F_d, k.F_d)
        return u
