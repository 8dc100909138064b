"""Case files of the electric spacecraft: vehicle.electric / launch / capture / spiral,
level1.optimize, and bad input with the exact messages (file, line, key, bad value,
allowed values; NBODY l. 1304, 1319, 1333-1336)."""

import math

import pytest

from workbench.case import loads_case
from workbench.errors import CaseError

BASE = """\
name: electric
vehicle:
  electric:
    power: 10 kW
    solar: true
    alpha_ps: 30 kg/kW
    efficiency: {b: 0.8, d: 15700 m/s}
    reference_mass: 15500 kg
  launch: {speed: 13375 m/s, soi_ratio: 150, circular_speed: 7810 m/s, exhaust_speed: 3811 m/s, k: 0.129}
  capture: {speed: 43200 m/s, soi_ratio: 345, circular_speed: 30500 m/s, exhaust_speed: 2940 m/s}
  stages:
    - duration: 500 d
      isp: 2600 s
      steering: optimal
initial_state:
  position: [1.49597893e11 m, 0, 0]
  velocity: [0, 29765.2 m/s, 0]
costates: {psi0: -88.27 deg, psi_dot0: 5.58e-6 deg/s, kappa0: 28.3, lambda0: 4.19145}
level1:
  nopt: 7
  vary: [psi0, psi_dot0]
  match: {r: 1.5e10 m, primer_over_lambda_m.x: 0}
"""


def load(text):
    return loads_case(text, "cases/e.yaml")


def error(text):
    with pytest.raises(CaseError) as exc:
        load(text)
    return str(exc.value)


def test_sections_become_inputs():
    case = load(BASE)
    e = case.electric
    assert (e.solar, e.power_input, e.launch, e.capture, e.spiral, e.jettison) == (True, True, True, True, False, False)
    inp = case.inputs
    assert inp["electric.power"] == 1.0e4  # W
    assert inp["electric.alpha_ps"] == pytest.approx(0.03)  # kg/W
    assert inp["electric.efficiency_b"] == 0.8 and inp["electric.efficiency_d"] == 15700.0
    assert inp["launch.soi_ratio"] == 150.0 and inp["capture.eccentricity"] == 0.0
    assert "stage[1].mass" not in inp  # eq. (16) gives it
    assert case.stages[0].thrust_input == "power"
    # the defaults b = 0.75, d = 14350 m/s (l. 1313)
    case = load(BASE.replace("    efficiency: {b: 0.8, d: 15700 m/s}\n", ""))
    assert (case.inputs["electric.efficiency_b"], case.inputs["electric.efficiency_d"]) == (0.75, 14350.0)


def test_optimize_appends_pairs_in_nbody_order():
    """OPTC, OPTA, OPTVB1, OPTVB2 in that order whatever the order given (l. 2311-2317);
    OPTA varies the thrust input of stage 1 (here the power)."""
    text = BASE.replace("  match: {r: 1.5e10 m, primer_over_lambda_m.x: 0}\n",
                        "  match: {r: 1.5e10 m, primer_over_lambda_m.x: 0}\n"
                        "  optimize: [retro_speed, launch_speed, flow_rate, isp]\n")
    l1 = load(text).level1
    assert l1.vary[2:] == ("stage[1].isp", "electric.power", "launch.speed", "capture.speed")
    assert [m.quantity for m in l1.match[2:]] == ["transversality.isp", "transversality.flow_rate",
                                                  "transversality.launch_speed", "transversality.retro_speed"]
    assert all(m.target == 0.0 and m.weight is None for m in l1.match[2:])
    # integrated through the vehicle model's end values (NBODY differenced them, l. 710)
    assert l1.partials == "auto"
    assert l1.optimize == ("isp", "flow_rate", "launch_speed", "retro_speed")


OPT = "  optimize: [isp]\n"


@pytest.mark.parametrize("old,new,message", [
    ("      isp: 2600 s\n", "      isp: 2600 s\n      flow_rate: 1.0e-5\n",
     "cases/e.yaml:14: vehicle.stages[1].flow_rate: enter only one of flow_rate, thrust_to_weight, power "
     "(vehicle.electric.power is stage 1's thrust input; NBODY l. 1304)"),
    ("    power: 10 kW\n", "",  # then two thrust inputs of the ordinary kind
     None),
    ("      isp: 2600 s\n", "      isp: 2600 s\n      mass: 2000 kg\n",
     "cases/e.yaml:14: vehicle.stages[1].mass: with vehicle.electric.power the initial mass comes from the "
     "launch-vehicle curve, eq. (16): give vehicle.electric.reference_mass (BOOSTM) instead of the mass "
     "(VMASS; l. 1319)"),
    ("  launch: {speed: 13375 m/s,", "  spiral: {circular_speed: 7810 m/s}\n  launch: {speed: 13375 m/s,",
     "cases/e.yaml:9: vehicle.spiral: give vehicle.launch (high-thrust launch) or vehicle.spiral (low-thrust "
     "escape spiral), not both: they are two departure options (l. 282)"),
    ("    efficiency: {b: 0.8, d: 15700 m/s}", "    efficiency: {b: 1.2, d: 15700 m/s}",
     "cases/e.yaml:7: vehicle.electric.efficiency.b: expected a value in (0, 1]: eq. (4), eta = "
     "b c^2/(c^2 + d^2), approaches b for a fast jet and an efficiency above 1 (or <= 0) is not physical, "
     "got 1.2"),
    ("    efficiency: {b: 0.8, d: 15700 m/s}", "    efficiency: {b: 0.8, d: -5 m/s}",
     "cases/e.yaml:7: vehicle.electric.efficiency.d: expected a value >= 0 m/s, got '-5 m/s'"),
    ("    reference_mass: 15500 kg\n", "",
     "cases/e.yaml:4: vehicle.electric.power: the power input needs the analytic launch (vehicle.launch) and "
     "vehicle.electric.reference_mass (BOOSTM): the initial mass comes from the launch-vehicle curve, "
     "eq. (16) (l. 1319)"),
    ("  launch: {speed: 13375 m/s,", "  launch: {speed: 10000 m/s,",
     "cases/e.yaml:9: vehicle.launch.speed: expected a value >= 11008.1 m/s, the speed that reaches the sphere "
     "of influence with circular_speed 7810 m/s and soi_ratio 150 (eq. (59)), got '10000 m/s'"),
    ("  capture: {speed: 43200 m/s,", "  capture: {speed: 43100 m/s, eccentricity: 1,",
     "cases/e.yaml:10: vehicle.capture.speed: expected a value >= 43133.5 m/s = circular_speed sqrt(1 + "
     "eccentricity): the retro brakes into the capture orbit (eq. (14)), got '43100 m/s'"),
    ("  nopt: 7", "  nopt: 3",
     "cases/e.yaml:20: level1.nopt: the power input (vehicle.electric.power) allows NOPT 0, 6 or 7 only "
     "(l. 1307), got NOPT 3"),
    ("  match: {r: 1.5e10 m, primer_over_lambda_m.x: 0}\n",
     "  match: {r: 1.5e10 m, primer_over_lambda_m.x: 0}\n  optimize: [isp, speed]\n",
     "cases/e.yaml:23: level1.optimize[2]: expected one of flow_rate, isp, launch_speed, retro_speed, got 'speed'"),
])
def test_bad_electric_input_messages(old, new, message):
    assert old in BASE
    text = BASE.replace(old, new)
    if message is None:  # no power: stage 1 with both ordinary thrust inputs
        text = text.replace("      isp: 2600 s\n", "      isp: 2600 s\n      mass: 2000 kg\n      flow_rate: 1e-5\n"
                            "      thrust_to_weight: 2e-5\n")
        message = ("cases/e.yaml:14: vehicle.stages[1].flow_rate: enter only one of thrust_to_weight, "
                   "flow_rate, power (NBODY l. 1304)")
    assert error(text) == message


def test_spiral_with_power_is_refused():
    text = BASE.replace("  launch: {speed: 13375 m/s, soi_ratio: 150, circular_speed: 7810 m/s, "
                        "exhaust_speed: 3811 m/s, k: 0.129}\n", "  spiral: {circular_speed: 7810 m/s}\n")
    assert error(text) == ("cases/e.yaml:4: vehicle.electric.power: the escape spiral is not allowed with the power "
                           "input: give stage 1 a flow_rate or thrust_to_weight instead (l. 296, 1335)")


def test_optimize_needs_the_electric_model_and_its_options():
    plain = """\
name: plain
vehicle:
  stages:
    - {duration: 500 d, mass: 1000 kg, isp: 5000 s, thrust_to_weight: 2.0e-4, steering: optimal}
initial_state: {position: [1 au, 0, 0], velocity: [0, 29.7847 km/s, 0]}
costates: {lambda_v: [3.3, 4.4, 0], lambda_r: [1.0e-6, 3.7e-7, 0], lambda_m: 63.0}
level1:
  nopt: 7
  vary: ['costate.lambda_v.x']
  match: {r: 7.0e11 m}
  optimize: [isp]
"""
    assert error(plain) == ("cases/e.yaml:11: level1.optimize[1]: the transversality conditions (70a)-(70d) hold "
                            "for the electric-spacecraft mass model only (l. 645): add vehicle.electric")
    text = plain.replace("vehicle:\n", "vehicle:\n  electric: {solar: true}\n").replace("[isp]", "[retro_speed]")
    assert error(text) == ("cases/e.yaml:12: level1.optimize[1]: optimizing the retro speed (OPTVB2) needs "
                           "vehicle.capture")


def test_tankage_in_one_place():
    text = BASE.replace("vehicle:\n  electric:\n", "vehicle:\n  tankage_factor: 0.1\n  electric:\n    tankage: 0.03\n")
    assert error(text) == ("cases/e.yaml:5: vehicle.electric.tankage: give vehicle.tankage_factor or "
                           "vehicle.electric.tankage (the same KE), not both")
    case = load(BASE.replace("    solar: true\n", "    solar: true\n    tankage: 0.03\n    structure: 0.1\n"))
    assert (case.inputs["vehicle.tankage_factor"], case.inputs["vehicle.structure_factor"]) == (0.03, 0.1)
    assert math.isclose(case.inputs["launch.exhaust_speed"], 3811.0)
