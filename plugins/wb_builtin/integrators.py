"""Built-in integrators: NBODY's compiled RK4 and a DOP853 reference."""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from workbench.kernels import rk4_nbody as K
from workbench.kernels import trajectory_quantities as TQ
from workbench.kernels import electric as E
from workbench.kernels.dynamics import kappa, rhs
from workbench.kernels.layout import IM, IR, NY, P_COAST, P_POWER_ZONE, P_SOLAR, P_STEER, STEER_OPTIMAL
from workbench.options import Option


class NbodyRK4:
    """NBODY's fourth-order Runge-Kutta with its step-size controller, eqs. (99)-(108).

    Compiled (numba): a whole stage runs in one call; engine switches at kappa = 0 are
    located and applied inside, user events return to the engine.
    """

    description = "NBODY RK4 with the eqs. (101)-(108) step controller (compiled)"
    options = (
        Option("eref", float, 1e-4, low=1e-14, high=1e-1, description="reference relative error EREF"),
        Option("erlimt", float, None, low=1e-14, high=1.0,
               description="limit relative error ERLIMT; default 3 EREF (3e-4 in NBODY)"),
        Option("max_steps", int, 100000, low=1, description="step limit per flight (STPMX)"),
    )

    def __init__(self, eref=1e-4, erlimt=None, max_steps=100000):
        self.eref = eref
        self.erlimt = erlimt if erlimt is not None else 3.0 * eref
        self.max_steps = max_steps

    def integrate(self, seg):
        ev = seg.events
        rec = seg.records
        status, t, eps = K.integrate(
            seg.y, seg.t, seg.t_end, seg.p, seg.eps, seg.k, self.eref, self.erlimt,
            self.max_steps, ev.codes, ev.targets, ev.arm_codes, ev.arm_values, ev.active,
            seg.print_dt, seg.t_print, rec.t, rec.y, rec.info, rec.counters, rec.floats)
        seg.t, seg.eps = t, eps
        return status


class DOP853Reference:
    """scipy's DOP853 at tight tolerances: a truth propagator for tests and checks.

    Slow (the compiled right-hand side is called from Python), exact event location by
    scipy's root finder, the same switch and sensitivity-jump logic as NBODY's RK4.
    """

    description = "scipy DOP853 reference integrator (tests, accuracy checks)"
    options = (
        Option("rtol", float, 1e-12, low=1e-14, high=1e-3, description="relative tolerance"),
        Option("atol", float, 1e-12, low=0.0, description="absolute tolerance (scaled states)"),
    )

    def __init__(self, rtol=1e-12, atol=1e-12):
        self.rtol, self.atol = rtol, atol

    def integrate(self, seg):
        y, p, k = seg.y, seg.p, seg.k
        n = NY * (1 + k)
        rec = seg.records
        ev = seg.events
        out = np.empty(n)
        state = {"eps": seg.eps, "theta": seg.theta}

        def f(t, yy):
            rhs(t, yy, p, state["eps"], k, out)
            return out.copy()

        def kap(t, yy):
            return kappa(yy[:NY])

        # a switch off is kappa falling through zero, a switch on kappa rising (eq. 49);
        # the direction keeps a root at the restart time from being found again
        kap.terminal = True
        kap.direction = -1.0 if seg.eps == 1.0 else 1.0
        funcs = []
        optimal_coast = p[P_STEER] == STEER_OPTIMAL and p[P_COAST] != 0.0
        if optimal_coast:
            funcs.append(kap)
        # the break radii of the solar power curve, eq. (8): the piece in use (p[P_POWER_ZONE])
        # switches there, with the sensitivity jump, as in the compiled RK4
        zone_funcs = []
        if p[P_SOLAR] != 0.0:
            if p[P_POWER_ZONE] == E.ZONE_FROM_R:
                p[P_POWER_ZONE] = E.solar_power_zone(float(np.linalg.norm(y[IR:IR + 3])))
            for low in (E.ZONE_CUT, E.ZONE_PLATEAU):
                rb = E.solar_power_zone_boundary(low, low + 1)

                def zf(t, yy, rb=rb):
                    return float(np.linalg.norm(yy[IR:IR + 3])) - rb

                zf.terminal = True
                zf.low = low
                zone_funcs.append(zf)
                funcs.append(zf)

        def zone_directions():
            z = int(p[P_POWER_ZONE])
            for zf in zone_funcs:  # falling out of the upper piece, rising out of the lower
                zf.direction = -1.0 if z == zf.low + 1 else 1.0 if z == zf.low else 0.0

        zone_directions()
        user = []
        for j in range(len(ev.codes)):
            if not ev.active[j]:
                continue

            def g(t, yy, j=j):
                return TQ.evaluate(ev.codes[j], t, yy[:NY], p, state["theta"]) - ev.targets[j]

            g.terminal = True
            funcs.append(g)
            user.append(j)
        m_floor = 1e-4 * y[IM]  # the same stop as NBODY's RK4: all but 1e-4 of the mass burnt

        def mass_floor(t, yy):
            return yy[IM] - m_floor

        mass_floor.terminal = True
        mass_floor.direction = -1.0
        funcs.append(mass_floor)
        scale = np.abs(y) + 1.0
        K._record(rec.t, rec.y, rec.info, rec.counters, seg.t, y, seg.eps, K.REC_START, state["theta"])
        while seg.t < seg.t_end:
            sol = solve_ivp(f, (seg.t, seg.t_end), y.copy(), method="DOP853", rtol=self.rtol,
                            atol=self.atol * scale, events=funcs or None)
            rec.counters[K.C_FEV] += sol.nfev
            for i in range(1, len(sol.t)):
                th = TQ.evaluate(TQ.Q_THETA, sol.t[i], sol.y[:, i], p, state["theta"])
                state["theta"] = th
                rec.counters[K.C_STEPS] += 1
                K._record(rec.t, rec.y, rec.info, rec.counters, sol.t[i], sol.y[:, i], state["eps"],
                          K.REC_STEP, th, sol.t[i] - sol.t[i - 1])
            y[:] = sol.y[:, -1]
            seg.t = float(sol.t[-1])
            rec.floats[K.F_THETA] = state["theta"]
            if sol.status != 1:
                if sol.status < 0:
                    return K.FAILED
                rec.info[rec.counters[K.C_NREC] - 1, 1] = K.REC_END
                return K.DONE
            fired = [i for i, te in enumerate(sol.t_events) if len(te)]
            i = fired[0]
            if funcs[i] is mass_floor:
                return K.NO_MASS
            zf = funcs[i] if funcs[i] in zone_funcs else None
            if zf is not None:
                fminus = f(seg.t, y)
                p[P_POWER_ZONE] = zf.low if zf.direction < 0 else zf.low + 1
                if k:
                    grad = np.zeros(NY)
                    grad[IR:IR + 3] = y[IR:IR + 3] / np.linalg.norm(y[IR:IR + 3])
                    fplus = np.empty(NY)
                    rhs(seg.t, y[:NY].copy(), p, state["eps"], 0, fplus)
                    K._saltation(y, k, grad, fminus[:NY], fplus, float(grad @ fminus[:NY]))
                zone_directions()
                continue
            if optimal_coast and i == 0:
                fminus = f(seg.t, y)
                eps_new = 0.0 if state["eps"] == 1.0 else 1.0
                if k:
                    grad = np.empty(NY)
                    K._event_gradient(-1, seg.t, y, p, state["theta"], ev.codes, ev.targets, grad)
                    fplus = np.empty(NY)
                    rhs(seg.t, y[:NY].copy(), p, eps_new, 0, fplus)
                    K._saltation(y, k, grad, fminus[:NY], fplus, float(grad @ fminus[:NY]))
                state["eps"] = eps_new
                seg.eps = eps_new
                rec.counters[K.C_SWITCHES] += 1
                rec.info[rec.counters[K.C_NREC] - 1, 0] = eps_new
                rec.info[rec.counters[K.C_NREC] - 1, 1] = K.REC_SWITCH
                kap.direction = -1.0 if eps_new == 1.0 else 1.0
                continue
            j = user[i - (1 if optimal_coast else 0) - len(zone_funcs)]
            rec.info[rec.counters[K.C_NREC] - 1, 1] = K.REC_EVENT
            rec.counters[K.C_EVENT] = j
            return K.EVENT
        return K.DONE

