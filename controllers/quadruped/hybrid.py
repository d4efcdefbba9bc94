"""The hybrid quadruped: per leg, position control in swing, the force school in stance.

The quadruped's version of `controllers.leg_switch.SwitchingLegController`.
Under the force school (``controller.mode = "force-impedance"``) the
swinging legs fail: each HDU renders ``F_d = K (x_r - x_p) + D (0 - v_p)``
on the leg's light links, the HAA's ``K`` mapped from the stiff lateral
foot stiffness (``quad.foot_stiffness_y``), and the reference's velocity is
zero, so the damping brakes the swing the trajectory asks for; the HAA
cylinders stall in swing (|v| up to 1 m/s) and the trot falls. The hybrid
gives each leg two sets of three HDU controllers (`QuadJoints` each):
``air`` in the position mode, ``ground`` in ``controller.mode``, and
switches each leg on its **measured** vertical foot force ``f_z`` (the
foot's force sensor), with hysteresis::

    air -> ground   when f_z > touchdown_force
    ground -> air   when f_z < liftoff_force

The incoming controllers of the leg are reset from the current reference
and measurement at the switch, a force-school one with its force loop preset
to hold the measured force (`ForceTracking.preset_holding`), so the command
does not jump by stale state (bumpless, as on the leg). On the ground the
force school's compensation low-pass is off (``free_load``, as on the leg).

The switch is on the force alone, also for a standing foot unloaded by a
push: under the 600 N push of ``quad-stance`` the unloaded feet switch to
position control and back, and the roll peaks at 0.38 rad (0.10 rad
without the hybrid; no fall either way). Guarding the lift-off by the
gait's planned stance keeps the pushed feet compliant (0.10 rad) but made
the 20 s ``quad-trot`` fall at 11.6 s (ideal sensors) and 11.1 s (lab):
a foot the force distribution unloads before its planned lift-off then
starts its swing under the force school (measured 2026-12-17).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from controllers.base import Controller, HduMeasurement
from controllers.contact import check_thresholds, foot_down
from controllers.quadruped.joints import QuadJoints


class HybridJoints:
    """Twelve HDUs, each leg's three switched between ``air`` and ``ground`` (module doc).

    Args:
        air: The swing's controllers (position mode).
        ground: The stance's controllers (a force-school mode).
        touchdown_force: Measured vertical foot force above which a foot is down [N].
        liftoff_force: Measured vertical foot force below which it is up [N].

    Attributes:
        on_ground: Per leg (4,), the ground controllers are active.
        switches: Switches made so far, all legs.
        x_r: Piston references of the last sample (12,) [m].
    """

    def __init__(self, air: QuadJoints, ground: QuadJoints, touchdown_force: float,
                 liftoff_force: float):
        check_thresholds(touchdown_force, liftoff_force)
        self.air, self.ground = air, ground
        self.touchdown_force, self.liftoff_force = touchdown_force, liftoff_force
        self.legs, self.mode = ground.legs, ground.mode
        self.stiffness, self.damping = ground.stiffness, ground.damping
        self.on_ground = [False] * len(self.legs)
        self.switches = 0
        self.x_r = np.zeros(len(ground.hdus))
        self.f_ff = np.zeros(len(ground.hdus))

    @property
    def hdus(self) -> tuple[Controller, ...]:
        """The active controller of each HDU."""
        a, g = self.air.hdus, self.ground.hdus
        return tuple(g[i] if self.on_ground[i // 3] else a[i] for i in range(len(a)))

    @property
    def x_D(self) -> np.ndarray:
        """The active controllers' desired positions (12,) [m] (NaN without a position loop)."""
        return np.array([c.x_D for c in self.hdus])

    def references(self, q_ref: Sequence[tuple[float, float, float]]) -> np.ndarray:
        """Piston references (12,) [m] of the legs' joint references."""
        return self.ground.references(q_ref)

    def _start(self, side: QuadJoints, i: int, x: float, f: float, m: HduMeasurement) -> None:
        c = side.hdus[i]
        c.reset(side._reference(i, x, f), m)
        if side.force_reference:
            c.preset_holding(m)  # type: ignore[attr-defined]
            c.free_load = False  # type: ignore[attr-defined]

    def reset(self, x_r: np.ndarray, f_ff: np.ndarray, measurement: Sequence[HduMeasurement],
              foot_force: np.ndarray | None = None) -> None:
        """Start each leg on the ground if its foot carries more than the touchdown force."""
        fz = np.zeros(len(self.legs)) if foot_force is None else np.asarray(foot_force)[:, 2]
        self.on_ground = [bool(f > self.touchdown_force) for f in fz]
        for i in range(len(self.x_r)):
            side = self.ground if self.on_ground[i // 3] else self.air
            self._start(side, i, float(x_r[i]), float(f_ff[i]), measurement[i])

    def update(self, x_r: np.ndarray, f_ff: np.ndarray, measurement: Sequence[HduMeasurement],
               foot_force: np.ndarray) -> list[float]:
        """One sample: switch each leg on its measured ``f_z`` (``foot_force`` (4, 3) [N])."""
        self.f_ff = f_ff
        out = []
        for k in range(len(self.legs)):
            fz = float(foot_force[k][2])
            was = self.on_ground[k]
            now = foot_down(was, fz, self.touchdown_force, self.liftoff_force)
            self.on_ground[k] = now
            side = self.ground if now else self.air
            for i in range(3 * k, 3 * k + 3):
                x, f = float(x_r[i]), float(f_ff[i])
                if now != was:
                    self._start(side, i, x, f, measurement[i])
                r = side._reference(i, x, f)
                self.x_r[i] = r.x_r if side.force_reference else r
                out.append(side.hdus[i].update(r, measurement[i]))
            if now != was:
                self.switches += 1
        return out
