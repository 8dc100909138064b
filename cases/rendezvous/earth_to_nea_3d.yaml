schema: 1
name: Earth to a near-Earth asteroid, 3-D fuel-optimal rendezvous in 400 days, no costates given
reference: beyond NBODY (a 3-D heliocentric fixed-time rendezvous, the problem class of issue 12)
description: >
  A 1000-kg solar-electric-class spacecraft (0.25 N, Isp 3000 s, constant power) leaves
  the Earth's orbit, taken circular at 1 AU in the ecliptic, and rendezvous in 400 days
  with an asteroid on a 2008 EV5-like orbit (a = 0.958 AU, e = 0.083, i = 7.44 deg,
  Omega = 93.4 deg, omega = 234.8 deg, mean anomaly 70 deg at arrival; the arrival state
  below is that orbit's two-body state). Fuel-optimal: primer steering with coast arcs.
  No costates are given: level 1 finds them from normalized random starts and the
  smoothing homotopy.

model:
  dimensions: 3
  forces:
    - use: point-mass
      body: sun
  integrator:
    use: dp87
    rtol: 1.0e-11
    atol: 1.0e-11

vehicle:
  stages:
    - duration: 400 d
      mass: 1000 kg
      isp: 3000 s
      thrust_to_weight: 2.5493e-5   # 0.25 N / (1000 kg * 9.80665 m/s^2)
      steering: optimal
      coast: true

initial_state:
  position: [1.49597873e11 m, 0 m, 0 m]
  velocity: [0 m/s, 29784.69 m/s, 0 m/s]   # circular: sqrt(mu / 1 AU)

costates: auto

level1:
  preset: cartesian-rendezvous   # NOPT 1: vary the six costates lambda_v, lambda_r
  match:
    x: {target: 9.39730183e10 m, weight: 1.49597873e11 m}
    y: {target: 1.03158183e11 m, weight: 1.49597873e11 m}
    z: {target: -1.30490070e10 m, weight: 1.49597873e11 m}
    vx: {target: -20985.0304 m/s, weight: 29784.69 m/s}
    vy: {target: 22822.9056 m/s, weight: 29784.69 m/s}
    vz: {target: 2558.7992 m/s, weight: 29784.69 m/s}
  tolerance: 1.0e-9
