schema: 1
name: Earth to Mars, 3-D low-thrust rendezvous with n-body perturbations (EPHEM, jpl-de, XMASS homotopy)
reference: NASA TN D-7543, l. 1402-1408 and 1503 (EPHEM), eq. (27) (n-body terms), Table III XMASS (COMMON 1063)
description: >
  A 200-day optimal low-thrust rendezvous (T/W 5e-5, Isp 3000 s, coast arcs) in three
  dimensions, departing 2033-04-01 (TDB). Departure and arrival come from the ephemeris
  (DE421, ecliptic of J2000): the start is the Earth's state moved 9.25e8 m (its
  sphere-of-influence radius, Table I) ahead along its heliocentric velocity with a
  2 km/s excess speed, the target the state of a point 5.78e8 m (Mars's sphere of
  influence) behind Mars, comoving with it, after 200 days: the two planets' own
  attraction stays finite there. The costates below are the two-body solution (XMASS = 0);
  the automatic sweep brings the Jupiter, Earth and Mars perturbations in (XMASS 0 -> 1,
  the manual's homotopy) and re-solves level 1 at every step with integrated partials
  (the perturbations' Jacobians in the variational equations). The two-body solution itself
  was reached by a multidimensional sweep of the targets from a primer-vector guess
  (benchmarks/bench_nbody.py repeats it). The closing note of the run gives the
  perturbations' effect on the final mass: 745.686 kg two-body, 743.699 kg with the three
  planets (-1.987 kg, -0.27 %), in 6 sweep points and 19 runs.

epoch: 2033-04-01T00:00:00 TDB

model:
  dimensions: 3
  ephemeris: {use: jpl-de, frame: ecliptic}
  forces:
    - use: point-mass
      body: sun
    - use: n-body
      bodies: [earth, mars, jupiter]
      xmass: 0.0              # XMASS: the two-body problem; the sweep below takes it to 1

vehicle:
  stages:
    - duration: 200 d
      mass: 1000 kg
      isp: 3000 s
      thrust_to_weight: 5.0e-5
      steering: optimal
      coast: true

initial_state:
  ephemeris: {body: earth, distance: 9.25e8 m, speed: 2000 m/s}   # EPHEM = T, departure planet

costates:                     # the two-body solution (XMASS = 0)
  lambda_v: [0.34641389694673774, -8.413482815499384, -1.9448837761863165]
  lambda_r: [-3.7483791826890597e-07, -1.6491247975782798e-06, 9.319281959673488e-08]
  lambda_m: 70

level1:
  preset: cartesian-rendezvous                    # NOPT = 1: lambda_1..6 -> V_a, R_a
  arrival: {body: mars, targets: both, distance: -5.78e8 m}   # EPHEM = T: DESIRE from the ephemeris
  tolerance: 1.0e-6
  maxnum: 300

sweep:
  scheme: automatic
  quantity: forces.n-body.xmass
  values: [1.0]

output:
  interval: 20 d
