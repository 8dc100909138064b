"""The manual's four example decks (cases/nbody/decks/) import to the hand-written cases.

Each deck is the input list as printed (TN D-7543 l. 1646-1666, 1828-1862, 2235-2244,
2568-2580, with the inventory's OCR corrections). Its imported case is compared as data
(:func:`workbench.case.compare.case_data`: every field but the file, texts and line
numbers) with the hand-written case of the same example. Where the hand-written case
deliberately differs from the manual, the test names the field and the reason, checks
that field on its own, and compares everything else.
"""

from dataclasses import replace
from pathlib import Path

import pytest

from workbench.case import load_case
from workbench.case.compare import case_data, differences
from workbench.runners import run

CASES = Path(__file__).resolve().parents[2] / "cases" / "nbody"
DECKS = CASES / "decks"

PAIRS = {
    "example1_jupiter_rendezvous": "example1_jupiter_rendezvous.yaml",
    "example2_solar_probe_isp_sweep": "example2_solar_probe_isp_sweep.yaml",
    "example3_jupiter_capture": "example3_jupiter_capture.yaml",
    "example4_nuclear_shuttle_level2": "example4_nuclear_shuttle_level2.yaml",
}


def _pair(imported, deck):
    result = imported[deck]
    assert result.messages() == []  # every item of the printed deck converts
    assert len(result.cases) == 1
    return result.cases[0].case, load_case(CASES / PAIRS[deck])


def test_the_four_decks_are_bundled():
    assert sorted(p.stem for p in DECKS.glob("*.nml")) == sorted(PAIRS)


def test_example1_equals_the_hand_written_sweep_case(imported):
    deck, yaml = _pair(imported, "example1_jupiter_rendezvous")
    a, b = case_data(deck), case_data(yaml)
    # The hand-written case writes NBODY's ERLIMT = 3e-4 (l. 1457); the deck leaves it, and
    # the nbody-rk4 plugin's default 3 EREF reads 3.0000000000000003e-4: the same to 1 ulp.
    assert a["integrator"]["reads"].pop("erlimt") == pytest.approx(3e-4, rel=1e-15)
    assert b["integrator"]["reads"].pop("erlimt") == 3e-4
    assert differences(a, b) == []


@pytest.mark.parametrize("deck", ["example2_solar_probe_isp_sweep", "example3_jupiter_capture"])
def test_examples_2_and_3_equal_the_hand_written_cases_but_for_eref(imported, deck):
    """The hand-written cases run EREF 1e-5 (their comments: this controller's per-vector
    error test is looser than NBODY's, 1e-5 gives the converged trajectory); the decks say
    EREF = 1.E-3, ERLIMT = 3.E-3 (l. 1852-1853, 2241-2242)."""
    deck_case, yaml = _pair(imported, deck)
    a, b = case_data(deck_case), case_data(yaml)
    assert a["integrator"]["reads"] == {**b["integrator"]["reads"], "eref": 1e-3, "erlimt": 3e-3}
    assert b["integrator"]["reads"]["eref"] == 1e-5
    a.pop("integrator"), b.pop("integrator")
    assert differences(a, b) == []


def test_example4_equals_the_hand_written_case_but_for_eref_and_the_structure_factor(imported):
    """The hand-written case runs EREF 1e-6 (its comment: the zero-lift turn magnifies
    integration error) where the deck has NBODY's default 1e-4, and forms k_s from the
    engines' specific weights 0.02 and 1/3 (l. 2531-2535) where the deck enters
    STRUCT = 0.053 (l. 2572)."""
    deck_case, yaml = _pair(imported, "example4_nuclear_shuttle_level2")
    a, b = case_data(deck_case), case_data(yaml)
    assert a["integrator"]["reads"]["eref"] == 1e-4 and b["integrator"]["reads"]["eref"] == 1e-6
    a.pop("integrator"), b.pop("integrator")
    assert a["inputs"].pop("vehicle.structure_factor") == 0.053
    w1 = b["inputs"].pop("stage[1].engine_specific_weight")
    w2 = b["inputs"].pop("stage[2].engine_specific_weight")
    # l. 2535: [0.02 (2e6)(1.25) + (1/3)(140)(1200)] / 2e6 = 0.053
    m0, tw1, flow2, isp2 = 2e6, 1.25, 140.0, 1200.0
    assert (w1 * tw1 * m0 + w2 * flow2 * isp2) / m0 == pytest.approx(0.053, abs=1e-12)
    assert differences(a, b) == []


def test_example1_start_case_from_the_deck_gives_the_yaml_case_result(imported):
    """The deck without its sweep (IAA, SVALUE) is the start problem
    (example1_jupiter_rendezvous_start.yaml): run through level 1, the same 3 runs and the
    same payload ratio, to 1e-12 (only the 1-ulp ERLIMT differs), and the printed
    PAY = 0.6285279 (l. 1748) to 2e-4."""
    deck_case, _ = _pair(imported, "example1_jupiter_rendezvous")
    start = replace(deck_case, sweep=None)
    yaml = load_case(CASES / "example1_jupiter_rendezvous_start.yaml")
    a, b = case_data(start), case_data(yaml)
    a["integrator"]["reads"].pop("erlimt"), b["integrator"]["reads"].pop("erlimt")
    assert differences(a, b) == []
    r_deck, r_yaml = run(start), run(yaml)
    assert r_deck.status == r_yaml.status == "converged"
    assert r_deck.runs == r_yaml.runs == 3
    pay = r_deck.headline()["payload_ratio"]
    assert pay == pytest.approx(r_yaml.headline()["payload_ratio"], abs=1e-12)
    assert pay == pytest.approx(0.6285279, abs=2e-4)


def test_example2_start_and_example3_from_the_decks_give_the_yaml_results(imported):
    """With the hand-written cases' EREF (the one deliberate difference), the decks give
    the same level-1 results: Example 2's 2600-s start (printed PAY 5.6443601e-2, l. 1938)
    and Example 3's seven-variable optimum (printed payload 0.04976, l. 2501)."""
    c2, y2 = _pair(imported, "example2_solar_probe_isp_sweep")
    c2 = replace(c2, sweep=None, integrator=y2.integrator)
    y2 = load_case(CASES / "example2_solar_probe.yaml")
    c3, y3 = _pair(imported, "example3_jupiter_capture")
    c3 = replace(c3, integrator=y3.integrator)
    for deck_case, yaml, printed, tol in ((c2, y2, 5.6443601e-2, 1e-4), (c3, y3, 0.04976, 1e-5)):
        r_deck, r_yaml = run(deck_case), run(yaml)
        assert r_deck.status == r_yaml.status == "converged"
        assert r_deck.runs == r_yaml.runs
        pay = r_deck.headline()["payload_ratio"]
        assert pay == pytest.approx(r_yaml.headline()["payload_ratio"], abs=1e-12)
        assert pay == pytest.approx(printed, abs=tol)


def test_example4_from_the_deck_gives_the_yaml_level2_optimum(imported):
    """Levels 1 and 2 from the deck, at the hand-written EREF 1e-6: the same optimum
    (elevation, stage-1 time) and payload ratio as the YAML case to 1e-12 (STRUCT 0.053 and
    the engine specific weights give the same k_s), near the printed 0.03334 (l. 2888)."""
    deck_case, yaml = _pair(imported, "example4_nuclear_shuttle_level2")
    deck_case = replace(deck_case, integrator=yaml.integrator)
    r_deck, r_yaml = run(deck_case), run(yaml)
    assert r_deck.status == r_yaml.status == "converged"
    assert r_deck.headline()["payload_ratio"] == pytest.approx(r_yaml.headline()["payload_ratio"], abs=1e-12)
    for name, value in r_yaml.solution.items():
        assert r_deck.solution[name] == pytest.approx(value, rel=1e-12)
    assert r_deck.headline()["payload_ratio"] == pytest.approx(0.03334, abs=1e-4)


def test_the_ocr_correction_is_commented_with_its_line():
    text = (DECKS / "example4_nuclear_shuttle_level2.nml").read_text()
    assert "ALT0=10" in text and "ALTO=" not in text
    assert "! ALT0 printed ALTO (OCR), l. 2576" in text
