"""Helpers: a stage's compiled dynamics from case text, and test states."""

import numpy as np

from workbench.case import loads_case
from workbench.dynamics.compose import Composer
from workbench.kernels.layout import IC, ILC, ILM, ILR, ILV, IM, IMD, IR, IV, NY
from workbench.registry import default_registry

HELIO = """
name: helio
model:
  dimensions: 3
  adjoints: ADJ
  forces:
    - use: point-mass
      body: sun
FORCES
vehicle:
  ELECTRIC
  stages:
    - duration: 300 d
      mass: 1000 kg
      isp: 5000 s
      thrust_to_weight: 2.0e-4
      steering: STEER
FIXED
initial_state:
  position: [1.1e11 m, 4.0e10 m, 5.0e9 m]
  velocity: [-9000 m/s, 31000 m/s, 700 m/s]
costates:
  lambda_v: [3.3, 4.4, 0.3]
  lambda_r: [1.07e-6, 3.7e-7, 2e-8]
  lambda_m: 63.3
"""

# the same with the departure epoch the n-body force needs (the planets from DE421)
HELIO_NBODY = "epoch: 2030-07-01T00:00:00 TDB\n" + HELIO

GEO = """
name: geo
model:
  dimensions: 3
  adjoints: ADJ
  forces:
    - use: point-mass
      body: earth
FORCES
vehicle:
  aerodynamics:
    drag0: [[0, 0.4, 0.01, 0.6], [1, 1.15306, -0.16326, 0.010204], [8, 0.5, 0, 0], [100]]
    drag_induced: [[0, 0.2, 0.01, 0.003], [100]]
    lift: [[0, 1.2, 0.05, -0.01], [100]]
  stages:
    - duration: 300 s
      mass: 5.0e5 kg
      isp: 425 s
      thrust_to_weight: 1.5
      steering: STEER
      reference_area: 100 m^2
      exit_area: 40 m^2
FIXED
initial_state:
  position: [6.40e6 m, 2.0e5 m, 3.0e5 m]
  velocity: [300 m/s, 900 m/s, 150 m/s]
costates:
  lambda_v: [0.8, 0.5, 0.1]
  lambda_r: [1.0e-3, 2.0e-4, -3.0e-4]
  lambda_m: 0.4
"""

FORCE_TEXT = {
    "oblate-earth": "    - use: oblate-earth\n",
    "earth-rotation": "    - use: earth-rotation\n",
    "aerodynamics": "    - use: aerodynamics\n      atmosphere: us1962\n",
    "third-body": "    - use: third-body\n      body: jupiter\n      distance: 7.8e11 m\n      period: 4332 d\n"
                  "      phase: 40 deg\n      inclination: 1.3 deg\n",
    "n-body": "    - use: n-body\n      bodies: [earth, mars, jupiter]\n      xmass: 1.0\n",
    "third-body-geo": "    - use: third-body\n      body: earth-moon\n      mu: 4.9028e12\n      distance: 3.844e8 m\n"
                      "      period: 27.32 d\n      phase: 30 deg\n      inclination: 5 deg\n",
}


class Stage:
    """Stage 1's compiled dynamics of a case, with p and d at its initial state."""

    def __init__(self, text, state=None):
        self.case = loads_case(text, "test.yaml")
        self.sd = Composer(self.case, default_registry()).stage(self.case.stages[0])
        from workbench.engine.flight import FlightModel

        model = FlightModel(self.case)
        self.y = model.initial_state(dict(self.case.inputs)) if state is None else state
        self.p = self.sd.pack(dict(self.case.inputs), self.y)
        self.d = self.sd.discrete()
        self.m = self.sd.module
        self.m.initialize(0.0, self.y, self.p, self.d)
        self.w = np.zeros(self.m.WORK)

    def rhs(self, y, k=0):
        dy = np.zeros(NY * (1 + k))
        self.m.compiled("rhs_var" if k else "rhs")(0.0, np.ascontiguousarray(y), self.p, self.d, k, dy, self.w)
        return dy

    def jacobian(self, y):
        A = np.zeros((NY, NY))
        self.m.jacobian(0.0, np.ascontiguousarray(y), self.p, self.d, self.w, A)
        return A


def adjoint_step(y, i):
    """A central-difference step for state slot i: 1e-6 of the slot, or of its vector's
    norm for a component near zero."""
    return 1e-6 * max(abs(y[i]), 1e-3 * np.linalg.norm(y[3 * (i // 3):3 * (i // 3) + 3]) if i < 6 else abs(y[i]),
                      1e-12)


def dH(stage, y, i, h):
    """dH/dy_i by central differences, the costates held: the rate differences contracted
    with the costates (no cancellation of H's large terms)."""
    yp, ym = y.copy(), y.copy()
    yp[i] += h
    ym[i] -= h
    df = stage.rhs(yp) - stage.rhs(ym)
    return (y[ILR:ILR + 3] @ df[IR:IR + 3] + y[ILV:ILV + 3] @ df[IV:IV + 3] + y[ILM] * df[IM]
            + y[ILC] * df[IC]) / (2 * h)


#: (state slot, its adjoint's slot): lambda_r = -dH/dR, lambda_v = -dH/dV, lambda_m = -dH/dm
ADJOINT_PAIRS = [(IR + i, ILR + i) for i in range(3)] + [(IV + i, ILV + i) for i in range(3)] + [(IM, ILM)]


def case_text(base, forces=(), steering="optimal", adjoints="full", electric="", fixed=""):
    text = base.replace("FORCES\n", "".join(FORCE_TEXT[f] for f in forces))
    text = text.replace("ADJ", adjoints).replace("STEER", steering)
    text = text.replace("  ELECTRIC\n", electric).replace("FIXED\n", fixed)
    return text


__all__ = ["Stage", "case_text", "dH", "adjoint_step", "ADJOINT_PAIRS", "HELIO", "HELIO_NBODY", "GEO", "IC", "ILC",
           "ILM", "ILR", "ILV", "IM", "IMD", "IR", "IV", "NY"]
