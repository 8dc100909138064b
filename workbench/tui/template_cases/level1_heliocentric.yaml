schema: 1
name: NBODY Example 1, start problem (Jupiter-distance rendezvous, 500 days)
reference: NASA TN D-7543, l. 1626-1748 (input l. 1646-1666; converged run 3, l. 1747-1748)
description: >
  A 500-day low-thrust rendezvous from a circular 1-AU orbit: T/W 2e-4, Isp 5000 s,
  coast arcs allowed, polar end conditions (NOPT = 2): r = 7.0528e11 m, v = 16570 m/s,
  path angle 30 deg, travel angle 138 deg. This is the "known solution of a related
  problem" from which the manual's multidimensional sweep starts. The manual converges
  it in 3 runs with integrated partials to payload ratio 0.6285279 and
  DELV = 22769.807 m/s.

model:
  dimensions: 2
  forces:
    - use: point-mass
      body: sun
  integrator:
    use: nbody-rk4
    error_test: all     # NBODY's rule: the partials take part in the step-size test too
    eref: 1.0e-4        # EREF, NBODY default; ERLIMT = 3 EREF = 3e-4, NBODY's default

vehicle:
  stages:
    - duration: 4.32e7 s     # TB = 500 days
      mass: 1000 kg          # VMASS
      isp: 5000 s            # ISP
      thrust_to_weight: 2.0e-4   # TW
      steering: optimal
      coast: true            # COAST = T

initial_state:
  position: [1.49597893e11 m, 0 m, 0 m]
  velocity: [0 m/s, 29784.7 m/s, 0 m/s]

costates:                    # LAMDA as printed, "correct solution values"
  lambda_v: [3.3431, 4.40876, 0]
  lambda_r: [1.072e-6, 3.70e-7, 0]
  lambda_m: 63.3065

level1:
  preset: polar-rendezvous   # NOPT = 2: vary lambda_1, lambda_2, lambda_4, lambda_5
  match:
    r: 7.0528e11 m
    v: 16570 m/s
    gamma: {target: 30 deg, weight: 365 deg}   # WEIGHT(3) = 365
    theta: 138 deg
  tolerance: 1.0e-4          # TOLER
  solver:
    use: nbody-hybrid

output:
  steps: 100                 # STEPS: a full-output block every 100 steps
