"""The quadruped's twelve HDU controllers, driven by foot references and foot forces.

Per leg (canonical frame, `legsim.kinematics.quadruped`) the scheme of the
single leg (`controllers.leg`) in three dimensions:

* **References**: a foot point ``p_r`` becomes the three piston references
  ``x_r,j = L_j(q_j(p_r)) - L_min,j`` through the leg's inverse kinematics.
* **Impedance**: with ``J_c = J diag(1/r)`` (3 x 3) at the mapping posture, a
  foot stiffness ``K_f = diag(k_x, k_y, k_z)`` and damping ``D_f`` give each
  HDU the diagonal of ``J_c^T K_f J_c`` and ``J_c^T D_f J_c`` ("cylinder"
  space of the leg: no cross-coupling; the foot is a little stiffer than
  ``K_f``).
* **Feedforward force**: a desired ground force ``f`` on the foot (the
  whole-body layer's) is the cylinder load ``F_ff = -J_c^T f`` (positive
  pressing, as the load cell reads). A mode that realises a spring
  (``x_D = x_r - F / K_D``) gets it as a reference shift ``x_r + F_ff / K_D``,
  so that at rest it carries ``F_ff`` at the reference posture: the leg's
  preload, now per sample. The force school's modes get it as the force of a
  `ForceReference`. Position control (no spring) ignores it.

Every HDU runs the mode of ``controller.mode`` (any entry of `MODES`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from controllers.base import Controller, ForceReference, HduMeasurement, Mode
from controllers.quadruped.compiled_impedance import CompiledImpedance, supported
from legsim.hydraulics.params import HduParams
from legsim.kinematics import compiled as kc
from legsim.kinematics import quadruped as qk
from legsim.kinematics.quadruped import QuadLeg


def map_leg_impedance(leg: QuadLeg, q: tuple[float, float, float], stiffness: np.ndarray,
                      damping: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per-HDU ``K_D`` [N/m] and ``C_D`` [N s/m] (HAA, hip, knee) of a foot impedance at ``q``.

    Args:
        leg: The leg.
        q: Mapping posture [rad].
        stiffness: Foot stiffness (x, y, z) in the canonical frame [N/m].
        damping: Foot damping (x, y, z) [N s/m].
    """
    jc = qk.cylinder_jacobian(leg, q)
    k = np.einsum("ij,i,ij->j", jc, np.asarray(stiffness, float), jc)
    c = np.einsum("ij,i,ij->j", jc, np.asarray(damping, float), jc)
    return k, c


class QuadJoints:
    """Twelve HDU controllers in leg order (FL, FR, HL, HR), each (HAA, hip, knee).

    Args:
        legs: The four legs.
        mode: The mode of every HDU.
        settings: The mode's settings; ``stiffness`` and ``damping`` replaced per HDU.
        models: The controllers' models of the HDUs, in HDU order (12).
        dt: Control period [s].
        q_map: The posture the impedance is mapped at [rad] (HAA, hip, knee).
        stiffness: Foot stiffness (x, y, z) [N/m].
        damping: Foot damping (x, y, z) [N s/m].

    Attributes:
        hdus: The twelve controllers.
        stiffness: ``K_D`` per HDU (12,) [N/m].
        damping: ``C_D`` per HDU (12,) [N s/m].
        x_r: Piston references of the last sample, feedforward shift included (12,) [m].
        f_ff: Feedforward cylinder loads of the last sample (12,) [N].
    """

    def __init__(self, legs: Sequence[QuadLeg], mode: Mode, settings: object,
                 models: Sequence[HduParams], dt: float, q_map: tuple[float, float, float],
                 stiffness: np.ndarray, damping: np.ndarray):
        self.legs = tuple(legs)
        self._rows = kc.rows(self.legs)
        self.mode = mode
        ks, cs = [], []
        for leg in self.legs:
            k, c = map_leg_impedance(leg, q_map, stiffness, damping)
            ks.extend(k)
            cs.extend(c)
        self.stiffness = np.array(ks)
        self.damping = np.array(cs)
        self.hdus: tuple[Controller, ...] = tuple(
            mode.build(settings.replace(stiffness=float(self.stiffness[i]),
                                        damping=float(self.damping[i])), models[i], dt)
            for i in range(len(models)))
        self.force_reference = mode.reference == "force"
        self.compliance = (1.0 / self.stiffness) if mode.spring else np.zeros(len(models))
        self.x_r = np.zeros(len(models))
        self.f_ff = np.zeros(len(models))
        self.compiled: CompiledImpedance | None = None
        """The twelve controllers' compiled sample, where `supported` (set by `reset`)."""

    @property
    def x_D(self) -> np.ndarray:
        """Each controller's desired displacement of the last sample (12,) [m]."""
        if self.compiled is not None:
            return self.compiled.x_D
        return np.array([c.x_D for c in self.hdus])

    def references(self, q_ref: Sequence[tuple[float, float, float]]) -> np.ndarray:
        """Piston references (12,) [m] of the legs' joint references (4, 3) [rad] (compiled)."""
        q = np.asarray(q_ref, dtype=np.float64)
        if q.shape != (len(self.legs), 3):
            raise ValueError(f"q_ref must be ({len(self.legs)}, 3) joint angles, got {q.shape}")
        out = np.empty(3 * len(self.legs))
        kc.piston_positions(self._rows, q, out)
        return out

    def _reference(self, i: int, x: float, f: float):
        if self.force_reference:
            return ForceReference(x, 0.0, f)
        return x + self.compliance[i] * f

    def reset(self, x_r: np.ndarray, f_ff: np.ndarray,
              measurement: Sequence[HduMeasurement], foot_force=None) -> None:
        """Initialise every controller from its first reference and measurement."""
        for i, c in enumerate(self.hdus):
            c.reset(self._reference(i, float(x_r[i]), float(f_ff[i])), measurement[i])
        self.compiled = (CompiledImpedance(self.hdus)
                         if not self.force_reference and supported(self.hdus) else None)

    def update(self, x_r: np.ndarray, f_ff: np.ndarray,
               measurement: Sequence[HduMeasurement],
               foot_force=None) -> list[float] | np.ndarray:
        """One sample of the twelve controllers: valve commands [V] (``foot_force`` unused).

        ``measurement`` may be a `legsim`-side record with ``x``, ``v`` and
        ``F`` arrays (12,) besides indexing: the compiled path reads those.
        """
        self.f_ff = f_ff
        fast = self.compiled
        if fast is not None and hasattr(measurement, "F"):
            r = x_r + self.compliance * f_ff
            self.x_r[:] = r
            return fast.update(r, measurement.x, measurement.v, measurement.F)
        out = []
        xs = self.x_r
        for i, c in enumerate(self.hdus):
            r = self._reference(i, float(x_r[i]), float(f_ff[i]))
            xs[i] = r.x_r if self.force_reference else r
            out.append(c.update(r, measurement[i]))
        return out
