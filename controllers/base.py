"""The one interface every HDU controller implements.

A controller runs at the control rate. Each sample it receives the measured
piston position ``x_p`` [m], velocity ``v_p`` [m/s], the force-sensor signal
``F`` [N] (positive pressing on the piston, i.e. opposing extension) and the
reference ``x_r`` [m], and returns the valve command ``U_s`` [V], held until
the next sample. It exposes what it computed on the way, for the recording:
``x_D`` (the desired displacement its inner position loop tracks) and
``p_L_hat`` (its observed load pressure, NaN if it has no observer).

Controllers hold their own model of the plant (an `HduParams`), which may
differ from the simulated plant's: that is how robustness is tested.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod


class Controller(ABC):
    """Cylinder-space controller: measurements in, valve command out.

    Attributes:
        x_D: Desired displacement tracked by the inner loop [m].
        p_L_hat: Observed load pressure [Pa], NaN without an observer.
    """

    x_D: float = math.nan
    p_L_hat: float = math.nan

    def reset(self, x_r: float, x_p: float, v_p: float, F: float) -> None:
        """Initialise internal states from the first measurement."""
        self.x_D = x_r

    @abstractmethod
    def update(self, x_r: float, x_p: float, v_p: float, F: float) -> float:
        """One control sample.

        Args:
            x_r: Position reference [m].
            x_p: Measured piston position [m].
            v_p: Measured piston velocity [m/s].
            F: Force-sensor signal [N], positive pressing on the piston.

        Returns:
            The valve command ``U_s`` [V] (the plant clips it to its limit).
        """
