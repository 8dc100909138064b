schema: 1
name: NBODY Example 1, Jupiter rendezvous by a multidimensional sweep (500 days)
reference: NASA TN D-7543, l. 1626-1822 (input l. 1646-1666; one-line summary l. 1744-1772; converged solution l. 1774-1822)
description: >
  The 500-day low-thrust rendezvous with Jupiter's distance and circular speed from a
  circular 1-AU orbit (T/W 2e-4, Isp 5000 s, coast arcs allowed, travel angle 133 deg),
  found by the multidimensional automatic sweep of eq. (135): the level-1 targets (NBODY's
  DESIRE, IAA = 866-869) move from the known solution of a related problem
  (r = 7.0528e11 m, v = 16570 m/s, gamma = 30 deg, theta = 138 deg; the start case) to the
  sought ones (r = 7.778e11 m, v = 13062.5 m/s, gamma = 0, theta = 133 deg). The weights
  keep their initial values (inventory sec. 4.1), WEIGHT(3) = 365 deg included. The manual
  reaches it in 25 runs: payload ratio 0.5226778, DELV = 31812.287 m/s, final mass
  522.67779 kg, LAMDA = 3.1028686, 4.7114164, 0, 1.0313585e-6, 3.6009298e-7, 0, 63.3065.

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

costates:                    # LAMDA: "correct solution values" for the start targets
  lambda_v: [3.3431, 4.40876, 0]
  lambda_r: [1.072e-6, 3.70e-7, 0]
  lambda_m: 63.3065

level1:
  preset: polar-rendezvous   # NOPT = 2: vary lambda_1, lambda_2, lambda_4, lambda_5
  match:                     # DESIRE: the current values of the final conditions (S1)
    r: 7.0528e11 m
    v: 16570 m/s
    gamma: {target: 30 deg, weight: 365 deg}   # WEIGHT(3) = 365
    theta: 138 deg
  tolerance: 1.0e-4          # TOLER
  solver:
    use: nbody-hybrid

sweep:
  scheme: multidimensional   # IAA = 866, 867, 868, 869 (the DESIRE array)
  to:                        # SVALUE: the sought final conditions (S2)
    target.r: 7.778e11 m
    target.v: 13062.5 m/s
    target.gamma: 0 deg
    target.theta: 133 deg
  fit_points: 2              # MAXPTS = 2: linear extrapolation of X
  criterion: payload_ratio   # IBB = 437

output:
  steps: 100                 # STEPS: a full-output block every 100 steps
