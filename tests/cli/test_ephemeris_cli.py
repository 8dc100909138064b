"""``workbench ephemeris``: the state of a body at an epoch, in SI, as text and JSON."""

import json

import numpy as np
import pytest

from workbench.cli import main


def test_json_state_matches_the_plugin(capsys):
    from workbench import epochs
    from workbench.registry import default_registry

    assert main(["ephemeris", "mars", "2030-07-01T12:00:00", "--center", "earth", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    t = epochs.parse("2030-07-01T12:00:00")
    ref = default_registry().get("ephemerides", "jpl-de")(frame="ecliptic").state("mars", "earth", t)
    assert np.allclose(data["position_m"], ref[:3], rtol=0, atol=1e-3)
    assert np.allclose(data["velocity_m_s"], ref[3:], rtol=0, atol=1e-9)
    assert data["epoch"]["tdb"] == "2030-07-01T12:00:00.000 TDB"
    assert data["epoch"]["utc"] == "2030-07-01T11:58:50.816 UTC"  # TT - UTC = 69.184 s
    assert data["distance_m"] == pytest.approx(np.linalg.norm(ref[:3]), rel=1e-12)


def test_text_output_julian_dates_and_sources(capsys):
    assert main(["ephemeris", "jupiter", "JD2440000.5", "--source", "nbody-table1", "--frame", "of-date"]) == 0
    text = capsys.readouterr().out
    assert "jupiter about sun (nbody-table1, of-date) at 1968-05-24T00:00:00.000 TDB" in text
    assert "R = [" in text and "m/s" in text


@pytest.mark.parametrize("argv, message", [
    (["ephemeris", "vulcan", "2030-01-01"], "no ephemeris of 'vulcan' (bodies: sun, mercury"),
    (["ephemeris", "moon", "2030-01-01", "--source", "nbody-table1"], "no ephemeris of 'moon'"),
    (["ephemeris", "mars", "2030-13-01"], "bad month"),
    (["ephemeris", "mars", "2030-01-01", "--source", "vsop"], "unknown ephemeris plugin 'vsop' (installed: jpl-de"),
    (["ephemeris", "mars", "2090-01-01"], "does not cover mars"),
])
def test_bad_input_is_a_message_and_exit_2(capsys, argv, message):
    assert main(argv) == 2
    assert message in capsys.readouterr().err
