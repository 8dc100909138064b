schema: 1
name: Lunar orbit with the L1 field, the Earth and the Sun (MAESTRO's lifetime mode)
reference: NASA CR-132910 (MAESTRO), FIELD2 and OBSET's Houston L1 field (l. 3430-3486, 6197-6205), GRAV's third bodies (l. 3288-3307), MODE 6 lunar lifetime (l. 387)
description: >
  A RAE-B-like lunar orbit (periapsis 1838 km from the centre, apoapsis 2638 km, inclined
  60 degrees to the ICRF equator) for one year from 1973-06-15 TDB: the Moon's point mass
  and Houston L1 field (3 x 3, in MAESTRO's lunar true equator and prime meridian with
  librations), the Earth's and the Sun's attractions from DE421 (direct and indirect
  terms). Cowell with DOP853 here; benchmarks/bench_maestro.py flies it with Encke and
  the averaged mean elements too. The tests fly the first 30 days.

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
