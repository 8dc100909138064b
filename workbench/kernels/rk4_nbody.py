"""NBODY's fourth-order Runge-Kutta integrator with its step-size controller, physics-free.

TN D-7543, "Integration Method" (l. 892-960):

* RK4 step, eqs. (99)-(100).
* Error model ``delta = Psi(t) h^5`` (101); next step ``ln h_n = (ln dbar - ln Psi_n)/5``
  (102) with ``ln Psi_n`` extrapolated linearly from the two previous steps (103),
  ``ln Psi = ln delta - 5 ln h`` (104).
* ``delta`` is the relative difference between the RK4 increment and the increment of a
  low-order formula built from the derivatives already at hand: the integral of the
  Lagrange quadratic through the last three derivative points (105)-(106) normally,
  Simpson's rule over two equal steps at a (re)start (108); maximum over all variables
  (107).
* A step with ``delta > ERLIMT`` is recomputed with a smaller ``h`` from (104); two
  consecutive failures restart the integration at that time (l. 943-945; the manual's
  "delta_r > delta_limit" there is a misprint for a failed test, inventory sec. 8).
* A step may not exceed 3 times the previous one (l. 956).

Normalisation of eq. (107): the manual divides by ``y_n``. A component that passes
through zero would then force tiny steps, so each component is divided by the magnitude
of the group it belongs to (``grp_start``, ``grp_len``: the formulation's vectors, e.g.
position, velocity, primer, position adjoint, mass, lambda_m). This is the relative error
of each physical vector, which is what the manual's tests ("three or four figures")
measure.

The sensitivity columns are advanced with the state in every step. NBODY's 150 equations
of Example 1 all entered its error test; here they do only with ``sens_in_error`` (the
manual's run counts), and by default ride on the state's steps outside the test, so that
a flight with partials takes the same steps as the same flight without them and Y(X) is
one function.

The integrator knows no physics: it calls the generated right-hand side and the event
functions (:mod:`workbench.kernels.signatures`) and handles events through
:mod:`workbench.kernels.events`. After every located event it restarts (two equal steps
before the next error test), as NBODY does after each trajectory interrupt (l. 962-977).
"""

import math

import numpy as np
from numba import njit, types

from . import events as E
from .layout import (C_CUTS, C_FEV, C_NREC, C_STEPS, DONE, EV_SWITCH, EVENT, F_H, F_T, FAILED, MAX_STEPS, NY,
                     REC_END, REC_EVENT, REC_PRINT, REC_START, REC_STEP, RI_KIND)
from .signatures import apply_value, event_gradient_value, event_value, rhs_value

# the classical RK4 tableau, for the event locator
RK4_A = np.array([[0.0, 0.0, 0.0, 0.0], [0.5, 0.0, 0.0, 0.0], [0.0, 0.5, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]])
RK4_C = np.array([0.0, 0.5, 0.5, 1.0])
RK4_B = np.array([1.0, 2.0, 2.0, 1.0]) / 6.0


@njit(cache=True, error_model="numpy")
def _rk4(rhs, t, y, h, p, d, k, w, n, out, k1, k2, k3, k4, tmp):
    """One RK4 step (99)-(100) of size h from (t, y) with k1 = f(t, y) given."""
    for i in range(n):
        tmp[i] = y[i] + 0.5 * h * k1[i]
    rhs(t + 0.5 * h, tmp, p, d, k, k2, w)
    for i in range(n):
        tmp[i] = y[i] + 0.5 * h * k2[i]
    rhs(t + 0.5 * h, tmp, p, d, k, k3, w)
    for i in range(n):
        tmp[i] = y[i] + h * k3[i]
    rhs(t + h, tmp, p, d, k, k4, w)
    for i in range(n):
        out[i] = y[i] + h * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) / 6.0


@njit(cache=True, error_model="numpy")
def _error(y0, y1, f0, f1, f2, h0, h1, simpson, n, grp_start, grp_len):
    """Relative error (107) of the last step (size h1): against eq. (106) (Lagrange
    quadratic through three derivative points), or against Simpson's rule over two equal
    steps of size h1 from y0 (eq. (108)). Components grouped as (grp_start, grp_len),
    repeated in every column of the n-long vector."""
    e = 0.0
    for base in range(0, n, NY):
        for g in range(grp_start.shape[0]):
            s0 = base + grp_start[g]
            m = grp_len[g]
            s = 0.0
            start = 0.0
            for i in range(s0, s0 + m):
                s += y1[i] * y1[i]
                start += y0[i] * y0[i]
            s = math.sqrt(s)
            # a group that starts the step at zero (a sensitivity column born at this step,
            # d lambda_m / d kappa_0 alone of eq. (78)) has no scale for a relative error yet
            if not (s > 0.0 and start > 0.0):
                continue
            for i in range(s0, s0 + m):
                if simpson:
                    low = h1 / 3.0 * (f0[i] + 4.0 * f1[i] + f2[i])
                else:
                    low = (-h1**3 * f0[i] / (h0 * (h0 + h1))
                           + h1 * (h1 + 3.0 * h0) * f1[i] / h0
                           + (2.0 * h1 + h0 * h1 / (h0 + h1)) * f2[i]) / 6.0
                dd = abs((y1[i] - y0[i]) - low) / s
                if dd > e:
                    e = dd
    return e


_SIG = types.int64(
    types.int64[::1],  # the addresses of rhs, event, apply, event_gradient (signatures.addresses)
    types.int64[::1], types.int64[::1], types.int64[::1],  # ev_kind, ev_dir, ev_enable
    types.float64[::1], types.float64, types.float64, types.float64[::1], types.int64[::1],  # y t t_end p d
    types.int64, types.float64[::1], types.int64[::1], types.int64[::1], types.int64,  # k w groups sens
    types.float64, types.float64, types.int64, types.float64, types.float64,  # eref erlimt steps print
    types.float64[::1], types.float64[:, ::1], types.int64[:, ::1], types.int64[:, ::1],
    types.float64[::1], types.int64[::1], types.float64[::1])


def _integrate(fp, ev_kind, ev_dir, ev_enable,
              y, t, t_end, p, d, k, w, grp_start, grp_len, sens_in_error,
              eref, erlimt, max_steps, print_dt, t_print,
              rec_t, rec_y, rec_d, rec_i, rec_h, counters, floats):
    """Integrate from t to t_end, or to the first stop event.

    ``y`` (state block plus k sensitivity columns) and ``d`` are updated in place; ``p``
    is only read. Returns a status (layout.DONE, EVENT, MAX_STEPS, FAILED); the time
    reached is ``floats[F_T]``, the step size to go on with ``floats[F_H]`` (in and out).
    ``print_dt > 0`` forces a record every print_dt seconds, at ``t_print`` first
    (NBODY's DELMAX).
    """
    rhs = rhs_value(fp[0], fp[1])
    event = event_value(fp[2], fp[3])
    apply = apply_value(fp[4], fp[5])
    event_gradient = event_gradient_value(fp[6], fp[7])
    n = NY * (1 + k)
    n_err = n if sens_in_error else NY
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    tmp = np.empty(n)
    ynew = np.empty(n)
    yprev = np.empty(n)
    fprev = np.empty(n)
    fcur = np.empty(n)
    nev = ev_kind.shape[0]
    g_prev = np.zeros(max(nev, 1))
    g_new = np.zeros(max(nev, 1))
    K = np.empty((4, NY))
    ytmp = np.empty(NY)
    yt = np.empty(NY)
    grad = np.empty(NY + 1)  # dg/dy and dg/dt
    fplus = np.empty(NY)
    dprev = d.copy()  # d before the last accepted step (its counters may be undone)

    h = floats[F_H]
    rhs(t, y, p, d, k, fcur, w)
    counters[C_FEV] += 1
    E.record(rec_t, rec_y, rec_d, rec_i, rec_h, counters, t, y, d, REC_START, E.NO_EVENT, h)
    E.refresh(event, t, y, p, d, w, nev, ev_enable, g_prev)

    # controller memory: phase 0/1 = first/second step of a (re)start
    phase = 0
    h0 = 0.0  # h_{n-2}
    h1 = 0.0  # h_{n-1}
    lnpsi1 = 0.0
    lnpsi2 = 0.0
    fails = 0
    t_prev = t
    lneref = math.log(eref)
    while True:
        floats[F_T] = t
        remaining = t_end - t
        if remaining <= 1e-12 * max(abs(t_end), 1.0):
            return DONE
        if counters[C_STEPS] >= max_steps:
            return MAX_STEPS
        hs = h
        kind = REC_STEP
        if phase == 0 and hs >= 0.5 * remaining * (1.0 - 1e-12):
            # a (re)start takes two equal steps before its first error test (l. 945):
            # split what is left so that the last piece of the stage is tested too
            hs = 0.5 * remaining
        elif hs >= remaining * (1.0 - 1e-12):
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
        if not (hs > 1e-9 * max(abs(t), 1.0)) or not math.isfinite(hs):
            return FAILED
        _rk4(rhs, t, y, hs, p, d, k, w, n, ynew, fcur, k2, k3, k4, tmp)
        rhs(t + hs, ynew, p, d, k, k1, w)  # f at the new point (next step's k1)
        counters[C_FEV] += 4
        total = 0.0
        for i in range(NY):
            total += ynew[i]
        if not math.isfinite(total):
            return FAILED
        # error test
        if phase == 0:
            delta = -1.0  # first step after a (re)start: no test yet (two equal steps, l. 945)
        elif phase == 1 and abs(hs - h1) <= 1e-9 * hs:
            delta = _error(yprev, ynew, fprev, fcur, k1, h1, hs, True, n_err, grp_start, grp_len)
        else:
            delta = _error(y, ynew, fprev, fcur, k1, h1, hs, False, n_err, grp_start, grp_len)
        if delta > erlimt:
            counters[C_CUTS] += 1
            fails += 1
            lnpsi = math.log(delta) - 5.0 * math.log(hs)  # (104)
            hnew = math.exp((lneref - lnpsi) / 5.0)  # (102)
            if phase == 1:
                # the restart pair failed: redo both steps from the earlier point
                for i in range(n):
                    y[i] = yprev[i]
                    fcur[i] = fprev[i]
                t = t_prev
                for i in range(d.shape[0]):
                    d[i] = dprev[i]
                counters[C_STEPS] -= 1
                if counters[C_NREC] > 0 and rec_i[counters[C_NREC] - 1, RI_KIND] == REC_STEP:
                    counters[C_NREC] -= 1  # drop the record of the discarded first step
                E.refresh(event, t, y, p, d, w, nev, ev_enable, g_prev)
                phase = 0
                h = 0.5 * hnew
            elif fails >= 2:
                phase = 0
                h = hnew
            else:
                h = hnew
            continue
        fails = 0
        # accepted: the first event on (t, t + hs]
        t_new = t + hs
        hit, tau = E.scan(rhs, event, t, y, fcur, hs, t_new, ynew, p, d, w, nev, ev_kind, ev_dir,
                          ev_enable, g_prev, g_new, RK4_A, RK4_C, RK4_B, K, ytmp, yt)
        if hit != E.NO_EVENT and phase == 0 and tau > 1e-6 * hs and 0.6 * tau > 1e-9 * max(abs(t), 1.0):
            # an event inside the untested first step of a (re)start (at a stage start this
            # is STEP, t_f/100 by default): its point would be as good as an untested step.
            # Two equal steps past the event instead (0.6 of its time each: the root falls
            # inside the second, not on its end), so that the pair's test passes on it.
            h = 0.6 * tau
            continue
        if hit != E.NO_EVENT and tau < hs * (1.0 - 1e-13):
            # advance the full vector (state and sensitivities) to the event
            _rk4(rhs, t, y, tau, p, d, k, w, n, ynew, fcur, k2, k3, k4, tmp)
            hs = tau
            t_new = t + hs
            rhs(t_new, ynew, p, d, k, k1, w)
            counters[C_FEV] += 5
        if hit != E.NO_EVENT:
            kind = REC_EVENT
        # shift the controller memory
        for i in range(d.shape[0]):
            dprev[i] = d[i]
        for i in range(n):
            yprev[i] = y[i]
            fprev[i] = fcur[i]
            y[i] = ynew[i]
            fcur[i] = k1[i]
        t_prev = t
        t = t_new
        counters[C_STEPS] += 1
        if kind == REC_PRINT:
            t_print += print_dt
        if E.run_counters(apply, event, t_prev, g_prev, t, y, p, d, w, nev, ev_kind, ev_dir, ev_enable, g_new,
                          hit == E.NO_EVENT):
            rhs(t, y, p, d, k, fcur, w)
            counters[C_FEV] += 1
        if hit != E.NO_EVENT:
            if E.end_step_at_event(hit, ev_kind, rhs, apply, event_gradient, t, y, p, d, w, k, fcur, grad, fplus,
                                   rec_t, rec_y, rec_d, rec_i, rec_h, counters, floats, hs):
                floats[F_H] = h
                return EVENT
            if ev_kind[hit] == EV_SWITCH:
                h = hs if hs > 0.05 * h else h
            # restart the integrator after the interrupt (a recorded event keeps h)
            E.refresh(event, t, y, p, d, w, nev, ev_enable, g_prev)
            phase = 0
            floats[F_H] = h
            continue
        for j in range(nev):
            g_prev[j] = g_new[j]
        E.record(rec_t, rec_y, rec_d, rec_i, rec_h, counters, t, y, d, kind, E.NO_EVENT, hs)
        # next step size
        if phase == 0:
            phase = 1
            h1 = hs
            continue
        if phase == 1:
            # start pair: ln Psi from (104) with the step size, and ln Psi_{n-2} = ln Psi_{n-1}
            lnpsi1 = math.log(max(delta, 1e-300)) - 5.0 * math.log(hs)
            lnpsi2 = lnpsi1
            h0 = h1
            h1 = hs
            phase = 2
        else:
            lnpsi2 = lnpsi1
            lnpsi1 = math.log(max(delta, 1e-300)) - 5.0 * math.log(hs)
            h0 = h1
            h1 = hs
        if kind == REC_END or kind == REC_PRINT:
            floats[F_H] = h
            continue
        lnpsin = lnpsi1 + (lnpsi1 - lnpsi2) * h1 / h0  # (103)
        hnext = math.exp((lneref - lnpsin) / 5.0)  # (102)
        h = min(hnext, 3.0 * h1)
        floats[F_H] = h


_COMPILED = []


def integrate(*args):
    """The compiled integrator (explicit signature, numba's disk cache), compiled on first
    use; the arguments are those of :func:`_integrate`."""
    if not _COMPILED:
        _COMPILED.append(njit(_SIG, cache=True, error_model="numpy")(_integrate))
    return _COMPILED[0](*args)
