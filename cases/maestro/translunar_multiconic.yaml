schema: 1
name: RAE-B-like translunar coast by the multiconic method
reference: NASA CR-132910 (MAESTRO), MULCON (METH 6, l. 5172-5264; Byrnes and Hooper, AIAA 70-1062) with the Earth's J2 (KOBLE); the injection state of rae_b_midcourse.yaml
description: >
  rae_b_midcourse.yaml's injection (6745 km from the Earth's centre at 10.83 km/s) coasted
  3.4 days past the Moon (closest approach about 6900 km from its centre at 3 days) by
  MAESTRO's multiconic method: Earth conics in 10-minute steps, the Moon's pull by the
  straight-line-back, conic-forward device, the Sun's and the Moon's indirect terms as
  step-averaged accelerations, and the Earth's J2 in sub-steps of the Earth conic. The
  force terms name the model the method flies (Cowell flies the same case without the
  formulation block); tests/engine/test_maestro_formulations.py compares the two.

epoch: 1973-06-10T14:13:00 TDB

model:
  dimensions: 3
  ephemeris: {use: jpl-de, frame: icrf}
  forces:
    - use: point-mass
      body: earth
    - use: oblate-earth
      j3: 0
      j4: 0
    - use: n-body
      bodies: [moon, sun]
  formulation:
    use: multiconic
    step: 600 s
    secondary: moon
    oblateness: true
  integrator: {use: dop853, rtol: 1.0e-12, atol: 1.0e-6}

vehicle:
  stages:
    - duration: 3.4 d
      mass: 331.4 kg
      steering: none

initial_state:
  position: [3282066.4497479647 m, 5175701.75065066 m, 2752514.8836058355 m]
  velocity: [-8421.160338567468 m/s, 960.1019788340975 m/s, 6737.909211863851 m/s]
