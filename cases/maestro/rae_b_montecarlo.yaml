schema: 1
name: RAE-B translunar coast with sampled injection and execution errors (MAESTRO mode 4)
reference: NASA CR-132910 (MAESTRO), mode 4 MONTE (l. 4987-5120), BELL (l. 2193-2325); KMAX 50, KSTART 17, SIGATM/SIGDVM/SIGATR/SIGDVR (inputs 435-438), ATFULA 6 kg, AFUEL 0.1678 kg/rad, FTOT 20.4 kg (inputs 470-472), WDROP 13.77 kg
description: >
  The translunar coast of cases/maestro/rae_b_midcourse.yaml (RAE-B-like, launched
  1973-06-10; the Earth's point mass and the DE421 Moon) with injection errors sampled from
  a covariance given in the local tangent plane (COVERT) and execution errors of every burn
  (MONTE). Each sample is re-targeted at 12 h to the 2838 km, 116.5 degree lunar periapsis
  by the minimum-fuel law, corrected again at 36 h, then fires the retro at closest approach
  and trims to the circle (KMONTE 3). The statistics of the Delta-v and fuel items, the
  probability of staying within the available fuel and BELL's expected second midcourse.

mode: montecarlo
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

initial_state:             # the anchor vector
  position: [3282066.4497479647 m, 5175701.75065066 m, 2752514.8836058355 m]
  velocity: [-8421.160338567468 m/s, 960.1019788340975 m/s, 6737.909211863851 m/s]

midcourse:
  execution_time: 12 h     # TMC1
  law: minimum-fuel        # KGLAW 1
  constraints: periapsis   # IBTR 2: r_p and inclination
  target: moon
  radius: 2838 km          # PSID(1), RO
  inclination: 116.5 deg   # PSID(2)
  tol_b_t: 1 km            # TOL(1)
  tol_b_r: 1 km            # TOL(2)
  dink: 0.3 m/s            # DINK
  retro_fuel: 71.1 kg      # WRETRO
  isp_retro: 282.5 s       # ASPR
  isp: 226 s               # ASPMC
  drop: 13.77 kg           # WDROP

montecarlo:
  kmonte: 3                # two midcourses, re-targeted per sample
  samples: 50              # KMAX
  seed: 17                 # KSTART
  frame: local-tangent-plane   # KCOV 1: R, (R x V) x R, R x V
  sigma_position: [1 km, 3 km, 3 km]
  sigma_velocity: [1 m/s, 0.5 m/s, 0.5 m/s]
  second_time: 36 h        # TMC2
  sigma_magnitude: 0.01    # SIGDVM
  sigma_pointing: 1 deg    # SIGATM
  sigma_magnitude_retro: 0.005   # SIGDVR
  sigma_pointing_retro: 1 deg    # SIGATR
  fuel_available: 23 kg    # FTOT: Table I has 20.4 kg, but this anchor already needs 21.85 kg (its
                           # approach at 1094 m/s leaves e = 0.26 after the retro, and a large trim)
  attitude_fuel: 6 kg      # ATFULA
  attitude_rate: 0.1678 kg # AFUEL, kg per radian turned
  level: 95                # PRX(95 %)
