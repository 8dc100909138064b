"""MAESTRO's TWELVE: the 12th-order summed Stormer-Cowell / Adams predictor-corrector with
a Runge-Kutta start-up, compiled and physics-free (CR-132910 l. 8858-8978).

Second-order equations y'' = f(t, y, y') (MAESTRO's METH 1 and 2): the position by the
Stormer predictor and Cowell corrector, the velocity by Adams-Bashforth and
Adams-Moulton on the same back values of f; first-order equations y' = F(t, y) (the
element methods) by the Adams pair alone. Coefficients: :mod:`.multistep_coefficients`
(exact rationals; the printed beta_4 corrected).

Start-up (KDIS = 1: the first step and after every discontinuity): Sarafyan's RK7
(:data:`workbench.kernels.tableaus.SARAFYAN_A`) with half the step, keeping f at every
second point, ten back values; then the sums from the correctors at the last of them:
PS_9 = y_10/h^2 - sum beta_i f_{11-i}, IS_9 = y'_10/h - sum beta*_i f_{11-i},
IS_10 = IS_9 + f_10 and **PS_10 = PS_9 + IS_10** (the printed "+ IS_9" breaks
exactness at degree 2, inventory sec. 3.11). Each step: predict, evaluate, correct, and
repeat evaluate-correct while the correction moves the state by more than ``tol``
(relative), at most ``iterations`` times (MAESTRO: 3); then the sums advance.

The step is fixed ("there are no provisions for modifying the back value table",
l. 8950): a discontinuity is a new start-up (:func:`workbench.integrators_multistep`'s
segments). The functions take the right-hand side as a compiled function argument:
``acc(t, y, v, d, out)`` (second order) or ``rhs(t, y, d, out)`` (first order), with
``d`` an integer array of discrete state (as the engine's): the segment driver sets d[0]
to the segment's index, so a force switched at a discontinuity takes its value on the
segment's own side there.
"""

import numpy as np
from .jit import njit  # deferred: compiled when the first flight needs it

from . import multistep_coefficients as MC
from .tableaus import SARAFYAN_A, SARAFYAN_B, SARAFYAN_C

ALPHA = np.array([float(x) for x in MC.ALPHA])
BETA = np.array([float(x) for x in MC.BETA])
ALPHA_STAR = np.array([float(x) for x in MC.ALPHA_STAR])
BETA_STAR = np.array([float(x) for x in MC.BETA_STAR])
NBACK = 10


@njit
def _rk7_second_order(acc, t, y, v, d, h, A, b, c):
    """One Sarafyan RK7 step of y'' = acc(t, y, v) written as (y, v)' = (v, acc)."""
    n = y.shape[0]
    s = b.shape[0]
    Ky = np.zeros((s, n))
    Kv = np.zeros((s, n))
    yt = np.empty(n)
    vt = np.empty(n)
    a = np.empty(n)
    for st in range(s):
        for i in range(n):
            sy = 0.0
            sv = 0.0
            for j in range(st):
                sy += A[st, j] * Ky[j, i]
                sv += A[st, j] * Kv[j, i]
            yt[i] = y[i] + h * sy
            vt[i] = v[i] + h * sv
        acc(t + c[st] * h, yt, vt, d, a)
        for i in range(n):
            Ky[st, i] = vt[i]
            Kv[st, i] = a[i]
    for i in range(n):
        sy = 0.0
        sv = 0.0
        for j in range(s):
            sy += b[j] * Ky[j, i]
            sv += b[j] * Kv[j, i]
        y[i] += h * sy
        v[i] += h * sv


@njit
def start_second_order(acc, t0, y0, v0, d, h, F, y, v):
    """The start-up: F[j] = f at t0 + j h (j = 0..9) by RK7 with h/2; y, v at t0 + 9 h."""
    A, b, c = SARAFYAN_A, SARAFYAN_B, SARAFYAN_C
    y[:] = y0
    v[:] = v0
    acc(t0, y, v, d, F[0])
    for j in range(1, NBACK):
        for half in range(2):
            _rk7_second_order(acc, t0 + (j - 1) * h + half * 0.5 * h, y, v, d, 0.5 * h, A, b, c)
        acc(t0 + j * h, y, v, d, F[j])


@njit
def march_second_order(acc, t9, F, y, v, d, h, nsteps, tol, iterations, out_y, out_v):
    """From the ten back values F (oldest first; F[9] at t9, the state y, v there), take
    ``nsteps`` steps; out_y[k], out_v[k] at t9 + (k + 1) h. Returns the corrector
    iterations that did not converge."""
    n = y.shape[0]
    h2 = h * h
    PS = np.empty(n)
    IS = np.empty(n)
    for i in range(n):  # the sums at the last start-up point from the correctors
        sb = 0.0
        sbs = 0.0
        for k in range(NBACK):
            sb += BETA[k] * F[NBACK - 1 - k, i]
            sbs += BETA_STAR[k] * F[NBACK - 1 - k, i]
        ps = y[i] / h2 - sb
        is_ = v[i] / h - sbs
        IS[i] = is_ + F[NBACK - 1, i]
        PS[i] = ps + IS[i]
    Fn = np.empty(n)
    yp = np.empty(n)
    vp = np.empty(n)
    misses = 0
    for step in range(nsteps):
        t = t9 + (step + 1) * h
        for i in range(n):  # predictor: f_k .. f_{k-9}
            sa = 0.0
            sas = 0.0
            for k in range(NBACK):
                sa += ALPHA[k] * F[NBACK - 1 - k, i]
                sas += ALPHA_STAR[k] * F[NBACK - 1 - k, i]
            yp[i] = h2 * (PS[i] + sa)
            vp[i] = h * (IS[i] + sas)
        for it in range(iterations):
            acc(t, yp, vp, d, Fn)
            moved = 0.0
            scale = 0.0
            for i in range(n):  # corrector: f_{k+1} .. f_{k-8}
                sb = BETA[0] * Fn[i]
                sbs = BETA_STAR[0] * Fn[i]
                for k in range(1, NBACK):
                    sb += BETA[k] * F[NBACK - k, i]
                    sbs += BETA_STAR[k] * F[NBACK - k, i]
                yc = h2 * (PS[i] + sb)
                vc = h * (IS[i] + sbs)
                moved = max(moved, abs(yc - yp[i]))
                scale = max(scale, abs(yc))
                yp[i] = yc
                vp[i] = vc
            if moved <= tol * scale:
                break
            if it == iterations - 1:
                misses += 1
        acc(t, yp, vp, d, Fn)  # the derivative of the accepted state (MAESTRO's KORECT = 0)
        for k in range(NBACK - 1):
            for i in range(n):
                F[k, i] = F[k + 1, i]
        for i in range(n):
            F[NBACK - 1, i] = Fn[i]
            IS[i] += Fn[i]
            PS[i] += IS[i]
            y[i] = yp[i]
            v[i] = vp[i]
            out_y[step, i] = yp[i]
            out_v[step, i] = vp[i]
    return misses


@njit
def march_first_order(rhs, t9, F, y, d, h, nsteps, tol, iterations, out_y):
    """The Adams pair for y' = rhs(t, y) from ten back values (as march_second_order)."""
    n = y.shape[0]
    IS = np.empty(n)
    for i in range(n):
        sbs = 0.0
        for k in range(NBACK):
            sbs += BETA_STAR[k] * F[NBACK - 1 - k, i]
        IS[i] = y[i] / h - sbs + F[NBACK - 1, i]
    Fn = np.empty(n)
    yp = np.empty(n)
    misses = 0
    for step in range(nsteps):
        t = t9 + (step + 1) * h
        for i in range(n):
            sas = 0.0
            for k in range(NBACK):
                sas += ALPHA_STAR[k] * F[NBACK - 1 - k, i]
            yp[i] = h * (IS[i] + sas)
        for it in range(iterations):
            rhs(t, yp, d, Fn)
            moved = 0.0
            scale = 0.0
            for i in range(n):
                sbs = BETA_STAR[0] * Fn[i]
                for k in range(1, NBACK):
                    sbs += BETA_STAR[k] * F[NBACK - k, i]
                yc = h * (IS[i] + sbs)
                moved = max(moved, abs(yc - yp[i]))
                scale = max(scale, abs(yc))
                yp[i] = yc
            if moved <= tol * scale:
                break
            if it == iterations - 1:
                misses += 1
        rhs(t, yp, d, Fn)
        for k in range(NBACK - 1):
            for i in range(n):
                F[k, i] = F[k + 1, i]
        for i in range(n):
            F[NBACK - 1, i] = Fn[i]
            IS[i] += Fn[i]
            y[i] = yp[i]
            out_y[step, i] = yp[i]
    return misses


def integrate_second_order(acc, t0, y0, v0, h, t_end, discontinuities=(), tol=1e-13, iterations=3):
    """y'' = acc(t, y, v) from t0 to t_end with the fixed step nearest h, a new start-up at
    each time of ``discontinuities`` (MAESTRO's KDIS = 1 at ignition and burnout): every
    segment between them is a whole number (>= 9) of steps. Returns the times, y and v at
    the end of every multistep step and of every start-up, and the count of corrector
    iterations that did not converge."""
    cuts = [t0] + sorted(t for t in discontinuities if t0 < t < t_end) + [t_end]
    y = np.array(y0, dtype=float)
    v = np.array(v0, dtype=float)
    n = y.shape[0]
    ts, ys, vs = [t0], [y.copy()], [v.copy()]
    misses = 0
    d = np.zeros(1, dtype=np.int64)
    for seg, (a, b) in enumerate(zip(cuts[:-1], cuts[1:])):
        steps = max(NBACK - 1, int(round((b - a) / h)))
        hs = (b - a) / steps
        F = np.zeros((NBACK, n))
        yy, vv = np.empty(n), np.empty(n)
        d[0] = seg
        start_second_order(acc, a, y, v, d, hs, F, yy, vv)
        ts.append(a + (NBACK - 1) * hs)
        ys.append(yy.copy())
        vs.append(vv.copy())
        m = steps - (NBACK - 1)
        if m:
            oy, ov = np.zeros((m, n)), np.zeros((m, n))
            misses += march_second_order(acc, a + (NBACK - 1) * hs, F, yy, vv, d, hs, m, tol, iterations, oy, ov)
            ts.extend(a + hs * np.arange(NBACK, steps + 1))
            ys.extend(oy)
            vs.extend(ov)
        y, v = ys[-1].copy(), vs[-1].copy()
    return np.array(ts), np.array(ys), np.array(vs), misses
