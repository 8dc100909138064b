"""A flight whose records do not fit the buffer is flown again with room for them (up to
MAX_RECORDS), so a long flight of short steps ends recorded and ok."""

import numpy as np

from workbench.case import loads_case
from workbench.engine.flight import FlightModel
from workbench.engine.segment import RecordBuffer

CASE = """
name: records
model:
  dimensions: 3
  forces:
    - use: point-mass
      body: moon
  integrator: {use: dop853, rtol: 1.0e-10}
vehicle:
  stages:
    - duration: 2 d
      mass: 100 kg
      steering: none
initial_state:
  position: [1.9e6 m, 0 m, 0 m]
  velocity: [0 m/s, 1400 m/s, 700 m/s]
"""


def test_a_full_record_buffer_grows_and_the_flight_is_flown_again():
    case = loads_case(CASE, "records.yaml")
    model = FlightModel(case)
    ref = model.fly(dict(case.inputs))
    assert ref.ok and len(ref.t) > 300
    model.records = RecordBuffer(capacity=100, nd=model.records.d.shape[1])
    flight = model.fly(dict(case.inputs))
    assert flight.ok, flight.message
    assert model.records.t.shape[0] > 100
    assert flight.final_t == ref.final_t and np.array_equal(flight.final_y, ref.final_y)
    assert len(flight.t) == len(ref.t)
