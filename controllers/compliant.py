"""The paper's controllers as one composition: observer, outer law, inner loop, feedforward.

Every sample (Figs. 12, 13, 15, 18)::

    p_hat = observer(x_p, v_p, F)                          eqs. (14)-(17)
    x_D   = law(x_r, x_p, v_p, F)                          Figs. 1, 13, 15, 18
    U_pos = K_p K_x (x_D - x_p)                            Fig. 3
    U_s   = U_pos + U_ff(F, F_f(v_p), p_hat, U_pos)        eq. (19), if enabled
                  + dU_s(v_p, p_hat)                       eqs. (30)-(34), if enabled

limited to the command range. The modes of ``controller.mode`` are
different compositions of these parts (`controllers.factories`).
"""

from __future__ import annotations

from controllers.base import Controller
from controllers.damping import LiteralDamping
from controllers.feedforward import LoadFeedforward
from controllers.laws import DisplacementLaw
from controllers.observer import LoadPressureObserver
from controllers.position import PositionConfig


class CompliantController(Controller):
    """Position loop around a desired-displacement law, with the paper's compensations.

    Attributes:
        position: Inner-loop gains.
        observer: The load-pressure observer (always runs; ``p_L_hat`` is recorded).
        law: The outer law giving ``x_D``.
        feedforward: Eq. (19), or None.
        correction: The literal damping law's ``dU_s``, or None.
    """

    def __init__(self, position: PositionConfig, observer: LoadPressureObserver,
                 law: DisplacementLaw, feedforward: LoadFeedforward | None = None,
                 correction: LiteralDamping | None = None):
        self.position = position
        self.observer = observer
        self.law = law
        self.feedforward = feedforward
        self.correction = correction

    def reset(self, x_r: float, x_p: float, v_p: float, F: float) -> None:
        """See `Controller.reset`."""
        self.p_L_hat = self.observer.reset(x_p, v_p, F)
        self.law.reset(x_r, x_p, v_p, F)
        self.x_D = self.law.desired(x_r, x_p, v_p, F)
        self.law.reset(x_r, x_p, v_p, F)
        if self.feedforward is not None:
            self.feedforward.reset()
        if self.correction is not None:
            self.correction.reset()

    def update(self, x_r: float, x_p: float, v_p: float, F: float) -> float:
        """See `Controller.update`."""
        p_hat = self.p_L_hat = self.observer.update(x_p, v_p, F)
        x_d = self.x_D = self.law.desired(x_r, x_p, v_p, F)
        c = self.position
        lim = c.u_max
        u_pos = c.kp * c.kx * (x_d - x_p)
        u_pos = lim if u_pos > lim else (-lim if u_pos < -lim else u_pos)
        u = u_pos
        if self.feedforward is not None:
            u += self.feedforward.update(F, self.observer.friction(v_p), p_hat, u_pos)
        if self.correction is not None:
            u += self.correction.update(v_p, p_hat)
        return lim if u > lim else (-lim if u < -lim else u)
