schema: 1
name: Earth to Jupiter through Earth's sphere of influence (n-body, origin shift)
reference: NASA TN D-7543, l. 981 and fig. 1(b) (origin shifts), eq. (27) (n-body terms), l. 1402-1408 (EPHEM)
description: >
  A ballistic 800-day flight from 5e8 m outside the Earth toward Jupiter, departing
  2032-04-15 (TDB). The equations of motion carry the Sun's and Jupiter's perturbations
  (direct and indirect terms) from DE421 about the Earth; at 9.25e8 m, the Earth's
  sphere-of-influence radius of Table I, the origin shifts to the Sun (the Earth becomes a
  perturbing body), which the full output and the one-line summary print. Level 1 finds
  the geocentric departure velocity that puts the probe 5e10 m behind Jupiter after 800
  days, with integrated partials carried through the shifts: on the way the probe passes
  through Jupiter's 4.81e10 m sphere (two more shifts, Sun -> Jupiter -> Sun). The first
  guess is the two-body Lambert arc of the same transfer (V-infinity 9.70 km/s) started on
  its asymptote; level 1 converges in 6 runs.

epoch: 2032-04-15T00:00:00 TDB

model:
  dimensions: 3
  ephemeris: {use: jpl-de, frame: ecliptic}   # DE421 (skyfield-data), ecliptic of J2000
  forces:
    - use: point-mass
      body: earth
    - use: n-body
      bodies: [sun, jupiter]
      origin_shifts: true
  integrator:
    use: dp87
    rtol: 1.0e-10

vehicle:
  stages:
    - duration: 800 d
      mass: 1000 kg
      steering: none

initial_state:
  position: [-3.26101797e7 m, -4.88758989e8 m, -1.00255808e8 m]
  velocity: [-637.681 m/s, -9557.518 m/s, -1960.469 m/s]

level1:
  vary: [initial.vx, initial.vy, initial.vz]
  arrival: {body: jupiter, targets: position, distance: -5.0e10 m}
  tolerance: 1.0e-6
  maxnum: 40

output:
  interval: 100 d
