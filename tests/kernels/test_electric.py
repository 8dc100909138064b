"""Tests for workbench.kernels.electric against NASA TN D-7543 (NBODY).

"L<n>" is a line of the manual's OCR text (shared/seeds/000_1ee73e7971ef6708.txt);
"inv §x" is a section of shared/reference/nbody-inventory.md. Every tolerance is an
absolute value in the quantity's units. Printed summary values carry single-precision
(36-bit, ~8 digit) round-off of the IBM 7094 run and are printed to 3-8 digits; the
tolerances are half a unit in the last printed digit unless a comment says otherwise.
"""

import math
import pathlib
import sys

import pytest

try:
    from workbench.kernels import electric as e
except ModuleNotFoundError:  # repository root not on sys.path (no pytest pythonpath config yet)
    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2]))
    from workbench.kernels import electric as e

G = e.G0  # 9.80665 m/s^2 (inv §5, derived constants)
AU = e.AU  # 1.495978730e11 m (Table I, L3132ff; inv §5)


# ---------------------------------------------------------------------------
# Example 3 (Jupiter orbiter), inputs L2235-2244 (inv §4.3)
# ---------------------------------------------------------------------------
EX3 = dict(m0=1000.0, alpha_ps=34e-3, k_t=0.1, k_s=0.1, b=0.75, d=14350.0,  # default b, d
           v_cl=7795.0, rrat1=150.0, c_l=4001.0, k_l=0.369,
           v_cr=30500.0, rrat2=345.0, c_r=2940.0, k_rt=0.2, e_r=1.0)

# first trajectory: ISP=3650, TW=3.73E-5, VB1=11540, VB2=43200 (L2235-2244);
# final RMASS = 783.51517 kg (L2293-2295); L7 at t0 / ta = 6.7942726 / 16.049241
# (L2262, L2299); psi0 = 103 deg, lambda0 = 1 (L1, L2 = cos, sin 103 deg; L2263 prints
# L1 = 0.2245510 for 0.2249511, OCR 9->5); primer at ta: L1 = 0.2562708,
# L2 = -2.4601715E-02 (L2300).
EX3_FIRST = dict(isp=3650.0, tw=3.73e-5, v_l=11540.0, v_r=43200.0, m_a=783.51517,
                 lam_m0=6.7942726, lam_ma=16.049241,
                 lam0=(math.cos(math.radians(103.0)), math.sin(math.radians(103.0))),
                 lama=(0.2562708, -2.4601715e-02))
# final (converged, run 68) trajectory: ISP=3100.2576, T/W=3.8048110E-05 (L2451),
# VB1=11443.124 (L2500), VB2=43229.507 (L2501), final RMASS 743.53381 kg (L2490-2491),
# L7 = 8.1405917 at t0 (L2457), 18.198613 at ta (L2495); primer L1, L2 at t0
# -0.2198330, 0.9755375 (L2458), at ta 0.4282741, 4.7746962E-02 (L2496).
EX3_FINAL = dict(isp=3100.2576, tw=3.8048110e-5, v_l=11443.124, v_r=43229.507,
                 m_a=743.53381, lam_m0=8.1405917, lam_ma=18.198613,
                 lam0=(-0.2198330, 0.9755375), lama=(0.4282741, 4.7746962e-02))


def ex3_vehicle(case, mass_ratio=None, jettison=False):
    """All vehicle quantities of an Example 3 trajectory (masses per m0 in the budget)."""
    p = EX3
    c = case["isp"] * G
    eta = e.thruster_efficiency(c, p["b"], p["d"])
    mdot0 = e.mass_flow_from_thrust_weight(case["tw"], p["m0"], c)
    mps = e.propulsion_mass_ratio(mdot0, c, eta, p["alpha_ps"], p["m0"])
    mr = case["m_a"] / p["m0"] if mass_ratio is None else mass_ratio
    dv_r = e.retro_delta_v(case["v_r"], p["v_cr"], p["e_r"])
    budget = e.mass_budget(1.0 - mr, mps, p["k_t"], p["k_s"], dv_r, p["c_r"], p["k_rt"],
                           jettison)
    mu = e.launch_vehicle_mass_ratio(case["v_l"], p["v_cl"], p["c_l"], p["k_l"])
    return dict(c=c, eta=eta, mdot0=mdot0, budget=budget, mu=mu, dv_r=dv_r,
                v_sd=e.departure_soi_speed(case["v_l"], p["v_cl"], p["rrat1"]),
                v_sa=e.arrival_soi_speed(case["v_r"], p["v_cr"], p["rrat2"]),
                pj_m1=e.jet_power(mdot0, c) / p["m0"] / 1e3)  # kW/kg


def test_ex3_first_trajectory_summary():
    v = ex3_vehicle(EX3_FIRST)
    b = v["budget"]
    # PFLOW = 1.0219178E-05 kg/s, header L2256; half unit of 8th digit
    assert abs(-v["mdot0"] - 1.0219178e-05) < 5e-13
    # eta(3650 s) = 0.646150 (inv §4.3 checks); ETAPOW=0.646 (L2305). Eq. (4) gives
    # 0.64614926, so the inventory's sixth decimal is rounded up: 1e-6
    assert abs(v["eta"] - 0.646150) < 1e-6
    assert abs(v["eta"] - 0.646) < 5e-4
    # PJ/M1 = 6.5465583E-03 kW/kg (L2305): jet power per m0, -mdot0 c^2/2/m0
    assert abs(v["pj_m1"] - 6.5465583e-03) < 5e-10
    # PJ/M0 = 1.0991951E-03 kW/kg (L2305): jet power per m_ref = PJ/M1 * m0/m_ref
    assert abs(v["pj_m1"] * v["mu"] - 1.0991951e-03) < 5e-10
    # m_ps/m0 = 0.34448 (inv §4.3; printed MPP/M1 = 0.244 on L2305 is OCR for 0.344)
    assert abs(b.m_ps - 0.34448) < 5e-6
    assert abs(b.m_ps - 0.344) < 5e-4
    # dv_r = 66.486 m/s and m_r/m0 = 0.021024 (inv §4.3 checks, eq. 14, 11-13)
    assert abs(v["dv_r"] - 66.486) < 5e-4
    assert abs(b.m_r - 0.021024) < 5e-7
    # ML/M1 = m_n/m0 = 0.29637 (L2305), from RMASS = 783.51517 kg (L2295)
    assert abs(b.m_n - 0.29637) < 5e-6
    # VSPH1 = 3529.5483 m/s (L2306; inv §4.3: 3529.548)
    assert abs(v["v_sd"] - 3529.5483) < 1e-3
    # VSPH2 = 3336.5803 m/s (L2307; inv §4.3: 3336.578). 2e-3 m/s off: single-precision
    # cancellation in v_r^2 - 2 v_cr^2 (v_r^2 = 1.9e9 m^2/s^2, 36-bit eps ~1.5e-8 gives
    # ~30 m^2/s^2, i.e. ~5e-3 m/s in v_s,a); tolerance 5e-3 m/s
    assert abs(v["v_sa"] - 3336.5803) < 5e-3
    assert abs(v["v_sa"] - 3336.578) < 5e-4
    # m0/m_ref = 0.167904 (inv §4.3), M1/M0 = 0.168 (L2306)
    assert abs(v["mu"] - 0.167904) < 5e-7
    assert abs(v["mu"] - 0.168) < 5e-4
    # PAYLOAD RATIO = 0.04976 (L2302) from RMASS
    assert abs(e.payload_ratio(v["mu"], b.m_n) - 0.04976) < 5e-6
    # payload 0.049761 (inv §4.3 checks, = ML/M1 x m0/m_ref): from RMASS (mass ratio
    # 0.78351517) within 5e-7; from the 5-digit MASS RATIO 0.78352 (L2302), which is
    # 4.8e-6 above RMASS/m0, the payload moves by ~1e-6: 1.5e-6
    assert abs(e.payload_ratio(v["mu"], b.m_n) - 0.049761) < 5e-7
    b2 = ex3_vehicle(EX3_FIRST, mass_ratio=0.78352)["budget"]
    assert abs(e.payload_ratio(v["mu"], b2.m_n) - 0.049761) < 1.5e-6


def test_ex3_final_trajectory_summary():
    v = ex3_vehicle(EX3_FINAL)
    b = v["budget"]
    # PFLOW = 1.2272564E-05 kg/s (L2451)
    assert abs(-v["mdot0"] - 1.2272564e-05) < 5e-13
    # eta = 0.613359 (inv §4.3), ETAPOW=0.613 (L2499)
    assert abs(v["eta"] - 0.613359) < 5e-7
    # PJ/M1 = 5.6720784E-03, PJ/M0 = 1.0270034E-03 kW/kg (L2499)
    assert abs(v["pj_m1"] - 5.6720784e-03) < 5e-10
    assert abs(v["pj_m1"] * v["mu"] - 1.0270034e-03) < 5e-10
    # m_ps/m0 = 0.314419 (inv §4.3), MPP/M1 = 0.314 (L2499). Eq. (3) gives 0.3144174,
    # as does alpha_ps*PJ/M1/eta from the printed PJ/M1; the inventory's figure is
    # 1.6e-6 high: 2e-6
    assert abs(b.m_ps - 0.314419) < 2e-6
    assert abs(b.m_ps - 0.314) < 5e-4
    # dv_r = 95.993 m/s, m_r/m0 = 0.028665 (inv §4.3; 0.0286619 from RMASS; the
    # inventory used mass ratio 0.74353): 5e-6
    assert abs(v["dv_r"] - 95.993) < 5e-4
    assert abs(b.m_r - 0.028665) < 5e-6
    # ML/M1 = 0.27481 (L2499)
    assert abs(b.m_n - 0.27481) < 5e-6
    # VSPH1 = 3198.6239 m/s (L2500); VSPH2 = 3699.0572 m/s (L2501, single precision,
    # see first-trajectory test)
    assert abs(v["v_sd"] - 3198.6239) < 1e-3
    assert abs(v["v_sa"] - 3699.0572) < 5e-3
    # m0/m_ref = 0.181063 (inv §4.3), M1/M0 = 0.181 (L2500)
    assert abs(v["mu"] - 0.181063) < 5e-7
    # PAYLOAD RATIO = 0.04976 (L2497)
    assert abs(e.payload_ratio(v["mu"], b.m_n) - 0.04976) < 5e-6
    # payload 0.049758 (inv §4.3 checks): from RMASS (0.74353381) within 5e-7; from the
    # 5-digit MASS RATIO 0.74353 (L2497; 3.8e-6 below RMASS/m0) within 1.5e-6
    assert abs(e.payload_ratio(v["mu"], b.m_n) - 0.049758) < 5e-7
    b2 = ex3_vehicle(EX3_FINAL, mass_ratio=0.74353)["budget"]
    assert abs(e.payload_ratio(v["mu"], b2.m_n) - 0.049758) < 1.5e-6


@pytest.mark.parametrize("case, printed", [(EX3_FIRST, 0.05141),   # L2307
                                           (EX3_FINAL, 0.05213)])  # L2501
def test_ex3_capsml_is_payload_with_jettison(case, printed):
    """CAPSML/M0 is not defined in the manual (inv §4.3). It is reproduced as the
    payload ratio m_n/m_ref of the same trajectory with DISPO=T (j = 1 in eqs. 11, 71)."""
    v = ex3_vehicle(case, jettison=True)
    assert abs(e.payload_ratio(v["mu"], v["budget"].m_n) - printed) < 5e-6


def _ex3_transversality(case):
    p = EX3
    v = ex3_vehicle(case)
    b = v["budget"]
    kg = {k: getattr(b, k) * p["m0"] for k in ("m_ps", "m_t", "m_r", "m_n")}
    lam0 = math.hypot(*case["lam0"])
    lama = math.hypot(*case["lama"])
    common = dict(m_a=case["m_a"], m_ps=kg["m_ps"], m_t=kg["m_t"], m_r=kg["m_r"],
                  k_t=p["k_t"], jettison=False)
    t_mdot0 = e.transversality_mdot0(case["lam_ma"], case["lam_m0"], p["m0"], **common)
    t_vl = e.transversality_vl(case["lam_ma"], lam0, kg["m_n"], v["v_sd"], case["v_l"],
                               p["c_l"], p["k_l"], v["mu"], **common)
    t_vr = e.transversality_vr(case["lam_ma"], lama, v["v_sa"], case["v_r"], p["c_r"],
                               p["k_rt"], **common)
    return t_mdot0, t_vl, t_vr


def test_ex3_first_trajectory_transversality_values():
    """Y5 = T_mdot0, Y6 = T_vl, Y7 = T_vr of run 1 (L2322; IB = 360, 361, 362, L2311-2317)
    recomputed from the printed arrival/initial costates and masses."""
    t_mdot0, t_vl, t_vr = _ex3_transversality(EX3_FIRST)
    # -9.25637E-02 and 8.34189E-02 (L2322): 2e-6 (inputs L7 printed to 8 digits)
    assert abs(t_mdot0 - (-9.25637e-02)) < 2e-6
    assert abs(t_vl - 8.34189e-02) < 2e-6
    # 0.40262 (L2322); recomputed 0.402728. 2e-4: the arrival primer magnitude 0.257449
    # comes from two printed components; 1.1e-4 in T_vr is 2e-5 in lambda_a (OCR or
    # single precision), nothing in the vehicle algebra
    assert abs(t_vr - 0.40262) < 2e-4


def test_ex3_final_trajectory_satisfies_transversality():
    """The converged run 68 (tau = 0.000002, L2446) meets (70a), (70c), (70d); unit weights
    (L2314-2317) so each |T| <= ~2e-6 in the program; 1e-5 allows for the 8-digit prints."""
    for t in _ex3_transversality(EX3_FINAL):
        assert abs(t) < 1e-5


# ---------------------------------------------------------------------------
# Example 2 (0.1-AU solar probe), inputs L1828-1862, summaries inv §4.2
# ---------------------------------------------------------------------------
EX2 = dict(p0=10e3, alpha_ps=30e-3, k_t=0.03, k_s=0.0, b=0.8, d=15700.0, m_ref=15500.0,
           v_cl=7810.0, rrat1=150.0, c_l=3811.0, k_l=0.129)
# (I s, VB1 m/s, RMASS t0 kg, RMASS ta kg, C(437), ML/M1, VSPH1 m/s, MPP/M1, M1/M0,
#  PFLOW kg/s, T/W, PJ/M0 kW/kg, PJ/M1 kW/kg, ETAPOW)
EX2_ROWS = [
    # L1872-1926, L1938: summary L1923-1926; header L1872
    (2600.0, 13375.000, 2063.5164, 1200.7586, 5.6443601e-02, 0.42397, 7596.8221, 0.145,
     0.133, 1.7845157e-05, 2.2484632e-05, 3.7423699e-04, 2.8110625e-03, 0.580),
    # L1978-2033: header PFLOW printed 1.4388166E-05 is OCR 8->6 for 1.4388186E-05
    # (eq. 7 gives 1.43881857e-5); MPP/M1 printed 0.150 is 0.158 (inv §4.2)
    (3000.0, 13536.264, 1895.1753, 1201.8968, 5.6845060e-02, 0.46492, 7877.2786, 0.158,
     0.122, 1.4388186e-05, 2.2776023e-05, 4.0172437e-04, 3.2855684e-03, 0.623),
    # L2038-2093
    (3500.0, 13714.463, 1717.2555, 1178.2644, 5.5619008e-02, 0.50202, 8179.7054, 0.175,
     0.111, 1.1231402e-05, 2.2891123e-05, 4.2682486e-04, 3.8525341e-03, 0.662),
    # L2102-2157: PFLOW printed 8.5625001E-06 is OCR 9->5 for 8.9625001E-06;
    # ETAPOW printed 0.65C is 0.690 (inv §4.2)
    (4000.0, 13879.104, 1560.1047, 1131.5998, 5.2822234e-02, 0.52480, 8452.8469, 0.192,
     0.101, 8.9625001e-06, 2.2979227e-05, 4.4486557e-04, 4.4198422e-03, 0.690),
]


@pytest.mark.parametrize("row", EX2_ROWS, ids=lambda r: f"I={r[0]:.0f}")
def test_ex2_vehicle_summary(row):
    (isp, v_l, m0_pr, m_a, pay, ml_m1, vsph1, mpp, m1_m0, pflow, tw, pj_m0, pj_m1,
     etapow) = row
    p = EX2
    c = isp * G
    eta = e.thruster_efficiency(c, p["b"], p["d"])
    mu = e.launch_vehicle_mass_ratio(v_l, p["v_cl"], p["c_l"], p["k_l"])
    m0 = mu * p["m_ref"]
    # RMASS at t0 (eq. 16 with BOOSTM): VB1 is printed to 1e-3 m/s, d m0/d v_l ~ -1 kg
    # per m/s, plus 8-digit RMASS: 1e-3 kg
    assert abs(m0 - m0_pr) < 1e-3
    assert abs(mu - m1_m0) < 5e-4  # M1/M0
    # POWER=10 kW is P_r; zeta0 at 1.49597893e11 m is 1 - 1.5e-7 (negligible here)
    mdot0 = e.mass_flow_from_power(p["p0"], c, eta)
    assert abs(-mdot0 - pflow) < 5e-13  # PFLOW, kg/s
    # header T/W = f/(m0 g) = -mdot0 c/(m0 g): 2e-11 (m0 from eq. 16 with VB1 printed
    # to 1e-3 m/s is uncertain by ~3e-7 relative)
    assert abs(-mdot0 * c / (m0 * G) - tw) < 2e-11
    assert abs(eta - etapow) < 5e-4  # ETAPOW
    pj = e.jet_power(mdot0, c) / 1e3  # kW, = eta P0
    # PJ/M0, kW/kg: printed values are single precision (~5e-8 relative): 5e-11
    assert abs(pj / p["m_ref"] - pj_m0) < 5e-11
    # PJ/M1, kW/kg: m0 ~3e-7 relative uncertainty (VB1 digits) -> 2e-9
    assert abs(pj / m0 - pj_m1) < 2e-9
    mps = e.propulsion_mass_ratio(mdot0, c, eta, p["alpha_ps"], m0)
    assert abs(mps - mpp) < 5e-4  # MPP/M1
    b = e.mass_budget(1.0 - m_a / m0, mps, p["k_t"], p["k_s"])
    assert abs(b.m_n - ml_m1) < 5e-6  # ML/M1
    # C(437) = PAY (8 digits): 1e-8 (single-precision RMASS, VB1 digits)
    assert abs(e.payload_ratio(mu, b.m_n) - pay) < 1e-8
    # VSPH1 (8 digits); VB1 printed to 1e-3 m/s -> ~1.7e-3 m/s in v_s,d: 2e-3 m/s
    assert abs(e.departure_soi_speed(v_l, p["v_cl"], p["rrat1"]) - vsph1) < 2e-3


@pytest.mark.parametrize("isp, eta_inv", [(2600, 0.580067), (3000, 0.622673),
                                          (3500, 0.661579), (4000, 0.689542)])
def test_ex2_efficiency_inventory(isp, eta_inv):
    # eta = 0.8 c^2/(c^2 + 15700^2), inv §4.2 "Vehicle numbers reproduced"
    assert abs(e.thruster_efficiency(isp * G, 0.8, 15700.0) - eta_inv) < 5e-7


# ---------------------------------------------------------------------------
# Solar power ratio, eq. (8) (L233; inv §5)
# ---------------------------------------------------------------------------
def test_solar_power_ratio_pieces():
    assert e.solar_power_ratio(AU) == pytest.approx(1.0, abs=1e-15)  # P/P_r = 1 at 1 AU
    assert e.solar_power_ratio(0.1 * AU) == 0.0
    assert e.solar_power_ratio(0.1299999 * AU) == 0.0
    assert e.solar_power_ratio(0.13 * AU) == 1.33
    assert e.solar_power_ratio(0.5 * AU) == 1.33
    assert e.solar_power_ratio(0.652 * AU) == 1.33
    assert e.solar_power_ratio(2.0 * AU) == pytest.approx(2.825 / 4 - 1.825 / 2 ** 2.5,
                                                           abs=1e-15)
    z, dz, d2z = e.solar_power_ratio_derivs(1.5 * AU)
    assert z == e.solar_power_ratio(1.5 * AU)
    assert dz == e.solar_power_ratio_dr(1.5 * AU)
    assert d2z == e.solar_power_ratio_d2r(1.5 * AU)


def test_solar_power_ratio_continuity_at_0652():
    """The printed eq. (8) is not continuous at 0.652 AU: 2.825/0.652^2 - 1.825/0.652^2.5
    = 1.3287115 against the 1.33 plateau, a jump of -1.2885e-3 (dimensionless)."""
    formula = 2.825 / 0.652 ** 2 - 1.825 / 0.652 ** 2.5
    jump = formula - 1.33
    assert abs(jump - (-1.28846e-3)) < 1e-8
    just_above = e.solar_power_ratio(0.652 * AU * (1 + 1e-12))
    assert abs(just_above - formula) < 1e-10
    assert abs(just_above - e.solar_power_ratio(0.652 * AU)) < 1.3e-3
    # the curve peaks at x = (4.5625/5.65)^2 = 0.652092 AU: slope there is 0, and at
    # 0.652+ it is 1.44e-3 per AU (vs -1.0875 per AU at 1 AU), so the break is
    # essentially a jump in value only
    x_max = (4.5625 / 5.65) ** 2
    assert abs(e.solar_power_ratio_dr(x_max * AU)) < 1e-25  # 1/m
    assert abs(e.solar_power_ratio_dr(0.652 * AU * (1 + 1e-12)) * AU - 1.438e-3) < 1e-5
    assert abs(e.solar_power_ratio_dr(AU) * AU - (-1.0875)) < 1e-12  # per AU


@pytest.mark.parametrize("x", [0.66, 0.8, 1.0, 1.5, 3.0, 5.2])
def test_solar_power_ratio_derivatives_fd(x):
    r = x * AU
    h = 1e-5 * AU  # m
    fd1 = (e.solar_power_ratio(r + h) - e.solar_power_ratio(r - h)) / (2 * h)
    fd2 = (e.solar_power_ratio_dr(r + h) - e.solar_power_ratio_dr(r - h)) / (2 * h)
    # dz/dr ~ 1e-11 1/m; truncation ~h^2 z'''/6 ~ 1e-21, rounding ~1e-16/h ~ 1e-22: 1e-19 1/m
    assert abs(e.solar_power_ratio_dr(r) - fd1) < 1e-19
    # d2z/dr2 ~ 1e-22 1/m^2: 1e-29 1/m^2
    assert abs(e.solar_power_ratio_d2r(r) - fd2) < 1e-29


def test_solar_power_ratio_flat_derivatives_zero():
    for x in (0.05, 0.2, 0.6):
        assert e.solar_power_ratio_dr(x * AU) == 0.0
        assert e.solar_power_ratio_d2r(x * AU) == 0.0


# ---------------------------------------------------------------------------
# Efficiency, flows
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("isp", [1500.0, 3100.2576, 3650.0, 6000.0])
def test_efficiency_derivative_fd(isp):
    c = isp * G
    h = 0.01  # m/s
    fd = (e.thruster_efficiency(c + h, 0.75, 14350.0)
          - e.thruster_efficiency(c - h, 0.75, 14350.0)) / (2 * h)
    assert abs(e.thruster_efficiency_dc(c, 0.75, 14350.0) - fd) < 1e-12  # s/m
    # constant efficiency: b = eta, d = 0 (L217)
    assert e.thruster_efficiency(c, 0.7, 0.0) == pytest.approx(0.7, abs=1e-15)
    assert e.thruster_efficiency_dc(c, 0.7, 0.0) == 0.0


def test_flow_rate_forms_consistent():
    c, eta, m0 = 3000.0 * G, 0.6, 1500.0
    mdot_p = e.mass_flow_from_power(10e3, c, eta, zeta0=1.0)  # eq. (7)
    assert e.jet_power(mdot_p, c) == pytest.approx(eta * 10e3, abs=1e-9)  # W
    tw = -mdot_p * c / (m0 * G)
    assert e.mass_flow_from_thrust_weight(tw, m0, c) == pytest.approx(mdot_p, abs=1e-18)
    # eq. (3) two ways: alpha_ps P_r / m0 (P_r = 10 kW)
    mps = e.propulsion_mass_ratio(mdot_p, c, eta, 0.03, m0)
    assert abs(mps - 0.03 * 10e3 / m0) < 1e-15
    assert abs(e.propulsion_mass_ratio_from_thrust_weight(tw, c, eta, 0.03) - mps) < 1e-15
    assert e.propellant_flow_rate(mdot_p, 0.8, True) == pytest.approx(0.8 * mdot_p, abs=0)
    assert e.propellant_flow_rate(mdot_p, 0.8, False) == 0.0


# ---------------------------------------------------------------------------
# Launch vehicle, eqs. (15)-(18); sphere of influence; spiral
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("k_l, c_l", [(0.369, 4001.0), (0.129, 3811.0)])  # Ex. 3, Ex. 2
def test_launch_vehicle_fit_round_trip(k_l, c_l):
    v_cl = 7795.0
    r1 = e.launch_vehicle_mass_ratio(v_cl + 2000.0, v_cl, c_l, k_l)
    r2 = e.launch_vehicle_mass_ratio(v_cl + 4000.0, v_cl, c_l, k_l)
    k, c = e.launch_vehicle_fit_doubling(2000.0, r1, r2)  # eqs. (17)-(18)
    assert abs(k - k_l) < 1e-10 and abs(c - c_l) < 1e-6  # -, m/s
    k, c = e.launch_vehicle_fit(2000.0, r1, 4000.0, r2)
    assert abs(k - k_l) < 1e-10 and abs(c - c_l) < 1e-6
    r3 = e.launch_vehicle_mass_ratio(v_cl + 3500.0, v_cl, c_l, k_l)
    k, c = e.launch_vehicle_fit(2000.0, r1, 3500.0, r3)  # general two-point fit
    assert abs(k - k_l) < 1e-9 and abs(c - c_l) < 1e-5


def test_sphere_of_influence_speed():
    # RRAT entered as r_s/r (inv §1.4, §8 item 1); inf -> hyperbolic excess speed
    v, vc = 11540.0, 7795.0
    assert e.sphere_of_influence_speed(v, vc, math.inf) == pytest.approx(
        math.sqrt(v * v - 2 * vc * vc), abs=1e-9)
    assert e.departure_soi_speed(v, vc, 150.0) == pytest.approx(
        math.sqrt(v * v - 2 * vc * vc * (1 - 1 / 150.0)), abs=1e-9)
    with pytest.raises(ValueError):
        e.sphere_of_influence_speed(10000.0, vc, 150.0)
    h = 1e-3  # m/s
    fd = (e.departure_soi_speed(v + h, vc, 150.0) - e.departure_soi_speed(v - h, vc, 150.0)) / (2 * h)
    assert abs(e.sphere_of_influence_speed_dv(v, vc, 150.0) - fd) < 1e-8


def test_spiral_escape_identities():
    tw, v_cl, c = 1.0e-4, 7795.0, 3000.0 * G
    assert e.spiral_xi(0.0) == 0.28988  # eq. (20) constant term
    mu = e.spiral_mass_ratio(tw, v_cl, c)  # eq. (19)
    # eq. (55): t_s = (1 - m0/m_ref) c/a0, s
    assert abs(e.spiral_time(tw, v_cl, c) - (1 - mu) * c / (tw * G)) < 1e-6


# ---------------------------------------------------------------------------
# Transversality conditions (70a)-(72): the pure vehicle algebra inside them
# ---------------------------------------------------------------------------
BUDGET = dict(mps=0.31, k_t=0.1, k_s=0.1, c_r=2940.0, k_rt=0.2)


def _m_n(m_a, mps, dv_r, jettison):
    """Net mass per m0 as a function of arrival mass per m0 (m0 = 1)."""
    b = BUDGET
    return e.mass_budget(1.0 - m_a, mps, b["k_t"], b["k_s"], dv_r, b["c_r"], b["k_rt"],
                         jettison).m_n


@pytest.mark.parametrize("jettison", [False, True])
def test_a1_a2_are_net_mass_partials(jettison):
    m_a, mps, dv_r, h = 0.74, BUDGET["mps"], 300.0, 1e-6
    bud = e.mass_budget(1.0 - m_a, mps, BUDGET["k_t"], BUDGET["k_s"], dv_r, BUDGET["c_r"],
                        BUDGET["k_rt"], jettison)
    a1 = e.transversality_a1(m_a, bud.m_ps, bud.m_t, bud.m_r, BUDGET["k_t"], jettison)
    a2 = e.transversality_a2(m_a, bud.m_ps, bud.m_t, bud.m_r, jettison)
    # A1 = dm_n/dm_a at fixed m0, m_ps, dv_r (eq. 71); dimensionless, 1e-9
    fd_a = (_m_n(m_a + h, mps, dv_r, jettison) - _m_n(m_a - h, mps, dv_r, jettison)) / (2 * h)
    assert abs(a1 - fd_a) < 1e-9
    # A2 = -dm_n/dm_ps (eq. 72)
    fd_ps = (_m_n(m_a, mps + h, dv_r, jettison) - _m_n(m_a, mps - h, dv_r, jettison)) / (2 * h)
    assert abs(a2 + fd_ps) < 1e-9
    # (70d) brace: {(1 + k_rt)[m_a - j(m_ps + m_t)] - m_r}/c_r = -dm_n/dv_r (per m0, s/m)
    hv = 1e-3
    fd_v = (_m_n(m_a, mps, dv_r + hv, jettison) - _m_n(m_a, mps, dv_r - hv, jettison)) / (2 * hv)
    base = m_a - (bud.m_ps + bud.m_t if jettison else 0.0)
    brace = (1 + BUDGET["k_rt"]) * base - bud.m_r
    assert abs(brace / BUDGET["c_r"] + fd_v) < 1e-12
    # ... and T_vr composes it with dv_sa/dv_r = v_r/v_sa (eq. 63)
    v_r, lam_ratio = 43229.507, 40.0
    v_sa = e.arrival_soi_speed(v_r, 30500.0, 345.0)
    hv2 = 1e-3
    dvsa = (e.arrival_soi_speed(v_r + hv2, 30500.0, 345.0)
            - e.arrival_soi_speed(v_r - hv2, 30500.0, 345.0)) / (2 * hv2)
    t = e.transversality_vr(lam_ratio, 1.0, v_sa, v_r, BUDGET["c_r"], BUDGET["k_rt"], m_a,
                            bud.m_ps, bud.m_t, bud.m_r, BUDGET["k_t"], jettison)
    assert abs((t + 1) - lam_ratio * (-fd_v) / (a1 * dvsa)) < 1e-6


def test_vl_factor_is_payload_derivative():
    """(70c)'s factor (m_n/m_ref)(1 + k_l m_ref/m0)/c_l is -d(m_n/m_ref)/dv_l from eqs.
    (15)-(16) at fixed m_n/m0 (T/W input: the heliocentric trajectory in mass-ratio terms
    does not depend on m0; only V0 does, through v_sd, which the costate factor
    lambda_0/(lambda_m)_a accounts for), and v_sd/v_l = 1/(dv_sd/dv_l) from eq. (59)."""
    p = EX3
    v_l, mn_m0, h = 11443.124, 0.27481, 1e-3  # m/s
    mu = e.launch_vehicle_mass_ratio(v_l, p["v_cl"], p["c_l"], p["k_l"])
    pay = lambda vl: e.payload_ratio(e.launch_vehicle_mass_ratio(vl, p["v_cl"], p["c_l"],
                                                                 p["k_l"]), mn_m0)
    fd = (pay(v_l + h) - pay(v_l - h)) / (2 * h)
    analytic = -(mn_m0 * mu) * (1 + p["k_l"] / mu) / p["c_l"]
    assert abs(fd - analytic) < 1e-13  # s/m
    assert abs(e.payload_ratio_dvl(v_l, p["v_cl"], p["c_l"], p["k_l"], mn_m0) - analytic) < 1e-16
    # composition of (70c): T_vl + 1 = (-dm_n/dv_l)(lambda_m_a/lambda_0)/(A1 dv_sd/dv_l)
    m_ref = 1000.0 / mu  # kg, so that m0 = 1000 kg
    v_sd = e.departure_soi_speed(v_l, p["v_cl"], p["rrat1"])
    dvsd = (e.departure_soi_speed(v_l + h, p["v_cl"], p["rrat1"])
            - e.departure_soi_speed(v_l - h, p["v_cl"], p["rrat1"])) / (2 * h)
    m_a, m_ps, m_t, m_r = 743.53381, 314.419, 25.6466, 28.6619  # kg (Ex. 3 final)
    a1 = e.transversality_a1(m_a, m_ps, m_t, m_r, p["k_t"])
    lam_ma, lam0 = 18.198613, 1.0
    t = e.transversality_vl(lam_ma, lam0, mn_m0 * 1000.0, v_sd, v_l, p["c_l"], p["k_l"], mu,
                            m_a, m_ps, m_t, m_r, p["k_t"])
    assert abs((t + 1) - (-fd * m_ref) * (lam_ma / lam0) / (a1 * dvsd)) < 1e-8


def test_c_factor_is_log_derivative_of_mps():
    """(70b)'s (2/c - eta'/eta) is d ln(m_ps)/dc of eq. (3) at fixed mdot0."""
    mdot0, m0, h = -1.2e-5, 1000.0, 1e-2  # kg/s, kg, m/s
    c = 3100.2576 * G

    def ln_mps(cc):
        return math.log(e.propulsion_mass_ratio(mdot0, cc, e.thruster_efficiency(cc, 0.75, 14350.0),
                                                0.034, m0))
    fd = (ln_mps(c + h) - ln_mps(c - h)) / (2 * h)
    eta = e.thruster_efficiency(c, 0.75, 14350.0)
    deta = e.thruster_efficiency_dc(c, 0.75, 14350.0)
    assert abs((2 / c - deta / eta) - fd) < 1e-12  # s/m
    # T_c formula: with A1 = A2 = 1 (no retro), T_c = (lam_m/lam_c) m_ps (2/c - eta'/eta) + 1
    m_ps = 314.4
    t = e.transversality_c(18.0, -50.0, c, eta, deta, 700.0, m_ps, 30.0, 0.0, 0.0)
    assert abs(t - ((18.0 / -50.0) * m_ps * fd + 1)) < 1e-8
