schema: 1
name: NBODY Example 4, single-stage shuttle with chemical and nuclear propulsion (level 1)
reference: NASA TN D-7543, l. 2509-2889 (input l. 2568-2580; final trajectory l. 2732-2889)
description: >
  A hypothetical single-stage Earth shuttle: chemical propulsion (Isp 425 s, lift-off
  thrust-to-weight 1.25, exit area 40 m^2) for lift-off and the atmospheric ascent at
  zero angle of attack, nuclear propulsion (Isp 1200 s, 140 kg/s) with optimal steering
  to a 444 165 m (240 n mi) circular orbit. Rotating spherical Earth, 1962 U.S. Standard
  Atmosphere, due-east equatorial launch from 10 m at Greenwich, 20 s vertical rise.
  Level 1 (phase 2, NOPT(2) = 7, optimum travel angle): psi0, psi_dot0 and the nuclear
  firing time to burnout altitude, speed and path angle. The elevation and the chemical
  firing time are the manual's level-2 optimum (89.3642712 deg, 222.64879 s, l. 2734-2738);
  its final trajectory has psi0 = 61.72 deg, (t_f)2 = 964.14 s and payload ratio 0.03334.
model:
  dimensions: 2
  adjoints: nbody            # NBODY's costate equations: no Earth and air terms (l. 462)
  forces:                    # NUMBOD = 11 (Earth), ROTATE = T, spherical (OBLATE = F)
    - use: point-mass
      body: earth
    - use: earth-rotation    # 7.29211515e-5 rad/s (Table I)
    - use: aerodynamics
      atmosphere: us1962
  integrator:
    use: nbody-rk4
    error_test: all     # NBODY's rule: the partials take part in the step-size test too
    # EREF 1e-6, not NBODY's 1e-4: the near-vertical zero-lift turn of phase 1 magnifies integration
    # error (at 1e-4 it is lofted by 0.5 deg at 200 s, level 1 ends at psi0 = 63.4 deg); 1e-6: 60.80 deg
    eref: 1.0e-6

vehicle:
  tankage_factor: 0.1        # KE
  # STRUCT = 0.053 in the manual, formed from the engines' specific weights (l. 2531-2535):
  # [0.02 (2e6)(1.25) + (1/3)(140)(1200)] / 2e6 = 0.053
  aerodynamics:
    drag0:                   # CD0C: C_D0 = a1 + a2 M + a3 M^2 on each Mach interval
      - [0, 0.4, 0, 0.6]
      - [1, 1.15306, -0.16326, 0.010204]
      - [8, 0.5, 0, 0]
      - [100]
  stages:
    - duration: 222.64879 s  # TB(1), level-2 optimum (first guess 220 s)
      mass: 2.0e6 kg         # VMASS
      isp: 425 s
      thrust_to_weight: 1.25 # TW(1): PFLOW(1) = 6854.8022 kg/s from eq. (22)
      steering: specified    # NOPT(1) = 0: zero angle of attack
      alpha: 0 deg
      reference_area: 100 m^2    # REFA
      exit_area: 40 m^2          # AEXIT
      engine_specific_weight: 0.02
    - duration: 1100 s       # TB(2), level-1 unknown
      isp: 1200 s
      flow_rate: 140 kg/s    # PFLOW(2)
      steering: optimal      # NOPT(2) = 7
      coast: false           # COAST = F
      engine_specific_weight: 0.3333333333333333

initial_state:
  earth_fixed:               # MODEI = 4
    latitude: 0 deg          # LAT
    longitude: 0 deg         # LONG
    altitude: 10 m           # ALT0
    speed: 0 m/s             # VEL0
    elevation: 89.3642712 deg  # ELEV, level-2 optimum (first guess 89.4 deg)
    azimuth: 90 deg          # AZI
    vertical_rise: 20 s      # TKICK

costates:                    # alternative set at the start of phase 2 (NBVP = 2)
  psi0: 54 deg               # PS
  psi_dot0: 0.053 deg/s      # DPS
  # kappa0 = 0, lambda0 = 1 (defaults); kappa_dot0 from eq. (79) (NOPT = 7)

events:                      # LOOKX = -479: one printout when the path angle reaches zero
  - quantity: gamma
    equals: 0 deg
    action: continue
    once: true

level1:
  nopt: 7                    # free end point, optimum travel angle, finite-difference partials
  vary:                      # IA = 343, 344, 2
    - psi0
    - psi_dot0
    - stage[2].duration
  match:                     # IB = 1263, 493, 479 at burnout
    altitude: 444165 m
    v: 7643.8 m/s
    gamma: 0 deg
  tolerance: 1.0e-4
  solver:
    use: nbody-hybrid        # NBODY's iterator (the manual's run counts; the default is trust-region)

output:
  interval: 100 s            # DELMAX
