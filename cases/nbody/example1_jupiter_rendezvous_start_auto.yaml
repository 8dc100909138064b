schema: 1
name: NBODY Example 1, start problem, without costates (costates auto)
reference: NASA TN D-7543, l. 1626-1748 (input l. 1646-1666; converged run 3, l. 1747-1748)
description: >
  Example 1's start problem (500-day rendezvous with r = 7.0528e11 m, v = 16570 m/s,
  path angle 30 deg, travel angle 138 deg; T/W 2e-4, Isp 5000 s, coast arcs) with no
  LAMDA: the costates are found from normalized random starts through the smoothing
  homotopy (epsilon from 1 to 1e-6, then the exact switches), and the best solution is
  solved as the case's own NOPT 2 problem. The manual, given LAMDA, converges to payload
  ratio 0.6285279 and DELV = 22769.807 m/s (l. 1748).

model:
  dimensions: 2
  forces:
    - use: point-mass
      body: sun
  integrator:
    use: nbody-rk4      # NBODY's RK4; the partials ride on the state's steps (error_test: state)
    eref: 1.0e-6        # EREF: the homotopy's steep throttle needs a tighter test than the manual's 1e-4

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

costates: auto               # no LAMDA: level1.start finds it

level1:
  preset: polar-rendezvous   # NOPT = 2: vary lambda_1, lambda_2, lambda_4, lambda_5
  match:
    r: 7.0528e11 m
    v: 16570 m/s
    gamma: {target: 30 deg, weight: 365 deg}   # WEIGHT(3) = 365
    theta: 138 deg
  tolerance: 1.0e-4          # TOLER
  solver:
    use: nbody-hybrid        # the case's own problem, from the best start: NBODY's iterator
  start:
    method: both             # every start through the homotopy, ranked by the payload ratio
    samples: 4
    seed: 1

output:
  steps: 100                 # STEPS: a full-output block every 100 steps
