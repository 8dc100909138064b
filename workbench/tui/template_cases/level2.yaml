schema: 1
name: NBODY Example 3 by level 2, Jupiter capture with optimum vehicle parameters
reference: NASA TN D-7543, l. 2503-2507 (the level-2 alternative to Example 3's transversality conditions)
description: >
  Example 3's optimum found the second way the manual describes (l. 2503-2507): level 2
  over the thrust-to-weight ratio, the specific impulse, the launch speed and the retro
  speed (IAA = 408, 418, 429, 430) for the largest payload ratio m_n/m_ref (IBB = 437),
  with level 1 switched to NOPT = 3 (optimum-angle rendezvous, lambda_5 from eq. (68a))
  on the trajectory end conditions r, v~, gamma~ alone. The transversality route
  (example3_jupiter_capture.yaml) gives Isp 3100.27 s, T/W 3.80475e-5, v_l 11443.1 m/s,
  v_r 43229.5 m/s, payload ratio 0.049760; the manual prints 3100.2576 s,
  3.8048110e-5, 11443.124 m/s, 43229.507 m/s and 0.04976.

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
    solar: true              # SOLAR, eq. (8)
    tankage: 0.1             # KE
    structure: 0.1           # STRUCT
    alpha_ps: 34 kg/kW       # ALFPOW; efficiency: the defaults b = 0.75, d = 14350 m/s
  launch:
    speed: 11540 m/s         # VB1 (first guess)
    soi_ratio: 150           # RRAT1 = r_s,d / r_l
    circular_speed: 7795 m/s # VC1, 185-km parking orbit
    exhaust_speed: 4001 m/s  # VJET1 (c_l)
    k: 0.369                 # K1 (k_l)
  capture:
    speed: 43200 m/s         # VB2 (first guess)
    soi_ratio: 345           # RRAT2 = r_s,a / r_r
    circular_speed: 30500 m/s   # VC2 at 2 Jupiter radii
    exhaust_speed: 2940 m/s  # VJET2 (c_r)
    tankage_factor: 0.2      # K2 (k_rt)
    eccentricity: 1          # ECC2: a parabolic capture orbit
  stages:
    - duration: 1.0368e8 s   # TB = 1200 days
      mass: 1000 kg          # VMASS: results read as mass ratios
      isp: 3650 s            # ISP (first guess)
      thrust_to_weight: 3.73e-5   # TW (first guess)
      steering: optimal      # COAST = T (the default)

initial_state:
  position: [1.49597893e11 m, 0 m, 0 m]
  velocity: [0 m/s, 29765.2 m/s, 0 m/s]

costates:                    # the alternative set, eqs. (74)-(79); kappa_dot0 from eq. (79)
  psi0: 103 deg              # PS
  psi_dot0: 8.97e-6 deg/s    # DPS
  kappa0: 29                 # KAPPA

level1:
  nopt: 3                    # optimum-angle rendezvous: vary lambda_1, lambda_2, lambda_4
  match:                     # the modified arrival conditions of eq. (62)
    r: 7.778e11 m
    v: 13050 m/s
    gamma: 0 deg
  tolerance: 1.0e-6          # level 1 solved tightly, so that Gamma(Z) is smooth for level 2
  maxnum: 6000               # MAXNUM: all trajectories of both levels
  solver:
    use: nbody-hybrid        # NBODY's iterator (the manual's run counts; the default is trust-region)

level2:
  vary:                      # IAA = 408, 418, 429, 430, from the first guesses of the input
    - {quantity: "stage[1].thrust_to_weight", perturbation: 1.0e-3}
    - {quantity: "stage[1].isp", perturbation: 1.0e-3}
    - {quantity: launch.speed, perturbation: 1.0e-4}
    - {quantity: capture.speed, perturbation: 1.0e-5}
  objective: payload_ratio   # IBB = 437
  tolerance: 1.0e-6          # TOL2 > 0: maximize (eq. (134)); tighter than NBODY's 1e-3: the optimum is flat
  optimizer:
    use: nbody-univariate

output:
  interval: 400 d            # DELMAX = 3.456e7 s
