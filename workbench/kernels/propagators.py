"""MAESTRO's propagation methods beside Cowell, compiled: Encke with rectification and the
averaged mean-element equations (CR-132910 l. 3276-3418, 1802-1886; inventory 3.8-3.9).

Both take the case's generated right-hand side ``rhs(t, y, p, d, k, dy, w)`` (the Cowell
form, :mod:`workbench.dynamics.codegen`) as the source of the total acceleration, so every
force plugin works with them; they integrate their own variables with one adaptive loop
(Prince and Dormand's RK8(7)13M, :mod:`.tableaus`; the step controlled on the error of the
total state, per vector, as :mod:`.erk` does).

Encke (METH 2, l. 3309-3335): R = R_ref(t) + xi with R_ref on the osculating conic of the
last rectification (the universal-variable Kepler solution of :mod:`.conic`);
xi'' = a(R, V) + mu R_ref/|R_ref|^3 (the total acceleration less the reference's; in
double precision the difference needs no f(q) series). Rectification (l. 3333): after a
step with |xi|^2/|R_ref|^2 > ``rect`` (MAESTRO: 0.001; the printed |X|^2 read as
|R_ref|^2) the reference becomes the current state and xi = 0.

Averaging (METH 5, NICE/Mean set p, e, M, omega, i, Omega, here in the order of
:mod:`.elements`: e, omega, Omega, i, M, p): mean-element rates
<dE/dt> = (1/T) int_0^T f(E, t) dt = (1/T) int_0^{2 pi} f r^2/h d nu, over the true anomaly
nu of the mean conic at frozen time t (l. 1867), by Gauss-Legendre quadrature on ``int``
equal sub-intervals (nodes and weights given, l. 1873); f are Gauss's equations of
:func:`.elements.rates` with the perturbing acceleration (the total less the central
point mass).
"""

import math

import numpy as np
from .jit import njit  # deferred: compiled when the first flight needs it

from . import conic
from . import elements as EL
from .layout import NY, P_MU
from .tableaus import RK87_A, RK87_B, RK87_C, RK87_E

ENCKE = 0
AVERAGED = 1
COWELL = 2  # R, V directly (for the method table's segments; the engine's flights are Cowell's too)
ELEMENTS_U = 3  # METH 7: p, e cos omega, e sin omega, u = omega + nu, i, Omega


@njit(cache=True)
def u_set_from_cartesian(mu, x, y, z, vx, vy, vz):
    """(p, e cos omega, e sin omega, u, i, Omega) of a state: METH 7's set, regular at e = 0."""
    p, e, inc, node, om, nu = conic.to_elements(mu, x, y, z, vx, vy, vz)
    return p, e * math.cos(om), e * math.sin(om), om + nu, inc, node


@njit(cache=True)
def u_set_to_cartesian(mu, p, ec, es, u, inc, node):
    e = math.sqrt(ec * ec + es * es)
    om = math.atan2(es, ec) if e > 0.0 else 0.0
    return conic.from_elements(mu, p, e, inc, node, om, u - om)


@njit(cache=True)
def u_set_rates(mu, s, ax, ay, az, out):
    """METH 7's variation of parameters (l. 3375-3397, with the inventory's corrections):
    R, C, W the radial, circumferential and normal components of the perturbing
    acceleration (the rows of [A]), r = p/(1 + e cos omega cos u + e sin omega sin u),

    p' = 2 r sqrt(p/mu) C,
    (e cos w)' = sqrt(p/mu) {sin u R + [(1 + r/p) cos u + (r/p) e cos w] C + (r/p) e sin w sin u cot i W},
    (e sin w)' = sqrt(p/mu) {-cos u R + [(1 + r/p) sin u + (r/p) e sin w] C - (r/p) e cos w sin u cot i W},
    u' = sqrt(mu p)/r^2 - (r/sqrt(mu p)) sin u cot i W,
    i' = r cos u W/sqrt(mu p),  Omega' = r sin u W/(sin i sqrt(mu p))."""
    p, ec, es, u, inc, node = s[0], s[1], s[2], s[3], s[4], s[5]
    cu, su, ci, si, cn, sn = math.cos(u), math.sin(u), math.cos(inc), math.sin(inc), math.cos(node), math.sin(node)
    R = ax * (cn * cu - sn * su * ci) + ay * (sn * cu + cn * su * ci) + az * su * si
    C = ax * (-cn * su - sn * cu * ci) + ay * (-sn * su + cn * cu * ci) + az * cu * si
    W = ax * sn * si - ay * cn * si + az * ci
    r = p / (1.0 + ec * cu + es * su)
    q = math.sqrt(p / mu)
    h = math.sqrt(mu * p)
    k = r / p
    cot = ci / si
    out[0] = 2.0 * r * q * C
    out[1] = q * (su * R + ((1.0 + k) * cu + k * ec) * C + k * es * su * cot * W)
    out[2] = q * (-cu * R + ((1.0 + k) * su + k * es) * C - k * ec * su * cot * W)
    out[3] = h / (r * r) - r / h * su * cot * W
    out[4] = r * cu * W / h
    out[5] = r * su * W / (si * h)


@njit(cache=True)
def true_set_from_cartesian(mu, x, y, z, vx, vy, vz):
    """(p, e, f, omega, i, Omega) of a state: METH 3's set (NICE/True)."""
    p, e, inc, node, om, nu = conic.to_elements(mu, x, y, z, vx, vy, vz)
    return p, e, nu, om, inc, node


@njit(cache=True)
def true_set_to_cartesian(mu, p, e, f, om, inc, node):
    return conic.from_elements(mu, p, e, inc, node, om, f)


@njit(cache=True)
def true_set_rates(mu, s, ax, ay, az, out):
    """METH 3's variation of parameters in Gauss's form (l. 3355-3372, with the inventory's
    correction of f' to sqrt(mu p)/r^2): R, C, W as in :func:`u_set_rates`, u = omega + f,
    r = p/(1 + e cos f),

    p' = 2 r sqrt(p/mu) C,  e' = sqrt(p/mu) {R sin f + (r/p)[2 cos f + e(1 + cos^2 f)] C},
    omega' = sqrt(p/mu) {(sin f/e)(1 + r/p) C - (cos f/e) R - (r/p) sin u cot i W},
    f' = sqrt(mu p)/r^2 + (1/e) sqrt(p/mu) {cos f R - sin f (1 + r/p) C},
    i' = r cos u W/sqrt(mu p),  Omega' = r sin u W/(sin i sqrt(mu p)).
    Singular at e = 0 and i = 0 (METH 7's set is regular at e = 0)."""
    p, e, f, om, inc, node = s[0], s[1], s[2], s[3], s[4], s[5]
    u = om + f
    cu, su, ci, si, cn, sn = math.cos(u), math.sin(u), math.cos(inc), math.sin(inc), math.cos(node), math.sin(node)
    R = ax * (cn * cu - sn * su * ci) + ay * (sn * cu + cn * su * ci) + az * su * si
    C = ax * (-cn * su - sn * cu * ci) + ay * (-sn * su + cn * cu * ci) + az * cu * si
    W = ax * sn * si - ay * cn * si + az * ci
    cf, sf = math.cos(f), math.sin(f)
    r = p / (1.0 + e * cf)
    q = math.sqrt(p / mu)
    h = math.sqrt(mu * p)
    k = r / p
    out[0] = 2.0 * r * q * C
    out[1] = q * (sf * R + k * (2.0 * cf + e * (1.0 + cf * cf)) * C)
    out[2] = h / (r * r) + q / e * (cf * R - sf * (1.0 + k) * C)
    out[3] = q * (sf / e * (1.0 + k) * C - cf / e * R - k * su * ci / si * W)
    out[4] = r * cu * W / h
    out[5] = r * su * W / (si * h)


@njit(cache=True)
def _encke_derivs(rhs, t, s, p, d, w, ctx, y, dy, out):
    """(xi', xi'') at t; ctx = [t_ref, R0, V0, ...]."""
    mu = p[P_MU]
    ref = conic.kepler(mu, ctx[1], ctx[2], ctx[3], ctx[4], ctx[5], ctx[6], t - ctx[0])
    for i in range(6):
        y[i] = ref[i] + s[i]
    rhs(t, y, p, d, 0, dy, w)
    r2 = ref[0] * ref[0] + ref[1] * ref[1] + ref[2] * ref[2]
    k = mu / (r2 * math.sqrt(r2))
    for i in range(3):
        out[i] = s[3 + i]
        out[3 + i] = dy[3 + i] + k * ref[i]


@njit(cache=True)
def _averaged_derivs(rhs, t, s, p, d, w, ctx, y, dy, out):
    """<d elements/dt> at t; ctx = [.., n_nodes, int, nodes..., weights...] from slot 8."""
    mu = p[P_MU]
    e, om, node, inc, pp = s[0], s[1], s[2], s[3], s[5]  # the rates do not depend on M
    nq = int(ctx[8])
    ni = int(ctx[9])
    for i in range(6):
        out[i] = 0.0
    a = pp / (1.0 - e * e)
    n = math.sqrt(mu / (a * a * a))
    period = 2.0 * math.pi / n
    h = math.sqrt(mu * pp)
    width = 2.0 * math.pi / ni
    for j in range(ni):
        mid = (j + 0.5) * width
        for q in range(nq):
            nu = mid + 0.5 * width * ctx[10 + q]
            wq = 0.5 * width * ctx[10 + nq + q]
            E = 2.0 * math.atan2(math.sqrt(1.0 - e) * math.sin(0.5 * nu), math.sqrt(1.0 + e) * math.cos(0.5 * nu))
            Mq = E - e * math.sin(E)
            st = EL.to_cartesian(e, om, node, inc, Mq, pp, mu)
            for i in range(6):
                y[i] = st[i]
            rhs(t, y, p, d, 0, dy, w)
            r = math.sqrt(st[0] * st[0] + st[1] * st[1] + st[2] * st[2])
            k = mu / (r * r * r)
            rt = EL.rates(e, om, node, inc, Mq, pp, st[0], st[1], st[2], dy[3] + k * st[0], dy[4] + k * st[1],
                          dy[5] + k * st[2], mu)
            dt_dnu = r * r / h
            for i in range(6):
                # M's rate less the mean motion: n is averaged exactly, not by the quadrature
                out[i] += wq * (rt[i] - (n if i == 4 else 0.0)) * dt_dnu
    for i in range(6):
        out[i] /= period
    out[4] += n


@njit(cache=True)
def _cowell_derivs(rhs, t, s, p, d, w, y, dy, out):
    for i in range(6):
        y[i] = s[i]
    rhs(t, y, p, d, 0, dy, w)
    for i in range(6):
        out[i] = dy[i]


@njit(cache=True)
def _u_set_derivs(rhs, t, s, p, d, w, y, dy, out):
    mu = p[P_MU]
    st = u_set_to_cartesian(mu, s[0], s[1], s[2], s[3], s[4], s[5])
    for i in range(6):
        y[i] = st[i]
    rhs(t, y, p, d, 0, dy, w)
    r = math.sqrt(st[0] * st[0] + st[1] * st[1] + st[2] * st[2])
    k = mu / (r * r * r)
    u_set_rates(mu, s, dy[3] + k * st[0], dy[4] + k * st[1], dy[5] + k * st[2], out)


@njit(cache=True)
def _derivs(method, rhs, t, s, p, d, w, ctx, y, dy, out):
    if method == ELEMENTS_U:
        _u_set_derivs(rhs, t, s, p, d, w, y, dy, out)
    elif method == ENCKE:
        _encke_derivs(rhs, t, s, p, d, w, ctx, y, dy, out)
    elif method == COWELL:
        _cowell_derivs(rhs, t, s, p, d, w, y, dy, out)
    else:
        _averaged_derivs(rhs, t, s, p, d, w, ctx, y, dy, out)


@njit(cache=True)
def _total(p, ctx, t, s, out):
    """The total Cartesian state of Encke's deviation s at t."""
    ref = conic.kepler(p[P_MU], ctx[1], ctx[2], ctx[3], ctx[4], ctx[5], ctx[6], t - ctx[0])
    for i in range(6):
        out[i] = ref[i] + s[i]


@njit(cache=True)
def _scale(method, t, s, ctx, p, rtol, atol, sc):
    """Error scales per vector: of the total position and velocity (Encke), or of the
    elements (e, the three angles, M, p) for the averaged equations."""
    if method != AVERAGED:
        if method == ENCKE:
            ref = conic.kepler(p[P_MU], ctx[1], ctx[2], ctx[3], ctx[4], ctx[5], ctx[6], t - ctx[0])
        else:
            ref = (s[0], s[1], s[2], s[3], s[4], s[5])
        rn = math.sqrt(ref[0] ** 2 + ref[1] ** 2 + ref[2] ** 2)
        vn = math.sqrt(ref[3] ** 2 + ref[4] ** 2 + ref[5] ** 2)
        for i in range(3):
            sc[i] = atol + rtol * rn
            sc[3 + i] = atol + rtol * vn
    elif method == ELEMENTS_U:
        sc[0] = atol + rtol * abs(s[0])
        for i in range(1, 6):
            sc[i] = atol + rtol * (1.0 if i < 3 else math.pi)
    else:
        sc[0] = atol + rtol
        for i in range(1, 5):
            sc[i] = atol + rtol * math.pi
        sc[5] = atol + rtol * abs(s[5])


@njit(cache=True)
def _record(method, p, ctx, t, s, out):
    """What a record holds: the Cartesian state (Encke, the element set), the averaged
    method's mean elements."""
    if method == ENCKE:
        _total(p, ctx, t, s, out)
    elif method == ELEMENTS_U:
        st = u_set_to_cartesian(p[P_MU], s[0], s[1], s[2], s[3], s[4], s[5])
        for i in range(6):
            out[i] = st[i]
    else:
        for i in range(6):
            out[i] = s[i]


@njit(cache=True)
def integrate(method, rhs, t0, s0, t_end, p, d, ctx, y_template, rtol, atol, h0, h_max, max_steps, rect, out_t, out_s):
    """Integrate the method's 6 variables from t0 to t_end (adaptive RK8(7)); Encke
    rectifies into ``ctx`` in place. Records every accepted step in out_t/out_s (as many as
    fit: Encke's as the total Cartesian state, the averaged method's as mean elements).
    Steps are at most ``h_max``: Encke's deviation equation xi'' = G xi has the gravity
    gradient's time scale, which its tiny error estimate does not see (unbounded steps
    would amplify rounding by G h^2).
    Returns (records, steps, rectifications, status 0 ok / 1 too many steps)."""
    s = s0.copy()
    nst = RK87_B.shape[0]
    K = np.zeros((nst, 6))
    tmp = np.empty(6)
    sc = np.empty(6)
    y = y_template.copy()
    dy = np.zeros(NY)
    w = np.zeros(600)
    t = t0
    h = h0 if h0 > 0 else (t_end - t0) / 1000.0
    nrec = 0
    steps = 0
    rects = 0
    if out_t.shape[0] > 0:
        out_t[0] = t
        _record(method, p, ctx, t, s, out_s[0])
        nrec = 1
    while t < t_end and steps < max_steps:
        h = min(h, h_max)
        if t + h > t_end:
            h = t_end - t
        _derivs(method, rhs, t, s, p, d, w, ctx, y, dy, K[0])
        for st in range(1, nst):
            for i in range(6):
                acc = 0.0
                for j in range(st):
                    acc += RK87_A[st, j] * K[j, i]
                tmp[i] = s[i] + h * acc
            _derivs(method, rhs, t + RK87_C[st] * h, tmp, p, d, w, ctx, y, dy, K[st])
        _scale(method, t, s, ctx, p, rtol, atol, sc)
        err = 0.0
        for i in range(6):
            e = 0.0
            for j in range(nst):
                e += RK87_E[j] * K[j, i]
            err += (h * e / sc[i]) ** 2
        err = math.sqrt(err / 6.0)
        if err <= 1.0 or h < 1e-6:
            for i in range(6):
                acc = 0.0
                for j in range(nst):
                    acc += RK87_B[j] * K[j, i]
                s[i] += h * acc
            t += h
            steps += 1
            if method == ENCKE:
                ref = conic.kepler(p[P_MU], ctx[1], ctx[2], ctx[3], ctx[4], ctx[5], ctx[6], t - ctx[0])
                r2 = ref[0] ** 2 + ref[1] ** 2 + ref[2] ** 2
                if (s[0] ** 2 + s[1] ** 2 + s[2] ** 2) / r2 > rect:
                    ctx[0] = t
                    for i in range(6):
                        ctx[1 + i] = ref[i] + s[i]
                        s[i] = 0.0
                    rects += 1
            if nrec < out_t.shape[0]:
                out_t[nrec] = t
                _record(method, p, ctx, t, s, out_s[nrec])
                nrec += 1
            h *= min(4.0, max(0.2, 0.9 * err ** (-1.0 / 8.0))) if err > 0 else 4.0
        else:
            h *= max(0.2, 0.9 * err ** (-1.0 / 8.0))
    return nrec, steps, rects, 0 if t >= t_end else 1
