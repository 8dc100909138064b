schema: 1
name: RAE-B translunar coast seen from the tracking network (MAESTRO VISIB, DOPLER, VIEW, SUNMIN)
reference: NASA CR-132910 (MAESTRO), VISIB (l. 9201-9242), DOPLER (l. 3067-3142), VIEW (l. 9080-9199), SUNMIN (l. 8006-8045); Table I stations OBSLON/OBSLAT (l. 2432-2434, 2444-2446), carriers CAR1/CAR2 (l. 2431-2432), RE 6378.14 km (l. 2418), Moon radius 1738.09 km (l. 2422)
description: >
  The translunar coast of rae_b_midcourse.yaml (launched 1973-06-10, the injection near
  perigee, the Earth's point mass and the DE421 Moon) flown to closest approach of the
  Moon, seen from Table I's eight tracking sites: the visibility windows above the
  horizon with VISIB's 10-degree elevation bins and the Moon's occultation near arrival,
  range rate and the one-way Doppler shift of both carriers, the lit percent of the
  Earth's and the Moon's disks seen from the spacecraft, and the least angle between the
  spin axis and the Sun while the axis turns at the 12-hour midcourse time.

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

output:
  interval: 60 s           # records every minute: exact states for the history, Hermite between

tracking:
  stations: [manual]       # OBSLON/OBSLAT, Table I loc. 410-417, 480-487
  min_elevation: 0 deg
  occulting: [moon]
  step: 60 s
  history_step: 30 min
  carriers: [1.36e8, 4.0e8]   # Hz, CAR1 and CAR2
  lighting: [earth, moon]
  reorientation_time: 12 h
  spin_axis_from: [0.6, -0.2, 0.77]    # the cruise attitude (an example)
  spin_axis_to: [-0.5, 0.4, -0.3]      # the midcourse thrust attitude (an example)
