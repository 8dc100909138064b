schema: 1
name: Lunar orbit lifetime, 30 x 8000 km at 80 degrees (MAESTRO mode 6)
reference: NASA CR-132910 (MAESTRO), MODE 6 lunar lifetime (l. 387), the averaged equations and AVSTRT (l. 1802-1995), FIELD2's Houston L1 field (l. 3430-3486, 6197-6205), GRAV's third bodies (l. 3288-3307)
description: >
  A low-periapsis lunar orbit (30 km above the Moon's 1737.4 km reference radius, apoapsis
  8000 km above it, inclined 80 degrees to the ICRF equator) from 1973-06-15 TDB, under the
  Moon's point mass and Houston L1 field and the Earth's and the Sun's attractions (DE421).
  The Earth's pull drives the eccentricity up: the lifetime mode flies it by the averaged
  mean elements and by Cowell until the periapsis reaches the surface (about 9.5 days) or
  60 days pass, and plots the periapsis altitude, eccentricity and inclination.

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
  integrator:
    use: dop853
    rtol: 1.0e-11
    atol: 1.0e-6

vehicle:
  stages:
    - duration: 60 d
      mass: 331.4 kg
      steering: none

initial_state:
  elements:                       # r_p = 1767.4 km, r_a = 9737.4 km
    eccentricity: 0.692754328628051
    semilatus_rectum: 2991.7740004172 km
    inclination: 80 deg
    node: 30 deg
    argument_of_pericenter: 45 deg
    mean_anomaly: 0 deg

output:
  interval: 1 h

lifetime:
  impact_altitude: 0 km
  method: both
