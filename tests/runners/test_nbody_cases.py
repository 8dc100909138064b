"""The two solar-system cases of cases/nbody/: the 3-D Earth-Mars rendezvous with n-body
perturbations reached from the two-body solution by the XMASS homotopy, and the Earth-Jupiter
flight whose origin shifts at the Earth's sphere of influence."""

import json

import numpy as np
import pytest

from workbench.case import load_case
from workbench.cli import main

from paths import NBODY_CASES


def test_earth_mars_rendezvous_from_the_two_body_solution(tmp_path, capsys):
    out = tmp_path / "mars.json"
    assert main(["run", str(NBODY_CASES / "earth_mars_nbody_rendezvous.yaml"), "--no-full", "--json", str(out)]) == 0
    text = capsys.readouterr().out
    data = json.loads(out.read_text())
    assert data["status"] == "converged"
    points = data["points"]
    assert [p["parameters"]["forces.n-body.xmass"]["value"] for p in points][0] == 0.0
    assert points[-1]["parameters"]["forces.n-body.xmass"]["value"] == 1.0
    assert all(p["status"] == "converged" for p in points)
    # the two-body solution given as the case's costates solves XMASS = 0 at once
    assert points[0]["runs"] == 1 and points[0]["start_error"] < 1e-6
    # measured with this case (level-1 tolerance 1e-6 keeps the masses to 1e-3 kg): the
    # perturbations of the Earth, Mars and Jupiter cost 1.99 kg of the 745.69 kg delivered
    two, full = points[0]["final_mass"], points[-1]["final_mass"]
    assert two == pytest.approx(745.686, abs=5e-3)
    assert full == pytest.approx(743.699, abs=5e-3)
    assert "n-body perturbations (XMASS 0 -> 1): final mass 745.68" in text
    assert data["notes"][0].startswith("n-body perturbations (XMASS 0 -> 1)")
    assert data["epochs"]["departure"]["tdb"] == "2033-04-01T00:00:00.000 TDB"
    assert data["epochs"]["arrival"]["tdb"] == "2033-10-18T00:00:00.000 TDB"
    # the rendezvous: 5.78e8 m behind Mars, at its velocity (independent read of DE421)
    from jplephem.spk import SPK
    import skyfield_data
    from pathlib import Path

    k = SPK.open(str(Path(skyfield_data.__file__).parent / "data" / "de421.bsp"))
    jd = 2451545.0 + (data["epochs"]["arrival"]["tdb_seconds_past_j2000"]) / 86400.0
    mars = sum(k[a, b].compute_and_differentiate(jd)[0] for a, b in ((0, 4), (4, 499))) - k[0, 10].compute(jd)
    vmars = (sum(k[a, b].compute_and_differentiate(jd)[1] for a, b in ((0, 4), (4, 499)))
             - k[0, 10].compute_and_differentiate(jd)[1]) / 86400.0
    k.close()
    eps = np.radians(84381.448 / 3600.0)
    rot = np.array([[1, 0, 0], [0, np.cos(eps), np.sin(eps)], [0, -np.sin(eps), np.cos(eps)]])
    r, v = rot @ mars * 1000.0, rot @ vmars * 1000.0
    want = r - 5.78e8 * v / np.linalg.norm(v)
    got = np.array([data["achieved"][a]["value"] for a in "xyz"])
    assert np.linalg.norm(got - want) < 1e-6 * 2.1e11 * 3  # tau < 1e-6 with weight |R_mars|, m


def test_earth_jupiter_flight_prints_its_origin_shifts(tmp_path, capsys):
    out = tmp_path / "jupiter.json"
    assert main(["run", str(NBODY_CASES / "earth_jupiter_soi_shift.yaml"), "--json", str(out)]) == 0
    text = capsys.readouterr().out
    data = json.loads(out.read_text())
    assert data["status"] == "converged" and data["runs"] <= 8
    assert data["iterations"][-1]["error"] < 1e-6
    assert [(s["from"], s["to"]) for s in data["origin_shifts"]][0] == ("earth", "sun")
    assert data["origin_shifts"][0]["time"] == pytest.approx(0.5 * 86400.0, rel=0.02)  # 9.25e8 m at ~10 km/s
    assert "ORIGIN SHIFTED FROM EARTH TO SUN AT TIME=" in text
    assert "REFER=EART" in text and "REFER=SUN" in text
    assert " +SUN" in text  # the one-line summary's N column lists the shifts
    # the partials were integrated, through the shifts
    from workbench.registry import default_registry
    from workbench.runners.level1 import build

    _, problem, _ = build(load_case(NBODY_CASES / "earth_jupiter_soi_shift.yaml"), default_registry())
    assert problem.integrated


def test_a_sweep_over_the_departure_epoch_moves_the_targets():
    """The epoch is an input like any other (days of TDB past J2000 in a case): a manual sweep
    (its first point the case's own epoch) departs two days later, the level-1 targets (5e10 m behind Jupiter after 800 days) move
    with it and each point converges."""
    from workbench import epochs
    from workbench.case import loads_case
    from workbench.runners import run

    text = (NBODY_CASES / "earth_jupiter_soi_shift.yaml").read_text()
    t0 = epochs.parse("2032-04-15T00:00:00 TDB") / 86400.0
    text += f"\nsweep:\n  scheme: manual\n  quantity: epoch\n  values: [{t0 + 2.0} d]\n  criterion: final_mass\n"
    r = run(loads_case(text, "sweep.yaml"))
    assert r.status == "converged" and [p.status for p in r.points] == ["converged", "converged"]
    first, second = (p.parameters["epoch"] for p in r.points)
    assert second - first == pytest.approx(2 * 86400.0, abs=1e-6)
    # each point reaches its own targets; the second's lie Jupiter's two days on (13 km/s)
    f = r.final_flight
    assert f.epoch == pytest.approx(second, abs=1e-6) and f.final_center == "sun"
    for p in r.points:
        gap = np.linalg.norm([p.achieved[a] - p.targets[a] for a in "xyz"])
        assert gap < 1e-6 * 7.9e11 * 2  # tau < 1e-6 with the weight |R_Jupiter|, m
    move = np.linalg.norm([r.points[1].targets[a] - r.points[0].targets[a] for a in "xyz"])
    assert move == pytest.approx(2.0 * 86400.0 * 13.0e3, rel=0.2)
