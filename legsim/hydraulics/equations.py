"""Pure hydraulic equations of a servo valve on a symmetric cylinder.

Every function here takes plain floats in SI units and returns plain floats:
no state, no MuJoCo, no numpy in the hot path. The plant (`legsim.hydraulics.plant`) and
the controllers' internal models (`controllers`) are built on them, and the
tests check each against hand-computed values.

Conventions:
    * Pressures are absolute [Pa].
    * ``Q1`` is the valve flow INTO chamber 1 (the cap side, which extends the
      rod when pressurised); ``Q2`` is the valve flow OUT OF chamber 2.
      Both have the sign of the spool opening ``x_v`` in normal operation, as
      in the paper's eqs. (21)-(22).
    * The piston position ``x`` [m] runs from 0 (fully retracted) to the
      stroke ``L`` [m]; positive velocity extends.
"""

from __future__ import annotations

import math


def signed_sqrt(dp: float, dp_laminar: float) -> float:
    """Regularised signed square root of a pressure drop [sqrt(Pa)].

    Above the laminar transition the turbulent orifice law holds exactly,
    ``sign(dp) * sqrt(|dp|)``. Below it a cubic blend, C1-continuous at
    ``|dp| = dp_laminar``, replaces the infinite slope of the square root at
    zero by a finite laminar conductance ``1.5 / sqrt(dp_laminar)``::

        |dp| <  dp_l:  f = dp * (3 - |dp| / dp_l) / (2 sqrt(dp_l))
        |dp| >= dp_l:  f = sign(dp) sqrt(|dp|)

    Args:
        dp: Pressure drop across the orifice [Pa], any sign.
        dp_laminar: Laminar-to-turbulent transition pressure drop [Pa], > 0.

    Returns:
        The regularised ``sign(dp) sqrt(|dp|)`` [sqrt(Pa)].
    """
    a = abs(dp)
    if a >= dp_laminar:
        return math.sqrt(a) if dp > 0.0 else -math.sqrt(a)
    return dp * (3.0 - a / dp_laminar) / (2.0 * math.sqrt(dp_laminar))


def valve_flows(
    x_v: float,
    p_1: float,
    p_2: float,
    p_s: float,
    p_0: float,
    k_d: float,
    dp_laminar: float,
) -> tuple[float, float]:
    """Flows through the two metering lands of a critical-centre 4/3 servo valve.

    Paper eqs. (21)-(22), with ``K_d = C_d W sqrt(2 / rho)``::

        x_v >= 0:  Q1 = K_d x_v sqrt(p_s - p_1),  Q2 = K_d x_v sqrt(p_2 - p_0)
        x_v <  0:  Q1 = K_d x_v sqrt(p_1 - p_0),  Q2 = K_d x_v sqrt(p_s - p_2)

    The square roots are `signed_sqrt`, so a chamber above supply pressure
    pushes oil back into the supply line instead of producing NaN.

    Args:
        x_v: Spool displacement [m].
        p_1: Chamber 1 pressure [Pa].
        p_2: Chamber 2 pressure [Pa].
        p_s: Supply pressure [Pa].
        p_0: Return pressure [Pa].
        k_d: Flow coefficient ``C_d W sqrt(2/rho)`` [m^2 / sqrt(kg/m^3)],
            i.e. [m^3 / (s m sqrt(Pa))].
        dp_laminar: Laminar transition pressure drop [Pa].

    Returns:
        ``(Q1, Q2)``: flow into chamber 1 and flow out of chamber 2 [m^3/s].
    """
    if x_v >= 0.0:
        q1 = k_d * x_v * signed_sqrt(p_s - p_1, dp_laminar)
        q2 = k_d * x_v * signed_sqrt(p_2 - p_0, dp_laminar)
    else:
        q1 = k_d * x_v * signed_sqrt(p_1 - p_0, dp_laminar)
        q2 = k_d * x_v * signed_sqrt(p_s - p_2, dp_laminar)
    return q1, q2


def null_leakage_flows(
    p_1: float, p_2: float, p_s: float, p_0: float, c_n: float
) -> tuple[float, float]:
    """Laminar leakage across the four lands of the valve at and near null [m^3/s].

    A real critical-centre valve leaks across each land (radial clearance,
    worn edges). Each chamber is connected to supply and to return through a
    conductance ``c_n``::

        Q1_leak = c_n (p_s - p_1) - c_n (p_1 - p_0)     into chamber 1
        Q2_leak = c_n (p_2 - p_0) - c_n (p_s - p_2)     out of chamber 2

    It holds the chambers' mean pressure near ``(p_s + p_0) / 2`` with the
    spool centred and adds the valve's pressure-flow coefficient
    ``K_c = c_n`` per unit load pressure.

    Args:
        p_1: Chamber 1 pressure [Pa].
        p_2: Chamber 2 pressure [Pa].
        p_s: Supply pressure [Pa].
        p_0: Return pressure [Pa].
        c_n: Leakage conductance of one land [m^3/(s Pa)].

    Returns:
        ``(Q1_leak, Q2_leak)`` with the sign conventions of `valve_flows`.
    """
    return c_n * (p_s + p_0 - 2.0 * p_1), c_n * (2.0 * p_2 - p_s - p_0)


def supply_flow(
    x_v: float, p_1: float, p_2: float, p_s: float, k_d: float, dp_laminar: float, c_n: float
) -> float:
    """Flow the valve draws from its supply port P [m^3/s] (`valve_flows`, `null_leakage_flows`).

    The metering land open to P, and the two lands' leakage from P::

        x_v >= 0:  Q_s = K_d x_v sqrt(p_s - p_1)   + c_n (p_s - p_1) + c_n (p_s - p_2)
        x_v <  0:  Q_s = K_d |x_v| sqrt(p_s - p_2) + c_n (p_s - p_1) + c_n (p_s - p_2)

    the square roots `signed_sqrt` (a chamber above ``p_s`` pushes oil back: ``Q_s < 0``).

    Args:
        x_v: Spool displacement [m].
        p_1: Chamber 1 pressure [Pa].
        p_2: Chamber 2 pressure [Pa].
        p_s: Supply pressure at P [Pa].
        k_d: Flow coefficient [m^3 / (s m sqrt(Pa))].
        dp_laminar: Laminar transition pressure drop [Pa].
        c_n: Leakage conductance of one valve land [m^3/(s Pa)].

    Returns:
        ``Q_s`` [m^3/s], positive out of the supply.
    """
    if x_v >= 0.0:
        q = k_d * x_v * signed_sqrt(p_s - p_1, dp_laminar)
    else:
        q = -k_d * x_v * signed_sqrt(p_s - p_2, dp_laminar)
    return q + c_n * (p_s - p_1) + c_n * (p_s - p_2)


def chamber_volumes(
    x: float, area: float, stroke: float, v_dead_1: float, v_dead_2: float
) -> tuple[float, float]:
    """Oil volumes of the two chambers, pipes included [m^3].

    ``V_1 = V_g1 + A_p x`` and ``V_2 = V_g2 + A_p (L - x)``, with ``x`` clipped
    to the stroke (beyond an end stop the piston does not move further into
    the oil). The paper writes ``A_p (L_0 + x_p)`` with ``x_p`` measured from
    the initial position ``L_0``; here ``x`` is measured from the retracted
    end, so ``x = L_0 + x_p``.

    Args:
        x: Piston position from the retracted end [m].
        area: Piston effective area, equal on both sides [m^2].
        stroke: Piston stroke ``L`` [m].
        v_dead_1: Pipe and dead volume of side 1 ``V_g1`` [m^3].
        v_dead_2: Pipe and dead volume of side 2 ``V_g2`` [m^3].

    Returns:
        ``(V_1, V_2)`` [m^3].
    """
    xc = 0.0 if x < 0.0 else (stroke if x > stroke else x)
    return v_dead_1 + area * xc, v_dead_2 + area * (stroke - xc)


def effective_bulk_modulus(p: float, beta_e: float, p_cav: float, p_air: float) -> float:
    """Pressure-dependent effective bulk modulus [Pa].

    ``beta(p) = beta_e (1 - exp(-(p - p_cav) / p_air))`` for ``p > p_cav`` and 0
    at or below it. Entrained air makes oil soft near the cavitation limit; as
    ``beta`` falls to zero there, ``dp/dt`` does too, so a chamber emptied by
    the valve approaches ``p_cav`` and never crosses it. Above about
    ``5 p_air`` it equals ``beta_e`` within 1 %.

    Args:
        p: Chamber pressure, absolute [Pa].
        beta_e: Effective bulk modulus of the oil, hoses included [Pa].
        p_cav: Cavitation (vapour) pressure, absolute [Pa].
        p_air: Pressure scale of air release [Pa], > 0.

    Returns:
        The effective bulk modulus at ``p`` [Pa].
    """
    if p <= p_cav:
        return 0.0
    r = (p - p_cav) / p_air
    if r > 38.0:  # exp(-38) < 2^-54: 1 - exp(-r) rounds to 1 exactly, skip the exp
        return beta_e
    return beta_e * (1.0 - math.exp(-r))


def relief_flow(p: float, p_relief: float, k_relief: float) -> float:
    """Flow out of a chamber through its relief valve [m^3/s].

    ``k_relief (p - p_relief)`` above the cracking pressure, 0 below.

    Args:
        p: Chamber pressure [Pa].
        p_relief: Cracking pressure [Pa].
        k_relief: Relief flow gain [m^3/(s Pa)].

    Returns:
        The relief flow [m^3/s], >= 0.
    """
    return k_relief * (p - p_relief) if p > p_relief else 0.0


def chamber_pressure_rates(
    p_1: float,
    p_2: float,
    q_1: float,
    q_2: float,
    v: float,
    v_1: float,
    v_2: float,
    beta_1: float,
    beta_2: float,
    area: float,
    c_ip: float,
    c_ep: float,
    beta_refill: float = 0.0,
) -> tuple[float, float]:
    """Pressure build-up in the two chambers (paper's continuity equations) [Pa/s].

    ::

        dp1/dt = beta_1 / V_1 (Q1 - A_p v - C_ip (p1 - p2) - C_ep p1)
        dp2/dt = beta_2 / V_2 (-Q2 + A_p v + C_ip (p1 - p2) - C_ep p2)

    A chamber whose net flow is inward uses at least ``beta_refill``: a
    cavitated chamber (modulus near zero at ``p_cav``) re-pressurises as soon
    as oil flows in, instead of staying trapped at ``p_cav``. The vapour
    volume is not tracked. ``dp/dt`` stays continuous in the flow, since both
    branches give zero at zero net flow.

    Args:
        p_1: Chamber 1 pressure [Pa].
        p_2: Chamber 2 pressure [Pa].
        q_1: Net flow into chamber 1 from outside the cylinder [m^3/s].
        q_2: Net flow out of chamber 2 to outside the cylinder [m^3/s].
        v: Piston velocity [m/s], positive extending.
        v_1: Chamber 1 volume [m^3].
        v_2: Chamber 2 volume [m^3].
        beta_1: Effective bulk modulus in chamber 1 [Pa].
        beta_2: Effective bulk modulus in chamber 2 [Pa].
        area: Piston area [m^2].
        c_ip: Internal (cross-piston) leakage coefficient [m^3/(s Pa)].
        c_ep: External leakage coefficient [m^3/(s Pa)].
        beta_refill: Least modulus of a chamber that oil flows into [Pa].

    Returns:
        ``(dp1/dt, dp2/dt)`` [Pa/s].
    """
    q_int = c_ip * (p_1 - p_2)
    n1 = q_1 - area * v - q_int - c_ep * p_1
    n2 = -q_2 + area * v + q_int - c_ep * p_2
    if n1 > 0.0 and beta_1 < beta_refill:
        beta_1 = beta_refill
    if n2 > 0.0 and beta_2 < beta_refill:
        beta_2 = beta_refill
    return beta_1 / v_1 * n1, beta_2 / v_2 * n2


def spool_acceleration(
    x_v: float, v_v: float, u: float, k_axv: float, omega: float, zeta: float
) -> float:
    """Servo-valve spool as a second-order lag of the command [m/s^2].

    ``x_v'' = omega^2 (K_axv U_s - x_v) - 2 zeta omega x_v'``.

    Args:
        x_v: Spool position [m].
        v_v: Spool velocity [m/s].
        u: Command voltage ``U_s`` [V].
        k_axv: Valve gain [m/V].
        omega: Valve natural frequency [rad/s].
        zeta: Valve damping ratio [-].

    Returns:
        Spool acceleration [m/s^2].
    """
    return omega * omega * (k_axv * u - x_v) - 2.0 * zeta * omega * v_v


def friction_force(
    v: float, f_coulomb: float, f_static: float, v_stribeck: float, b_p: float, v_smooth: float
) -> float:
    """Static smoothed friction curve: Stribeck curve plus viscous term [N], opposing ``v``.

    ``F_f = (F_c + (F_s - F_c) exp(-(v / v_s)^2)) tanh(v / v_smooth) + B_p v``.
    The ``tanh`` replaces the sign function so the force is continuous at
    ``v = 0``; ``v_smooth`` sets how stiff that region is (its slope there,
    ``F_s / v_smooth + B_p``, acts as a damper). This is the controllers'
    friction model (the observer's, `controllers.observer`); the plant uses the
    LuGre model of `legsim.hydraulics.friction`, whose slope near zero speed
    is ``B_p`` alone.

    Args:
        v: Piston velocity [m/s].
        f_coulomb: Coulomb friction ``F_c`` [N].
        f_static: Break-away (static) friction ``F_s`` [N], >= ``F_c``.
        v_stribeck: Stribeck velocity ``v_s`` [m/s].
        b_p: Viscous damping coefficient ``B_p`` [N s/m].
        v_smooth: Velocity scale of the regularised sign [m/s].

    Returns:
        The friction force [N], with the sign of ``v``.
    """
    r = v / v_stribeck
    return (f_coulomb + (f_static - f_coulomb) * math.exp(-r * r)) * math.tanh(
        v / v_smooth
    ) + b_p * v


def end_stop_force(x: float, v: float, stroke: float, k_stop: float, c_stop: float) -> float:
    """Contact force of the cylinder's end stops [N], positive extending.

    A stiff spring-damper acts beyond 0 and beyond the stroke; the damper
    only resists penetration and never pulls the piston into the stop.

    Args:
        x: Piston position [m].
        v: Piston velocity [m/s].
        stroke: Stroke ``L`` [m].
        k_stop: End-stop stiffness [N/m].
        c_stop: End-stop damping [N s/m].

    Returns:
        The end-stop force on the piston [N].
    """
    if x < 0.0:
        f = -k_stop * x - c_stop * v
        return f if f > 0.0 else 0.0
    if x > stroke:
        f = -k_stop * (x - stroke) - c_stop * v
        return f if f < 0.0 else 0.0
    return 0.0
