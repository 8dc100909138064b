"""NBODY's fourth-order Runge-Kutta integrator with its step-size controller.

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
through zero (``y`` on a heliocentric orbit starting on the x axis, a primer component)
would then force tiny steps, so each component is divided by the magnitude of the vector
it belongs to (position, velocity, primer, position adjoint) or by its own magnitude
(mass, lambda_m). This is the relative error of each physical vector, which is what the
manual's tests ("three or four figures") measure.

The sensitivity columns are advanced with the state in every step and enter the error
test like every other integrated variable, as NBODY's 150 equations of Example 1 did:
with them in the test, Example 1's first trajectory takes 63 steps at EREF = 1e-4
(the manual prints 62, l. 1725) and is accurate to 6e-5 in final mass; without them it
takes 48 steps and is 4 times less accurate.

Events are located exactly: the root in ``tau`` of ``g(RK4 step of size tau)`` on the
bracketing step, by the Illinois variant of regula falsi; engine switches (kappa = 0) are
handled here, with the jump of the sensitivities (eq. (82)); user events (LOOKX) and the
stage end return to the caller.

Two more discontinuities of the right-hand side are located and crossed the same way, so
that no step straddles them: the break radii of the solar power curve, eq. (8) (the cut
to zero power below 0.13 AU and the jump at 0.652 AU; the piece in use is
``p[P_POWER_ZONE]``), and the changes of the best angle of a fixed-angle set (ALF,
eq. (50); the angle in use is ``p[P_ALF_ACTIVE]``). Each restarts the integrator and
jumps the sensitivities by eq. (82) in matrix form.
"""

import math

import numpy as np
from numba import njit

from .dynamics import best_fixed_angle, fixed_angle_score, kappa, kappa_dot, rhs
from .electric import ZONE_CUT, ZONE_FROM_R, solar_power_zone, solar_power_zone_boundary
from .layout import (IC, ILV, IM, IR, NERR, NY, P_ALF_ACTIVE, P_ALF_N, P_COAST, P_POWER_ZONE,
                     P_SOLAR, P_STEER, P_TSKIP0, P_TSKIP1, STEER_OPTIMAL)
from .trajectory_quantities import Q_THETA, evaluate

# return codes
DONE = 0  # reached t_end
EVENT = 1  # a user event fired; index in counters[C_EVENT]
MAX_STEPS = 2  # step limit reached
FAILED = 3  # non-finite state or step size underflow
NO_MASS = 4  # the vehicle mass fell below 1e-4 of its value at the segment start

# record kinds
REC_STEP = 0
REC_START = 1
REC_SWITCH = 2
REC_EVENT = 3
REC_END = 4
REC_PRINT = 5
REC_LIFTOFF = 6  # Earth-fixed lift-off point, written by the engine before the vertical rise
REC_ANGLE = 7  # the best angle of a fixed-angle set changed (ALF, eq. (50); LOOKX(3))

# internal event codes (user events are 0, 1, ...)
EV_NONE = -1000
EV_KAPPA = -1  # engine switch, kappa = 0 (eq. (49))
EV_CUTOFF = -2  # r = 0.13 AU, eq. (8)
EV_PLATEAU = -3  # r = 0.652 AU, eq. (8)
EV_ANGLE0 = -10  # -10 - i: fixed angle i becomes the best of the set (eq. (50))

# counters (int64 array shared with the caller)
C_STEPS = 0  # accepted steps
C_CUTS = 1  # rejected steps (NBODY's cutback count k in "STEP= n. + k.")
C_FEV = 2  # right-hand-side evaluations
C_NREC = 3  # records written
C_EVENT = 4  # index of the user event that fired
C_SWITCHES = 5  # engine switches
C_OVERFLOW = 6  # 1 if the record buffer filled up
N_COUNTERS = 8

# float scratch shared with the caller
F_H = 0  # step size to use next
F_THETA = 1  # unwrapped travel angle at the current point
N_FLOATS = 4

_GROUPS = (0, 0, 0, 3, 3, 3, 6, 7, 7, 7, 10, 10, 10, 13)


@njit(cache=True)
def _rk4(t, y, h, p, eps, k, n, out, k1, k2, k3, k4, tmp):
    """One RK4 step (99)-(100) of size h from (t, y) with k1 = f(t, y) given."""
    for i in range(n):
        tmp[i] = y[i] + 0.5 * h * k1[i]
    rhs(t + 0.5 * h, tmp, p, eps, k, k2)
    for i in range(n):
        tmp[i] = y[i] + 0.5 * h * k2[i]
    rhs(t + 0.5 * h, tmp, p, eps, k, k3)
    for i in range(n):
        tmp[i] = y[i] + h * k3[i]
    rhs(t + h, tmp, p, eps, k, k4)
    for i in range(n):
        out[i] = y[i] + h * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) / 6.0


@njit(cache=True)
def _scale(y, i):
    """Normaliser of component i in eq. (107): the magnitude of the vector it belongs to
    (its own magnitude for m and lambda_m); 0 for the constant slots c and mdot0. The
    same grouping applies inside each sensitivity column."""
    base = NY * (i // NY)
    j = i - base
    if j >= 14:
        return 0.0
    g = _GROUPS[j]
    if g == 6 or g == 13:
        return abs(y[base + g])
    g += base
    return math.sqrt(y[g] ** 2 + y[g + 1] ** 2 + y[g + 2] ** 2)


@njit(cache=True)
def _error_lagrange(y0, y1, f0, f1, f2, h0, h1):
    """Relative error (107) of the last step (size h1) against eq. (106)."""
    e = 0.0
    for i in range(y0.shape[0]):
        low = (
            -h1**3 * f0[i] / (h0 * (h0 + h1))
            + h1 * (h1 + 3.0 * h0) * f1[i] / h0
            + (2.0 * h1 + h0 * h1 / (h0 + h1)) * f2[i]
        ) / 6.0
        s = _scale(y1, i)
        if s > 0.0:
            d = abs((y1[i] - y0[i]) - low) / s
            if d > e:
                e = d
    return e


@njit(cache=True)
def _error_simpson(y0, y2, f0, f1, f2, h):
    """Relative error over two equal steps against Simpson's rule, eq. (108)."""
    e = 0.0
    for i in range(y0.shape[0]):
        low = h / 3.0 * (f0[i] + 4.0 * f1[i] + f2[i])
        s = _scale(y2, i)
        if s > 0.0:
            d = abs((y2[i] - y0[i]) - low) / s
            if d > e:
                e = d
    return e


@njit(cache=True)
def _event_value(j, t, y, p, theta_ref, codes, targets):
    if j >= 0:
        return evaluate(codes[j], t, y, p, theta_ref) - targets[j]
    if j == EV_KAPPA:
        return kappa(y)
    if j == EV_CUTOFF or j == EV_PLATEAU:
        r = math.sqrt(y[IR] ** 2 + y[IR + 1] ** 2 + y[IR + 2] ** 2)
        zone = ZONE_CUT if j == EV_CUTOFF else ZONE_CUT + 1
        return r - solar_power_zone_boundary(zone, zone + 1)
    # fixed angle i against the one in use
    return fixed_angle_score(y, p, EV_ANGLE0 - j) - fixed_angle_score(y, p, int(p[P_ALF_ACTIVE]))


@njit(cache=True)
def _locate(j, t0, y0, f0, h, g0, g1, p, eps, theta_ref, codes, targets, scratch):
    """Root tau in (0, h] of g(Phi_tau(y0)) by Illinois regula falsi (state only)."""
    k1, k2, k3, k4, tmp, yt = scratch
    a, b = 0.0, h
    ga, gb = g0, g1
    side = 0
    tau = b
    tol = 1e-12 * (abs(t0) + h) + 1e-9 * h
    for _ in range(80):
        if gb == ga:
            tau = 0.5 * (a + b)
        else:
            tau = b - gb * (b - a) / (gb - ga)
        if not (a < tau < b):
            tau = 0.5 * (a + b)
        _rk4(t0, y0, tau, p, eps, 0, NY, yt, f0, k2, k3, k4, tmp)
        gt = _event_value(j, t0 + tau, yt, p, theta_ref, codes, targets)
        if gt == 0.0:
            return tau
        if (gt > 0.0) == (gb > 0.0):
            b, gb = tau, gt
            if side == 1:
                ga *= 0.5
            side = 1
        else:
            a, ga = tau, gt
            if side == -1:
                gb *= 0.5
            side = -1
        if b - a < tol:
            break
    return b


@njit(cache=True)
def _event_gradient(j, t, y, p, theta_ref, codes, targets, grad):
    """Gradient of event function j over the state block by central differences."""
    yp = y[:NY].copy()
    for i in range(NY):
        if i < 14:
            s = _scale(y, i)
        else:
            s = abs(y[i])
        hstep = 1e-7 * max(abs(y[i]), s, 1e-30)
        yp[i] = y[i] + hstep
        gp = _event_value(j, t, yp, p, theta_ref, codes, targets)
        yp[i] = y[i] - hstep
        gm = _event_value(j, t, yp, p, theta_ref, codes, targets)
        yp[i] = y[i]
        grad[i] = (gp - gm) / (2.0 * hstep)


@njit(cache=True)
def _saltation(y, k, grad, fminus, fplus, gdot):
    """Jump of the sensitivities at an event where the right-hand side changes:
    S+ = S- + (f+ - f-) (grad g . S-) / g' (eq. (82) in matrix form)."""
    for j in range(k):
        base = NY + j * NY
        dg = 0.0
        for i in range(NY):
            dg += grad[i] * y[base + i]
        c = dg / gdot
        for i in range(NY):
            y[base + i] += (fplus[i] - fminus[i]) * c


@njit(cache=True)
def free_time_correction(j, t, y, p, theta, codes, targets, k, f):
    """Sensitivities at a point fixed by event j instead of a fixed time:
    S <- S - f (grad g . S) / g' (the end time moves by -grad g . S / g')."""
    grad = np.empty(NY)
    _event_gradient(j, t, y, p, theta, codes, targets, grad)
    gdot = 0.0
    for i in range(NY):
        gdot += grad[i] * f[i]
    zero = np.zeros(NY)
    _saltation(y, k, grad, f, zero, gdot)
    return gdot


@njit(cache=True)
def _record(rec_t, rec_y, rec_info, counters, t, y, eps, kind, theta, h=0.0):
    n = counters[C_NREC]
    if n >= rec_t.shape[0]:
        counters[C_OVERFLOW] = 1
        return
    rec_t[n] = t
    for i in range(NY):
        rec_y[n, i] = y[i]
    rec_info[n, 0] = eps
    rec_info[n, 1] = kind
    rec_info[n, 2] = theta
    rec_info[n, 3] = counters[C_STEPS]
    rec_info[n, 4] = counters[C_CUTS]
    rec_info[n, 5] = h
    counters[C_NREC] = n + 1


@njit(cache=True)
def engine_state(y, p):
    """Engine indicator at the start of an optimal arc: eq. (49), and at kappa = 0 the
    sign of kappa' decides (l. 516-517)."""
    if p[P_STEER] != STEER_OPTIMAL or p[P_COAST] == 0.0:
        return 1.0
    kap = kappa(y)
    if kap > 0.0:
        return 1.0
    if kap < 0.0:
        return 0.0
    return 1.0 if kappa_dot(y) > 0.0 else 0.0


@njit(cache=True)
def integrate(
    y, t, t_end, p, eps, k, eref, erlimt, max_steps,
    ev_codes, ev_targets, ev_arm_codes, ev_arm_values, ev_active,
    print_dt, t_print,
    rec_t, rec_y, rec_info, counters, floats,
):
    """Integrate from t to t_end, or to the first user event.

    ``y`` (state block plus k sensitivity columns) is updated in place. Returns
    ``(status, t, eps)``. ``floats[F_H]`` carries the step size in and out;
    ``floats[F_THETA]`` the unwrapped travel angle. ``ev_*`` describe the user events
    (quantity code, target, arming quantity code or -1, arming threshold, 1 if
    searching). ``print_dt > 0`` forces a recorded point every print_dt seconds, at
    ``t_print`` first (NBODY's DELMAX).
    """
    n = NY * (1 + k)
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    tmp = np.empty(n)
    ynew = np.empty(n)
    yprev = np.empty(n)
    yprev2 = np.empty(n)
    fprev = np.empty(n)
    fprev2 = np.empty(n)
    fcur = np.empty(n)
    scratch = (np.empty(NY), np.empty(NY), np.empty(NY), np.empty(NY), np.empty(NY), np.empty(NY))
    grad = np.empty(NY)
    fplus = np.empty(NY)
    nev = ev_codes.shape[0]
    g_prev = np.empty(max(nev, 1))
    armed = np.zeros(max(nev, 1), dtype=np.bool_)

    optimal_coast = p[P_STEER] == STEER_OPTIMAL and p[P_COAST] != 0.0
    solar = p[P_SOLAR] != 0.0
    if solar and p[P_POWER_ZONE] == ZONE_FROM_R:
        p[P_POWER_ZONE] = solar_power_zone(math.sqrt(y[IR] ** 2 + y[IR + 1] ** 2 + y[IR + 2] ** 2))
    fixed_angles = p[P_STEER] == STEER_OPTIMAL and p[P_ALF_N] > 0.0
    if fixed_angles:
        p[P_ALF_ACTIVE] = best_fixed_angle(y, p)
    m_floor = 1e-4 * y[IM]
    zone_next = 0
    h = floats[F_H]
    theta = evaluate(Q_THETA, t, y, p, floats[F_THETA])
    rhs(t, y, p, eps, k, fcur)
    counters[C_FEV] += 1
    _record(rec_t, rec_y, rec_info, counters, t, y, eps, REC_START, theta, h)
    for j in range(nev):
        armed[j] = ev_arm_codes[j] < 0 or evaluate(ev_arm_codes[j], t, y, p, theta) > ev_arm_values[j]
        g_prev[j] = evaluate(ev_codes[j], t, y, p, theta) - ev_targets[j]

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
        remaining = t_end - t
        if remaining <= 1e-12 * max(abs(t_end), 1.0):
            return DONE, t, eps
        if counters[C_STEPS] >= max_steps:
            return MAX_STEPS, t, eps
        hs = h
        kind = REC_STEP
        if phase == 0 and hs >= 0.5 * remaining * (1.0 - 1e-12):
            # a (re)start takes two equal steps before its first error test (l. 945):
            # split what is left so that the last piece of the stage is tested too
            hs = 0.5 * remaining
        elif hs >= remaining * (1.0 - 1e-12):
            hs = remaining
            kind = REC_END
        if print_dt > 0.0 and t + hs > t_print * (1.0 + 1e-15):
            if t_print - t < hs:
                hs = t_print - t
                kind = REC_PRINT
        if not (hs > 1e-9 * max(abs(t), 1.0)) or not math.isfinite(hs):
            return FAILED, t, eps
        # one RK4 step from (t, y) with k1 = fcur
        _rk4(t, y, hs, p, eps, k, n, ynew, fcur, k2, k3, k4, tmp)
        rhs(t + hs, ynew, p, eps, k, k1)  # f at the new point (next step's k1)
        counters[C_FEV] += 4
        if not math.isfinite(ynew[0] + ynew[3] + ynew[6] + ynew[7] + ynew[13]):
            return FAILED, t, eps
        if ynew[IM] <= m_floor:
            # all but 1e-4 of the mass burnt: the acceleration is unbounded from here
            return NO_MASS, t, eps
        # error test
        if phase == 0:
            # first step after a (re)start: no test yet (two equal steps, l. 945)
            delta = -1.0
        elif phase == 1:
            delta = _error_simpson(yprev, ynew, fprev, fcur, k1, hs) if abs(hs - h1) <= 1e-9 * hs else \
                _error_lagrange(y, ynew, fprev, fcur, k1, h1, hs)
        else:
            delta = _error_lagrange(y, ynew, fprev, fcur, k1, h1, hs)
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
                counters[C_STEPS] -= 1
                if counters[C_NREC] > 0 and rec_info[counters[C_NREC] - 1, 1] == REC_STEP:
                    counters[C_NREC] -= 1  # drop the record of the discarded first step
                phase = 0
                h = 0.5 * hnew
            elif fails >= 2:
                phase = 0
                h = hnew
            else:
                h = hnew
            continue
        fails = 0
        # accepted: look for events on (t, t + hs]
        t_new = t + hs
        theta_new = evaluate(Q_THETA, t_new, ynew, p, theta)
        hit = EV_NONE
        tau_hit = hs
        if solar:
            # a crossing of a break radius of eq. (8): the piece in use ends there
            zone = int(p[P_POWER_ZONE])
            rnew = math.sqrt(ynew[IR] ** 2 + ynew[IR + 1] ** 2 + ynew[IR + 2] ** 2)
            znew = solar_power_zone(rnew)
            if znew != zone:
                zone_next = zone + 1 if znew > zone else zone - 1  # the neighbouring piece
                jz = EV_CUTOFF if min(zone, zone_next) == ZONE_CUT else EV_PLATEAU
                g0 = _event_value(jz, t, y, p, theta, ev_codes, ev_targets)
                g1 = _event_value(jz, t_new, ynew, p, theta, ev_codes, ev_targets)
                tau = hs
                if (g0 > 0.0) != (g1 > 0.0) and g0 != 0.0:
                    tau = _locate(jz, t, y, fcur, hs, g0, g1, p, eps, theta,
                                     ev_codes, ev_targets, scratch)
                tau_hit = tau
                hit = jz
        if fixed_angles:
            cur = int(p[P_ALF_ACTIVE])
            best = best_fixed_angle(ynew, p)
            if best != cur:
                ja = EV_ANGLE0 - best
                g0 = _event_value(ja, t, y, p, theta, ev_codes, ev_targets)
                g1 = _event_value(ja, t_new, ynew, p, theta, ev_codes, ev_targets)
                tau = hs
                if g0 < 0.0 < g1:
                    tau = _locate(ja, t, y, fcur, hs, g0, g1, p, eps, theta,
                                     ev_codes, ev_targets, scratch)
                if hit == EV_NONE or tau < tau_hit:
                    tau_hit = tau
                    hit = ja
        if optimal_coast:
            knew = kappa(ynew)
            in_skip = p[P_TSKIP0] < t_new and t < p[P_TSKIP1]
            if not in_skip and ((eps == 1.0 and knew < 0.0) or (eps == 0.0 and knew > 0.0)):
                kold = kappa(y)
                if (kold > 0.0) != (knew > 0.0) and kold != 0.0:
                    tau = _locate(EV_KAPPA, t, y, fcur, hs, kold, knew, p, eps, theta,
                                     ev_codes, ev_targets, scratch)
                else:
                    tau = hs  # kappa reached zero at the step start: switch here
                if hit == EV_NONE or tau < tau_hit:
                    tau_hit = tau
                    hit = EV_KAPPA
        for j in range(nev):
            if ev_active[j] == 0:
                continue
            if not armed[j]:
                if ev_arm_codes[j] < 0 or evaluate(ev_arm_codes[j], t_new, ynew, p, theta_new) > ev_arm_values[j]:
                    armed[j] = True
                    g_prev[j] = evaluate(ev_codes[j], t_new, ynew, p, theta_new) - ev_targets[j]
                continue
            gnew = evaluate(ev_codes[j], t_new, ynew, p, theta_new) - ev_targets[j]
            if (gnew == 0.0) or ((gnew > 0.0) != (g_prev[j] > 0.0) and g_prev[j] != 0.0):
                tau = _locate(j, t, y, fcur, hs, g_prev[j], gnew, p, eps, theta,
                                 ev_codes, ev_targets, scratch)
                if tau < tau_hit or hit == EV_NONE:
                    tau_hit = tau
                    hit = j
            g_prev[j] = gnew
        if hit != EV_NONE and tau_hit < hs * (1.0 - 1e-13):
            # advance the full vector (state and sensitivities) to the event
            _rk4(t, y, tau_hit, p, eps, k, n, ynew, fcur, k2, k3, k4, tmp)
            counters[C_FEV] += 4
            hs = tau_hit
            t_new = t + hs
            theta_new = evaluate(Q_THETA, t_new, ynew, p, theta)
            rhs(t_new, ynew, p, eps, k, k1)
            counters[C_FEV] += 1
            kind = REC_SWITCH if hit == EV_KAPPA else REC_EVENT
        elif hit != EV_NONE:
            kind = REC_SWITCH if hit == EV_KAPPA else REC_EVENT
        # shift the controller memory
        for i in range(n):
            yprev2[i] = yprev[i]
            yprev[i] = y[i]
            fprev2[i] = fprev[i]
            fprev[i] = fcur[i]
            y[i] = ynew[i]
            fcur[i] = k1[i]
        t_prev = t
        t = t_new
        theta = theta_new
        counters[C_STEPS] += 1
        if kind == REC_PRINT:
            t_print += print_dt
        if hit < 0 and hit != EV_NONE:
            # a discontinuity of the right-hand side: engine switch at kappa = 0 (trajectory
            # interrupt, l. 962-977), a break radius of eq. (8), a fixed-angle change (50)
            if k > 0:
                _event_gradient(hit, t, y, p, theta, ev_codes, ev_targets, grad)
            eps_new = eps
            rec_kind = REC_STEP
            if hit == EV_KAPPA:
                eps_new = 0.0 if eps == 1.0 else 1.0
                counters[C_SWITCHES] += 1
                rec_kind = REC_SWITCH
            elif hit == EV_CUTOFF or hit == EV_PLATEAU:
                p[P_POWER_ZONE] = zone_next
            else:
                p[P_ALF_ACTIVE] = EV_ANGLE0 - hit
                rec_kind = REC_ANGLE
            if k > 0:
                rhs(t, y, p, eps_new, 0, fplus)
                gdot = 0.0
                for i in range(NY):
                    gdot += grad[i] * fcur[i]
                _saltation(y, k, grad, fcur, fplus, gdot)
            eps = eps_new
            rhs(t, y, p, eps, k, fcur)
            counters[C_FEV] += 1
            _record(rec_t, rec_y, rec_info, counters, t, y, eps, rec_kind, theta, hs)
            phase = 0  # restart the integrator after the interrupt
            h = hs if hs > 0.05 * h else h
            continue
        if hit >= 0:
            _record(rec_t, rec_y, rec_info, counters, t, y, eps, REC_EVENT, theta, hs)
            counters[C_EVENT] = hit
            floats[F_H] = h
            floats[F_THETA] = theta
            return EVENT, t, eps
        _record(rec_t, rec_y, rec_info, counters, t, y, eps, kind, theta, hs)
        floats[F_THETA] = theta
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
