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
from legsim.hydraulics.supply import SharedSupply, SupplyParams, SupplyState, step_constants

SUPPLY_SIGNALS = ("supply.p_s", "supply.p", "supply.Q_pump", "supply.Q_acc", "supply.Q_draw",
                  "supply.V_acc", "supply.power")
"""Signals of a shared supply: pressure at the P ports [Pa], node (pump, accumulator)
pressure [Pa], pump flow, flow into the accumulator and line oil, total draw of the HDUs
[m^3/s], oil in the accumulator [m^3], hydraulic power of the pump ``p Q_pump`` [W];
then ``<hdu>.Q_s`` [m^3/s], each HDU's draw (`SupplyLink.signal_names`)."""


class SupplyLink:
    """A `SharedSupply` wired to HDUs of a `Coupling`.

    Build it at the start of a run, once the HDUs have their initial states (at rest):
    their chambers are moved to the rest pressures of the supply's (`_start_at`).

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
        from legsim.hydraulics import compiled

        self._kernels = ((compiled.supply_draws, compiled.hold_supply_pressure,
                          compiled.supply_row, compiled.supply_advance)
                         if coupling.compiled else None)
        step = compiled.step_pressure if coupling.compiled else None
        self._fresh = False
        self._q = 0.0
        self.supply = SharedSupply(params, self._draw(), step)
        for _ in range(5):  # at rest: the draw at the pressure the draw gives (a fixed point)
            self._start_at(self.supply.p_port)
            self.supply = SharedSupply(params, self._draw(), step)
        self._start_at(self.supply.p_port)
        st, sp = self.supply.state, params
        self._sup = np.array([st.p, st.q_pump, st.q_acc, st.q_draw, self.supply.p_port])
        """The supply's state (`legsim.hydraulics.compiled.SUPPLY_STATE_FIELDS`), compiled path."""
        self._k = np.array([*step_constants(sp), sp.line_resistance])
        self._out = np.zeros(len(self.signal_names))

    def _start_at(self, p_s: float) -> None:
        """Hold ``p_s`` [Pa] and move each HDU's chambers by half its change, load kept.

        A centred valve's chambers rest at ``(p_s + p_0 +- p_L) / 2``
        (`legsim.hydraulics.plant.equilibrium_state`): an HDU started at rest for its
        nominal ``supply_pressure`` is then at rest for the supply's pressure.
        """
        for h in self.hdus:
            d = 0.5 * (p_s - h.constants.ps)
            s = h.state
            h.state = s._replace(p_1=s.p_1 + d, p_2=s.p_2 + d)
        self._hold(p_s)

    def _draw(self) -> float:
        """Each HDU's draw now into `draws`; their sum [m^3/s]."""
        if self._kernels is not None:
            state, const = self.coupling.hdu_arrays()
            self._q = q = self._kernels[0](state, const, self.rows, self.draws)
            return q
        for j, h in enumerate(self.hdus):
            s, c = h.state, h.constants
            self.draws[j] = hy.supply_flow(s.x_v, s.p_1, s.p_2, c.ps, c.k_d, c.dp_lam, c.c_n)
        self._q = q = float(self.draws.sum())
        return q

    def _hold(self, p_s: float) -> None:
        """Give every HDU's valve the supply pressure ``p_s`` [Pa]."""
        for h in self.hdus:
            h.constants.ps = p_s
        if self._kernels is not None:
            self._kernels[1](self.coupling.hdu_arrays()[1], self.rows, p_s)
        else:
            from legsim.hydraulics.compiled import PS_COLUMN

            self.coupling.hdu_arrays()[1][self.rows, PS_COLUMN] = p_s

    def advance(self, period: float) -> None:
        """Step the supply over ``period`` [s] under the draw now, and hold its pressure.

        On the compiled path one call steps the state array and holds the pressure in
        the constants rows (`legsim.hydraulics.compiled.supply_advance`); the
        `SharedSupply` and the HDUs' own constants are then given the same values.
        """
        q = self._q if self._fresh else self._draw()
        self._fresh = False
        if self._kernels is None:
            self._hold(self.supply.step(period, q))
            return
        a = self._sup
        p_s = self._kernels[3](a, self._k, self.coupling.hdu_arrays()[1], self.rows, period, q)
        sup = self.supply
        sup.state = SupplyState(float(a[0]), float(a[1]), float(a[2]), float(a[3]))
        sup.p_port = p_s
        for h in self.hdus:
            h.constants.ps = p_s

    def row(self) -> tuple[float, ...] | np.ndarray:
        """Values of `signal_names` now (the draws are taken now and reused by `advance`).

        On the compiled path an array (`legsim.hydraulics.compiled.supply_row`), the
        same one each call: copy it before the next.
        """
        if self._kernels is not None:
            state, const = self.coupling.hdu_arrays()
            self._q = self._kernels[2](state, const, self.rows, self.draws, self._sup, self._k,
                                       self._out)
            self._fresh = True
            return self._out
        q = self._draw()
        self._fresh = True
        sup = self.supply
        s = sup.state
        return (sup.p_port, s.p, s.q_pump, s.q_acc, q, sup.accumulator_oil, sup.power,
                *self.draws.tolist())
