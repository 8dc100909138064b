schema: 1
name: RAE-B translunar coast and its midcourse correction (MAESTRO mode 3)
reference: NASA CR-132910 (MAESTRO), mode 3 PROTO and MDCORS (l. 416-437, 4682-4862, 6687-6770), SENSO (l. 7440-7442), TARGET's B-plane (BVE), JET (l. 3962-4182); PSID r_p 2838 km, inclination 116.5 deg, TOL (inputs 490-497), DINK 0.3 m/s, MCLIM 100, TMC 7200 s
description: >
  A translunar coast like RAE-B's (launched 1973-06-10): the injection state near perigee,
  6745 km from the Earth's centre at 10.83 km/s, from a Lambert arc of 3.2 days to a point
  6000 km beside the Moon's position at arrival (the two-body Earth only), flown in the
  Earth's point mass and the Moon's attraction from DE421 (n-body, direct and indirect
  terms) to closest approach of the Moon. The Moon pulls the coast off its conic: the
  midcourse correction at the execution time brings the B-plane to the lunar orbit of
  2838 km periapsis radius and 116.5 degrees inclination (to the ICRF equator here; MAESTRO
  measures it from the Moon's true equator).

epoch: 1973-06-10T14:13:00 TDB

model:
  dimensions: 3
  ephemeris: {use: jpl-de, frame: icrf}
  forces:
    - use: point-mass
      body: earth
    - use: n-body
      bodies: [moon]
    - use: approach
      body: moon
      stop: closest
  integrator:
    use: dop853
    rtol: 1.0e-11
    atol: 1.0e-4

vehicle:
  stages:
    - duration: 6 d
      mass: 331.4 kg       # WTO
      steering: none

initial_state:
  position: [3282066.4497479647 m, 5175701.75065066 m, 2752514.8836058355 m]
  velocity: [-8421.160338567468 m/s, 960.1019788340975 m/s, 6737.909211863851 m/s]

midcourse:
  execution_time: 12 h     # TMC
  law: minimum-fuel        # KGLAW 1; fixed-time-of-arrival, fixed-target-energy, variable-target-energy, minimum-total-fuel
  constraints: periapsis   # IBTR 2: r_p and inclination
  target: moon
  radius: 2838 km          # PSID(1)
  inclination: 116.5 deg   # PSID(2)
  flight_time: 72 h        # PSID(3), for FTA (from the injection)
  v_infinity: 1000 m/s     # PSID(4), for FTE
  excess: 800 m/s          # PSID(5), for VTE: the retro's Delta-v at periapsis
  tol_b_t: 1 km            # TOL(1) (MAESTRO's 10 km; 1 km keeps r_p within 1 km)
  tol_b_r: 1 km            # TOL(2)
  tol_time: 10 s           # TOL(3)
  tol_v_infinity: 0.1 m/s  # TOL(4)
  tol_excess: 0.1 m/s      # TOL(5)
  dink: 0.3 m/s            # DINK
  mclim: 100               # ALIMIT = 30 m/s
  nt: 20                   # NT
  ngropt: 20               # NGROPT
  jet: false               # MCKLUG
  first_method: case       # KMETHP: multiconic targets first on multiconic flights (multiconic_step), then restarts here
  probability: 95          # KPROB: BELL's execution-error statistics at 95 % (PRX 1.96)
  sigma_pointing: 0.7 deg  # SIGATM
  sigma_magnitude: 0.02    # SIGDVM (a fraction)
  equator: frame           # inclinations about z of the ICRF; body: the Moon's true equator of date (M50LEQ)
  # second_time: 36 h       # TMC2: BELL's expected second correction
  # verify: true            # mode 5: the burn of finite length, closed form and on the engine
  scan_count: 4            # JMC: the correction at 12, 24, 36 and 48 h (KTF = 0), as a mission analysis
  scan_step: 12 h          # DELTMC
  # flight_time_count: 5    # KTF > 0: FTA at flight_time + j flight_time_step (1 h) at each execution time
  # fixed_attitude_count: 6 # KTF < 0 (FIXATG): |DV| = 0 .. 6 dv_step along right_ascension, declination (RAI, DECI)
