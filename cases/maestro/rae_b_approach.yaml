schema: 1
name: RAE-B lunar approach and retro analysis (MAESTRO modes 1 and 2)
reference: NASA CR-132910 (MAESTRO), APROCH (l. 1556-1697), RETDV (l. 7050-7082), TRIM (l. 8437-8573); Table I's retro (WTO 331.4 kg, WRETRO 71.1 kg, ASPR 282.5 s, ASPMC 226 s, WDROP 13.77 kg, RBURN 20 s), PSID (r_p 2838 km, v-infinity 0.62 km/s)
description: >
  The RAE-B-like approach hyperbola of the Moon (v-infinity 620 m/s, periapsis 2838 km from
  the centre, inclined 59 degrees to the frame's equator), started 10 h before closest
  approach and flown to it (the approach force's closest-approach stop); on its conic the
  grid of retro firings (KAPOPT 1: five firing points within 5 degrees of true anomaly of
  closest approach, 5 x 5 attitudes within 4 degrees of the anti-velocity there), each
  trial's post-retro orbit and trim to the 2838 km circle at 59 degrees. The retro's
  Delta-v is RETDV's from 71.1 kg of retro fuel. The Moon alone (a point mass): the Earth's
  pull over the last 10 h moves the periapsis by kilometres, which the grid would absorb but
  which the tests' exact reference would not.

epoch: 1973-06-13T05:00:00 TDB   # 10 h before closest approach (the Sun's place for the Sun angles and shadows)

model:
  dimensions: 3
  ephemeris: {use: jpl-de, frame: icrf}   # the Sun only: the Moon alone pulls
  forces:
    - use: point-mass
      body: moon
    - use: approach
      stop: closest
  integrator:
    use: dop853
    rtol: 1.0e-12
    atol: 1.0e-6

vehicle:
  stages:
    - duration: 20 h
      mass: 331.4 kg       # WTO
      steering: none

# 10 h before the periapsis of the hyperbola (v_inf 620 m/s, r_p 2838 km, i 59 deg), by Kepler's equation
initial_state:
  position: [-23412086.004839875 m, -13350441.400114901 m, -22218865.702534154 m]
  velocity: [654.2784247639291 m/s, 250.7594367707238 m/s, 417.33378562328767 m/s]

approach:
  burn: impulsive          # mode 2; finite: mode 1
  kapopt: 1
  kfire: 4
  spread: 5 deg            # TRUE
  cone: 4 deg
  jra: 4
  jdec: 4
  retro_fuel: 71.1 kg      # WRETRO; DELV from RETDV
  isp_retro: 282.5 s       # ASPR
  isp_trim: 226 s          # ASPMC
  drop: 13.77 kg           # WDROP
  burn_time: 20 s          # RBURN (mode 1)
  radius: 2838 km
  inclination: 59 deg
  equator: frame           # inclinations about z of the ICRF; body: the Moon's true equator of date (M50LEQ)
