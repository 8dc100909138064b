schema: 1
name: NBODY Example 2, 0.1-AU solar probe, without costates (costates auto)
reference: NASA TN D-7543, l. 1824-1938 (input l. 1828-1862; run 1 converged, l. 1937-1938)
description: >
  Example 2's solar-electric 0.1-AU flyby (Titan IID/Centaur launch, 10 kW, Isp 2600 s, 500
  days, no coast arcs, optimum travel angle NOPT 7) with no PS, DPS, KAPPA, LAM: psi0 and
  psi_dot0 come from normalized random starts (the launch speed from the case's guess),
  each solved as the case's own problem; without coast arcs there is nothing to smooth, so
  the starts are solved directly (multistart): the steering for the flyby conditions
  first (the launch speed held), then the radius moved from where that trajectory ends
  to 0.1 AU. The manual, given the alternative set,
  prints payload ratio 5.6443601e-2 (accurate 0.05638 at this EREF).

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

costates: auto               # no PS, DPS, KAPPA, LAM: level1.start finds them

level1:
  nopt: 7                    # optimum travel angle, eq. (68a)/(79)
  vary: [psi0, psi_dot0, launch.speed]    # IA = 343, 344, 429
  match:                     # IB = 480, 363, 364
    r: {target: 1.49597893e10 m, weight: 1.496e11 m}
    primer_over_lambda_m.x: 0
    primer_over_lambda_m.y: 0
  tolerance: 1.0e-6          # the manual's TOLER 1e-3 leaves 1 % in the payload ratio: the optimum to 1e-6
  solver:
    use: nbody-hybrid        # the case's own problem, from the best start: NBODY's iterator
  start:
    method: multistart       # no coast arcs: each start's psi0, psi_dot0 solved for the flyby conditions
    samples: 8               # first, then the radius moved to 0.1 AU with the launch speed free (and from
    seed: 11                 # the primer's sign reflections, then at the orbit's rate): 99 in 100 converge
                             # (benchmarks/bench_starts.py, seed 12), 2 to the manual's optimum, whose primer
                             # turns at half the orbit's rate; the others reach the families of payload ratio
                             # 0.0355, 0.0294, 0.0249 and 0.0125. With this seed the 1st and the 8th reach it

output:
  interval: 100 d            # DELMAX = 8 640 000 s
