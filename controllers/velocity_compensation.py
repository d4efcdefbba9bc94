"""The velocity compensation's low-pass: why a lagging velocity pumps a light load, and the rule.

The force loop's velocity compensation (`controllers.force_tracking`) opens
the valve for the flow ``A_p v_m`` the moving piston displaces, so that the
oil column's natural velocity feedback ``-k_h v_p`` drops out of the force
dynamics. The valve delivers it through its own dynamics and the loop's
delays, and ``v_m`` itself lags ``v_p``: the path from the piston velocity
to the flow it asks for, per unit of the no-load flow gain, is::

    L(s) = G_v(s) ZOH(s) e^{-s n T} H_v(s) LP_c(s)
    H_v(s) = (1 - e^{-sT}) / (sT) / (1 + s / (2 pi f_v))    differentiated, low-passed (lab)
           = 1                                             velocity read directly (f_v = 0)
    LP_c(s) = 1 / (1 + s / (2 pi f_c))                     the compensation's own low-pass

(``G_v`` the servo valve, ``ZOH`` the command's hold over the period ``T``,
``n`` samples of I/O delay). The force is then, linearised about the null,
``F' = -k_h (1 - L) v_p - w_l F + ...``, with ``w_l`` the leakage pole
(`controllers.force_calibration.leakage_pole`). On a free mass ``m`` (a leg
in the air) ``m v_p' = F``, so the oil-column mode obeys::

    m s^2 + m w_l s + k_h (1 - L(s)) = 0

At a root ``s = j w`` the real part gives ``m w^2 = k_h (1 - Re L)`` and the
imaginary part the net damping ``m w_l w - k_h Im L``: the mode is damped as
long as, at the root's frequency, ::

    rho(w) = w Im L(j w) / (1 - Re L(j w))  <  w_l

``rho`` does not depend on the mass or the oil stiffness: ``max_w rho`` is
the most damping [1/s] the compensation drains from the oil-column mode of
any load, and ``w_l`` what the leakage gives it. ``Im L > 0`` once the path
lags more than 180 deg: with the lab sensors (one sample late, the velocity
differentiated and low-passed at 100 Hz) that happens from about 86 Hz, near
a light leg's oil-column resonance, and ``max rho`` = 223 1/s at 135 Hz
against ``w_l`` = 32 1/s for the leg's HDU: the swing in the air of
`docs/leg_schools.md` (120 Hz in the simulation). With the ideal sensors
(no delay, the plant's velocity) ``max rho`` = 91 1/s at 390 Hz, where no leg
mass resonates.

**The rule** (`compensation_cutoff`): ``f_c`` is the largest cut-off for which
``max_w rho <= w_l``: the compensation never removes more damping from the
oil column of any load than the leakage alone gives it (friction and the
impedance's damping are the margin). It is computed on the controller's
model for the sensing the loop is designed for (``design_delay``,
``design_velocity_filter``, which follows the sensors): 8.5 Hz for the leg's
HDU and 16.7 Hz for the bench's under the lab sensors. A velocity read
directly (the ideal sensors) gets no filter: its path lags only by the valve
and the delay, and its drain peaks above 200 Hz (91 1/s at 390 Hz without
delay, 247 1/s at 219 Hz with one sample), above the oil-column frequency of
the loads of both rigs (the leg's links: 50-130 Hz), so the rule, which
asks it of any load, would be needlessly strict there.
Below ``f_c`` the compensation acts fully; the force loop (crossover
22 Hz) sees part of ``-k_h v_p`` again above it, and that lag costs a loaded
HDU's slow modes: on the bench (the rod held by the load HDU) the lab release
of Fig. 19 set 2 (K = 2e6 N/m, D = 1e5 N s/m) becomes a limit cycle with the
16.7 Hz low-pass (as without compensation), and the leg on the ground rings
at 10 Hz for 0.3 s after a landing (foot-force std 19 N against 4.5 N). So
the low-pass is used where the rule's premise holds, a free load: on the leg
(``compensation_lowpass``, the leg's default) while the measured foot force
is below ``leg.liftoff_force`` (`controllers.leg.LegController`); the bench
keeps the unfiltered compensation. The filter is the hardware
practice of compensating only in the band the velocity estimate is good
for; the criterion and its numbers are ours.
"""

from __future__ import annotations

import math

import numpy as np

from controllers.force_calibration import leakage_pole
from legsim.hydraulics.params import HduParams


def path_response(model: HduParams, dt: float, delay_samples: int, velocity_filter_hz: float,
                  cutoff_hz: float, w: np.ndarray) -> np.ndarray:
    """``L(j w)`` of the module docstring [-].

    Args:
        model: The controller's model of its HDU (valve frequency and damping).
        dt: Control period [s].
        delay_samples: I/O delay [samples].
        velocity_filter_hz: Low-pass of the differentiated velocity [Hz]; 0: the velocity
            read directly (no difference, no filter).
        cutoff_hz: The compensation's own low-pass [Hz]; ``inf``: none.
        w: Angular frequencies [rad/s].
    """
    s = 1j * np.asarray(w, dtype=float)
    wv, z = model.valve_omega, model.valve_damping
    zoh = (1.0 - np.exp(-s * dt)) / (s * dt)
    out = wv**2 / (s**2 + 2.0 * z * wv * s + wv**2) * zoh * np.exp(-s * delay_samples * dt)
    if velocity_filter_hz > 0.0:
        out = out * zoh / (1.0 + s / (2.0 * math.pi * velocity_filter_hz))
    if math.isfinite(cutoff_hz):
        out = out / (1.0 + s / (2.0 * math.pi * cutoff_hz))
    return out


def damping_drain(model: HduParams, dt: float, delay_samples: int, velocity_filter_hz: float,
                  cutoff_hz: float) -> tuple[float, float]:
    """``max_w rho(w)`` [1/s] and its frequency [Hz], up to the Nyquist frequency."""
    w = np.logspace(0.0, math.log10(math.pi / dt), 4000)
    L = path_response(model, dt, delay_samples, velocity_filter_hz, cutoff_hz, w)
    rho = w * L.imag / (1.0 - L.real)
    i = int(np.argmax(rho))
    return float(rho[i]), float(w[i] / (2.0 * math.pi))


def compensation_cutoff(model: HduParams, dt: float, delay_samples: int,
                        velocity_filter_hz: float) -> float:
    """The rule: the largest ``f_c`` [Hz] with ``max rho <= w_l`` (module docstring).

    ``inf`` for a velocity read directly (``velocity_filter_hz = 0``: see the module
    docstring) or if the unfiltered path already satisfies it; else found by bisection
    in ``log f_c`` between 0.01 Hz and the Nyquist frequency (``max rho`` grows with
    ``f_c``).
    """
    if velocity_filter_hz <= 0.0:
        return math.inf
    w_l = leakage_pole(model)

    def drain(fc: float) -> float:
        return damping_drain(model, dt, delay_samples, velocity_filter_hz, fc)[0]

    if drain(math.inf) <= w_l:
        return math.inf
    lo, hi = math.log(0.01), math.log(0.5 / dt)
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if drain(math.exp(mid)) <= w_l else (lo, mid)
    return math.exp(lo)
