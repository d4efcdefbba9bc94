"""One hydraulic supply shared by many HDUs: pump, accumulator, supply line, return.

No MuJoCo and no HDU here: the supply sees only the total flow its HDUs draw
from their valves' P ports, and gives back the pressure there. Wiring HDUs to
it is `legsim.sim.supply_link`.

Circuit (one node ``p``, the pump outlet and the accumulator, then the line)::

    pump --> node p --[ R_line ]--> P ports of the HDUs --> valves --> T (tank, p_0)
               |
          accumulator (gas precharge p_pre, gas volume V_0, p V_gas^n = const)
          + the line's oil  (volume V_line, bulk modulus beta)

* **Pump**, pressure-compensated: full flow ``Q_max`` below the regulation band,
  none at the set point, linear in between (`pump_flow`)::

      Q_pump = Q_max clip((p_set - p) / dp_band, 0, 1)

* **Accumulator**, gas-charged: empty below its precharge; above it the gas
  shrinks along the polytropic ``p V_gas^n = p_pre V_0^n`` (`gas_volume`), so
  it holds ``V_oil = V_0 - V_gas`` (`accumulator_oil`) and its capacitance is
  ``dV_oil/dp = V_gas / (n p)`` (`capacitance`).
* **Node volume balance**, the stored volume ``V(p) = V_oil(p) + V_line (p -
  p_0) / beta`` (`stored_volume`)::

      dV(p)/dt = Q_pump(p) - Q_draw

* **Supply line**: a laminar resistance between node and P ports,
  ``p_port = p - R_line Q_draw`` (`port_pressure`); its oil is lumped into the
  node (above).
* **Return**: at tank pressure ``p_0``, the HDUs' ``return_pressure`` (ideal tank
  line: the return flow costs no pressure).

Integration (`supply_step`): backward Euler on the stored volume with the draw
held over the step, ``V(p') = V(p) + dt (Q_pump(p') - Q_draw)``, solved for
``p'`` by a safeguarded Newton iteration. It is unconditionally stable, and
conserves volume exactly; where the pump delivers full flow (``p`` below the
band) it is exact for a constant draw, so an accumulator discharged or
recharged at a constant net flow follows the gas law's closed form
(`discharge_time`) to round-off.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

from legsim.hydraulics.params import L_PER_MIN, ParameterError


def _p(default, unit, lo, hi, doc, source, *, lo_open=False):
    return field(default=default, metadata={"unit": unit, "min": lo, "max": hi, "doc": doc,
                                            "source": source, "min_open": lo_open})


@dataclass(frozen=True)
class SupplyParams:
    """Parameters of the shared supply, SI units.

    The defaults size a power unit for twelve HDUs of legsim's class on a
    HyQReal-class robot; no public figure of HyQReal's power unit was found,
    so the pump's flow is reasoned (see ``pump_flow_limit``).
    """

    set_point: float = _p(21e6, "Pa", 1e5, 6e7, "pump pressure set point p_set (absolute)",
                          "the HDU's supply_pressure, 21 MPa", lo_open=True)
    pump_flow_limit: float = _p(20.0 * L_PER_MIN, "m^3/s", 1e-8, 1e-1,
                                "pump flow limit Q_max (below the regulation band)",
                                "reasoned: 12 HDUs of 10 l/min at 7 MPa reach about 17 l/min "
                                "each at no load (200 l/min together); a trot moves the joints "
                                "at a small fraction of that; 20 l/min at 21 MPa is 7 kW",
                                lo_open=True)
    regulation_band: float = _p(1e6, "Pa", 1e3, 1e7, "pressure band over which the "
                                "compensator takes the flow from Q_max to 0 at p_set",
                                "typical pressure-compensated piston pump, 5 % of p_set",
                                lo_open=True)
    precharge: float = _p(14e6, "Pa", 1e5, 6e7, "accumulator gas precharge p_pre (absolute)",
                          "rule of thumb: about 2/3 of the working pressure", lo_open=True)
    gas_volume: float = _p(0.5e-3, "m^3", 0.0, 1e-1, "accumulator gas volume V_0 at "
                           "precharge (0: no accumulator)", "0.5 l, a small robot accumulator")
    polytropic_exponent: float = _p(1.4, "-", 1.0, 1.67, "polytropic exponent n of the gas "
                                    "(1: isothermal, 1.4: adiabatic nitrogen)",
                                    "adiabatic: fast draws")
    line_resistance: float = _p(5.6e8, "Pa/(m^3/s)", 0.0, 1e13, "laminar resistance of the "
                                "supply line R_line", "Hagen-Poiseuille 128 mu L / (pi d^4), "
                                "mu = 0.028 Pa s (VG32, 40 C), L = 2 m, d = 8 mm")
    line_volume: float = _p(1e-4, "m^3", 0.0, 1e-1, "oil volume of the supply line V_line, "
                            "lumped into the node", "2 m of 8 mm hose")
    line_bulk_modulus: float = _p(0.8e9, "Pa", 1e7, 2.5e9, "effective bulk modulus of the "
                                  "line's oil beta", "as the HDU's bulk_modulus", lo_open=True)
    return_pressure: float = _p(0.5e6, "Pa", 0.0, 5e6, "tank pressure p_0 (the HDUs' "
                                "return_pressure)", "as the HDU's return_pressure")

    def __post_init__(self):
        for f in self.__dataclass_fields__.values():
            v = getattr(self, f.name)
            m = f.metadata
            lo_ok = v > m["min"] if m["min_open"] else v >= m["min"]
            if not (math.isfinite(v) and lo_ok and v <= m["max"]):
                raise ParameterError(f"{f.name} = {v!r} {m['unit']}: must be "
                                     f"{'>' if m['min_open'] else '>='} {m['min']:g} and "
                                     f"<= {m['max']:g}")
        if self.regulation_band >= self.set_point - self.return_pressure:
            raise ParameterError("regulation_band: must be below set_point - return_pressure")
        if self.gas_volume == 0.0 and self.line_volume == 0.0:
            raise ParameterError("gas_volume and line_volume are both 0: the supply holds no "
                                 "oil (give either a volume)")

    @property
    def line_capacitance(self) -> float:
        """``V_line / beta`` [m^3/Pa]."""
        return self.line_volume / self.line_bulk_modulus


def supply_table() -> str:
    """The supply's default parameters as a Markdown table (key, meaning, default, unit, source)."""
    import dataclasses

    rows = ["| key | meaning | default | unit | source |", "|---|---|---|---|---|"]
    for f in dataclasses.fields(SupplyParams):
        m = f.metadata
        rows.append(f"| `supply.{f.name}` | {m['doc']} | {f.default:g} | {m['unit']} | "
                    f"{m['source']} |")
    sp = SupplyParams()
    c = capacitance(sp.set_point, sp)
    oil = accumulator_oil(sp.set_point, sp.precharge, sp.gas_volume, sp.polytropic_exponent)
    rows += ["", f"Derived at the set point: accumulator oil {oil * 1e3:.3g} l, "
             f"capacitance {c:.3g} m^3/Pa, the band's time constant C band / Q_max = "
             f"{c * sp.regulation_band / sp.pump_flow_limit * 1e3:.3g} ms, the pump's full "
             f"power p_set Q_max = {sp.set_point * sp.pump_flow_limit / 1e3:.3g} kW."]
    return "\n".join(rows)


class SupplyState(NamedTuple):
    """State of the supply and what it did over the last step."""

    p: float
    """Node pressure (pump outlet, accumulator), absolute [Pa]."""
    q_pump: float = 0.0
    """Pump flow over the last step [m^3/s]."""
    q_acc: float = 0.0
    """Flow into the accumulator and line oil over the last step, mean [m^3/s]."""
    q_draw: float = 0.0
    """Flow the HDUs drew over the last step [m^3/s]."""


def pump_flow(p: float, set_point: float, q_max: float, band: float) -> float:
    """Pressure-compensated pump flow [m^3/s]: ``Q_max clip((p_set - p) / band, 0, 1)``."""
    r = (set_point - p) / band
    return q_max if r >= 1.0 else (0.0 if r <= 0.0 else q_max * r)


def gas_volume(p: float, precharge: float, v0: float, n: float) -> float:
    """Accumulator gas volume [m^3]: ``V_0 (p_pre / p)^(1/n)`` above precharge, ``V_0`` below."""
    return v0 if p <= precharge else v0 * (precharge / p) ** (1.0 / n)


def accumulator_oil(p: float, precharge: float, v0: float, n: float) -> float:
    """Oil held by the accumulator [m^3]: ``V_0 - V_gas(p)``, 0 at or below precharge."""
    return v0 - gas_volume(p, precharge, v0, n)


def capacitance(p: float, sp: SupplyParams) -> float:
    """``dV/dp`` of the node [m^3/Pa]: ``V_gas / (n p)`` above precharge, plus ``V_line / beta``."""
    c = sp.line_capacitance
    if p > sp.precharge:
        c += gas_volume(p, sp.precharge, sp.gas_volume, sp.polytropic_exponent) / (
            sp.polytropic_exponent * p)
    return c


def stored_volume(p: float, sp: SupplyParams) -> float:
    """Oil stored at the node above its state at tank pressure and empty accumulator [m^3].

    ``V_oil(p) + V_line (p - p_0) / beta``: increasing in ``p``.
    """
    return (accumulator_oil(p, sp.precharge, sp.gas_volume, sp.polytropic_exponent)
            + sp.line_capacitance * (p - sp.return_pressure))


def port_pressure(p: float, q_draw: float, r_line: float, p_0: float) -> float:
    """Pressure at the valves' P ports [Pa]: ``p - R_line Q_draw``, not below ``p_0``."""
    pp = p - r_line * q_draw
    return pp if pp > p_0 else p_0


def steady_pressure(q_draw: float, sp: SupplyParams) -> float:
    """Node pressure at rest under a constant draw [Pa]: ``p_set - band Q_draw / Q_max``.

    The pump's flow equals the draw; below the band (draw at or above ``Q_max``) there is
    no rest state and this returns ``p_set - band``, where the pump saturates.
    """
    r = min(max(q_draw / sp.pump_flow_limit, 0.0), 1.0)
    return sp.set_point - sp.regulation_band * r


def discharge_time(p_from: float, p_to: float, net_flow: float, sp: SupplyParams) -> float:
    """Time for a constant net flow to move the node from ``p_from`` to ``p_to`` [s].

    ``(V(p_to) - V(p_from)) / net_flow`` (`stored_volume`, gas law closed form): the
    recharge time at ``net_flow = Q_max - Q_draw > 0``, or the discharge time at a draw
    above the pump's (``net_flow < 0``). Valid where the pump delivers its full flow.
    """
    return (stored_volume(p_to, sp) - stored_volume(p_from, sp)) / net_flow


def supply_step(s: SupplyState, dt: float, q_draw: float, sp: SupplyParams) -> SupplyState:
    """The supply after ``dt`` [s] under a draw ``q_draw`` [m^3/s] held over it.

    Backward Euler on the stored volume (module docstring):
    ``g(p') = V(p') - V(p) - dt (Q_pump(p') - Q_draw) = 0``, ``g`` increasing in
    ``p'``; Newton from ``p`` inside a bracket that bisection keeps. The node pressure
    does not fall below ``p_0``: a draw the supply cannot give there is cut (``q_draw``
    of the result is then what was given). The arithmetic is `step_pressure`'s.

    Args:
        s: State at the start.
        dt: Step [s], > 0.
        q_draw: Total flow the HDUs draw [m^3/s] (negative: oil pushed back).
        sp: Parameters.
    """
    return SupplyState(*step_pressure(s.p, dt, q_draw, *step_constants(sp)))


def step_constants(sp: SupplyParams) -> tuple[float, ...]:
    """The parameters `step_pressure` takes after ``(p, dt, q_draw)``, in its order."""
    return (sp.set_point, sp.pump_flow_limit, sp.regulation_band, sp.return_pressure,
            sp.precharge, sp.gas_volume, sp.polytropic_exponent, sp.line_capacitance)


def _volume(p: float, p_0: float, pre: float, v0: float, inv_n: float, c_line: float) -> float:
    """`stored_volume` with the parameters as floats (``inv_n = 1 / n``) [m^3]."""
    v = c_line * (p - p_0)
    return v + v0 - v0 * (pre / p) ** inv_n if p > pre else v


def step_pressure(p_start: float, dt: float, q_draw: float, p_set: float, q_max: float,
                  band: float, p_0: float, pre: float, v0: float, n: float,
                  c_line: float) -> tuple[float, float, float, float]:
    """`supply_step` on floats: ``(p, q_pump, q_acc, q_draw)`` after ``dt`` [Pa, m^3/s].

    Plain float arithmetic, so that `legsim.hydraulics.compiled` compiles this very
    source; the parameters are `step_constants`' (set point [Pa], pump flow limit
    [m^3/s], regulation band [Pa], return pressure [Pa], precharge [Pa], gas volume
    [m^3], polytropic exponent [-], line capacitance [m^3/Pa]).
    """
    inv_n = 1.0 / n
    k_band = dt * q_max / band
    v_n = _volume(p_start, p_0, pre, v0, inv_n, c_line) - dt * q_draw
    lo, hi = p_0, math.inf
    p = p_start if p_start > p_0 else p_0
    for _ in range(100):
        r = (_volume(p, p_0, pre, v0, inv_n, c_line) - v_n
             - dt * pump_flow(p, p_set, q_max, band))
        if r > 0.0:
            hi = p
        else:
            lo = p
        slope = c_line + (v0 * (pre / p) ** inv_n / (n * p) if p > pre else 0.0) + (
            k_band if p_set - band < p < p_set else 0.0)
        step = r / slope if slope > 0.0 else (math.inf if r > 0.0 else -math.inf)
        if abs(step) <= 1e-12 * p:  # converged (a root at a bracket end included)
            p -= step
            break
        q = p - step
        if not lo < q < hi:
            q = 2.0 * p if hi == math.inf else 0.5 * (lo + hi)
        if q <= p_0:
            g_0 = (_volume(p_0, p_0, pre, v0, inv_n, c_line) - v_n
                   - dt * pump_flow(p_0, p_set, q_max, band))
            if g_0 >= 0.0:  # the draw empties the node down to tank pressure
                q_pump = pump_flow(p_0, p_set, q_max, band)
                q_acc = (_volume(p_0, p_0, pre, v0, inv_n, c_line) - v_n - dt * q_draw) / dt
                return p_0, q_pump, q_acc, q_pump - q_acc
            q = 0.5 * (p_0 + p)
        p = q
    q_pump = pump_flow(p, p_set, q_max, band)
    return p, q_pump, q_pump - q_draw, q_draw


class SharedSupply:
    """The supply as an object: its parameters and its current state.

    ``step(dt, q_draw)`` advances it and returns the pressure at the P ports;
    `legsim.sim.supply_link.SupplyLink` calls it once per control period with the
    HDUs' summed draw.

    Attributes:
        params: Parameters.
        state: Current state.
        p_port: Pressure at the P ports after the last step [Pa].
    """

    def __init__(self, params: SupplyParams, q_draw: float = 0.0, stepper=None):
        """At rest under ``q_draw`` [m^3/s] (`steady_pressure`).

        ``stepper``: `step_pressure` or a compiled copy of it
        (`legsim.hydraulics.compiled.step_pressure`); `step_pressure` by default.
        """
        self.params = params
        p = steady_pressure(q_draw, params)
        q = pump_flow(p, params.set_point, params.pump_flow_limit, params.regulation_band)
        self.state = SupplyState(p, q, 0.0, q_draw)
        self.p_port = port_pressure(p, q_draw, params.line_resistance, params.return_pressure)
        self._stepper = step_pressure if stepper is None else stepper
        self._constants = step_constants(params)

    def step(self, dt: float, q_draw: float) -> float:
        """Advance by ``dt`` [s] under the held draw ``q_draw`` [m^3/s]; P-port pressure [Pa]."""
        sp = self.params
        self.state = s = SupplyState(*self._stepper(self.state.p, dt, q_draw, *self._constants))
        self.p_port = port_pressure(s.p, s.q_draw, sp.line_resistance, sp.return_pressure)
        return self.p_port

    @property
    def accumulator_oil(self) -> float:
        """Oil in the accumulator now [m^3]."""
        sp = self.params
        return accumulator_oil(self.state.p, sp.precharge, sp.gas_volume,
                               sp.polytropic_exponent)

    @property
    def power(self) -> float:
        """Hydraulic power the pump delivers, ``p Q_pump`` [W] (absolute pressure)."""
        return self.state.p * self.state.q_pump
