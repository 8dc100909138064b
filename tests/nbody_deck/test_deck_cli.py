"""The command line with decks: import-nbody, export-nbody, run and validate of a deck."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from workbench.case import load_case
from workbench.case.compare import case_data, differences
from workbench.cli import main

ROOT = Path(__file__).resolve().parents[2]
DECKS = ROOT / "cases" / "nbody" / "decks"
START = """\
! Example 1's start problem (TN D-7543 l. 1646-1666 without the sweep)
&NBODY
 TB=4.32E7, R=1.49597893E11, 0, 0, V=0, 29784.7, 0, VMASS=1000, TW=2.E-4, ISP=5000, COAST=T,
 STEPS=100, NOPT=2, DESIRE=7.0528E11, 16570, 30, 138, WEIGHT(3)=365,
 LAMDA=3.3431, 4.40876, 0, 1.072E-6, 3.70E-7, 0, 63.3065
/
"""


def cli(*args):
    return subprocess.run([sys.executable, "-m", "workbench", *args], cwd=ROOT, capture_output=True, text=True,
                          timeout=300)


def test_import_nbody_writes_the_case_file(tmp_path, capsys):
    out = tmp_path / "ex3.yaml"
    assert main(["import-nbody", str(DECKS / "example3_jupiter_capture.nml"), "-o", str(out)]) == 0
    assert f"wrote {out}" in capsys.readouterr().err
    text = out.read_text()
    assert text.startswith("# Imported from the NBODY deck example3_jupiter_capture.nml")
    assert "optimize: [flow_rate, isp, launch_speed, retro_speed]  # OPTA, OPTC, OPTVB1, OPTVB2" in text
    # the written file loads to the case the deck imports to
    assert main(["validate", str(out)]) == 0
    from workbench.nbody_deck import import_deck

    assert differences(case_data(load_case(out)),
                       case_data(import_deck(DECKS / "example3_jupiter_capture.nml").cases[0].case)) == []


def test_import_nbody_to_stdout_and_stacked_cases_to_numbered_files(tmp_path, capsys):
    assert main(["import-nbody", str(DECKS / "example1_jupiter_rendezvous.nml")]) == 0
    assert "scheme: multidimensional  # IAA with SVALUE: eq. (135)" in capsys.readouterr().out
    deck = tmp_path / "two.nml"
    deck.write_text(START + "&NBODY TB=4.4E7 /\n")
    assert main(["import-nbody", str(deck), "-o", str(tmp_path / "c.yaml")]) == 0
    assert load_case(tmp_path / "c.yaml").inputs["stage[1].duration"] == 4.32e7
    assert load_case(tmp_path / "c-2.yaml").inputs["stage[1].duration"] == 4.4e7


def test_a_bad_deck_exits_2_with_located_messages_and_still_writes_the_rest(tmp_path):
    deck = tmp_path / "bad.nml"
    deck.write_text(START.replace(" COAST=T,", " COAST=5, TBX=3,"))
    out = tmp_path / "bad.yaml"
    p = cli("import-nbody", str(deck), "-o", str(out))
    assert p.returncode == 2
    assert p.stderr.splitlines()[:2] == [
        f"error: {deck}:3: COAST: expected T or F, got 5",
        f"error: {deck}:3: TBX: unknown variable (not an input of TN D-7543, l. 1265-1544); did you mean TB?"]
    assert "Traceback" not in p.stderr
    assert "#   bad.nml:3: COAST: expected T or F, got 5" in out.read_text()
    load_case(out)  # the rest converted
    p = cli("run", str(deck))
    assert p.returncode == 2 and "Traceback" not in p.stderr
    assert f"{deck}:3: TBX: unknown variable" in p.stderr


def test_run_a_deck_directly(tmp_path):
    deck = tmp_path / "start.deck"
    deck.write_text(START)
    out = tmp_path / "r.json"
    p = cli("run", str(deck), "--json", str(out), "--quiet")
    assert p.returncode == 0, p.stderr
    data = json.loads(out.read_text())
    assert data["status"] == "converged" and data["runs"] == 3
    assert abs(data["payload_ratio"] - 0.6285279) < 2e-4  # printed PAY, l. 1748


def test_a_deck_is_told_by_its_content(tmp_path):
    from workbench.nbody_deck import is_deck

    plain = tmp_path / "start.txt"
    plain.write_text(START)
    assert is_deck(plain) and is_deck(DECKS / "example1_jupiter_rendezvous.nml")
    assert not is_deck(ROOT / "cases" / "nbody" / "example1_jupiter_rendezvous.yaml")
    assert main(["validate", str(plain)]) == 0


def test_export_nbody_writes_a_deck_that_imports_back(tmp_path, capsys):
    case = ROOT / "cases" / "nbody" / "example2_solar_probe.yaml"
    out = tmp_path / "ex2.nml"
    assert main(["export-nbody", str(case), "-o", str(out)]) == 0
    text = out.read_text()
    assert "&NBODY" in text and " POWER=10," in text and " IA=343, 344, 429," in text
    assert main(["validate", str(out)]) == 0
    capsys.readouterr()


@pytest.mark.parametrize("case", ["example4_nuclear_shuttle.yaml"])
def test_export_nbody_reports_what_it_cannot_express(case, capsys):
    path = ROOT / "cases" / "nbody" / case
    assert main(["export-nbody", str(path)]) == 2
    captured = capsys.readouterr()
    assert (f"not expressed: {path}: vehicle.stages[1].engine_specific_weight: no NBODY input: NBODY folds the "
            "engine masses into STRUCT (l. 2531-2535)") in captured.err
    assert captured.out.startswith("! NBODY Example 4")
