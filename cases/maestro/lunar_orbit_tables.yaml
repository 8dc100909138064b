schema: 1
name: Lunar orbit on MAESTRO's analytic Sun and Moon, printed in the lunar true equator
reference: NASA CR-132910 (MAESTRO), SOL and LUNA (l. 7816-7869, 4188-4318, JMN = 2), OUT1/OUTPUT print tables (l. 6490-6524) and output frames KOUTPT (l. 1011, 6468-6474)
description: >
  The RAE-B-like lunar orbit of lunar_orbit_l1.yaml for two days, the Earth's and the Sun's
  attractions from MAESTRO's analytic ephemeris (the mean-element Sun and the Moon with its
  solar perturbations) instead of DE421, and two printed tables: every hour for the first
  day then every three hours (OUT1's TOUT/DTOUT table) in the Moon's true equator, and
  every 6 hours in EME1950. The tables are written to results/ beside this file.

epoch: 1973-06-15T00:00:00 TDB

model:
  dimensions: 3
  ephemeris: {use: maestro-sun-moon, moon: perturbed, frame: icrf}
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

vehicle:
  stages:
    - duration: 2 d
      mass: 331.4 kg
      steering: none

initial_state:
  position: [1838000.0 m, 0 m, 0 m]
  velocity: [0 m/s, 862.6 m/s, 1494.1 m/s]

output:
  export:
    - use: print-table
      file: results/lunar_orbit_tables_moon.txt
      frame: moon-true-equator
      intervals: ["1 h until 1 d", "3 h"]
    - use: print-table
      file: results/lunar_orbit_tables_eme1950.txt
      frame: eme1950
      interval: 6 h
