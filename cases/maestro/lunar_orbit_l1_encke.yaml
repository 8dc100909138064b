schema: 1
name: Lunar orbit with the L1 field, the Earth and the Sun, by Encke's method
reference: NASA CR-132910 (MAESTRO), Encke with rectification, METH 2 (l. 3309-3335); the force model of lunar_orbit_l1.yaml (FIELD2's Houston L1 field, GRAV's third bodies)
description: >
  lunar_orbit_l1.yaml's year (the Moon's point mass and L1 field, the Earth and the Sun
  from DE421) flown by Encke's method: the deviation from a two-body conic is integrated
  (DOP853; atol in metres of the deviation) and the conic is rectified where
  |xi|^2/|R_ref|^2 passes 0.001, MAESTRO's threshold. tests/engine/test_maestro_formulations.py
  flies the first 30 days against Cowell; benchmarks/bench_maestro.py times the year.

epoch: 1973-06-15T00:00:00 TDB

model:
  dimensions: 3
  ephemeris: {use: jpl-de, frame: icrf}
  forces:
    - use: point-mass
      body: moon
    - use: spherical-harmonics
      field: lunar-l1
    - use: n-body
      bodies: [earth, sun]
  formulation:
    use: encke
    rect: 1.0e-3
  integrator:
    use: dop853
    rtol: 1.0e-12
    atol: 1.0e-8
    max_steps: 400000    # one year is about 164 000 steps at this tolerance

vehicle:
  stages:
    - duration: 365.25 d
      mass: 331.4 kg
      steering: none

initial_state:
  position: [1838000.0 m, 0 m, 0 m]
  velocity: [0 m/s, 862.6 m/s, 1494.1 m/s]

output:
  interval: 1 d
