schema: 1
name: NBODY Example 3, Jupiter capture with optimum vehicle parameters, without costates (costates auto)
reference: NASA TN D-7543, l. 2159-2507 (input l. 2235-2244; set-up l. 2308-2317; converged run 68, l. 2449-2501)
description: >
  Example 3's 1200-day solar-electric flight to a parabolic capture at Jupiter (analytic
  launch and capture, optimum travel angle NOPT 7, coast arcs) with its seven-variable
  level 1 (psi0, psi_dot0, kappa0 and the optimum Isp, thrust-to-weight ratio, launch and
  retro speeds by their transversality conditions), with no PS, DPS, KAPPA: the costates
  come from normalized random starts through the smoothing homotopy, the vehicle
  parameters from the case's first guesses. The manual, given the alternative set,
  converges in 68 runs to payload ratio 0.04976 (Isp 3100.2576 s, l. 2449-2501).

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

costates: auto               # no PS, DPS, KAPPA: level1.start finds them

level1:
  nopt: 7
  vary: [psi0, psi_dot0, kappa0]         # IA = 343, 344, 345
  match:                                 # IB = 480, 493, 479 (v and gamma modified, eq. (62))
    r: 7.778e11 m
    v: 13050 m/s
    gamma: 0 deg
  optimize: [flow_rate, isp, launch_speed, retro_speed]   # OPTA, OPTC, OPTVB1, OPTVB2
  partials: finite-difference            # required by the transversality conditions (l. 710)
  solver:
    use: nbody-hybrid                    # the case's own problem, from the best start: NBODY's iterator
  start:
    method: homotopy                     # starts through the homotopy in turn until one converges:
    samples: 30                          # 99 in 100 do here (benchmarks/bench_starts.py; uniform on the
    seed: 12                             # sphere 75, 39 without the primer's reflections, 3 without the
                                         # thrust continuation); with this seed the 1st,
    thrust_start: 2                      # and the case's own problem then finds the vehicle. The last try
                                         # from twice the thrust: a weak engine's smoothed problem at
                                         # epsilon = 1 reaches Jupiter from few directions

output:
  interval: 400 d            # DELMAX = 3.456e7 s
