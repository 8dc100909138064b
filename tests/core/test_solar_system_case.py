"""The solar-system keys of a case: epoch, model.ephemeris, the n-body force, EPHEM starts and
targets, orbit elements; bad input gets the file, line, key and the valid choices."""

import pytest

from workbench import epochs
from workbench.case import loads_case
from workbench.errors import CaseError

from paths import CASES

JUPITER = (CASES / "nbody" / "earth_jupiter_soi_shift.yaml").read_text()
MARS = (CASES / "nbody" / "earth_mars_nbody_rendezvous.yaml").read_text()


def test_the_keys_load():
    case = loads_case(MARS, "mars.yaml")
    assert case.inputs["epoch"] == epochs.parse("2033-04-01T00:00:00 TDB")
    assert case.ephemeris.name == "jpl-de" and case.ephemeris.options["frame"] == "ecliptic"
    assert case.initial_form == "ephemeris" and case.departure_body == "earth"
    assert case.inputs["departure.distance"] == 9.25e8 and case.inputs["departure.speed"] == 2000.0
    assert case.level1.arrival.body == "mars" and case.level1.arrival.distance == -5.78e8
    assert [m.quantity for m in case.level1.match] == ["vx", "vy", "vz", "x", "y", "z"]
    assert case.inputs["forces.n-body.xmass"] == 0.0  # a float option is an input (the sweep sets it)
    utc = loads_case(MARS.replace("epoch: 2033-04-01T00:00:00 TDB", "epoch: {date: 2033-04-01, scale: UTC}"), "m.yaml")
    assert utc.inputs["epoch"] - case.inputs["epoch"] == pytest.approx(69.184, abs=2e-3)  # TT - UTC, s
    jd = loads_case(MARS.replace("epoch: 2033-04-01T00:00:00 TDB", "epoch: {julian_day: 2463688, fraction: 0.5}"),
                    "m.yaml")
    assert jd.inputs["epoch"] == pytest.approx(case.inputs["epoch"], abs=1e-4)


@pytest.mark.parametrize("text,old,new,message", [
    (JUPITER, "      bodies: [sun, jupiter]", "      bodies: [sun, vulcan]",
     "j.yaml:25: model.forces[2].bodies: unknown 'vulcan' (valid: sun, mercury, venus, earth-moon"),
    (JUPITER, "  ephemeris: {use: jpl-de, frame: ecliptic}", "  ephemeris: {use: nbody-table1}",
     None),  # the Sun and Jupiter are in NBODY's table: loads
    (JUPITER.replace("bodies: [sun, jupiter]", "bodies: [sun, moon]"), "  ephemeris: {use: jpl-de, frame: ecliptic}",
     "  ephemeris: {use: nbody-table1}", "j.yaml:25: model.forces[2].bodies: the nbody-table1 ephemeris has no moon"),
    (JUPITER, "epoch: 2032-04-15T00:00:00 TDB", "",
     "j.yaml:24: model.forces[2]: n-body perturbations need the departure epoch"),
    (JUPITER, "epoch: 2032-04-15T00:00:00 TDB", "epoch: {date: 2032-04-15, scale: UT1}",
     "j.yaml:16: epoch.scale: expected one of TDB, TT, UTC, got 'UT1'"),
    (JUPITER, "epoch: 2032-04-15T00:00:00 TDB", "epoch: April 2032",
     "j.yaml:16: epoch: expected an ISO date such as 2030-07-01T00:00:00"),
    (JUPITER, "  ephemeris: {use: jpl-de, frame: ecliptic}", "  ephemeris: {use: jpl-de, frame: galactic}",
     "j.yaml:20: model.ephemeris.frame: expected one of ecliptic, icrf, of-date, got 'galactic'"),
    (MARS, "  arrival: {body: mars, targets: both, distance: -5.78e8 m}", "  arrival: {body: sun, targets: both}",
     "m.yaml:51: level1.arrival.body: sun is the central body"),
    (MARS, "  arrival: {body: mars, targets: both, distance: -5.78e8 m}", "  arrival: {body: mars, targets: all}",
     "m.yaml:51: level1.arrival.targets: expected one of position, velocity, both, got 'all'"),
    (MARS, "  ephemeris: {body: earth, distance: 9.25e8 m, speed: 2000 m/s}", "  ephemeris: {body: vulcan}",
     "m.yaml:42: initial_state.ephemeris.body: expected a body of the jpl-de ephemeris (sun, mercury"),
])
def test_bad_input_messages(text, old, new, message):
    assert old in text
    name = "j.yaml" if text is JUPITER or "jupiter" in text.split("\n")[1].lower() else "m.yaml"
    bad = text.replace(old, new)
    if message is None:
        loads_case(bad, name)
        return
    with pytest.raises(CaseError) as info:
        loads_case(bad, name)
    assert message in str(info.value)
