"""The hybrid leg: position control in the air, a force-school impedance on the ground.

Hybrid legged-robot controllers switch the law with the contact: stiff
position control to swing the leg, compliance on the ground. The paper names
such a switch as the alternative its impedance spares (a switch between
position and force control at touchdown); this controller realises it with
the force school on the ground. Two `controllers.leg.LegController` s share
the foot reference: ``air`` (position mode) and ``ground`` (a force-school
mode). The contact is read from the **measured** vertical foot force
``f_z`` (the foot's force sensor, `legsim.rigs.leg.sensing`), with
hysteresis::

    air -> ground   when f_z > touchdown_force
    ground -> air   when f_z < liftoff_force

The incoming controller is reset from the current measurement at the switch
(its force loop preset to hold the measured force, `ForceTracking.preset_holding`),
so the command does not jump by an integrator's stale state.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from controllers.base import Controller, HduMeasurement
from controllers.contact import check_thresholds, foot_down
from controllers.leg import LegController


class SwitchingLegController(Controller):
    """Position control in the air, ``ground``'s mode on the ground (see the module doc).

    Args:
        air: The leg controller of the swing (position mode).
        ground: The leg controller of the stance (force school).
        touchdown_force: Measured vertical foot force above which the foot is down [N].
        liftoff_force: Measured vertical foot force below which it is up [N].

    Attributes:
        on_ground: The ground controller is active.
        switches: Switches made so far.
    """

    def __init__(self, air: LegController, ground: LegController, touchdown_force: float,
                 liftoff_force: float):
        check_thresholds(touchdown_force, liftoff_force)
        self.air, self.ground = air, ground
        self.touchdown_force, self.liftoff_force = touchdown_force, liftoff_force
        self.on_ground = False
        self.switches = 0
        self.geom, self.mode = ground.geom, ground.mode
        self.impedance, self.compliant = ground.impedance, ground.compliant
        self.force_school = ground.force_school
        self.preload = air.preload

    @property
    def active(self) -> LegController:
        """The controller in charge."""
        return self.ground if self.on_ground else self.air

    @property
    def hdus(self) -> tuple[Controller, ...]:
        """The active controller's HDU controllers."""
        return self.active.hdus

    @property
    def x_r(self) -> tuple[float, float]:
        """The active controller's piston references [m]."""
        return self.active.x_r

    @property
    def F_d(self) -> tuple[float, float]:
        """The desired forces of the ground's force loops, NaN in the air [N]."""
        return self.ground.F_d if self.on_ground else (math.nan, math.nan)

    def references(self, foot_x: float, foot_z: float) -> tuple[float, float]:
        """Piston references of a foot position [m] (neither controller preloads)."""
        return self.air.references(foot_x, foot_z)

    def rest_pistons(self, forces: Sequence[float]) -> tuple[float, float]:
        """Where the active law balances loads ``forces`` [N] (`LegController.rest_pistons`)."""
        return self.active.rest_pistons(forces)

    def reset(self, reference: Sequence[float], measurement: Sequence[HduMeasurement],
              foot_force_z: float = 0.0) -> None:
        """Start on the ground if the foot already carries more than the touchdown force."""
        self.on_ground = foot_force_z > self.touchdown_force
        self.active.reset(reference, measurement)

    def update(self, reference: Sequence[float], measurement: Sequence[HduMeasurement],
               foot_force_z: float = 0.0) -> tuple[float, float]:
        """One sample: switch on the measured foot force ``foot_force_z`` [N], then control."""
        down = foot_down(self.on_ground, foot_force_z, self.touchdown_force, self.liftoff_force)
        if down == self.on_ground:
            return self.active.update(reference, measurement, foot_force_z)
        self.on_ground = down
        self.switches += 1
        self.active.reset(reference, measurement)
        return self.active.update(reference, measurement, foot_force_z)
