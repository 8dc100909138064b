"""Starting points for "new case": small, valid cases an analyst edits into their own.

Kept as text in the package (not as data files) so they travel with any install.
"""

LEVEL1_RENDEZVOUS = """\
schema: 1
name: {name}
description: >
  A level-1 low-thrust rendezvous (NBODY NOPT 2, polar end conditions), started from
  NBODY Example 1: edit the vehicle, the targets and the costate guesses.

model:
  dimensions: 2
  forces:
    - use: point-mass
      body: sun
  integrator:
    use: nbody-rk4

vehicle:
  stages:
    - duration: 500 d
      mass: 1000 kg
      isp: 5000 s
      thrust_to_weight: 2.0e-4
      steering: optimal
      coast: true

initial_state:
  position: [1.49597893e11 m, 0 m, 0 m]
  velocity: [0 m/s, 29784.7 m/s, 0 m/s]

costates:
  lambda_v: [3.3431, 4.40876, 0]
  lambda_r: [1.072e-6, 3.70e-7, 0]
  lambda_m: 63.3065

level1:
  preset: polar-rendezvous
  match:
    r: 7.0528e11 m
    v: 16570 m/s
    gamma: {{target: 30 deg, weight: 365 deg}}
    theta: 138 deg
  tolerance: 1.0e-4
  solver:
    use: nbody-hybrid

output:
  steps: 100
"""

TRAJECTORY = """\
schema: 1
name: {name}
description: >
  One trajectory with optimal steering from given costates (no boundary-value
  problem): a quick look at what a set of initial multipliers does.

model:
  dimensions: 2
  forces:
    - use: point-mass
      body: sun

vehicle:
  stages:
    - duration: 200 d
      mass: 1000 kg
      isp: 3000 s
      thrust_to_weight: 1.0e-4
      steering: optimal
      coast: true

initial_state:
  position: [1.49597893e11 m, 0 m, 0 m]
  velocity: [0 m/s, 29784.7 m/s, 0 m/s]

costates:
  lambda_v: [0.5, 1.0, 0]
  lambda_r: [0, 0, 0]
  lambda_m: 0

output:
  steps: 50
"""

TEMPLATES = {
    "level-1 rendezvous (from NBODY Example 1)": LEVEL1_RENDEZVOUS,
    "single trajectory (optimal steering)": TRAJECTORY,
}


def render(template: str, name: str) -> str:
    from .yamledit import scalar

    return TEMPLATES[template].format(name=scalar(name))
