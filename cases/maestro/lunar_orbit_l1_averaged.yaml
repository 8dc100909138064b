schema: 1
name: Lunar orbit with the L1 field, the Earth and the Sun, by averaged mean elements
reference: NASA CR-132910 (MAESTRO), averaged mean elements, METH 5 with AVSTRT (l. 1802-1995); the force model of lunar_orbit_l1.yaml (FIELD2's Houston L1 field, GRAV's third bodies)
description: >
  lunar_orbit_l1.yaml's year flown by MAESTRO's averaged equations: the osculating start
  is averaged over its first revolution (AVSTRT), then the mean elements move by
  Gauss-Legendre quadratures (6 nodes on 3 sub-intervals of each revolution) of Gauss's
  equations with the same force terms, in steps of about a day. The records after the
  first half revolution are the mean conic's states (short-period terms averaged out).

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
    use: averaged
    nord: 6
    intervals: 3
  integrator:
    use: dop853
    rtol: 1.0e-12
    atol: 1.0e-6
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
