"""Starting points for "new case": small, valid cases an analyst edits into their own.

Kept as text in the package (not as data files) so they travel with any install.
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

# one starting point per kind of case the bundled examples show: copies of NBODY's
# examples (their comments name the manual's variables and lines) and two sweeps of
# Example 1 for the schemes no example uses
_FILES = {
    "level 1, heliocentric rendezvous (NBODY Example 1)": "level1_heliocentric.yaml",
    "electric spacecraft with launch and capture (Example 3)": "electric_launch_capture.yaml",
    "launch vehicle: atmosphere, then optimal stage (Example 4)": "launch_vehicle.yaml",
    "level 2: optimum vehicle parameters (Example 3)": "level2.yaml",
    "sweep, manual: listed values (Example 1)": "sweep_manual.yaml",
    "sweep, automatic: steps to a value (Example 2)": "sweep_automatic.yaml",
    "sweep, multidimensional: eq. (135) (Example 1)": "sweep_multidimensional.yaml",
    "grid of independent points (Example 1)": "grid.yaml",
}


def _read(file: str) -> str:
    from importlib.resources import files

    return files(__package__).joinpath("template_cases", file).read_text()


TEMPLATES = dict(_FILES)
TEMPLATES = {**dict(list(TEMPLATES.items())[:1]),
             "single trajectory (optimal steering)": TRAJECTORY.replace("name: {name}", "name: New case"),
             **dict(list(TEMPLATES.items())[1:])}


def text_of(template: str) -> str:
    """The template's YAML text (a file of template_cases, or the text itself)."""
    body = TEMPLATES[template]
    return _read(body) if body.endswith(".yaml") else body


def render(template: str, name: str) -> str:
    """The template with the case name set (comments and layout kept)."""
    from .yamledit import set_scalar

    return set_scalar(text_of(template), ("name",), name)[0]
