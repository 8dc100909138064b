"""Printed output in NBODY's formats: the full-output block (l. 1550-1608), the stage
line, the iteration set-up table and the one-line summary (l. 1610-1620).

Plain text, so the same lines serve the terminal, files and the TUI.
"""

from __future__ import annotations

import math

import numpy as np

from . import quantities as Q
from .constants import G0
from .kernels import layout as L
from .kernels.layout import P_MU
from .orbit import elements
from .units import from_si

DEG = 180.0 / math.pi
_BLOCK = ("x", "y", "z", "vx", "vy", "vz", "mass", "theta", "lambda", "lambda_v.x", "lambda_v.y", "lambda_v.z",
          "lambda_r.x", "lambda_r.y", "lambda_r.z", "lambda_m", "psi", "psi_dot", "kappa", "kappa_dot",
          "thrust_angle", "engine")
_AIR = ("relative_path_angle", "drag_acceleration", "relative_speed", "axial_load", "thrust_acceleration",
        "altitude", "mach", "lift_acceleration", "drag_coefficient", "dynamic_pressure", "heating_rate")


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


def _has_air(flight, i) -> bool:
    dyn = flight.dynamics[min(int(flight.stage_of[i]), len(flight.dynamics) - 1)]
    return ("forces", "aerodynamics") in dyn.owners


def block(flight, i: int, body: str = "SUN") -> list[str]:
    """The full-output block of record i of a flight (quantities by name)."""
    if int(flight.kind[i]) == L.REC_LIFTOFF:
        return liftoff_block(flight, i)
    t = float(flight.t[i])
    q = flight.values_at(i, _BLOCK)
    p = flight.params_at(i)
    body = flight.center_at(i) or body
    R = np.array([q["x"], q["y"], q["z"]])
    V = np.array([q["vx"], q["vy"], q["vz"]])
    el = elements(R, V, p[P_MU])
    r, v = float(np.linalg.norm(R)), float(np.linalg.norm(V))
    gamma = math.asin(max(-1.0, min(1.0, float(R @ V) / (r * v))))
    Lv = np.array([q["lambda_v.x"], q["lambda_v.y"], q["lambda_v.z"]])
    lam = q["lambda"]
    alfa = math.nan
    if lam > 0:
        # angle from the thrust (primer) to the velocity, signed in the x-y plane as the
        # manual prints it (Example 3 starts at -11.63 deg: thrust 103 deg, velocity 91.37 deg)
        alfa = math.acos(max(-1.0, min(1.0, float(Lv @ V) / (lam * v)))) * DEG
        if Lv[0] * V[1] - Lv[1] * V[0] < 0:
            alfa = -alfa
    elif q["engine"]:
        alfa = q["thrust_angle"] * DEG  # the programmed angle, from V_r
    lines = [
        f"STEP= {int(flight.step[i])}. + {int(flight.cuts[i])}.  ECCENTRICITY= {g(el['e'])}  "
        f"OMEGA= {g(el['omega'])}  V= {g(v)}  R= {g(r)}  REFER={body[:4].upper()}  "
        + ("ELEM 1" if flight.d.shape[1] > L.D_MODE and flight.d[i, L.D_MODE] == 1
           else f"RECT {2 if abs(R[2]) + abs(V[2]) == 0 else 3}"),
        f"TIME= {g(t)}  SEMILATUS R.= {g(el['p'])}  TRU A= {g(el['nu'])}  VX= {g(V[0])}  X= {g(R[0])}  "
        f"RMASS= {g(q['mass'])}",
        f"DAYS= {t / 86400.0:.4f}  MEAN ANOMALY= {g(el['M'])}  NODE= {g(el['node'])}  VY= {g(V[1])}  "
        f"Y= {g(R[1])}  REVS.= {g(q['theta'] / (2 * math.pi))}" + _date(flight, t),
        f"ALFA= {g(alfa)}  PATH ANGLE= {g(gamma * DEG)}  INCL= {g(el['incl'])}  VZ= {g(V[2])}  Z= {g(R[2])}  "
        f"DELT= {g(float(flight.h[i]))}",
    ]
    if _has_air(flight, i):
        lines.extend(atmosphere_lines(flight, i))
    if lam > 0:
        lines.append(f"PSI= {g(q['psi'] * DEG)}  DPSI= {g(q['psi_dot'] * DEG)}  THETA= {g(q['theta'] * DEG)}  "
                     f"DK= {g(q['kappa_dot'])}  K= {g(q['kappa'])}  L7= {g(q['lambda_m'])}")
        lines.append("  ".join(f"L{j + 1}= {g(Lv[j])}" for j in range(3)) + "  " +
                     "  ".join(f"L{j + 4}= {g(q['lambda_r.' + ax])}" for j, ax in enumerate("xyz")))
    return lines


def _date(flight, t: float) -> str:
    """The calendar date of flight time t, for a flight with an epoch (``  DATE= ... TDB``)."""
    if getattr(flight, "epoch", None) is None:
        return ""
    from . import epochs

    return f"  DATE= {epochs.iso(flight.epoch + t, 'TDB', 0)}"


def atmosphere_lines(flight, i) -> list[str]:
    """The two lines of atmospheric flight (l. 1579-1594): BETA, R PATH ANGLE, DRAG, VR, G,
    PUSH / ALT., MACH NUMBER, LIFT, CD, Q, HEAT."""
    d = flight.values_at(i, _AIR)
    beta = flight.stages[min(int(flight.stage_of[i]), len(flight.stages) - 1)].beta if flight.stages else 0.0
    return [f"BETA= {g(beta * DEG)}  R PATH ANGLE= {g(d['relative_path_angle'] * DEG)}  "
            f"DRAG= {g(d['drag_acceleration'])}  VR= {g(d['relative_speed'])}  G= {g(d['axial_load'])}  "
            f"PUSH= {g(d['thrust_acceleration'])}",
            f"ALT.= {g(d['altitude'])}  MACH NUMBER= {g(d['mach'])}  LIFT= {g(d['lift_acceleration'])}  "
            f"CD= {g(d['drag_coefficient'])}  Q= {g(d['dynamic_pressure'])}  HEAT= {g(d['heating_rate'])}"]


def liftoff_block(flight, i) -> list[str]:
    """The Earth-fixed initial block of a launch (Example 4, l. 2590-2591)."""
    site = flight.launch or {}
    y = flight.y[i]
    a = lambda k: g(site.get(k, 0.0) * DEG)  # noqa: E731
    return [f"STEP= 0. + 0.  LAT.= {a('latitude')}  LONG.= {a('longitude')}  AZI.= {a('azimuth')}  "
            f"ELEV.= {a('elevation')}  ALT.= {g(site.get('altitude', 0.0))}",
            f"TIME= {g(float(flight.t[i]))}  VEL.= {g(site.get('speed', 0.0))}  RMASS= {g(y[L.IM])}  "
            f"X= {g(y[L.IR])}  Y= {g(y[L.IR + 1])}  Z= {g(y[L.IR + 2])}"]


def stage_header(flight, k: int, i: int) -> str:
    """``2 DIMENSIONS 7 DIFF.EQNS. T/W= ISP= PFLOW= REFA= AEXIT=`` at the start of stage k + 1
    (record i; l. 2592, 2775); T/W is the thrust-to-weight ratio of eq. (22) at the stage
    start, at sea level for an Earth-fixed lift-off."""
    s = flight.stages[k]
    y = flight.y[i]
    dims = 3 if np.any(flight.y[:, L.IR + 2] != 0) or np.any(flight.y[:, L.IV + 2] != 0) else 2
    neq = 14 if flight.dynamics[k].costates else 7
    c, md0 = float(y[L.IC]), float(y[L.IMD])
    refa = flight.inputs.get(f"stage[{s.index}].reference_area", 0.0)
    aexit = flight.inputs.get(f"stage[{s.index}].exit_area", 0.0)
    p_ae = 0.0
    if aexit and ("forces", "aerodynamics") in flight.dynamics[k].owners:
        lift = flight.launch is not None and k == 0
        p_ae = (flight.liftoff_pressure if lift else flight.value_at(i, "pressure")) * aexit
    tw = (-md0 * c - p_ae) / (s.m_start * G0) if md0 else 0.0
    return (f"{dims} DIMENSIONS  {neq} DIFF.EQNS.  T/W= {g(tw)}  ISP= {g(c / G0)}  PFLOW= {g(-md0)}  "
            f"REFA= {g(refa)}  AEXIT= {g(aexit)}")


_INTERRUPT = {"engine-switch": "engine switch, kappa = 0 (C(LOOKX(5)) = 0)",
              "fixed-angle": "fixed thrust angle switch, eq. (50) (C(LOOKX(3)))"}
_SHOWN_EVENTS = ("engine-switch", "fixed-angle", "user", "origin-shift", "mode-switch")


def full_output(flight, steps: int = 0, body: str = "SUN") -> list[str]:
    """Blocks at the start, every ``steps`` steps, at print times, at interrupts and at
    stage ends, with the interrupt and stage lines of the examples."""
    if not flight.params:  # a flight that failed before its first stage started
        return [f"NO TRAJECTORY: {flight.message}"]
    out: list[str] = []
    stage_end = {round(s.t_end, 6): s for s in flight.stages}
    headed: set[int] = set()
    for i in range(len(flight.t)):
        kind = int(flight.kind[i])
        step = int(flight.step[i])
        slot = flight.event_slot(i)
        interrupt = slot is not None and slot.tag in _SHOWN_EVENTS
        show = kind in (L.REC_START, L.REC_END, L.REC_PRINT, L.REC_LIFTOFF) or interrupt or \
            (steps and step % steps == 0 and kind == L.REC_STEP)
        if not show:
            continue
        if kind == L.REC_START and flight.params:
            k = min(int(flight.stage_of[i]), len(flight.params) - 1)
            if k not in headed and (k > 0 or flight.launch is not None):
                headed.add(k)
                out.append(stage_header(flight, k, i))
        out.extend(block(flight, i, body))
        if kind == L.REC_LIFTOFF:
            continue
        if interrupt:
            out.append("TRAJECTORY INTERRUPT -- " + _INTERRUPT.get(slot.tag) if slot.tag in _INTERRUPT
                       else "TRAJECTORY INTERRUPT -- " + _event_text(flight, i, slot))
        if slot is not None and slot.tag == "origin-shift":
            out.append(origin_shift_line(flight, i))
        if slot is not None and slot.tag == "mode-switch":  # l. 1024: "a printout message is issued"
            to = "RECTANGULAR COORDINATES" if flight.d[i, L.D_MODE] == 1 else "ORBIT ELEMENTS"
            e = elements(np.array(flight.y[i, :3]), np.array(flight.y[i, 3:6]), flight.params_at(i)[P_MU])['e']
            out.append(f"INTEGRATION SHIFTED TO {to} AT TIME= {g(float(flight.t[i]))}  (ECCENTRICITY= {g(e)})")
        out.append("")
        s = stage_end.get(round(float(flight.t[i]), 6))
        if s is not None and (kind == L.REC_END or (slot is not None and slot.tag == "user")):
            out.append(stage_line(flight, s))
            if s is flight.stages[-1] and getattr(flight, "electric", None) is not None:
                out.extend(electric_lines(flight))
            out.append("")
    return out


def homotopy_note(result) -> str:
    """The effect of the n-body perturbations on the final mass, for a sweep of XMASS from 0
    to 1 (the manual's homotopy, Table III COMMON 1063): two-body against full solution."""
    sweep = getattr(result, "sweep", None) or {}
    quantities = sweep.get("quantities") or []
    if len(quantities) != 1 or not quantities[0].endswith(".xmass"):
        return ""
    done = [p for p in result.points if p.converged]
    two = next((p for p in done if p.parameters.get(quantities[0]) == 0.0), None)
    full = next((p for p in reversed(done) if p.parameters.get(quantities[0]) == 1.0), None)
    if two is None or full is None:
        return ""
    dm = full.final_mass - two.final_mass
    return (f"n-body perturbations (XMASS 0 -> 1): final mass {two.final_mass:.4f} kg -> {full.final_mass:.4f} kg "
            f"({dm:+.4f} kg, {dm / two.final_mass * 100:+.3f} %)")


def epoch_lines(flight) -> list[str]:
    """Departure and arrival as calendar dates next to the flight time, and the origin shifts."""
    if flight is None or getattr(flight, "epoch", None) is None or not flight.params:
        return []
    from . import epochs

    t = flight.final_t
    out = [f"departure: {epochs.iso(flight.epoch, 'TDB')} ({epochs.iso(flight.epoch, 'UTC')})  "
           f"arrival: {epochs.iso(flight.epoch + t, 'TDB')} after {t / 86400.0:.4f} d"]
    for ts, a, b in flight.shifts:
        out.append(f"origin shift: {a} -> {b} at {ts / 86400.0:.4f} d ({epochs.iso(flight.epoch + ts, 'TDB')})")
    return out


def origin_shift_line(flight, i) -> str:
    """NBODY's message at a sphere-of-influence crossing (l. 981): the origin moves to the
    dominant body and the integration restarts (the next block is in the new origin)."""
    t = float(flight.t[i])
    shift = next(((a, b) for ts, a, b in flight.shifts if abs(ts - t) <= 1e-9 * max(1.0, abs(t))), None)
    if shift is None:
        return "ORIGIN SHIFT"
    line = f"ORIGIN SHIFTED FROM {shift[0].upper()} TO {shift[1].upper()} AT TIME= {g(t)}"
    if flight.epoch is not None:
        from . import epochs

        line += f"  ({epochs.iso(flight.epoch + t, 'TDB')})"
    return line + f"  REFERENCE BODY IS {shift[1][:4].upper()}"


def _event_text(flight, i, slot) -> str:
    """``gamma = -1.8491502E-07 deg`` for the user event at record i (NBODY prints
    ``C(LOOKX(1)) = -1.8491502E-07``, l. 2839)."""
    name = slot.name
    try:
        value = flight.value_at(i, name)
    except KeyError:
        return name
    unit = Q.get(name).unit
    unit = "" if unit in ("", "1") else f" {unit}"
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
    """Cells of one one-line-summary record in display units; the N cell says how many
    origin shifts the trajectory made besides its engine switches."""
    n = str(rec.switches)
    shifts = getattr(rec, "shifts", ())
    if shifts:
        n += " +" + ",".join(f"{b[:4].upper()}" for _, _, b in shifts)
    return ([str(rec.run), rec.flag, n, f"{rec.error:.6f}", f"{rec.time:.4E}"]
            + [f"{shown(k, v):.6G}" for k, v in rec.x.items()]
            + [f"{shown(k, v):.6G}" for k, v in rec.y.items()])


def summary_header(rec) -> list[str]:
    return ["RUN", "flag", "N", "ERROR", "TIME"] + [f"{k} [{Q.get(k).unit}]" for k in rec.x] + \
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
