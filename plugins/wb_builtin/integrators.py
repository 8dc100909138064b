"""Built-in integrators: NBODY's RK4, DOP853, Prince-Dormand RK8(7) and MAESTRO's Sarafyan
RK7(4), all compiled.

None knows any physics: each calls the stage's generated right-hand side and event
functions (:mod:`workbench.kernels.signatures`) and shares the event locator and the jump
routine of :mod:`workbench.kernels.events`. ``dp87`` is the accurate default wherever
NBODY compatibility is not asked for; ``nbody-rk4`` reproduces the manual's runs.
"""

from __future__ import annotations

from workbench.kernels import tableaus as T
from workbench.options import IntervalTable, Option, parse_intervals

_SENS = Option("error_test", str, "state", choices=("state", "all"),
               description="what the step-size test measures: the state block (the sensitivity columns "
                           "ride on its steps, so a flight with partials takes the steps of the same flight "
                           "without), or all integrated variables, partials included (NBODY's rule, l. 892)")


class NbodyRK4:
    """NBODY's fourth-order Runge-Kutta with its step-size controller, eqs. (99)-(108).

    Compiled (numba): a whole stage runs in one call, events included; the initial step
    is the stage's STEP (default t_f/100, l. 954).
    """

    description = "NBODY RK4 with the eqs. (101)-(108) step controller (compiled)"
    options = (
        Option("eref", float, 1e-4, low=1e-14, high=1e-1, description="reference relative error EREF"),
        Option("erlimt", float, None, low=1e-14, high=1.0,
               description="limit relative error ERLIMT; default 3 EREF (3e-4 in NBODY)"),
        Option("max_steps", int, 100000, low=1, description="step limit per flight (STPMX)"),
        _SENS,
    )
    uses_stage_step = True

    def __init__(self, eref=1e-4, erlimt=None, max_steps=100000, error_test="state"):
        self.eref = eref
        # 3 EREF; at NBODY's default EREF exactly NBODY's default ERLIMT, 3e-4 (l. 1456-1457)
        self.erlimt = erlimt if erlimt is not None else (3.0e-4 if eref == 1e-4 else 3.0 * eref)
        self.max_steps = max_steps
        self.sens = int(error_test == "all")

    def integrate(self, seg):
        from workbench.kernels import rk4_nbody  # the compiled loop: loaded by the first flight

        return rk4_nbody.integrate(*seg.args(), self.sens, self.eref, self.erlimt, self.max_steps,
                                   seg.print_dt, seg.t_print, *seg.buffers())


class _EmbeddedRK:
    """An adaptive embedded Runge-Kutta pair of :mod:`workbench.kernels.erk`."""

    options = (
        Option("rtol", float, 1e-10, low=1e-15, high=1e-2, description="relative tolerance (per vector)"),
        Option("atol", float, 1e-10, low=0.0, description="absolute tolerance, in the state's units"),
        Option("max_steps", int, 100000, low=1, description="step limit per flight"),
        _SENS,
    )
    uses_stage_step = False
    tableau: tuple = ()

    def __init__(self, rtol=1e-10, atol=1e-10, max_steps=100000, error_test="state"):
        self.rtol, self.atol, self.max_steps = rtol, atol, max_steps
        self.sens = int(error_test == "all")

    def integrate(self, seg):
        A, c, b, e5, e3, expo = self.tableau
        from workbench.kernels import erk  # the compiled loop: loaded by the first flight

        return erk.integrate(*seg.args(), self.sens, A, c, b, e5, e3, expo, self.rtol, self.atol,
                             self.max_steps, seg.print_dt, seg.t_print, *seg.buffers())


class DOP853(_EmbeddedRK):
    """Dormand and Prince's 8th-order method with Hairer's 5(3) error estimator, compiled."""

    description = "DOP853 (Hairer's Dormand-Prince 8(5,3)), compiled"
    tableau = (T.DOP853_A, T.DOP853_C, T.DOP853_B, T.DOP853_E5, T.DOP853_E3, 1.0 / 8.0)


class RK87(_EmbeddedRK):
    """Prince and Dormand's RK8(7)13M: 8th order with a 7th-order embedded error estimate."""

    description = "Prince-Dormand RK8(7)13M, compiled: the accurate default"
    tableau = (T.RK87_A, T.RK87_C, T.RK87_B, T.RK87_E, T.DOP853_E3[:0], 1.0 / 8.0)


class SarafyanRK7(_EmbeddedRK):
    """MAESTRO's RKSEVN: Sarafyan's 7th-order, 10-stage Runge-Kutta with the embedded
    4th-order estimate (K0 + 4 K2 + K3)/6 (the printed K4 corrected, inventory sec. 3.11).

    The step size follows the shared controller of :mod:`workbench.kernels.erk` with the
    exponent 1/5 of MAESTRO's rule H (ERRC/err)^(1/5) (l. 7317); the error is the
    4th-order estimate's, so the 7th-order solution carried on is far more accurate than
    the tolerance (MAESTRO's ERRC is likewise a bound on that difference)."""

    description = "MAESTRO RKSEVN: Sarafyan 7th-order Runge-Kutta with the embedded 4th-order estimate, compiled"
    tableau = (T.SARAFYAN_A, T.SARAFYAN_C, T.SARAFYAN_B, T.SARAFYAN_E, T.DOP853_E3[:0], 1.0 / 5.0)


class MaestroTwelve:
    """MAESTRO's TWELVE: the 12th-order summed Adams predictor-corrector with a fixed step
    (the stage's ``step``, default t_f/100, or the ``compute_intervals`` table), started and
    restarted at every event and table switch by Sarafyan's RK7 with half steps
    (:mod:`workbench.kernels.twelve`)."""

    description = ("MAESTRO TWELVE: 12th-order summed Adams predictor-corrector, fixed step (the stage's step or "
                   "the compute-interval table), "
                   "RK7 start-up and restarts at events, compiled")
    options = (
        Option("tol", float, 1e-12, low=0.0, high=1e-3,
               description="corrector convergence: the largest change relative to the state (TOL, INPUT 8)"),
        Option("iterations", int, 3, low=1, high=10, description="corrector iterations at most (3 in MAESTRO)"),
        Option("max_steps", int, 1000000, low=1, description="step limit per flight"),
        IntervalTable("compute_intervals", default=(),
                      description="the compute-interval table (TCOMP/DELT, INPUT 170-189): entries 'DELT until TCOMP' "
                                  "and a last 'DELT' (times from departure), e.g. ['300 s until 1 h', '1800 s until "
                                  "5 h', '5 h'] (CONTRL's table below 20000 km); default the stage's step throughout"),
    )
    uses_stage_step = True

    def __init__(self, tol=1e-12, iterations=3, max_steps=1000000, compute_intervals=()):
        self.tol, self.iterations, self.max_steps = tol, iterations, max_steps
        self.compute_intervals = tuple(compute_intervals)
        self._table = None
        if self.compute_intervals:
            import numpy as np

            rows = parse_intervals(self.compute_intervals, "compute_intervals")
            self._table = (np.array([end for _, end in rows]), np.array([dt for dt, _ in rows]))

    def integrate(self, seg):
        import numpy as np

        from workbench.kernels import twelve  # the compiled loop: loaded by the first flight

        args = seg.args()
        tcomp, delt = self._table if self._table is not None else (np.array([np.inf]), np.array([float(seg.h)]))
        return twelve.integrate(*args[:11], seg.h, tcomp, delt, self.tol, self.iterations, self.max_steps,
                                seg.print_dt, seg.t_print, *seg.buffers())
