"""The shared event scan (workbench/kernels/events.py) on a toy problem: x' = 1 with the
switch event g = x - 1 (> 0: the discrete state must change).

A step that ends exactly on the root leaves g = 0, not yet > 0; the next step must put the
change where it starts (tau = 0), not at its own end a whole step late. This is what an
RK4 restart pair aimed at an event does (nbody-rk4: two equal steps to the event), and it
once delayed a fixed-angle change by a step (tests/dynamics/test_integrators_agree.py).
"""

import numpy as np
from numba import njit

from workbench.kernels import events as E
from workbench.kernels.layout import EV_SWITCH, NY
from workbench.kernels.rk4_nbody import RK4_A, RK4_B, RK4_C
from workbench.kernels.signatures import EVENT, RHS, FunctionHandle


@njit(RHS)
def _rhs(t, y, p, d, k, dy, w):
    for i in range(dy.shape[0]):
        dy[i] = 0.0
    dy[0] = 1.0


@njit(EVENT)
def _event(j, t, y, p, d, w):
    return y[0] - 1.0


RHS_H = FunctionHandle(_rhs, RHS)
EVENT_H = FunctionHandle(_event, EVENT)


def scan(x0, h, g_start):
    y = np.zeros(NY)
    y[0] = x0
    y_new = y.copy()
    y_new[0] = x0 + h
    f0 = np.zeros(NY)
    f0[0] = 1.0
    args = dict(p=np.zeros(4), d=np.zeros(2, dtype=np.int64), w=np.zeros(8))
    g_prev, g_new = np.array([g_start]), np.zeros(1)
    hit, tau = E.scan(RHS_H, EVENT_H, 0.0, y, f0, h, h, y_new, args["p"], args["d"], args["w"], 1,
                      np.array([EV_SWITCH]), np.array([0]), np.array([-1]), g_prev, g_new,
                      RK4_A, RK4_C, RK4_B, np.zeros((4, NY)), np.zeros(NY), np.zeros(NY))
    return hit, tau


def test_a_crossing_inside_the_step_is_located():
    hit, tau = scan(0.5, 1.0, -0.5)
    assert hit == 0 and abs(tau - 0.5) < 1e-12  # x = 1 at 0.5 of the step


def test_a_step_that_started_on_the_root_switches_at_its_start():
    hit, tau = scan(1.0, 1.0, 0.0)  # the previous step ended with g exactly 0
    assert hit == 0 and tau == 0.0


def test_no_switch_while_g_stays_negative():
    hit, _ = scan(0.0, 0.5, -1.0)
    assert hit == E.NO_EVENT
