"""The contact a hybrid controller switches on: the measured foot force with hysteresis.

A foot is down once its measured vertical force ``f_z`` exceeds the touchdown
force, and up again once it falls below the lift-off force::

    up -> down   when f_z > touchdown_force
    down -> up   when f_z < liftoff_force

Shared by `controllers.leg_switch` (the leg) and `controllers.quadruped.hybrid`
(each leg of the quadruped).
"""

from __future__ import annotations


def check_thresholds(touchdown_force: float, liftoff_force: float) -> None:
    """Raise ValueError unless the lift-off force [N] is below the touchdown force [N]."""
    if not liftoff_force < touchdown_force:
        raise ValueError(f"lift-off force {liftoff_force} N must be below the touchdown "
                         f"force {touchdown_force} N")


def foot_down(was_down: bool, f_z: float, touchdown_force: float,
              liftoff_force: float) -> bool:
    """Whether the foot is down after a sample of measured force ``f_z`` [N]."""
    return f_z >= liftoff_force if was_down else f_z > touchdown_force
