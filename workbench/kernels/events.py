"""What every integrator shares: the event scan, the one event locator, the one jump
(saltation) routine and the record writer.

Events are declared by the plugins that own them and reach the integrators as generated
functions (:mod:`workbench.kernels.signatures`) plus three integer arrays: ``ev_kind``
(:data:`~workbench.kernels.layout.EV_SWITCH` ...), ``ev_dir`` (+1 rising, -1 falling, 0
both; crossing kinds only) and ``ev_enable`` (the slot of ``d`` that enables the event,
-1 when always enabled). Two semantics:

* a *switch* event's function says whether the discrete state is still right: g > 0 at a
  step end means it is not. The crossing is located when g < 0 at the step start, else
  the switch happens at the step end (NBODY's rule for a kappa that is already past zero
  when a TSKIP window ends or at a tie of the initial kappa, l. 516-517);
* *record*, *stop* and *counter* events fire when g crosses zero in their direction.

The locator finds the root in tau of ``g(Phi_tau(y0))`` on the bracketing step, with
Phi_tau one step of size tau of the integrator's own Runge-Kutta tableau (so the root is
exact for the integrator's trajectory), by the Illinois variant of regula falsi. The
returned tau lies on the far side of the root (g has its post-crossing sign there), so an
event never fires twice at one point.

At a switch the sensitivity columns jump by eq. (82) of TN D-7543 in matrix form,
``S+ = S- + (f+ - f-) (grad g . S-) / g'`` with ``g' = grad g . f- + dg/dt`` (the last term
for events that depend on time explicitly, e.g. the shadow of a moving body); at a stop
event the segment's end time depends on the state, ``S <- S - f (grad g . S) / g'`` (the
same jump with f+ = 0). Event gradients have NY + 1 entries: dg/dy, then dg/dt.
"""

import numpy as np
from numba import njit

from .signatures import EVENT_GRADIENT, FunctionHandle

from .layout import (C_CUTS, C_EVENT, C_FEV, C_NREC, C_OVERFLOW, C_STEPS, EV_COUNTER, EV_STOP, EV_SWITCH, F_T,
                     N_RI, NY, REC_EVENT, RI_CUTS, RI_EVENT, RI_KIND, RI_STEP)

NO_EVENT = -1


@njit(cache=True, error_model="numpy")
def is_enabled(j, d, ev_enable):
    s = ev_enable[j]
    return s < 0 or d[s] != 0


@njit(cache=True, error_model="numpy")
def refresh(event, t, y, p, d, w, nev, ev_enable, g):
    """Event values at a point (after a start, a restart or an action that changed d)."""
    for j in range(nev):
        if is_enabled(j, d, ev_enable):
            g[j] = event(j, t, y, p, d, w)
        else:
            g[j] = 0.0


@njit(cache=True, error_model="numpy")
def crossing(direction, g0, g1):
    """Whether g went through zero from g0 to g1 in the event's direction."""
    rising = g0 < 0.0 <= g1
    falling = g0 > 0.0 >= g1
    if direction > 0:
        return rising
    if direction < 0:
        return falling
    return rising or falling


@njit(cache=True, error_model="numpy")
def rk_state_step(rhs, t0, y0, f0, h, p, d, w, A, c, b, K, ytmp, yout):
    """One explicit Runge-Kutta step of the state block (no sensitivities) with the
    tableau (A, c, b); ``f0`` is f(t0, y0). Stage derivatives go to the rows of K."""
    s = b.shape[0]
    for i in range(NY):
        K[0, i] = f0[i]
    for st in range(1, s):
        for i in range(NY):
            acc = 0.0
            for j in range(st):
                a = A[st, j]
                if a != 0.0:
                    acc += a * K[j, i]
            ytmp[i] = y0[i] + h * acc
        rhs(t0 + c[st] * h, ytmp, p, d, 0, K[st], w)
    for i in range(NY):
        acc = 0.0
        for j in range(s):
            if b[j] != 0.0:
                acc += b[j] * K[j, i]
        yout[i] = y0[i] + h * acc


@njit(cache=True, error_model="numpy")
def locate(j, rhs, event, t0, y0, f0, h, g0, g1, p, d, w, A, c, b, K, ytmp, yt):
    """Root tau in (0, h] of event j along the integrator's step map (Illinois regula
    falsi, at most 80 trials); returns the end of the final bracket on g1's side."""
    a, bb = 0.0, h
    ga, gb = g0, g1
    side = 0
    tol = 1e-12 * (abs(t0) + h) + 1e-9 * h
    for _ in range(80):
        if gb == ga:
            tau = 0.5 * (a + bb)
        else:
            tau = bb - gb * (bb - a) / (gb - ga)
        if not (a < tau < bb):
            tau = 0.5 * (a + bb)
        rk_state_step(rhs, t0, y0, f0, tau, p, d, w, A, c, b, K, ytmp, yt)
        gt = event(j, t0 + tau, yt, p, d, w)
        if gt == 0.0:
            return tau
        if (gt > 0.0) == (gb > 0.0):
            bb, gb = tau, gt
            if side == 1:
                ga *= 0.5
            side = 1
        else:
            a, ga = tau, gt
            if side == -1:
                gb *= 0.5
            side = -1
        if bb - a < tol:
            break
    return bb


@njit(cache=True, error_model="numpy")
def scan(rhs, event, t, y, f0, h, t_new, y_new, p, d, w, nev, ev_kind, ev_dir, ev_enable, g_prev,
         g_new, A, c, b, K, ytmp, yt):
    """The first located event of an accepted step from (t, y) to (t_new, y_new).

    Returns ``(j, tau)``: the event (NO_EVENT if none) and the step fraction where it
    lies (tau = h when a switch is due at the step end). Counter events are not located
    (their actions run at the step end, :func:`run_counters`); ``g_new`` receives the
    event values at the step end. Ties go to the event declared first.
    """
    hit = NO_EVENT
    tau_hit = h
    for j in range(nev):
        if not is_enabled(j, d, ev_enable):
            g_new[j] = 0.0
            continue
        g1 = event(j, t_new, y_new, p, d, w)
        g_new[j] = g1
        kind = ev_kind[j]
        if kind == EV_COUNTER:
            continue
        g0 = g_prev[j]
        if kind == EV_SWITCH:
            if not g1 > 0.0:
                continue
            tau = h
            if g0 < 0.0:
                tau = locate(j, rhs, event, t, y, f0, h, g0, g1, p, d, w, A, c, b, K, ytmp, yt)
            elif g0 == 0.0:
                # the last step ended on the root itself (g exactly 0, not yet > 0): the
                # change is due where this step starts, not a whole step later
                tau = 0.0
        else:
            if not crossing(ev_dir[j], g0, g1):
                continue
            tau = h
            if g1 != 0.0:
                tau = locate(j, rhs, event, t, y, f0, h, g0, g1, p, d, w, A, c, b, K, ytmp, yt)
        if hit == NO_EVENT or tau < tau_hit:
            hit = j
            tau_hit = tau
    return hit, tau_hit


@njit(cache=True, error_model="numpy")
def run_counters(apply, event, t0, g0s, t, y, p, d, w, nev, ev_kind, ev_dir, ev_enable, g_end, exact):
    """Counter events that crossed over the accepted step ending at (t, y): their actions
    (e.g. the revolution count of the travel angle). ``g_end`` holds the event values at
    the step end when ``exact`` (the step was not cut back to an event), so they are not
    evaluated twice. Returns 1 if any ran."""
    ran = 0
    for j in range(nev):
        if ev_kind[j] != EV_COUNTER or not is_enabled(j, d, ev_enable):
            continue
        g1 = g_end[j] if exact else event(j, t, y, p, d, w)
        if crossing(ev_dir[j], g0s[j], g1):
            apply(j, t, y, p, d)
            ran = 1
    return ran


@njit(cache=True, error_model="numpy")
def jump(y, k, grad, fminus, fplus, gdot):
    """Jump of the sensitivity columns at an event, eq. (82) in matrix form:
    S+ = S- + (f+ - f-) (grad g . S-) / g'."""
    if gdot == 0.0:
        return
    for j in range(k):
        base = NY + j * NY
        dg = 0.0
        for i in range(NY):
            dg += grad[i] * y[base + i]
        cj = dg / gdot
        for i in range(NY):
            y[base + i] += (fplus[i] - fminus[i]) * cj


@njit(cache=True, error_model="numpy")
def take_event(j, kind, rhs, apply, event_gradient, t, y, p, d, w, k, fcur, grad, fplus):
    """Apply event j at the point (t, y) where it was located: the action on d and, with
    sensitivities, the jump of eq. (82) (switch) or the free-end-time correction (stop).
    ``fcur`` is f(t, y) before the action (state block). Returns the action's flag."""
    gdot = 0.0
    if k > 0:
        # g' = grad g . f + dg/dt (the explicit time dependence in grad[NY])
        event_gradient(j, t, y, p, d, w, grad)
        for i in range(NY):
            gdot += grad[i] * fcur[i]
        gdot += grad[NY]
    flag = apply(j, t, y, p, d)
    if k > 0 and kind == EV_SWITCH:
        rhs(t, y, p, d, 0, fplus, w)
        jump(y, k, grad, fcur, fplus, gdot)
    elif k > 0 and kind == EV_STOP:
        for i in range(NY):
            fplus[i] = 0.0
        jump(y, k, grad, fcur, fplus, gdot)
    return flag


@njit(cache=True, error_model="numpy")
def end_step_at_event(hit, ev_kind, rhs, apply, event_gradient, t, y, p, d, w, k, fcur, grad, fplus,
                      rec_t, rec_y, rec_d, rec_i, rec_h, counters, floats, h):
    """What every integrator does with the event ``hit`` its step was cut to: take it
    (:func:`take_event`), record it (with the step size ``h`` taken), note the time reached,
    and after a switch evaluate f again on the new side. Returns True when the segment ends
    there (a stop event, or an action that asks to end: ``counters[C_EVENT]`` names it).
    The integrator then sets its next step and calls :func:`refresh`."""
    ek = ev_kind[hit]
    flag = take_event(hit, ek, rhs, apply, event_gradient, t, y, p, d, w, k, fcur, grad, fplus)
    record(rec_t, rec_y, rec_d, rec_i, rec_h, counters, t, y, d, REC_EVENT, hit, h)
    floats[F_T] = t
    if ek == EV_STOP or flag != 0:
        counters[C_EVENT] = hit
        return True
    if ek == EV_SWITCH:
        rhs(t, y, p, d, k, fcur, w)
        counters[C_FEV] += 1
    return False


@njit(cache=True, error_model="numpy")
def record(rec_t, rec_y, rec_d, rec_i, rec_h, counters, t, y, d, kind, ev, h):
    """Write one record (state block, discrete state, kind, event, step counts, step size)."""
    n = counters[C_NREC]
    if n >= rec_t.shape[0]:
        counters[C_OVERFLOW] = 1
        return
    rec_t[n] = t
    for i in range(NY):
        rec_y[n, i] = y[i]
    nd = min(d.shape[0], rec_d.shape[1])
    for i in range(nd):
        rec_d[n, i] = d[i]
    rec_i[n, RI_KIND] = kind
    rec_i[n, RI_EVENT] = ev
    rec_i[n, RI_STEP] = counters[C_STEPS]
    rec_i[n, RI_CUTS] = counters[C_CUTS]
    rec_h[n] = h
    counters[C_NREC] = n + 1


@njit(EVENT_GRADIENT, cache=True)
def _no_event_gradient(j, t, y, p, d, w, g):
    """Stands in for a stage's event gradient on flights without sensitivity columns (the
    integrators call it only when there are columns to jump)."""
    return


no_event_gradient = FunctionHandle(_no_event_gradient, EVENT_GRADIENT)


def empty_records(capacity: int, nd: int):
    """Record arrays for ``capacity`` points and ``nd`` discrete slots."""
    return (np.empty(capacity), np.empty((capacity, NY)), np.zeros((capacity, nd), dtype=np.int64),
            np.zeros((capacity, N_RI), dtype=np.int64), np.empty(capacity))
