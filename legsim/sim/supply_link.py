"""HDUs on one shared supply: their draws summed into it, its pressure fed back to their valves.

Once per control period, before the physics substeps (`Coupling.substeps`)::

    Q_s,i = supply_flow(state_i, p_s)        each HDU's draw from its P port
    p_s  <- SharedSupply.step(T, sum Q_s,i)  pump, accumulator, line over the period T
    ps_i <- p_s                              the supply pressure of every valve, held over T

so the valves see the supply pressure of the period's start, the supply the
draw of the period's start (explicit coupling across one control period; the
accumulator's time constants are tens of milliseconds, the period one). With
no link attached the coupling runs as before, bit for bit.

Usage, any number of HDUs already bound into a `Coupling`::

    link = SupplyLink(coupling, SupplyParams(), [hdu_1, ..., hdu_12])
    coupling.attach_supply(link)
    row = link.row()     # at each sample: link.signal_names's values
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from legsim.hydraulics import equations as hy
from legsim.hydraulics.plant import HduActuator
from legsim.hydraulics.supply import SharedSupply, SupplyParams

SUPPLY_SIGNALS = ("supply.p_s", "supply.p", "supply.Q_pump", "supply.Q_acc", "supply.Q_draw",
                  "supply.V_acc", "supply.power")
"""Signals of a shared supply: pressure at the P ports [Pa], node (pump, accumulator)
pressure [Pa], pump flow, flow into the accumulator and line oil, total draw of the HDUs
[m^3/s], oil in the accumulator [m^3], hydraulic power of the pump ``p Q_pump`` [W];
then ``<hdu>.Q_s`` [m^3/s], each HDU's draw (`SupplyLink.signal_names`)."""


class SupplyLink:
    """A `SharedSupply` wired to HDUs of a `Coupling`.

    Args:
        coupling: The coupling the HDUs are bound into (`legsim.sim.coupling.Coupling`).
        params: The supply's parameters.
        hdus: The HDUs it feeds (any subset of the coupling's, each once).

    Attributes:
        supply: The supply.
        hdus: The HDUs it feeds.
        draws: Each HDU's draw at the last sample or period start [m^3/s], shape (n,).
        signal_names: `SUPPLY_SIGNALS` and ``<hdu>.Q_s`` per HDU.
    """

    def __init__(self, coupling, params: SupplyParams, hdus: Sequence[HduActuator]):
        self.coupling = coupling
        self.hdus = list(hdus)
        bound = [c.hdu for c in coupling.cylinders]
        missing = [h.name for h in self.hdus if not any(h is b for b in bound)]
        if missing:
            raise ValueError(f"supply: HDU(s) {', '.join(missing)} not bound in the coupling")
        self.rows = np.array([next(i for i, b in enumerate(bound) if b is h) for h in self.hdus],
                             dtype=np.intp)
        self.draws = np.zeros(len(self.hdus))
        self.signal_names = SUPPLY_SIGNALS + tuple(f"{h.name}.Q_s" for h in self.hdus)
        self._fresh = False
        self.supply = SharedSupply(params, self._draw())
        self._hold(self.supply.p_port)

    def _draw(self) -> float:
        """Each HDU's draw now into `draws`; their sum [m^3/s]."""
        state, const = self.coupling.hdu_arrays()
        if self.coupling.compiled:
            from legsim.hydraulics.compiled import supply_draws

            return float(supply_draws(state, const, self.rows, self.draws))
        for j, h in enumerate(self.hdus):
            s, c = h.state, h.constants
            self.draws[j] = hy.supply_flow(s.x_v, s.p_1, s.p_2, c.ps, c.k_d, c.dp_lam, c.c_n)
        return float(self.draws.sum())

    def _hold(self, p_s: float) -> None:
        """Give every HDU's valve the supply pressure ``p_s`` [Pa]."""
        from legsim.hydraulics.compiled import PS_COLUMN

        self.coupling.hdu_arrays()[1][self.rows, PS_COLUMN] = p_s
        for h in self.hdus:
            h.constants.ps = p_s

    def advance(self, period: float) -> None:
        """Step the supply over ``period`` [s] under the draw now, and hold its pressure."""
        q = float(self.draws.sum()) if self._fresh else self._draw()
        self._fresh = False
        self._hold(self.supply.step(period, q))

    def row(self) -> tuple[float, ...]:
        """Values of `signal_names` now (the draws are taken now and reused by `advance`)."""
        q = self._draw()
        self._fresh = True
        sup = self.supply
        s = sup.state
        return (sup.p_port, s.p, s.q_pump, s.q_acc, q, sup.accumulator_oil, sup.power,
                *self.draws.tolist())
