"""Specified thrust programs: the piecewise-quadratic alpha(t) table (ALFCOE, eq. (41))
with both references (eq. (44)), and optimal choice among fixed angles (ALF, eqs. (50)-(52)).

Truth: the thrust direction recovered from the integrated right-hand side (acceleration
minus gravity) against the programmed angle; eq. (50) (the chosen angle maximises
Lambda . T_i) at every record; eq. (52) for the 2-D direction psi_i.
"""

import math

import numpy as np
import pytest

from workbench.case import loads_case
from workbench.constants import MU_SUN
from workbench.engine.flight import FlightModel
from workbench.errors import CaseError
from workbench.kernels.layout import IR, IV
from wb_builtin.controls.angles import best_fixed, fixed_score

TABLE = """
name: programmed
vehicle:
  stages:
    - duration: 200 d
      mass: 1000 kg
      isp: 3000 s
      thrust_to_weight: 1.0e-4
      steering: specified
      alpha_reference: REFERENCE
      alpha_table: [[0 d, 10, 0, 0], [50 d, 90, 0, 0], [100 d, -30 deg, 2.0e-6, 0], [200 d]]
initial_state:
  position: [1.49597893e11 m, 0, 0]
  velocity: [0, 29784.7 m/s, 0]
"""


def _thrust_angle(flight, i, reference):
    """The programmed angle as the flight flew it: alpha from the velocity, or alpha_c from
    the local horizontal (eq. (44)), in the x-y plane (eq. (52)), from the thrust
    acceleration of the generated right-hand side less gravity."""
    t, y, p, d, view = flight._point(i)
    f = np.zeros(17)
    view.module.compiled("rhs")(t, y, p, d, 0, f, np.zeros(view.module.WORK))
    R, V = y[IR:IR + 3], y[IV:IV + 3]
    a = f[IV:IV + 3] + MU_SUN * R / np.linalg.norm(R) ** 3
    psi = math.atan2(a[1], a[0])
    theta = math.atan2(R[1], R[0])
    gamma = math.asin(R @ V / (np.linalg.norm(R) * np.linalg.norm(V)))
    # eq. (52): psi = pi/2 + theta - (alpha + gamma), or pi/2 + theta - alpha_c
    ang = math.pi / 2 + theta - psi - (gamma if reference == "velocity" else 0.0)
    return (ang + math.pi) % (2 * math.pi) - math.pi


@pytest.mark.parametrize("reference", ["velocity", "circumferential"])
def test_alpha_table_is_flown_piece_by_piece(reference):
    case = loads_case(TABLE.replace("REFERENCE", reference), "table.yaml")
    model = FlightModel(case)
    f = model.fly(dict(case.inputs))
    assert f.ok
    day = 86400.0
    # the integration stops at the table's break times (alpha jumps there): a record each
    for tb in (50 * day, 100 * day):
        assert np.min(np.abs(f.t - tb)) < 1e-6
    breaks = f.event_records("table-break")
    assert len(breaks) == 2
    for i, t in enumerate(f.t):
        # the piece of a break record is the new one (the event has been applied)
        if t < 50 * day and i < breaks[0]:
            expect = 10.0
        elif t < 100 * day and i < breaks[1]:
            expect = 90.0
        else:
            expect = -30.0 + 2.0e-6 * t  # a10 + a11 t (deg, t in s from departure), eq. (41)
        assert math.degrees(_thrust_angle(f, i, reference)) == pytest.approx(expect, abs=1e-9)


def test_alpha_table_needs_specified_steering_and_increasing_times():
    text = TABLE.replace("REFERENCE", "velocity")
    with pytest.raises(CaseError) as exc:
        loads_case(text.replace("steering: specified", "steering: optimal"), "t.yaml")
    assert "vehicle.stages[1].alpha_table: alpha_table is a specified thrust program: it needs " \
           "steering: specified, got steering 'optimal'" in str(exc.value)
    with pytest.raises(CaseError) as exc:
        loads_case(text.replace("[100 d, -30 deg", "[40 d, -30 deg"), "t.yaml")
    assert "vehicle.stages[1].alpha_table[9]: times must increase: got 3.456e+06 s after 4.32e+06 s" \
           in str(exc.value)


FIXED = """
name: fixed angles
vehicle:
  stages:
    - duration: 500 d
      mass: 1000 kg
      isp: 5000 s
      thrust_to_weight: 2.0e-4
      steering: optimal
      alpha_reference: circumferential
      fixed_angles: [0, 60, -60, 180]
initial_state:
  position: [1.49597893e11 m, 0 m, 0 m]
  velocity: [0 m/s, 29784.7 m/s, 0 m/s]
costates:
  lambda_v: [3.3431, 4.40876, 0]
  lambda_r: [1.072e-6, 3.70e-7, 0]
  lambda_m: 63.3065
"""


def test_fixed_angles_follow_the_best_of_the_set():
    """Eq. (50): the engine points along the fixed angle with the largest Lambda . T_i; the
    changes of the choice are located (records of kind REC_ANGLE where two scores tie)."""
    case = loads_case(FIXED, "alf.yaml")
    f = FlightModel(case).fly(dict(case.inputs))
    assert f.ok
    p = f.params[0]
    o, od = f.dynamics[0].owners[("controls", "fixed-angles")]
    angles = np.radians([0.0, 60.0, -60.0, 180.0])
    changes = f.event_records("fixed-angle")
    assert len(changes) >= 2
    for i, y in enumerate(f.y):
        y = np.ascontiguousarray(y)
        best = best_fixed(y, p, o)
        scores = [fixed_score(y, p, o, j) for j in range(4)]
        if i in changes:  # a tie of the old and the new best angle
            top = sorted(scores)[-2:]
            assert top[1] - top[0] <= 1e-7 * abs(top[1])
            continue
        assert f.d[i, od + 1] == best  # the angle in use is the best one, eq. (50)
        if f.value_at(i, "engine") == 0.0:
            continue  # coasting
        ang = _thrust_angle(f, i, "circumferential")
        assert abs((ang - angles[best] + math.pi) % (2 * math.pi) - math.pi) < 1e-9


def test_fixed_angles_are_for_optimal_2d_stages():
    with pytest.raises(CaseError) as exc:
        loads_case(FIXED.replace("fixed_angles: [0, 60, -60, 180]", "fixed_angles: [0, 1, 2, 3, 4, 5]"), "a.yaml")
    assert "vehicle.stages[1].fixed_angles: expected a list of 1 to 5 angles (deg), got [0, 1, 2, 3, 4, 5]" \
        in str(exc.value)
