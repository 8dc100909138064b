schema: 1
name: RAE-B in lunar orbit seen from the tracking network (MAESTRO VISIB's lunar occultation)
reference: NASA CR-132910 (MAESTRO), VISIB (l. 9201-9242) with the Moon as central body (its occultation test), DOPLER (l. 3067-3142), VIEW (l. 9080-9199); Table I stations (l. 2432-2434, 2444-2446), Moon radius 1738.09 km (l. 2422)
description: >
  The RAE-B-like lunar orbit of lunar_orbit_l1.yaml (1838 x 2638 km from the Moon's
  centre, 60 degrees to the ICRF equator, from 1973-06-15 TDB) for one day, the Moon's
  point mass with the Earth's and the Sun's attractions from DE421: each revolution the
  spacecraft passes behind the Moon as seen from the sites that have the Moon above their
  horizon, and VISIB's bins drop to zero between the occultation's edges.

epoch: 1973-06-15T00:00:00 TDB

model:
  dimensions: 3
  ephemeris: {use: jpl-de, frame: icrf}
  forces:
    - use: point-mass
      body: moon
    - use: n-body
      bodies: [earth, sun]
  integrator:
    use: dop853
    rtol: 1.0e-12
    atol: 1.0e-6

vehicle:
  stages:
    - duration: 1 d
      mass: 331.4 kg
      steering: none

initial_state:
  position: [1838000.0 m, 0 m, 0 m]
  velocity: [0 m/s, 862.6 m/s, 1494.1 m/s]

output:
  interval: 30 s

tracking:
  stations: [manual]
  occulting: [moon]
  step: 30 s
  history_step: 10 min
  lighting: [earth, moon]
