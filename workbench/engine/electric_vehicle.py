"""NBODY's electric spacecraft around the integrated trajectory (TN D-7543, l. 190-296, 549-645).

The trajectory integration knows only the flow rate, the exhaust speed and the power
ratio (eq. (8)). Everything else about an electric vehicle is closed-form algebra, done
here with the functions of :mod:`workbench.kernels.electric`:

* thrust from the initial power, eq. (7), with the efficiency of eq. (4); with that input
  the initial mass comes from the launch-vehicle curve, eq. (16) (POWER needs BOOSTM);
* the analytic high-thrust launch: the speed at the departure sphere of influence v_s,d of
  eq. (59), added to V0 along the initial primer, eq. (58), and m0/m_ref of eq. (16);
* the analytic low-thrust escape spiral: m0/m_ref of eq. (19) with the fit of eq. (20) and
  the spiral time of eq. (55), added to the mission time;
* the analytic high-thrust capture: the retro speed change of eq. (14), the speed at the
  arrival sphere of influence v_s,a of eq. (63) and the modified arrival velocity
  V~ = V_a + v_s,a (Lambda/lambda)_a of eq. (62), which the end conditions on v, gamma
  (and vx, vy, vz) use;
* the mass budget of eqs. (1)-(3), (9)-(13), the payload ratio m_n/m_ref of eq. (15) and
  the transversality conditions for the optimum flow rate, exhaust speed, launch speed and
  retro speed, eqs. (70a)-(73).

Inputs are catalogue quantities (SI): ``electric.power`` (P_r, W), ``electric.reference_mass``
(m_ref, kg), ``electric.alpha_ps`` (kg/W), ``electric.efficiency_b``, ``electric.efficiency_d``
(m/s), ``vehicle.tankage_factor`` (k_t), ``vehicle.structure_factor`` (k_s), ``launch.*``,
``spiral.*``, ``capture.*``; the structure (solar power, jettison, which options) is the
case's :class:`~workbench.case.model.ElectricSpec`.

Mass flow convention: ``mdot0`` is the (negative) flow rate at 1 AU, the state slot IMD;
the power P_r = -mdot0 c^2 / (2 eta) is the 1-AU power (POWER, Table III "P_r").
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from ..constants import G0
from ..kernels import electric as E
from ..kernels.layout import ILC, ILM, ILV, IMD

#: quantities that an analytic capture replaces by the modified arrival velocity, eq. (62)
MODIFIED_AT_ARRIVAL = ("v", "gamma", "vx", "vy", "vz")


@dataclass
class ElectricSummary:
    """The vehicle numbers of one electric flight (SI; mass ratios per m0 in ``budget``).

    ``m0`` is the heliocentric initial mass (the printout's M1) and ``m_ref`` the launch
    vehicle's payload in the parking orbit (M0)."""

    m0: float  # kg
    m0_mref: float  # m0/m_ref, eq. (16) or (19); m0/BOOSTM or 1 without an analytic departure
    c: float  # m/s
    eta: float  # eq. (4)
    mdot0: float  # kg/s at 1 AU, negative
    m_a: float  # arrival mass before the retro, kg
    budget: E.ElectricMassBudget  # eqs. (2)-(13), per m0
    capsule: E.ElectricMassBudget  # the same with j = 1 (CAPSML/M0)
    v_sd: float = 0.0  # eq. (59), m/s
    v_sa: float = 0.0  # eq. (63), m/s
    dv_r: float = 0.0  # eq. (14), m/s
    t_spiral: float = 0.0  # eq. (55), s
    t_flight: float = 0.0  # heliocentric flight time, s
    transversality: dict = field(default_factory=dict)  # name -> T, eqs. (70a)-(70d)
    values: dict = field(default_factory=dict)  # the printed inputs (k_t, k_s, alpha_ps, ...)

    @property
    def m_ref(self) -> float:
        return self.m0 / self.m0_mref

    @property
    def power(self) -> float:
        """P_r = -mdot0 c^2 / (2 eta), the 1-AU power (W), eqs. (3), (7)."""
        return -self.mdot0 * self.c * self.c / (2.0 * self.eta)

    @property
    def jet_power(self) -> float:
        """eta P_r = -mdot0 c^2 / 2 (W), the printed PJ."""
        return E.jet_power(self.mdot0, self.c)

    @property
    def payload_ratio(self) -> float:
        """m_n/m_ref, eq. (15)."""
        return E.payload_ratio(self.m0_mref, self.budget.m_n)

    @property
    def capsule_ratio(self) -> float:
        """m_n/m_ref with the propulsion system and tankage jettisoned before the retro
        (j = 1): the printed CAPSML/M0 (undefined in the manual; reproduces Example 3's
        0.05141 and 0.05213, tests/kernels/test_electric.py)."""
        return E.payload_ratio(self.m0_mref, self.capsule.m_n)

    @property
    def mission_time(self) -> float:
        """Flight time plus the spiral time of eq. (55), s (TMISSION)."""
        return self.t_flight + self.t_spiral


class ElectricVehicle:
    """The electric-spacecraft model of a case (``case.electric`` not None)."""

    def __init__(self, case):
        self.spec = case.electric

    # -- inputs ----------------------------------------------------------------------------
    @staticmethod
    def efficiency(inputs: Mapping[str, float], c: float) -> float:
        """eta(c) of eq. (4) with b, d from ``electric.efficiency_b/_d``."""
        return E.thruster_efficiency(c, inputs["electric.efficiency_b"], inputs["electric.efficiency_d"])

    def launch_mass_ratio(self, inputs: Mapping[str, float], m0: float | None = None,
                          c: float | None = None, mdot0: float | None = None) -> float:
        """m0/m_ref: eq. (16) with a launch, eq. (19) with a spiral (needs c and mdot0 for
        a0/g), else m0/BOOSTM when a reference mass is given, else 1."""
        if self.spec.launch:
            return E.launch_vehicle_mass_ratio(inputs["launch.speed"], inputs["launch.circular_speed"],
                                               inputs["launch.exhaust_speed"], inputs["launch.k"])
        if self.spec.spiral:
            return E.spiral_mass_ratio(self.spiral_thrust_to_weight(m0, c, mdot0),
                                       inputs["spiral.circular_speed"], c)
        m_ref = inputs.get("electric.reference_mass", 0.0)
        return m0 / m_ref if m_ref > 0.0 and m0 else 1.0

    @staticmethod
    def spiral_thrust_to_weight(m0, c, mdot0) -> float:
        """a0/g = -mdot0 c / (m0 g) at 1 AU, the argument of the spiral fit, eq. (20)."""
        return -mdot0 * c / (m0 * G0)

    def complete(self, inputs: Mapping[str, float]) -> Mapping[str, float]:
        """With the power input (POWER needs BOOSTM) the initial mass is m_ref (m0/m_ref) of
        eq. (16): ``stage[1].mass`` is filled in; other inputs come back unchanged."""
        if not self.spec.power_input:
            return inputs
        out = dict(inputs)
        out["stage[1].mass"] = inputs["electric.reference_mass"] * self.launch_mass_ratio(inputs)
        return out

    def flow_rate(self, inputs: Mapping[str, float], c: float) -> float:
        """mdot0 = -2 eta P_r / c^2 (kg/s at 1 AU), eq. (7), from ``electric.power`` (W)."""
        return E.mass_flow_from_power(inputs["electric.power"], c, self.efficiency(inputs, c))

    def departure_speed(self, inputs: Mapping[str, float]) -> float:
        """v_s,d of eq. (59) (m/s): ValueError below the speed that reaches the sphere of influence."""
        return E.departure_soi_speed(inputs["launch.speed"], inputs["launch.circular_speed"],
                                     inputs["launch.soi_ratio"])

    def arrival_speed(self, inputs: Mapping[str, float]) -> float:
        """v_s,a of eq. (63) (m/s), 0 without a capture."""
        if not self.spec.capture:
            return 0.0
        return E.arrival_soi_speed(inputs["capture.speed"], inputs["capture.circular_speed"],
                                   inputs["capture.soi_ratio"])

    # -- after the flight -----------------------------------------------------------------
    def summary(self, inputs: Mapping[str, float], flight) -> ElectricSummary:
        """The mass budget, payload and transversality conditions of a flown trajectory."""
        s = self.spec
        first = flight.stages[0]
        m0, c = first.m_start, first.c
        mdot0 = float(flight.y[0, IMD])
        m_a = flight.final_mass
        m_p = sum(st.m_start - st.m_end for st in flight.stages)  # dropped masses excluded
        eta = self.efficiency(inputs, c)
        alpha = inputs.get("electric.alpha_ps", 0.0)
        k_t, k_s = flight.tankage_factor, flight.structure_factor
        mps = E.propulsion_mass_ratio(mdot0, c, eta, alpha, m0) if mdot0 else 0.0
        dv_r = c_r = k_rt = 0.0
        if s.capture:
            dv_r = E.retro_delta_v(inputs["capture.speed"], inputs["capture.circular_speed"],
                                   inputs["capture.eccentricity"])
            c_r, k_rt = inputs["capture.exhaust_speed"], inputs["capture.tankage_factor"]
        budget = E.mass_budget(m_p / m0, mps, k_t, k_s, dv_r, c_r, k_rt, s.jettison)
        capsule = E.mass_budget(m_p / m0, mps, k_t, k_s, dv_r, c_r, k_rt, True)
        out = ElectricSummary(m0=m0, m0_mref=self.launch_mass_ratio(inputs, m0, c, mdot0), c=c, eta=eta,
                              mdot0=mdot0, m_a=m_a, budget=budget, capsule=capsule, dv_r=dv_r,
                              t_flight=flight.final_t - float(flight.t[0]))
        out.values = {"k_t": k_t, "k_s": k_s, "alpha_ps": alpha}
        if s.launch:
            out.v_sd = self.departure_speed(inputs)
            out.values.update({k: inputs[f"launch.{n}"] for k, n in
                               (("k_l", "k"), ("c_l", "exhaust_speed"), ("v_cl", "circular_speed"),
                                ("v_l", "speed"))})
        if s.spiral:
            out.t_spiral = E.spiral_time(self.spiral_thrust_to_weight(m0, c, mdot0),
                                         inputs["spiral.circular_speed"], c)
            out.values["v_cl"] = inputs["spiral.circular_speed"]
        if s.capture:
            out.v_sa = self.arrival_speed(inputs)
            out.values.update({k: inputs[f"capture.{n}"] for k, n in
                               (("k_rt", "tankage_factor"), ("c_r", "exhaust_speed"),
                                ("v_cr", "circular_speed"), ("v_r", "speed"), ("e_r", "eccentricity"))})
        out.transversality = self._transversality(inputs, flight, out)
        return out

    def _transversality(self, inputs, flight, v: ElectricSummary) -> dict:
        """T_mdot0, T_c, T_vl, T_vr of eqs. (70a)-(70d) (NaN where they do not apply).

        The adjoints come from the start of the boundary-value problem (the first record
        with a primer: (lambda_m)_0, lambda_0 = |Lambda_0|) and from arrival ((lambda_m)_a,
        lambda_a, (lambda_c)_a with (lambda_c)_0 = 0, eq. (73)); masses in kg."""
        nan = math.nan
        out = {"flow_rate": nan, "isp": nan, "launch_speed": nan, "retro_speed": nan}
        with np.errstate(over="ignore"):  # adjoints of a start far from any solution may
            # overflow to inf: the transversality values are then not finite, which the
            # iteration reads as a failed trajectory; no RuntimeWarning on the terminal
            lam = np.linalg.norm(flight.y[:, ILV:ILV + 3], axis=1)
        start = np.flatnonzero(lam > 0.0)
        if not len(start):
            return out
        y0, ya = flight.y[start[0]], flight.y[-1]
        lam_m0, lam0 = float(y0[ILM]), float(lam[start[0]])
        lam_ma, lam_a, lam_ca = float(ya[ILM]), float(lam[-1]), float(ya[ILC])
        m0, b, j = v.m0, v.budget, self.spec.jettison
        kg = dict(m_a=v.m_a, m_ps=b.m_ps * m0, m_t=b.m_t * m0, m_r=b.m_r * m0, k_t=v.values["k_t"],
                  jettison=j)
        if lam_m0 != 0.0:
            out["flow_rate"] = E.transversality_mdot0(lam_ma, lam_m0, m0, **kg)
        if lam_ca != 0.0:
            out["isp"] = E.transversality_c(lam_ma, lam_ca, v.c, v.eta,
                                            E.thruster_efficiency_dc(v.c, inputs["electric.efficiency_b"],
                                                                     inputs["electric.efficiency_d"]), **kg)
        if self.spec.launch:
            out["launch_speed"] = E.transversality_vl(lam_ma, lam0, b.m_n * m0, v.v_sd, inputs["launch.speed"],
                                                      inputs["launch.exhaust_speed"], inputs["launch.k"],
                                                      v.m0_mref, **kg)
        if self.spec.capture and lam_a > 0.0:
            out["retro_speed"] = E.transversality_vr(lam_ma, lam_a, v.v_sa, inputs["capture.speed"],
                                                     inputs["capture.exhaust_speed"],
                                                     inputs["capture.tankage_factor"], **kg)
        return out


def modified_arrival_state(y: np.ndarray, v_sa: float) -> np.ndarray:
    """The state with V replaced by V~ = V + v_s,a Lambda/lambda, eq. (62) (a copy)."""
    out = y.copy()
    L = y[ILV:ILV + 3]
    lam = float(np.linalg.norm(L))
    if lam > 0.0 and v_sa:
        out[3:6] = y[3:6] + v_sa * L / lam
    return out


def launch_increment(V: np.ndarray, primer: np.ndarray | None, v_sd: float) -> np.ndarray:
    """V0 + v_s,d T0 of eq. (58): along the initial primer (the optimum launch direction);
    along V0 itself when the first stage is not optimally steered."""
    d = primer if primer is not None and np.any(primer) else V
    return V + v_sd * d / np.linalg.norm(d)
