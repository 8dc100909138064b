schema: 1
name: Shadow times of a lunar orbiter through the penumbral eclipse of 1973-06-15 (MAESTRO SHADOW, SHORB2, QUIKIE)
reference: NASA CR-132910 (MAESTRO), SHADOW (l. 7560-7691), SADOUT (l. 7389-7413), SHORB2 (l. 7703-7810), QUIKIE (l. 6911-6984)
description: >
  The RAE-B-like lunar orbit of lunar_orbit_l1.yaml (1838 x 2638 km from the centre,
  60 degrees to the ICRF equator) for two days from 1973-06-15 TDB, with the L1 field, the
  Earth and the Sun. The shadow-events term locates the entries and exits of the Moon's
  umbra and penumbra, of the Earth's (the Moon passes through the Earth's penumbra on the
  evening of June 15) and the Moon's occultations of the vehicle as seen from the Earth.
  The shadow mode lists those passages, the per-orbit arcs by SHORB2's quartic on the
  osculating conic, the days with shadows and QUIKIE's circular-orbit estimate.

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
    - use: shadow-events
      bodies: [earth]         # the Earth's umbra and penumbra too (KJ 1, 2)
      occultation: earth      # the Moon hiding the vehicle from the Earth (KJ 5)
  integrator:
    use: dop853
    rtol: 1.0e-12
    atol: 1.0e-6

vehicle:
  stages:
    - duration: 2 d
      mass: 331.4 kg
      steering: none

initial_state:
  position: [1838000.0 m, 0 m, 0 m]
  velocity: [0 m/s, 862.6 m/s, 1494.1 m/s]

output:
  interval: 10 min

shadow:
  orbits: true
  quikie: true
