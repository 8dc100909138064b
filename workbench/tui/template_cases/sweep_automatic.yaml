schema: 1
name: NBODY Example 2, 0.1-AU solar probe, automatic sweep on Isp 2600 to 4000 s
reference: NASA TN D-7543, l. 1824-2157 (input l. 1828-1862; sweep l. 1935-2157)
description: >
  Example 2's automatic single-parameter sweep (IAA = 418, SVALUE = 3000, 3500, 4000,
  MAXPTS = 2): from the converged 2600-s solution of example2_solar_probe.yaml the
  specific impulse is stepped so that each new point starts with a level-1 error of about
  0.1 (ERRBAR), the launch speed and the steering re-optimized at every point, with a full
  printout at 3000, 3500 and 4000 s. Printed (inventory sec. 4.2): payload ratio 0.056845,
  0.055619, 0.052822 and launch speed 13536, 13714, 13879 m/s; an accurate solution of the
  same problem gives 0.056847 / 13536.0, 0.055459 / 13716.9 and 0.052981 / 13876.2.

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

sweep:
  scheme: automatic          # IAA = 418: a single sweep parameter
  quantity: stage[1].isp
  values: [3000 s, 3500 s, 4000 s]   # SVALUE: printed in full; the sweep ends at the last
  fit_points: 2              # MAXPTS = 2: linear extrapolation
  criterion: payload_ratio   # IBB = 437
