"""Adaptive embedded explicit Runge-Kutta integration, compiled and physics-free.

One loop serves every embedded pair given by its tableau (:mod:`workbench.kernels.tableaus`):
Dormand and Prince's DOP853 (order 8 with the 5th- and 3rd-order error estimators
combined as in Hairer's code) and Prince and Dormand's RK8(7)13M. The error of a step is
measured per physical vector, like NBODY's eq. (107): each component of a group
(position, velocity, ..., declared by the formulation) is scaled by
``atol + rtol * max(|y_g|, |y_g,new|)`` with |y_g| the group's magnitude, so that a
component passing through zero does not force small steps; the norm is the RMS over the
tested components. Sensitivity columns ride on the state's steps outside the error test
unless ``sens_in_error``.

Step control (Hairer, Norsett and Wanner, Solving ODEs I, sec. II.4): after a step with
error norm err <= 1 the next is ``h * min(10, max(0.2, 0.9 err^(-1/(q+1))))``, after a
rejected one ``h * max(0.2, 0.9 err^(-1/(q+1)))`` and no growth on the next acceptance;
q + 1 is ``err_exponent``. With ``h = 0`` on entry the first step is Hairer's estimate
(two extra right-hand-side evaluations).

Events go through :mod:`workbench.kernels.events` (the locator re-steps with this
tableau's propagating weights); a switch recomputes f at the event point and goes on
with the current step size.
"""

import math

import numpy as np
from numba import njit, types

from . import events as E
from .layout import (C_CUTS, C_FEV, C_STEPS, DONE, EVENT, F_H, F_T, FAILED, MAX_STEPS, NY, REC_END, REC_EVENT,
                     REC_PRINT, REC_START, REC_STEP)
from .signatures import apply_value, event_gradient_value, event_value, rhs_value


@njit(cache=True, error_model="numpy")
def _stages(rhs, t, y, h, p, d, k, w, n, A, c, K, tmp):
    """Stages 1.. of a step from (t, y) with K[0] = f(t, y) given."""
    s = c.shape[0]
    for st in range(1, s):
        for i in range(n):
            acc = 0.0
            for j in range(st):
                a = A[st, j]
                if a != 0.0:
                    acc += a * K[j, i]
            tmp[i] = y[i] + h * acc
        rhs(t + c[st] * h, tmp, p, d, k, K[st], w)


@njit(cache=True, error_model="numpy")
def _combine(y, h, b, K, n, out):
    s = b.shape[0]
    for i in range(n):
        acc = 0.0
        for j in range(s):
            if b[j] != 0.0:
                acc += b[j] * K[j, i]
        out[i] = y[i] + h * acc


@njit(cache=True, error_model="numpy")
def _scales(y, ynew, n_err, grp_start, grp_len, rtol, atol, sc):
    """Per-component error scale: atol + rtol max(|y_g|, |y_g,new|) of its group (0: not tested)."""
    for i in range(n_err):
        sc[i] = 0.0
    for base in range(0, n_err, NY):
        for g in range(grp_start.shape[0]):
            s0 = base + grp_start[g]
            m = grp_len[g]
            a = 0.0
            bnew = 0.0
            for i in range(s0, s0 + m):
                a += y[i] * y[i]
                bnew += ynew[i] * ynew[i]
            s = atol + rtol * math.sqrt(max(a, bnew))
            for i in range(s0, s0 + m):
                sc[i] = s


@njit(cache=True, error_model="numpy")
def _error_norm(h, K, e5, e3, n_err, sc):
    """RMS error norm of the step: h sum_j e5_j K_j scaled; with an e3 estimator (DOP853)
    the combination err5^2 / sqrt(err5^2 + 0.01 err3^2) of Hairer's code."""
    s5 = 0.0
    s3 = 0.0
    m = 0
    ns = e5.shape[0]
    use3 = e3.shape[0] > 0
    for i in range(n_err):
        if sc[i] <= 0.0:
            continue
        m += 1
        a5 = 0.0
        a3 = 0.0
        for j in range(ns):
            a5 += e5[j] * K[j, i]
            if use3:
                a3 += e3[j] * K[j, i]
        a5 /= sc[i]
        s5 += a5 * a5
        if use3:
            a3 /= sc[i]
            s3 += a3 * a3
    if m == 0:
        return 0.0
    if use3:
        if s5 == 0.0 and s3 == 0.0:
            return 0.0
        return abs(h) * s5 / math.sqrt((s5 + 0.01 * s3) * m)
    return abs(h) * math.sqrt(s5 / m)


_SIG = types.int64(
    types.int64[::1],  # the addresses of rhs, event, apply, event_gradient (signatures.addresses)
    types.int64[::1], types.int64[::1], types.int64[::1],  # ev_kind, ev_dir, ev_enable
    types.float64[::1], types.float64, types.float64, types.float64[::1], types.int64[::1],  # y t t_end p d
    types.int64, types.float64[::1], types.int64[::1], types.int64[::1], types.int64,  # k w groups sens
    types.float64[:, ::1], types.float64[::1], types.float64[::1], types.float64[::1], types.float64[::1],
    types.float64,  # A c b e5 e3 err_exponent
    types.float64, types.float64, types.int64, types.float64, types.float64,  # rtol atol steps print
    types.float64[::1], types.float64[:, ::1], types.int64[:, ::1], types.int64[:, ::1],
    types.float64[::1], types.int64[::1], types.float64[::1])


def _integrate(fp, ev_kind, ev_dir, ev_enable,
              y, t, t_end, p, d, k, w, grp_start, grp_len, sens_in_error,
              A, c, b, e5, e3, err_exponent,
              rtol, atol, max_steps, print_dt, t_print,
              rec_t, rec_y, rec_d, rec_i, rec_h, counters, floats):
    """Integrate from t to t_end, or to the first stop event, with the pair (A, c, b; e5,
    e3). ``e5`` has one more entry than ``b``: its last weight multiplies f(t + h, y_new).
    The arguments and the return value are those of :func:`workbench.kernels.rk4_nbody.integrate`."""
    rhs = rhs_value(fp[0], fp[1])
    event = event_value(fp[2], fp[3])
    apply = apply_value(fp[4], fp[5])
    event_gradient = event_gradient_value(fp[6], fp[7])
    n = NY * (1 + k)
    n_err = n if sens_in_error else NY
    s = c.shape[0]
    K = np.empty((s + 1, n))
    tmp = np.empty(n)
    ynew = np.empty(n)
    sc = np.empty(n_err)
    nev = ev_kind.shape[0]
    g_prev = np.zeros(max(nev, 1))
    g_new = np.zeros(max(nev, 1))
    KS = np.empty((s, NY))
    ytmp = np.empty(NY)
    yt = np.empty(NY)
    grad = np.empty(NY + 1)  # dg/dy and dg/dt
    fplus = np.empty(NY)
    fcur = np.empty(n)

    rhs(t, y, p, d, k, fcur, w)
    counters[C_FEV] += 1
    h = floats[F_H]
    if not h > 0.0:
        # Hairer's starting step (Solving ODEs I, sec. II.4)
        _scales(y, y, n_err, grp_start, grp_len, rtol, atol, sc)
        d0 = 0.0
        d1 = 0.0
        m = 0
        for i in range(n_err):
            if sc[i] > 0.0:
                d0 += (y[i] / sc[i]) ** 2
                d1 += (fcur[i] / sc[i]) ** 2
                m += 1
        d0 = math.sqrt(d0 / max(m, 1))
        d1 = math.sqrt(d1 / max(m, 1))
        h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
        h0 = min(h0, t_end - t)
        for i in range(n):
            tmp[i] = y[i] + h0 * fcur[i]
        rhs(t + h0, tmp, p, d, k, K[0], w)
        counters[C_FEV] += 1
        d2 = 0.0
        for i in range(n_err):
            if sc[i] > 0.0:
                d2 += ((K[0, i] - fcur[i]) / sc[i]) ** 2
        d2 = math.sqrt(d2 / max(m, 1)) / h0
        if max(d1, d2) <= 1e-15:
            h1 = max(1e-6, h0 * 1e-3)
        else:
            h1 = (0.01 / max(d1, d2)) ** err_exponent
        h = min(100.0 * h0, h1)
    E.record(rec_t, rec_y, rec_d, rec_i, rec_h, counters, t, y, d, REC_START, E.NO_EVENT, h)
    E.refresh(event, t, y, p, d, w, nev, ev_enable, g_prev)
    rejected = False
    while True:
        floats[F_T] = t
        floats[F_H] = h
        remaining = t_end - t
        if remaining <= 1e-12 * max(abs(t_end), 1.0):
            return DONE
        if counters[C_STEPS] >= max_steps:
            return MAX_STEPS
        hs = h
        kind = REC_STEP
        if hs >= remaining * (1.0 - 1e-12):
            hs = remaining
            kind = REC_END
        if print_dt > 0.0 and t_print - t <= 1e-12 * max(abs(t), 1.0):
            t_print += print_dt  # reached already (an event ended on it): a cut here would vanish
        if print_dt > 0.0 and t + hs > t_print * (1.0 + 1e-15):
            if t_print - t < hs:
                hs = t_print - t
                kind = REC_PRINT
        elif print_dt > 0.0 and kind == REC_STEP and t + hs >= t_print * (1.0 - 1e-15):
            kind = REC_PRINT  # the step lands on the print time itself (it was taken for a step)
        if not (hs > 1e-12 * max(abs(t), 1.0)) or not math.isfinite(hs):
            return FAILED
        for i in range(n):
            K[0, i] = fcur[i]
        _stages(rhs, t, y, hs, p, d, k, w, n, A, c, K, tmp)
        _combine(y, hs, b, K, n, ynew)
        rhs(t + hs, ynew, p, d, k, K[s], w)
        counters[C_FEV] += s
        total = 0.0
        for i in range(NY):
            total += ynew[i]
        if not math.isfinite(total):
            counters[C_CUTS] += 1
            h = 0.25 * hs
            rejected = True
            continue
        _scales(y, ynew, n_err, grp_start, grp_len, rtol, atol, sc)
        err = _error_norm(hs, K, e5, e3, n_err, sc)
        if err > 1.0:
            counters[C_CUTS] += 1
            h = hs * max(0.2, 0.9 * err ** (-err_exponent))
            rejected = True
            continue
        # accepted: the first event on (t, t + hs]
        t_new = t + hs
        hit, tau = E.scan(rhs, event, t, y, fcur, hs, t_new, ynew, p, d, w, nev, ev_kind, ev_dir,
                          ev_enable, g_prev, g_new, A, c, b, KS, ytmp, yt)
        if hit != E.NO_EVENT and tau < hs * (1.0 - 1e-13):
            # the full vector to the event with the same tableau
            _stages(rhs, t, y, tau, p, d, k, w, n, A, c, K, tmp)
            _combine(y, tau, b, K, n, ynew)
            rhs(t + tau, ynew, p, d, k, K[s], w)
            counters[C_FEV] += s
            t_new = t + tau
            kind = REC_EVENT
        elif hit != E.NO_EVENT:
            kind = REC_EVENT
        t_prev = t
        for i in range(n):
            y[i] = ynew[i]
            fcur[i] = K[s, i]
        step = t_new - t
        t = t_new
        counters[C_STEPS] += 1
        if kind == REC_PRINT:
            t_print += print_dt
        if E.run_counters(apply, event, t_prev, g_prev, t, y, p, d, w, nev, ev_kind, ev_dir, ev_enable, g_new,
                          hit == E.NO_EVENT):
            rhs(t, y, p, d, k, fcur, w)
            counters[C_FEV] += 1
        # the next step size (from the error of the full step)
        if err == 0.0:
            fac = 10.0
        else:
            fac = min(10.0, max(0.2, 0.9 * err ** (-err_exponent)))
        if rejected:
            fac = min(fac, 1.0)
        rejected = False
        if kind == REC_STEP:
            h = hs * fac
        if hit != E.NO_EVENT:
            floats[F_H] = h
            if E.end_step_at_event(hit, ev_kind, rhs, apply, event_gradient, t, y, p, d, w, k, fcur, grad, fplus,
                                   rec_t, rec_y, rec_d, rec_i, rec_h, counters, floats, step):
                return EVENT
            E.refresh(event, t, y, p, d, w, nev, ev_enable, g_prev)
            continue
        for j in range(nev):
            g_prev[j] = g_new[j]
        E.record(rec_t, rec_y, rec_d, rec_i, rec_h, counters, t, y, d, kind, E.NO_EVENT, step)


_COMPILED = []


def integrate(*args):
    """The compiled integrator (explicit signature, numba's disk cache), compiled on first
    use; the arguments are those of :func:`_integrate`."""
    if not _COMPILED:
        _COMPILED.append(njit(_SIG, cache=True, error_model="numpy")(_integrate))
    return _COMPILED[0](*args)
