"""MAESTRO's TWELVE as an engine integrator: the 12th-order summed Adams predictor-corrector
on the whole integrated vector, with the Sarafyan RK7 start-up, compiled and physics-free
(CR-132910 l. 8858-8978; the first-derivative form, NK = 6, of :mod:`.multistep`).

Fixed step ``h``, or MAESTRO's compute-interval table (TCOMP/DELT, TIMEC l. 8314-8385):
the step DELT(i) while TCOMP(i-1) <= t < TCOMP(i), each TCOMP reached exactly by an RK7
step. A start-up (MAESTRO's KDIS = 1) at the segment's start, at every table switch and
after every located event: 18 RK7 steps of h/2 give the ten back values f_0..f_9 (the event scan and
the print records run on these steps as in :mod:`.erk`); the first sum from the
Adams-Moulton corrector at the tenth point. Each multistep step: the Adams-Bashforth
prediction, evaluation, the Adams-Moulton correction, repeated while the correction moves
the state by more than ``tol`` relative (at most ``iterations`` times, MAESTRO: 3).
Events are scanned after each step on the step's own RK7 re-step from its start
(:func:`.events.scan` with the Sarafyan tableau); at an event the state is carried to it
by RK7, the event taken, and the back values started again. Print times and the
segment's end are reached by one RK7 step from the last multistep point (MAESTRO:
interpolation on back values and TF as a discontinuity). The arguments and return value
are those of :func:`.rk4_nbody.integrate` (with ``h``, ``tol`` and ``iterations``).
"""

import math

import numpy as np
from numba import njit, types

from . import events as E
from .erk import _combine, _stages
from .layout import (C_FEV, C_STEPS, DONE, EVENT, F_H, F_T, FAILED, MAX_STEPS, NY, REC_END, REC_EVENT, REC_PRINT,
                     REC_START, REC_STEP)
from .multistep import ALPHA_STAR, BETA_STAR, NBACK
from .signatures import apply_value, event_gradient_value, event_value, rhs_value
from .tableaus import SARAFYAN_A, SARAFYAN_B, SARAFYAN_C

_SIG = types.int64(
    types.int64[::1], types.int64[::1], types.int64[::1], types.int64[::1],
    types.float64[::1], types.float64, types.float64, types.float64[::1], types.int64[::1],
    types.int64, types.float64[::1],
    types.float64, types.float64[::1], types.float64[::1],  # h, the compute-interval table
    types.float64, types.int64, types.int64, types.float64, types.float64,  # tol iter steps print
    types.float64[::1], types.float64[:, ::1], types.int64[:, ::1], types.int64[:, ::1],
    types.float64[::1], types.int64[::1], types.float64[::1])


def _integrate(fp, ev_kind, ev_dir, ev_enable, y, t, t_end, p, d, k, w,
               h, tcomp, delt, tol, iterations, max_steps, print_dt, t_print,
               rec_t, rec_y, rec_d, rec_i, rec_h, counters, floats):
    rhs = rhs_value(fp[0], fp[1])
    event = event_value(fp[2], fp[3])
    apply = apply_value(fp[4], fp[5])
    event_gradient = event_gradient_value(fp[6], fp[7])
    A, c, b = SARAFYAN_A, SARAFYAN_C, SARAFYAN_B
    n = NY * (1 + k)
    s = c.shape[0]
    K = np.empty((s + 1, n))
    tmp = np.empty(n)
    ynew = np.empty(n)
    yrk = np.empty(n)
    nev = ev_kind.shape[0]
    g_prev = np.zeros(max(nev, 1))
    g_new = np.zeros(max(nev, 1))
    KS = np.empty((s, NY))
    ytmp = np.empty(NY)
    yt = np.empty(NY)
    grad = np.empty(NY + 1)
    fplus = np.empty(NY)
    fcur = np.empty(n)
    F = np.empty((NBACK, n))
    IS = np.empty(n)
    fn = np.empty(n)

    rhs(t, y, p, d, k, fcur, w)
    counters[C_FEV] += 1
    E.record(rec_t, rec_y, rec_d, rec_i, rec_h, counters, t, y, d, REC_START, E.NO_EVENT, h)
    E.refresh(event, t, y, p, d, w, nev, ev_enable, g_prev)
    back = 0  # back values held since the last (re)start; the start-up's RK7 fills them
    half = 0  # half steps taken towards the next back value
    # the compute-interval table (TIMEC): DELT(i) while TCOMP(i-1) <= t < TCOMP(i); an empty
    # table keeps h. Each switch is reached exactly (an RK7 step) and restarts the back values.
    ntab = tcomp.shape[0]
    row = 0
    while row < ntab - 1 and t >= tcomp[row] - 1e-12 * max(abs(t), 1.0):
        row += 1
    if ntab > 0:
        h = delt[row]
    for i in range(n):
        F[0, i] = fcur[i]
    back = 1
    while True:
        if row < ntab - 1 and t >= tcomp[row] - 1e-12 * max(abs(t), 1.0):
            while row < ntab - 1 and t >= tcomp[row] - 1e-12 * max(abs(t), 1.0):
                row += 1
            h = delt[row]
            for i in range(n):  # a new compute interval: start the back values again (KDIS = 1)
                F[0, i] = fcur[i]
            back, half = 1, 0
        floats[F_T] = t
        floats[F_H] = h
        remaining = t_end - t
        if remaining <= 1e-12 * max(abs(t_end), 1.0):
            return DONE
        if counters[C_STEPS] >= max_steps:
            return MAX_STEPS
        multistep = back == NBACK
        hs = h if multistep else 0.5 * h
        kind = REC_STEP
        exact = False  # a step off the grid (print, end): by RK7, the back values kept
        if hs >= remaining * (1.0 - 1e-12):
            hs = remaining
            kind = REC_END
            exact = True
        switch = False
        if row < ntab - 1 and tcomp[row] - t < hs and tcomp[row] < t_end:
            hs = tcomp[row] - t
            kind = REC_STEP
            exact = True
            switch = True
        if print_dt > 0.0 and t_print - t <= 1e-9 * max(abs(t), 1.0):
            t_print += print_dt  # a print time on the step grid: the step's record is the print
        if print_dt > 0.0 and t + hs > t_print * (1.0 + 1e-15) and t_print - t < hs:
            hs = t_print - t
            kind = REC_PRINT
            exact = True
            switch = False
        if not (hs > 1e-12 * max(abs(t), 1.0)) or not math.isfinite(hs):
            return FAILED
        if multistep and not exact:
            for i in range(n):  # Adams-Bashforth: f_k .. f_{k-9}
                acc = 0.0
                for j in range(NBACK):
                    acc += ALPHA_STAR[j] * F[NBACK - 1 - j, i]
                ynew[i] = hs * (IS[i] + acc)
            for it in range(iterations):
                rhs(t + hs, ynew, p, d, k, fn, w)
                counters[C_FEV] += 1
                moved = 0.0
                scale = 0.0
                for i in range(n):  # Adams-Moulton: f_{k+1} .. f_{k-8}
                    acc = BETA_STAR[0] * fn[i]
                    for j in range(1, NBACK):
                        acc += BETA_STAR[j] * F[NBACK - j, i]
                    yc = hs * (IS[i] + acc)
                    moved = max(moved, abs(yc - ynew[i]))
                    scale = max(scale, abs(yc))
                    ynew[i] = yc
                if moved <= tol * scale:
                    break
            rhs(t + hs, ynew, p, d, k, fn, w)
            counters[C_FEV] += 1
        else:
            for i in range(n):
                K[0, i] = fcur[i]
            _stages(rhs, t, y, hs, p, d, k, w, n, A, c, K, tmp)
            _combine(y, hs, b, K, n, ynew)
            rhs(t + hs, ynew, p, d, k, fn, w)
            counters[C_FEV] += s
        total = 0.0
        for i in range(NY):
            total += ynew[i]
        if not math.isfinite(total):
            return FAILED
        t_new = t + hs
        hit, tau = E.scan(rhs, event, t, y, fcur, hs, t_new, ynew, p, d, w, nev, ev_kind, ev_dir,
                          ev_enable, g_prev, g_new, A, c, b, KS, ytmp, yt)
        if hit != E.NO_EVENT and tau < hs * (1.0 - 1e-13):
            for i in range(n):
                K[0, i] = fcur[i]
            _stages(rhs, t, y, tau, p, d, k, w, n, A, c, K, tmp)
            _combine(y, tau, b, K, n, ynew)
            rhs(t + tau, ynew, p, d, k, fn, w)
            counters[C_FEV] += s
            t_new = t + tau
            kind = REC_EVENT
            exact = True
        elif hit != E.NO_EVENT:
            kind = REC_EVENT
        t_prev = t
        step = t_new - t
        if exact and not switch and kind != REC_EVENT:
            # a print or the end: record the RK7 point, keep integrating from the grid point
            for i in range(n):
                yrk[i] = ynew[i]
            counters[C_STEPS] += 1
            E.record(rec_t, rec_y, rec_d, rec_i, rec_h, counters, t_new, yrk, d, kind, E.NO_EVENT, step)
            if kind == REC_PRINT:
                t_print += print_dt
                continue
            for i in range(n):
                y[i] = yrk[i]
            t = t_new
            continue
        for i in range(n):
            y[i] = ynew[i]
            fcur[i] = fn[i]
        t = t_new
        counters[C_STEPS] += 1
        if E.run_counters(apply, event, t_prev, g_prev, t, y, p, d, w, nev, ev_kind, ev_dir, ev_enable, g_new,
                          hit == E.NO_EVENT):
            rhs(t, y, p, d, k, fcur, w)
            counters[C_FEV] += 1
        if hit != E.NO_EVENT:
            floats[F_H] = h
            if E.end_step_at_event(hit, ev_kind, rhs, apply, event_gradient, t, y, p, d, w, k, fcur, grad, fplus,
                                   rec_t, rec_y, rec_d, rec_i, rec_h, counters, floats, step):
                return EVENT
            E.refresh(event, t, y, p, d, w, nev, ev_enable, g_prev)
            for i in range(n):  # a discontinuity: start the back values again (KDIS = 1)
                F[0, i] = fcur[i]
            back, half = 1, 0
            continue
        for j in range(nev):
            g_prev[j] = g_new[j]
        if switch:  # on a compute-interval switch: the loop's head takes the next step and restarts
            E.record(rec_t, rec_y, rec_d, rec_i, rec_h, counters, t, y, d, REC_STEP, E.NO_EVENT, step)
            continue
        if multistep:
            for j in range(NBACK - 1):
                for i in range(n):
                    F[j, i] = F[j + 1, i]
            for i in range(n):
                F[NBACK - 1, i] = fcur[i]
                IS[i] += fcur[i]
        else:
            half += 1
            if half == 2:
                half = 0
                for i in range(n):
                    F[back, i] = fcur[i]
                back += 1
                if back == NBACK:  # the first sum from the corrector at the tenth point
                    for i in range(n):
                        acc = 0.0
                        for j in range(NBACK):
                            acc += BETA_STAR[j] * F[NBACK - 1 - j, i]
                        IS[i] = y[i] / h - acc + F[NBACK - 1, i]
        E.record(rec_t, rec_y, rec_d, rec_i, rec_h, counters, t, y, d, kind, E.NO_EVENT, step)


_COMPILED = []


def integrate(*args):
    """The compiled integrator (explicit signature, numba's disk cache), compiled on first use."""
    if not _COMPILED:
        _COMPILED.append(njit(_SIG, cache=True, error_model="numpy")(_integrate))
    return _COMPILED[0](*args)
