# The example plugin's case: a circular low Earth orbit, coasting three revolutions with
# cannonball radiation pressure (this package's force term, with its umbra event), analysed
# by this package's eclipses mode (its own case section) and written as a CCSDS OEM file by
# this package's exporter.
#
# With the Sun in the orbit plane (beta = 0) the cylindrical umbra covers the arc where
# |R x s| < R_b on the night side: 2 asin(R_b / r) of the orbit, passed at the orbit's rate
# n less the Sun's apparent rate w (the plugin's Sun circles in 365.25 d), so each passage
# lasts 2 asin(R_b / r) / (n - w) = 2 asin(6378.137 / 6778.137) / (1.1313673e-3 - 1.991e-7) s
# = 2166.85 s (36.11 min).
name: LEO eclipses (example third-party plugin)
description: three revolutions at 400 km altitude; umbra passages against a 40-minute limit
epoch: 2030-03-20T12:00:00 TDB
model:
  dimensions: 2
  integrator: {use: dp87, rtol: 1.0e-12, atol: 1.0e-6}
  forces:
    - {use: point-mass, body: earth}
    - use: cannonball-srp
      area: 1 m^2
      reflectivity: 1.3
      sun_phase: 0 deg              # the Sun along +x: the umbra is behind the Earth, on -x
      shadow_radius: 6378137 m      # the Earth's equatorial radius
vehicle:
  stages:
    - duration: 16700 s            # three revolutions (period 5553.6 s)
      mass: 1000 kg
initial_state:
  position: [6778137 m, 0 m, 0 m]
  velocity: [0 m/s, 7668.5635 m/s, 0 m/s]  # circular: sqrt(mu / r), mu of NBODY's Table I Earth
eclipses:
  limit: 40 min
output:
  export:
    - {use: ccsds-oem, file: leo_eclipses.oem, object_name: EXAMPLE-LEO}
