"""Position control of an HDU (paper Fig. 3)."""

from __future__ import annotations

from dataclasses import dataclass

from controllers.base import Controller


@dataclass(frozen=True)
class PositionConfig:
    """Gains of the proportional position loop.

    Attributes:
        kp: Proportional gain ``K_p`` [V/V].
        kx: Displacement-sensor gain ``K_x`` [V/m].
        u_max: Command voltage limit [V].
    """

    kp: float = 1.95
    kx: float = 200.0
    u_max: float = 10.0


def position_command(cfg: PositionConfig, x_d: float, x_p: float) -> float:
    """``U_s = K_p K_x (x_D - x_p)``, limited to ``+-u_max`` [V]."""
    u = cfg.kp * cfg.kx * (x_d - x_p)
    return cfg.u_max if u > cfg.u_max else (-cfg.u_max if u < -cfg.u_max else u)


class PositionController(Controller):
    """``U_s = K_p (K_x x_r - K_x x_p)`` with the command's voltage limit."""

    def __init__(self, cfg: PositionConfig):
        self.cfg = cfg

    def update(self, x_r: float, x_p: float, v_p: float, F: float) -> float:
        """See `Controller.update`."""
        self.x_D = x_r
        return position_command(self.cfg, x_r, x_p)
