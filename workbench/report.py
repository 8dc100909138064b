"""Printed output in NBODY's formats: the full-output block (l. 1550-1608), the stage
line, the iteration set-up table and the one-line summary (l. 1610-1620).

Plain text, so the same lines serve the terminal, files and the TUI.
"""

from __future__ import annotations

import math

import numpy as np

from . import quantities as Q
from .kernels import rk4_nbody as K
from .kernels import trajectory_quantities as TQ
from .kernels import earth_forces as EF
from .kernels.dynamics import kappa, kappa_dot
from .kernels.layout import (IC, ILM, ILR, ILV, IM, IMD, IR, IV, P_AEXIT, P_ALPHA, P_ATMOS,
                             P_BETA, P_MU, P_RBODY, P_REFA, P_STEER, STEER_OPTIMAL, STEER_SPECIFIED)
from .orbit import elements
from .units import from_si

DEG = 180.0 / math.pi


def g(x: float) -> str:
    """NBODY-like number: 8 significant digits, exponent form outside 1e-3 .. 1e8."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return str(x)
    if x == 0:
        return "0"
    ax = abs(x)
    if 1e-3 <= ax < 1e8:
        digits = max(0, 7 - int(math.floor(math.log10(ax))))
        return f"{x:.{digits}f}"
    return f"{x:.7E}"


def block(flight, i: int, body: str = "SUN") -> list[str]:
    """The full-output block of record i of a flight."""
    t = float(flight.t[i])
    y = flight.y[i]
    info = flight.info[i]
    if int(info[1]) == K.REC_LIFTOFF:
        return liftoff_block(flight, i)
    p = flight.params[min(_stage_of(flight, t, int(info[1]) == K.REC_START), len(flight.params) - 1)]
    R, V = y[IR:IR + 3], y[IV:IV + 3]
    el = elements(R, V, p[P_MU])
    r, v = float(np.linalg.norm(R)), float(np.linalg.norm(V))
    gamma = math.asin(max(-1.0, min(1.0, float(R @ V) / (r * v))))
    theta = float(info[2])
    L = y[ILV:ILV + 3]
    lam = float(np.linalg.norm(L))
    alfa = math.nan
    if lam > 0:
        # angle from the thrust (primer) to the velocity, signed in the x-y plane as the
        # manual prints it (Example 3 starts at -11.63 deg: thrust 103 deg, velocity 91.37 deg)
        alfa = math.acos(max(-1.0, min(1.0, float(L @ V) / (lam * v)))) * DEG
        if L[0] * V[1] - L[1] * V[0] < 0:
            alfa = -alfa
    elif p[P_STEER] == STEER_SPECIFIED:
        alfa = p[P_ALPHA] * DEG  # the programmed angle (from V_r, or alpha_c with ALPHAC)
    lines = [
        f"STEP= {int(info[3])}. + {int(info[4])}.  ECCENTRICITY= {g(el['e'])}  OMEGA= {g(el['omega'])}  "
        f"V= {g(v)}  R= {g(r)}  REFER={body[:4].upper()}  RECT {2 if abs(R[2]) + abs(V[2]) == 0 else 3}",
        f"TIME= {g(t)}  SEMILATUS R.= {g(el['p'])}  TRU A= {g(el['nu'])}  VX= {g(V[0])}  X= {g(R[0])}  "
        f"RMASS= {g(y[IM])}",
        f"DAYS= {t / 86400.0:.4f}  MEAN ANOMALY= {g(el['M'])}  NODE= {g(el['node'])}  VY= {g(V[1])}  "
        f"Y= {g(R[1])}  REVS.= {g(theta / (2 * math.pi))}",
        f"ALFA= {g(alfa)}  PATH ANGLE= {g(gamma * DEG)}  INCL= {g(el['incl'])}  VZ= {g(V[2])}  Z= {g(R[2])}  "
        f"DELT= {g(float(info[5]))}",
    ]
    if p[P_ATMOS]:
        lines.extend(atmosphere_lines(t, y, p, float(info[0])))
    if lam > 0:
        psi = TQ.evaluate(TQ.Q_PSI, t, y, p, theta) * DEG
        dpsi = TQ.evaluate(TQ.Q_PSI_DOT, t, y, p, theta) * DEG
        lines.append(f"PSI= {g(psi)}  DPSI= {g(dpsi)}  THETA= {g(theta * DEG)}  DK= {g(kappa_dot(y))}  "
                     f"K= {g(kappa(y))}  L7= {g(y[ILM])}")
        lines.append("  ".join(f"L{j + 1}= {g(y[ILV + j])}" for j in range(3)) + "  " +
                     "  ".join(f"L{j + 4}= {g(y[ILR + j])}" for j in range(3)))
    return lines


def atmosphere_lines(t, y, p, eps) -> list[str]:
    """The two lines of atmospheric flight (l. 1579-1594): BETA, R PATH ANGLE, DRAG, VR, G,
    PUSH / ALT., MACH NUMBER, LIFT, CD, Q, HEAT (earth_forces.flight_data)."""
    d = np.empty(EF.N_FLIGHT_DATA)
    TQ.flight_values(t, y, p, eps, d)
    return [f"BETA= {g(p[P_BETA] * DEG)}  R PATH ANGLE= {g(d[EF.FD_RGAMMA] * DEG)}  DRAG= {g(d[EF.FD_DRAG])}  "
            f"VR= {g(d[EF.FD_VR])}  G= {g(d[EF.FD_GLOAD])}  PUSH= {g(d[EF.FD_PUSH])}",
            f"ALT.= {g(d[EF.FD_ALT])}  MACH NUMBER= {g(d[EF.FD_MACH])}  LIFT= {g(d[EF.FD_LIFT])}  "
            f"CD= {g(d[EF.FD_CD])}  Q= {g(d[EF.FD_Q])}  HEAT= {g(d[EF.FD_HEAT])}"]


def liftoff_block(flight, i) -> list[str]:
    """The Earth-fixed initial block of a launch (Example 4, l. 2590-2591)."""
    site = flight.launch or {}
    y = flight.y[i]
    a = lambda k: g(site.get(k, 0.0) * DEG)  # noqa: E731
    return [f"STEP= 0. + 0.  LAT.= {a('latitude')}  LONG.= {a('longitude')}  AZI.= {a('azimuth')}  "
            f"ELEV.= {a('elevation')}  ALT.= {g(site.get('altitude', 0.0))}",
            f"TIME= {g(float(flight.t[i]))}  VEL.= {g(site.get('speed', 0.0))}  RMASS= {g(y[IM])}  "
            f"X= {g(y[IR])}  Y= {g(y[IR + 1])}  Z= {g(y[IR + 2])}"]


def stage_header(flight, k: int, y) -> str:
    """``2 DIMENSIONS 7 DIFF.EQNS. T/W= ISP= PFLOW= REFA= AEXIT=`` at the start of stage k + 1
    (l. 2592, 2775); T/W is the thrust-to-weight ratio of eq. (22) at the stage start, at
    sea level for an Earth-fixed lift-off."""
    p, s = flight.params[k], flight.stages[k]
    dims = 3 if any(abs(v) > 0 for v in flight.y[:, IR + 2]) or any(abs(v) > 0 for v in flight.y[:, IV + 2]) else 2
    neq = 14 if p[P_STEER] == STEER_OPTIMAL else 7
    c, md0 = float(y[IC]), float(y[IMD])
    p_ae = 0.0
    if p[P_ATMOS] and p[P_AEXIT]:
        alt = 0.0 if (k == 0 and flight.launch) else float(np.linalg.norm(y[IR:IR + 3])) - p[P_RBODY]
        p_ae = EF.atmosphere(int(p[P_ATMOS]), alt)[1] * p[P_AEXIT]
    tw = (-md0 * c - p_ae) / (s.m_start * EF.G0) if md0 else 0.0
    return (f"{dims} DIMENSIONS  {neq} DIFF.EQNS.  T/W= {g(tw)}  ISP= {g(c / EF.G0)}  PFLOW= {g(-md0)}  "
            f"REFA= {g(p[P_REFA])}  AEXIT= {g(p[P_AEXIT])}")


def _stage_of(flight, t, start: bool = False) -> int:
    """Index of the stage of a record at time t; ``start``: the stage that starts there."""
    if start:
        return max([k for k, s in enumerate(flight.stages) if s.t_start <= t * (1 + 1e-12)] or [0])
    for k, s in enumerate(flight.stages):
        if t <= s.t_end * (1 + 1e-12):
            return k
    return len(flight.stages) - 1


def full_output(flight, steps: int = 0, body: str = "SUN") -> list[str]:
    """Blocks at the start, every ``steps`` steps, at print times, at interrupts and at
    stage ends, with the interrupt and stage lines of the examples."""
    if not flight.params:  # a flight that failed before its first stage started
        return [f"NO TRAJECTORY: {flight.message}"]
    out: list[str] = []
    stage_end = {round(s.t_end, 6): s for s in flight.stages}
    headed: set[int] = set()
    for i in range(len(flight.t)):
        kind = int(flight.info[i, 1])
        step = int(flight.info[i, 3])
        show = kind in (K.REC_START, K.REC_SWITCH, K.REC_EVENT, K.REC_END, K.REC_PRINT, K.REC_LIFTOFF,
                        K.REC_ANGLE) or \
            (steps and step % steps == 0 and kind == K.REC_STEP)
        if not show:
            continue
        if kind == K.REC_START and flight.params:
            k = min(_stage_of(flight, float(flight.t[i]), True), len(flight.params) - 1)
            if k not in headed and (k > 0 or flight.launch is not None):
                headed.add(k)
                out.append(stage_header(flight, k, flight.y[i]))
        out.extend(block(flight, i, body))
        if kind == K.REC_LIFTOFF:
            continue
        if kind == K.REC_SWITCH:
            out.append("TRAJECTORY INTERRUPT -- engine switch, kappa = 0 (C(LOOKX(5)) = 0)")
        elif kind == K.REC_EVENT:
            out.append("TRAJECTORY INTERRUPT -- " + _event_text(flight, i))
        elif kind == K.REC_ANGLE:
            out.append("TRAJECTORY INTERRUPT -- fixed thrust angle switch, eq. (50) (C(LOOKX(3)))")
        out.append("")
        s = stage_end.get(round(float(flight.t[i]), 6))
        if s is not None and kind in (K.REC_END, K.REC_EVENT):
            out.append(stage_line(flight, s))
            if s is flight.stages[-1] and getattr(flight, "electric", None) is not None:
                out.extend(electric_lines(flight))
            out.append("")
    return out


def _event_text(flight, i) -> str:
    """``gamma = -1.8491502E-07 deg`` for the user event at record i (NBODY prints
    ``C(LOOKX(1)) = -1.8491502E-07``, l. 2839)."""
    t = float(flight.t[i])
    name = next((q for te, q in flight.events if abs(te - t) <= 1e-9 * max(1.0, abs(t))), None)
    if name is None:
        return "user event"
    q = Q.get(name)
    p = flight.params[min(_stage_of(flight, t), len(flight.params) - 1)]
    value = TQ.evaluate(q.code, t, flight.y[i], p, float(flight.info[i, 2]))
    unit = "" if q.unit in ("", "1") else f" {q.unit}"
    return f"{name} = {g(shown(name, value))}{unit}"


def stage_line(flight, s) -> str:
    """``PHASE i COMPLETED. DELV= MASS RATIO=``, with the totals and the payload ratio after
    the last phase (Example 4, l. 2773, 2888)."""
    line = f"PHASE {s.index} COMPLETED.  DELV= {s.delta_v:.0f}.  MASS RATIO= {s.mass_ratio:.5f}"
    if s is not flight.stages[-1]:
        return line
    done = [x for x in flight.stages if x.index <= s.index]
    total_dv = sum(x.delta_v for x in done)
    total_mr = done[-1].m_end / done[0].m_start
    return (f"{line}  ***  TOTAL DELV= {total_dv:.0f}.  TOTAL MASS RATIO= {total_mr:.5f}  "
            f"PAYLOAD RATIO= {flight.payload_ratio:.5f}")


def _factor(x: float) -> str:
    """NBODY's F-format of a factor: ``.030``, ``0.``, ``1.000``."""
    if x == 0.0:
        return "0."
    text = f"{x:.3f}"
    return text[1:] if text.startswith("0.") else text


def electric_lines(flight) -> list[str]:
    """The electric-spacecraft summary after the last phase (Examples 2 and 3, l. 1924-1926,
    2498-2501): mass-model factors and power per mass (kW/kg; M0 is m_ref, M1 the initial
    mass m0); the launch or spiral line; the capture line. CAPSML/M0 (not defined in the
    manual) is m_n/m_ref with the propulsion system and tankage jettisoned before the retro."""
    e = flight.electric
    v = e.values
    pj = e.jet_power / 1e3  # kW
    day = 86400.0
    lines = [f"KE={_factor(v['k_t'])}  STRUCT={_factor(v['k_s'])}  ALFPOW= {v['alpha_ps'] * 1e3:.3f}  "
             f"PJ/M0= {pj / e.m_ref:.7E}  PJ/M1= {pj / e.m0:.7E}  MPP/M1= {e.budget.m_ps:.3f}  "
             f"ETAPOW= {e.eta:.3f}  ML/M1= {e.budget.m_n:.5f}"]
    if "k_l" in v or "v_cl" in v:
        lines.append(f"K1={_factor(v.get('k_l', 0.0))}  VJET1= {v.get('c_l', 0.0):.1f}  VC1= {v['v_cl']:.1f}  "
                     f"VB1= {v.get('v_l', 0.0):.3f}  VSPH1= {g(e.v_sd)}  M1/M0= {e.m0_mref:.3f}  "
                     f"TSPIR= {_factor(e.t_spiral / day) if e.t_spiral else '0.'}  "
                     f"TMISSION= {e.mission_time / day:.3f}")
    if "v_r" in v:
        lines.append(f"K2={_factor(v['k_rt'])}  VJET2= {v['c_r']:.1f}  VC2= {v['v_cr']:.1f}  VB2= {v['v_r']:.3f}  "
                     f"VSPH2= {g(e.v_sa)}  ECC2={_factor(v['e_r'])}  CAPSML/M0= {e.capsule_ratio:.5f}")
    return lines


def shown(name: str, value: float) -> float:
    """A quantity's SI value in its display unit."""
    try:
        return from_si(value, Q.get(name).unit)
    except KeyError:
        return value


def setup_lines(setup: dict) -> list[str]:
    """The iteration set-up table (l. 1736-1742)."""
    lines = [f"NOPT= {setup['nopt']}  PARTIALS= {setup['partials']}",
             f"{'IA (vary)':<28}{'IB (match)':<16}{'DESIRE':>16}  {'WEIGHT':>14}  {'PERTEN':>10}  {'PERTNR':>10}"]
    for xa, yb, d, w in zip(setup["vary"], setup["match"], setup["targets"], setup["weights"]):
        lines.append(f"{xa:<28}{yb:<16}{g(shown(yb, d)):>16}  {g(shown(yb, w)):>14}  "
                     f"{setup['search_step']:>10.3E}  {setup['perturbation']:>10.3E}")
    return lines


def summary_row(rec) -> list[str]:
    """Cells of one one-line-summary record in display units."""
    return ([str(rec.run), rec.flag, str(rec.switches), f"{rec.error:.6f}", f"{rec.time:.4E}"]
            + [f"{shown(k, v):.6G}" for k, v in rec.x.items()]
            + [f"{shown(k, v):.6G}" for k, v in rec.y.items()])


def summary_header(rec) -> list[str]:
    return ["RUN", "", "N", "ERROR", "TIME"] + [f"{k} [{Q.get(k).unit}]" for k in rec.x] + \
        [f"{k} [{Q.get(k).unit}]" for k in rec.y]


# --- level 2 and sweeps ----------------------------------------------------------------
def unit_suffix(name: str) -> str:
    unit = Q.get(name).unit
    return "" if unit in ("", "1") else f" {unit}"


def parameters_text(values: dict) -> str:
    """``name = value unit, ...`` in display units (the C(IAA) = ... part of a YIELDS line)."""
    return ", ".join(f"{k} = {g(shown(k, v))}{unit_suffix(k)}" for k, v in values.items())


def yields_line(pt) -> str:
    """NBODY's solution notation, named by quantity (l. 1616, 1822):
    ``C(866) = 7.7779999E+11 YIELDS C(437) = 0.5226778 DELV= 31812.287 PAY= 0.5226778``
    reads ``target.r = 7.7780000E+11 m, ... YIELDS payload_ratio = 0.5226778 DELV= ... PAY= ...``."""
    head = f"[{pt.progress[0]}/{pt.progress[1]}] " if pt.progress else ""
    if pt.homotopy is not None:
        head += f"l_s = {pt.homotopy:.6g}: "
    head += parameters_text(pt.parameters)
    if not pt.converged:
        return f"{head} DID NOT CONVERGE ({pt.message})"
    return (f"{head} YIELDS {pt.criterion} = {g(shown(pt.criterion, pt.value))}{unit_suffix(pt.criterion)}  "
            f"DELV= {pt.delta_v:.3f}  PAY= {pt.payload_ratio:.7f}")


def points_table(points) -> list[str]:
    """The points of a sweep, a grid or level 2 as aligned text lines."""
    if not points:
        return []
    names = list(dict.fromkeys(k for p in points for k in p.parameters))
    crit = points[0].criterion
    head = ["#", "status", *(f"{k} [{Q.get(k).unit}]" for k in names), "start err", "runs", "traj",
            f"{crit}", "DELV", "PAY"]
    rows = []
    for p in points:
        rows.append([str(p.index), p.status, *(g(shown(k, p.parameters[k])) if k in p.parameters else ""
                                               for k in names),
                     f"{p.start_error:.4g}", str(p.runs), str(p.trajectories),
                     g(shown(crit, p.value)) if p.converged else "", f"{p.delta_v:.3f}" if p.converged else "",
                     f"{p.payload_ratio:.7f}" if p.converged else ""])
    widths = [max(len(r[i]) for r in [head] + rows) for i in range(len(head))]
    return ["  ".join(c.rjust(w) for c, w in zip(r, widths)) for r in [head] + rows]
