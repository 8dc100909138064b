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
from .kernels.dynamics import kappa, kappa_dot
from .kernels.layout import ILM, ILR, ILV, IM, IR, IV, P_MU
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
    p = flight.params[min(_stage_of(flight, t), len(flight.params) - 1)]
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
    if lam > 0:
        psi = TQ.evaluate(TQ.Q_PSI, t, y, p, theta) * DEG
        dpsi = TQ.evaluate(TQ.Q_PSI_DOT, t, y, p, theta) * DEG
        lines.append(f"PSI= {g(psi)}  DPSI= {g(dpsi)}  THETA= {g(theta * DEG)}  DK= {g(kappa_dot(y))}  "
                     f"K= {g(kappa(y))}  L7= {g(y[ILM])}")
        lines.append("  ".join(f"L{j + 1}= {g(y[ILV + j])}" for j in range(3)) + "  " +
                     "  ".join(f"L{j + 4}= {g(y[ILR + j])}" for j in range(3)))
    return lines


def _stage_of(flight, t) -> int:
    for k, s in enumerate(flight.stages):
        if t <= s.t_end * (1 + 1e-12):
            return k
    return len(flight.stages) - 1


def full_output(flight, steps: int = 0, body: str = "SUN") -> list[str]:
    """Blocks at the start, every ``steps`` steps, at print times, at interrupts and at
    stage ends, with the interrupt and stage lines of the examples."""
    out: list[str] = []
    stage_end = {round(s.t_end, 6): s for s in flight.stages}
    for i in range(len(flight.t)):
        kind = int(flight.info[i, 1])
        step = int(flight.info[i, 3])
        show = kind in (K.REC_START, K.REC_SWITCH, K.REC_EVENT, K.REC_END, K.REC_PRINT) or \
            (steps and step % steps == 0 and kind == K.REC_STEP)
        if not show:
            continue
        out.extend(block(flight, i, body))
        if kind == K.REC_SWITCH:
            out.append("TRAJECTORY INTERRUPT -- engine switch, kappa = 0 (C(LOOKX(5)) = 0)")
        elif kind == K.REC_EVENT:
            out.append("TRAJECTORY INTERRUPT -- user event")
        out.append("")
        s = stage_end.get(round(float(flight.t[i]), 6))
        if s is not None and kind in (K.REC_END, K.REC_EVENT):
            out.append(stage_line(flight, s))
            out.append("")
    return out


def stage_line(flight, s) -> str:
    done = [x for x in flight.stages if x.index <= s.index]
    total_dv = sum(x.delta_v for x in done)
    total_mr = done[-1].m_end / done[0].m_start
    return (f"PHASE {s.index} COMPLETED.  DELV= {s.delta_v:.0f}.  MASS RATIO= {s.mass_ratio:.5f}  ***  "
            f"TOTAL DELV= {total_dv:.0f}.  TOTAL MASS RATIO= {total_mr:.5f}  "
            f"PAYLOAD RATIO= {flight.payload_ratio:.5f}")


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
