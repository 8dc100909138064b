schema: 1
name: Earth-Mars cruise and its B-plane targeting correction (MAESTRO mode 3 about the Sun)
reference: NASA CR-132910 (MAESTRO), mode 3 PROTO and MDCORS (l. 416-437, 4682-4862), the B-plane of TARGET/BVE; the laws and the iteration as for the lunar case, with the Sun as the central body and Mars as the target
description: >
  A type-I Earth-Mars transfer of the 2026 window: the state 1.5e9 m out along the departure
  asymptote (v-infinity 3.06 km/s) on 2026-11-06, on a heliocentric Lambert arc to Mars'
  centre on 2027-08-08 (the Sun alone), flown with the Sun's point mass and Mars from DE421
  (n-body) to closest approach of Mars. Aimed at Mars' centre, the cruise passes 343 km from
  it (B.T = -1107 km, B.R = 1477 km), far from the B-plane point wanted (B.T = 8000 km,
  B.R = 4000 km: a periapsis about 2000 km above the surface); the correction ten days into
  the cruise (0.61 m/s by MFG) brings it there.
  The B-plane sensitivity is about 270 days times the impulse, so the secant perturbation
  DINK is 0.03 m/s (MAESTRO's 0.3 m/s is for a 3-day lunar coast) and ALIMIT 3 m/s.

epoch: 2026-11-06T16:20:46.859 TDB

model:
  dimensions: 3
  ephemeris: {use: jpl-de, frame: icrf}
  forces:
    - use: point-mass
      body: sun
    - use: n-body
      bodies: [mars]
    - use: approach
      body: mars
      stop: closest
  integrator:
    use: dop853
    rtol: 1.0e-12
    atol: 1.0e-3

vehicle:
  stages:
    - duration: 300 d
      mass: 1000 kg
      steering: none

initial_state:
  position: [105977435092.66245 m, 95483928367.12822 m, 41279982711.53976 m]
  velocity: [-22916.206448058503 m/s, 21926.21388519709 m/s, 9283.177926963832 m/s]

midcourse:
  execution_time: 10 d
  law: minimum-fuel
  constraints: b-plane
  target: mars
  b_t: 8000 km
  b_r: 4000 km
  tol_b_t: 1 km
  tol_b_r: 1 km
  dink: 0.03 m/s
  mclim: 100
  nt: 20
  soi: 5.77e5 km
  isp: 320 s
  flow_rate: 0.3 kg/s
