import numpy as np

from legsim.params import HduParams
from legsim.stall import STALL_MIN_DURATION_S, find_stalls, stall_speed


def test_stall_threshold_is_derived_from_the_no_load_speed():
    p = HduParams()
    assert stall_speed(p) == 0.3 * p.no_load_speed
    assert 0.3 < stall_speed(p) < 0.4  # 0.36 m/s for the default HDU


def test_short_spring_back_is_not_a_stall_but_a_sustained_runaway_is():
    p = HduParams()
    t = np.arange(0, 0.2, 1e-3)
    vs = stall_speed(p)
    v = np.zeros_like(t)
    v[10:20] = 2 * vs  # 10 ms burst: the oil springing back
    v[100:150] = -1.5 * vs  # 50 ms runaway
    st = find_stalls(t, v, p)
    assert len(st) == 1
    assert st[0].t_start == t[100] and st[0].duration > STALL_MIN_DURATION_S
    assert st[0].peak_speed == 1.5 * vs
