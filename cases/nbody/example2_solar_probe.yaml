schema: 1
name: NBODY Example 2, 0.1-AU solar probe (Isp 2600 s starting solution)
reference: NASA TN D-7543, l. 1824-1938 (input l. 1828-1862; run 1 converged, l. 1937-1938)
description: >
  A Titan IID/Centaur launches a 10-kW solar-electric spacecraft to a 0.1-AU flyby in
  500 days: analytic high-thrust launch (v_l = 13375 m/s, the initial mass from the
  launch-vehicle curve, eq. (16)), solar power of eq. (8) (zero below 0.13 AU), no coast
  arcs, optimum travel angle (NOPT = 7). Level 1 varies psi0, psi_dot0 and the launch
  speed to reach r = 0.1 AU with (Lambda/lambda_m)_a = 0 (eq. (69)). The printed start
  already meets TOLER = 0.001 on run 1: payload ratio m_n/m_ref 5.6443601e-2,
  DELV 13805.712 m/s, 2.5 revolutions. (The manual then sweeps the Isp to 3000, 3500
  and 4000 s: sweep: {scheme: automatic, quantity: stage[1].isp, values: [3000 s,
  3500 s, 4000 s]}.)

model:
  dimensions: 2
  forces:
    - use: point-mass
      body: sun
  integrator:
    use: nbody-rk4
    error_test: all     # NBODY's rule: the partials take part in the step-size test too
    # The manual ran EREF = 1e-3. This controller measures the relative error of each vector
    # (position, velocity, primer, ...), looser than NBODY's per component: fewer steps for the same
    # EREF; 1e-5 gives the converged trajectory (the manual's 1e-3 run is good to 1e-3 in mass).
    eref: 1.0e-5
    erlimt: 3.0e-5           # ERLIMT = 3 EREF, as the manual's 3e-3 for 1e-3

vehicle:
  electric:
    power: 10 kW             # POWER (P_r at 1 AU): stage 1's thrust input, eq. (7)
    solar: true              # SOLAR, eq. (8)
    tankage: 0.03            # KE
    structure: 0             # STRUCT
    alpha_ps: 30 kg/kW       # ALFPOW
    efficiency: {b: 0.8, d: 15700 m/s}   # BE, DE
    reference_mass: 15500 kg # BOOSTM: Titan IID/Centaur payload in the parking orbit
  launch:
    speed: 13375 m/s         # VB1
    soi_ratio: 150           # RRAT1 = r_s,d / r_l
    circular_speed: 7810 m/s # VC1, 160-n mi parking orbit
    exhaust_speed: 3811 m/s  # VJET1 (c_l)
    k: 0.129                 # K1 (k_l)
  stages:
    - duration: 4.32e7 s     # TB = 500 days
      isp: 2600 s            # ISP
      steering: optimal
      coast: false           # COAST = F

initial_state:
  position: [1.49597893e11 m, 0 m, 0 m]
  velocity: [0 m/s, 29765.2 m/s, 0 m/s]   # the Earth's heliocentric velocity

costates:                    # the alternative set, eqs. (74)-(79)
  psi0: -88.27 deg           # PS
  psi_dot0: 5.58e-6 deg/s    # DPS
  kappa0: 28.3               # KAPPA
  lambda0: 4.19145           # LAM

level1:
  nopt: 7                    # optimum travel angle, eq. (68a)/(79)
  vary: [psi0, psi_dot0, launch.speed]    # IA = 343, 344, 429
  match:                     # IB = 480, 363, 364
    r: {target: 1.49597893e10 m, weight: 1.496e11 m}
    primer_over_lambda_m.x: 0
    primer_over_lambda_m.y: 0
  tolerance: 1.0e-3          # TOLER
  solver:
    use: nbody-hybrid        # NBODY's iterator (the manual's run counts; the default is trust-region)

output:
  interval: 100 d            # DELMAX = 8 640 000 s
