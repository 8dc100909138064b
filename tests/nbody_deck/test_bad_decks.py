"""Decks with mistakes: every problem is reported as ``DECK:line: VARIABLE: message``, and the
rest of the deck is still converted, the problems heading the YAML as comments."""

import pytest

from workbench.case.compare import case_data, differences
from workbench.nbody_deck import import_text

# Example 1's start problem (l. 1646-1666 without the sweep), one item per line: line k+2
GOOD = ["TB=4.32E7", "R=1.49597893E11, 0, 0", "V=0, 29784.7, 0", "VMASS=1000", "TW=2.E-4", "ISP=5000",
        "COAST=T", "STEPS=100", "NOPT=2", "DESIRE=7.0528E11, 16570, 30, 138", "WEIGHT(3)=365",
        "LAMDA=3.3431, 4.40876, 0, 1.072E-6, 3.70E-7, 0, 63.3065"]


def deck(*extra, replace=None):
    """The good deck, its items replaced ({index: text}) and extra items appended; the
    first item is on line 3 (line 1 the title, line 2 the group)."""
    items = list(GOOD)
    for k, text in (replace or {}).items():
        items[k] = text
    return "! test deck\n&NBODY\n" + "\n".join(f" {x}" for x in items + list(extra)) + "\n/\n"


def messages(text):
    return import_text(text, "bad.nml").messages()


LAST = len(GOOD) + 3  # the line of the first extra item


def test_the_good_deck_has_no_problems():
    assert messages(deck()) == []


@pytest.mark.parametrize("item,message", [
    ("TBX=3", "TBX: unknown variable (not an input of TN D-7543, l. 1265-1544); did you mean TB?"),
    ("ALTO=10", "ALTO: unknown variable; ALT0 is meant (the manual's OCR prints ALTO, inventory sec. 0)"),
    ("FOO=1", "FOO: unknown variable (not an input of TN D-7543, l. 1265-1544)"),
    ("EPHEM=T", "EPHEM: EPHEM = T needs NUMBOD = 1, departure planet, arrival planet (a Sun-centred two-body "
                "problem, l. 1406-1407)"),
    ("TSKIP=1.E6, 2.E6", "TSKIP: not converted: ignoring engine switches in a time interval is not available yet"),
    ("COAST=5", "COAST: expected T or F, got 5"),
    ("NOPT=2.5", "NOPT(1): expected an integer, got 2.5"),
    ("EREF='small'", "EREF: expected a number, got 'small'"),
    ("TOL2=0.01", "TOL2: used only by level 2 (IAA without SVALUE, l. 1514-1522)"),
    ("DELMAX=100", "DELMAX: enter only one of STEPS, DELMAX (l. 1465)"),
    ("PFLOW=4.E-5", "PFLOW(1): enter only one of PFLOW, TW, POWER (l. 1304-1307); TW(1) is given"),
    ("IA=347, 348", "IA: NOPT 2 fills IA itself (Table IV, l. 653-669); IA is for NOPT 0, 6 and 7"),
    ("MODEI=1", "MODEI: MODEI = 1 takes the orbit elements E, OMEGA, NODE, INCL, MA, RECTUM (l. 1375-1383): "
                "RECTUM is missing"),
    ("MODEI=3", "MODEI: expected 2 (rectangular input), -1 (orbit elements), 4 (Earth-fixed), integrated in "
                "rectangular coordinates, or 1 (orbit elements) or -2 (rectangular input) integrated as orbit "
                "elements (l. 1447-1452), got 3"),
    ("LOOKX(5)=479", "LOOKX(5): LOOKX(5) is taken by the engine on/off search of coasting optimal stages (l. 1476); "
                     "use LOOKX(1) or LOOKX(2)"),
    ("LOOKX=1062", "LOOKX(1): location 1062 (KBODYS, number of bodies included in the variational equations; "
                   "Table III, l. 3469) names no supported quantity; LOOKX takes a trajectory quantity "
                   "(`workbench quantities` lists them with their COMMON locations)"),
    ("XLOOK(2)=5", "XLOOK(2): has no interrupt LOOKX(2) to go with it"),
    ("IAA=866, 867, SVALUE=7.7E11", "SVALUE: the multidimensional sweep needs one sought value per IAA (2), got 1 "
                                    "(l. 1538-1539)"),
    ("IAA=1062", "IAA(1): location 1062 (KBODYS, number of bodies included in the variational equations; "
                 "Table III, l. 3469) names no supported quantity; IAA takes an input or a level-1 target "
                 "(DESIRE, 866-875) (`workbench quantities` lists them with their COMMON locations)"),
    ("IAA=480", "IAA(1): location 480 (RADIUS) is 'r', a trajectory quantity, but IAA takes an input or a "
                "level-1 target (DESIRE, 866-875)"),
    ("TB(3)=5", "TB(3): the stages are the non-zero TB from TB(1) on (l. 1317); TB(2) = 0 ends them"),
    ("NUMBOD=12", "NUMBOD(1): expected a body index (1 sun, 2 mercury, 3 venus, 4 earth-moon, 5 mars, 6 jupiter, "
                  "7 saturn, 8 uranus, 9 neptune, 10 pluto, 11 earth), got 12"),
    ("XMASS=0.5", "XMASS: used only with perturbing bodies after the origin in NUMBOD (n-body problems, "
                  "l. 1272-1281)"),
    ("OBLATE=T", "OBLATE: OBLATE = T is for the Earth: needs NUMBOD(1) = 11 (the origin body is sun)"),
    ("SPIR=T, VB1=11540, RRAT1=150, VC1=7795, VJET1=4001, K1=0.369",
     "SPIR: give the escape spiral (SPIR) or the high-thrust launch (VB1), not both (l. 1331-1345)"),
    ("LAMDA(9)=1", "LAMDA: LAMDA is 7 elements (l. 1429), got element 9"),
    ("EREF=1.E-3, 2.E-3", "EREF: EREF is a single value (l. 1456), got 2 values"),
    ("VC1=7795", "VC1: used only with the analytic launch (VB1 > 0) or the escape spiral (SPIR = T) (l. 1336, 1344)"),
    ("RRAT1=0.5", "RRAT1: used only with the analytic high-thrust launch, VB1 > 0 (l. 1338-1345)"),
    ("X=-", "X: cannot read the value '-' (not a Fortran constant)"),
    ("KAPPA=29", "KAPPA: not used: the alternative set PS, DPS, KAPPA, DKAPPA, LAM needs PS != 0 (l. 1439)"),
    ("LOOKX=479, ENDX=2", "ENDX(1): expected -1 (end the flight), 0 (continue) or 1 (end the stage) "
                          "(l. 1478-1480), got 2"),
    ("NSWEEP=418", "NSWEEP: the manual sweep has no later data set with a new value of the sweep parameter "
                   "(fig. 2)"),
    ("NBVP=2", "NBVP: expected a stage with NOPT != 0, where the boundary-value problem starts (l. 1500; "
               "NOPT != 0: 1), got 2"),
])
def test_one_bad_item_is_reported_and_the_rest_converts(item, message):
    result = import_text(deck(item), "bad.nml")
    assert result.messages() == [f"bad.nml:{LAST}: {message}"]
    case = result.cases[0]
    assert case.case is not None  # the rest of the deck still converts and loads
    assert f"#   bad.nml:{LAST}: {message}" in case.yaml  # the comment block heads the YAML
    assert case.yaml.index("# Not converted") < case.yaml.index("schema: 1")


def test_a_bad_sweep_location_leaves_the_others_paired_with_their_own_values():
    """SVALUE(i) belongs to IAA(i): a bad IAA(2) drops its own sought value only (a sweep
    to gamma = 13000 deg from SVALUE(2) would load and run)."""
    result = import_text(deck("IAA=866, 1062, 868, SVALUE=7.7E11, 13000, 0"), "bad.nml")
    [message] = result.messages()
    assert message.startswith(f"bad.nml:{LAST}: IAA(2): location 1062 (KBODYS")
    sweep = result.cases[0].case.sweep
    assert sweep.scheme == "multidimensional"
    assert dict(zip(sweep.quantities, sweep.values[0])) == {"target.r": 7.7e11, "target.gamma": 0.0}  # S2, SI


def test_a_sweep_whose_only_location_is_bad_is_left_out():
    result = import_text(deck("IAA=1062, SVALUE=5"), "bad.nml")
    assert len(result.messages()) == 1 and "IAA(1): location 1062" in result.messages()[0]
    assert result.cases[0].case is not None and result.cases[0].case.sweep is None


def test_a_missing_value_is_reported_once_with_its_line():
    result = import_text(deck(replace={5: "ISPP=5000"}), "bad.nml")
    assert result.messages() == [
        "bad.nml:7: ISP(1): a thrusting stage needs ISP(1) > 0 s (l. 1300), none given",
        "bad.nml:8: ISPP: unknown variable (not an input of TN D-7543, l. 1265-1544); did you mean ISP?"]


def test_a_wrong_typed_value_leaves_the_rest_as_the_good_deck():
    """WEIGHT(3) = .TRUE. is dropped: the case is the good deck's but for gamma's weight,
    which falls back to the default of eq. (94)."""
    good = import_text(deck(), "good.nml").cases[0].case
    bad = import_text(deck(replace={10: "WEIGHT(3)=.TRUE."}), "bad.nml")
    assert bad.messages() == ["bad.nml:13: WEIGHT(3): expected a number, got True"]
    diffs = differences(case_data(good), case_data(bad.cases[0].case))
    assert diffs == [f"level1.match[2].weight: {good.level1.match[2].weight!r} != None"]


def test_ps_selects_the_alternative_set_and_lamda_is_not_used():
    result = import_text(deck("PS=52.8, KAPPA=208"), "bad.nml")
    assert result.messages() == ["bad.nml:14: LAMDA: not used: PS != 0 selects the alternative set PS, DPS, KAPPA, "
                                 "DKAPPA, LAM (l. 1433-1439)"]
    inputs = result.cases[0].case.inputs
    assert result.cases[0].case.costate_form == "alternative" and inputs["kappa0"] == 208.0


def test_a_loader_check_is_traced_back_to_the_deck_variable():
    """The capture speed must reach the sphere of influence (eq. (63)): the case loader's
    check names the deck line of VB2, and the capture is left out."""
    text = deck("VB2=20000, RRAT2=300, VC2=15000, VJET2=3000", "ALFPOW=20")
    assert messages(text) == [
        f"bad.nml:{LAST}: VB2: expected a value >= 21177.8 m/s, the speed that reaches the sphere of influence "
        "with circular_speed 15000 m/s and soi_ratio 300 (eq. (63)), got '20000 m/s'"]


def test_problems_of_several_items_come_in_line_order():
    text = deck("FOO=1", "COAST=5", replace={5: "ISP=fast"})
    assert messages(text) == [
        "bad.nml:8: ISP(1): expected a number (s), got 'fast'",
        f"bad.nml:{LAST}: FOO: unknown variable (not an input of TN D-7543, l. 1265-1544)",
        f"bad.nml:{LAST + 1}: COAST: expected T or F, got 5",
    ]


def test_text_outside_a_group_and_an_unclosed_group():
    result = import_text("! t\nTB=1\n&NBODY\n TB=4.32E7\n", "bad.nml")
    assert result.messages() == ["bad.nml:2: text outside a NAMELIST group: 'TB=1'",
                                 "bad.nml:3: the group &NBODY has no end ('/' or '&END')",
                                 "bad.nml:3: R: missing: the initial position R (and velocity V) of MODEI = 2 (l. 1372)"]


def test_an_empty_deck():
    assert import_text("! nothing\n", "empty.nml").messages() == ["empty.nml: no NAMELIST data set in the deck"]
