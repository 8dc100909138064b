schema: 1
name: RAE-B translunar coast seen from the tracking network (MAESTRO VISIB, DOPLER, VIEW, SUNMIN)
reference: NASA CR-132910 (MAESTRO), VISIB (l. 9201-9242), DOPLER (l. 3067-3142), VIEW (l. 9080-9199), SUNMIN (l. 8006-8045); Table I stations OBSLON/OBSLAT (l. 2432-2434, 2444-2446), carriers CAR1/CAR2 (l. 2431-2432), RE 6378.14 km (l. 2418), Moon radius 1738.09 km (l. 2422)
description: >
  The translunar coast of rae_b_midcourse.yaml (launched 1973-06-10; the Earth's point
  mass and the DE421 Moon) from its midcourse correction at 12 h to closest approach of
  the Moon at 2838 km, seen from Table I's eight tracking sites: the visibility windows above the
  horizon with VISIB's 10-degree elevation bins and the Moon's occultation test,
  range rate and the one-way Doppler shift of both carriers, the lit percent of the
  Earth's and the Moon's disks seen from the spacecraft, and the least angle between the
  spin axis and the Sun while the axis turns for the midcourse burn at the start.

epoch: 1973-06-11T02:13:00 TDB   # 12 h after the injection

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
  # rae_b_midcourse.yaml's state at its 12 h execution time with its minimum-fuel correction
  # (32.144 m/s) added: the coast reaches the Moon at 2838 km
  position: [-91116286.45286748 m, -94982412.59097506 m, -29222915.692065082 m]
  velocity: [-1076.0913459408464 m/s, -1650.2099214449725 m/s, -819.6360782206971 m/s]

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
  reorientation_time: 0 s
  spin_axis_from: [0.6, -0.2, 0.77]    # the cruise attitude (an example)
  spin_axis_to: [-7.507294, -23.823678, 20.231436]   # along the midcourse correction
