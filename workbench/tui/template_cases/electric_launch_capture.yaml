schema: 1
name: NBODY Example 3, Jupiter capture with optimum vehicle parameters
reference: NASA TN D-7543, l. 2159-2507 (input l. 2235-2244; set-up l. 2308-2317; converged run 68, l. 2449-2501)
description: >
  A 1200-day solar-electric flight from 1 AU to Jupiter's distance with an analytic
  high-thrust launch (Atlas/Centaur/SLV-3C curve: k_l = 0.369, c_l = 4001 m/s) and an
  analytic high-thrust capture into a parabolic orbit of periapsis 2 Jupiter radii
  (v_c,r = 30500 m/s, r_s,a/r_r = 345, c_r = 2940 m/s, k_rt = 0.2). Optimal steering with
  coast arcs, optimum travel angle (NOPT = 7), the alternative costate set. Level 1 has
  seven variables: psi0, psi_dot0, kappa0 for the modified arrival conditions r, v~,
  gamma~ (eq. (62)), and the specific impulse, thrust-to-weight ratio, launch speed and
  retro speed for their transversality conditions T_c, T_mdot0, T_vl, T_vr (eqs. (70a)-
  (70d); OPTC, OPTA, OPTVB1, OPTVB2), with finite-difference partials. The manual converges
  in 68 runs to Isp 3100.2576 s, T/W 3.8048110e-5, v_l 11443.124 m/s, v_r 43229.507 m/s,
  mass ratio 0.74353 and payload ratio m_n/m_ref 0.04976.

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
  nopt: 7
  vary: [psi0, psi_dot0, kappa0]         # IA = 343, 344, 345
  match:                                 # IB = 480, 493, 479 (v and gamma modified, eq. (62))
    r: 7.778e11 m
    v: 13050 m/s
    gamma: 0 deg
  optimize: [flow_rate, isp, launch_speed, retro_speed]   # OPTA, OPTC, OPTVB1, OPTVB2
  partials: finite-difference            # as NBODY, whose transversality conditions needed them (l. 710);
                                         # auto integrates them: 4 runs, 4 trajectories
  solver:
    use: nbody-hybrid        # NBODY's iterator (the manual's run counts; the default is trust-region)

output:
  interval: 400 d            # DELMAX = 3.456e7 s
