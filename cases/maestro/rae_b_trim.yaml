schema: 1
name: RAE-B post-injection trim to the 2838 km lunar orbit (MAESTRO mode 7)
reference: NASA CR-132910 (MAESTRO), mode 7 ARMPIT (l. 1707-1764), TRIM (l. 8437-8573), TRIM2 and TWOPIT (l. 8575-8738, 8980-9038); RO 2838 km (input 444), inclination 59 deg (Table I 421/446)
description: >
  The orbit left by the retro burn of a RAE-B-like lunar mission (periapsis 2700 km from the
  Moon's centre, apoapsis 3300 km, inclined 58 degrees to the frame's equator, the state at
  periapsis) trimmed to the mission's circular orbit of radius 2838 km inclined 59 degrees:
  Sun's optimal two-impulse 180-degree transfer against the Hohmann transfer with a separate
  plane change. Nothing is flown: the mode works on the conic of the initial state. The
  state is meant in the Moon's true equator frame (MAESTRO's inclinations are to it).

model:
  dimensions: 3
  forces:
    - use: point-mass
      body: moon

vehicle:
  stages:
    - duration: 1 d
      mass: 260.3 kg       # WTO 331.4 kg less the retro's 71.1 kg (Table I)
      steering: none

initial_state:
  position: [2700000.0 m, 0 m, 0 m]
  velocity: [0 m/s, 748.9372 m/s, 1198.5501 m/s]   # periapsis speed of the 2700 x 3300 km ellipse, 58 deg

trim:
  radius: 2838 km          # RO
  inclination: 59 deg      # i_d
  dead_band: 0 deg
  isp: 226 s               # ASPMC, the midcourse/trim motor
