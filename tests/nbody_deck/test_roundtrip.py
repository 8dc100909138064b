"""Deck -> case -> deck -> case is the identity on what NBODY's input can express.

The four example decks and decks that use the rest of the input section (stages with mass
drops and cumulative times, thrust-angle tables, Earth-fixed starts, oblateness, rotation,
aerodynamics, interrupts with delays and actions, the escape spiral, capture, level 2,
stacked manual sweeps and stacked cases, 3-D with forced finite differences) are imported,
exported and imported again: the two cases are equal as data. The hand-written YAML cases
go through case -> deck -> case the same way, except for what the exporter reports it
cannot express.
"""

from pathlib import Path

import pytest

from workbench.case import load_case, loads_case
from workbench.case.compare import case_data, differences
from workbench.nbody_deck import export_case, import_text

CASES = Path(__file__).resolve().parents[2] / "cases" / "nbody"

DECKS = {
    "a": """\
! Launch vehicle, three phases, Earth-fixed start
&NBODY
 NUMBOD=11, OBLATE=T, ROTATE=T, MODEI=4,
 LAT=0, LONG=10, ALT0=0, VEL0=0, ELEV=88, AZI=90, TKICK=10,
 TB=100, -300, 50, VMASS=5.E5, -2.E4, 0, ISP=300, 320, 0, TW=1.5, PFLOW(2)=200,
 NOPT=0, 0, 0, ALFCOE=0, 10, 0.1, 0, 100, 20, 0, 0, 400, ALPHAC=T,
 REFA=10, 5, AEXIT=1, CD0C=0, 0.3, 0, 0.1, 10, CLC=0, 0.5, 0, 0, 10,
 KE=0.05, STRUCT=0.02, STEP=1, 2, 5,
 LOOKX=-479, 1263, ENDX(2)=1, XLOOK(2)=1.E5, LOOKSW(2)=480, SWLOOK(2)=6.4E6,
 DELMAX=10, EREF=1.E-5, STPMX=50000
/
""",
    "b": """\
! Example 1's start problem swept by hand on the specific impulse (fig. 2)
&NBODY
 TB=4.32E7, R=1.49597893E11, 0, 0, V=0, 29784.7, 0, VMASS=1000, TW=2.E-4, ISP=5000,
 STEPS=100, NOPT=2, DESIRE=7.0528E11, 16570, 30, 138, WEIGHT(3)=365,
 LAMDA=3.3431, 4.40876, 0, 1.072E-6, 3.70E-7, 0, 63.3065, NSWEEP=418
/
&NBODY ISP=5050 /
&NBODY ISP=5100, DESIRE(1)=7.06E11 /
""",
    "c": """\
! Electric spiral escape, capture, jettison; optimum-angle rendezvous
&NBODY
 TB=3.E7, VMASS=1000, TW=1.E-4, ISP=3000, NOPT=3, SPIR=T, VC1=7800, SOLAR=T, DISPO=T,
 ALFPOW=20, BE=0.7, DE=15000, KE=0.05, VB2=25000, RRAT2=300, VC2=15000, VJET2=3000, K2=0.1, ECC2=0.5,
 R=1.49597893E11, 0, 0, V=0, 29784.7, 0, LAMDA=1, 1, 0, 1.E-7, 0, 0, 10, COAST=F,
 DESIRE=2.28E11, 24000, 0, TOLER=1.E-5, ERSTAR=0.5, MAXNUM=200
/
""",
    "d": """\
! Three-dimensional Cartesian rendezvous with finite differences, level 2 on the mass
&NBODY
 NDEM=3, TB=2.E7, VMASS=500, PFLOW=1.E-5, ISP=4000, NOPT=-1,
 R=1.49597893E11, 0, 0, V=0, 29784.7, 100, LAMDA=1, 2, 0.1, 1.E-7, 2.E-7, 0, 20,
 DESIRE=-5000, 25000, 100, 1.E11, 1.5E11, 1.E9,
 IAA=418, IBB=2159, TOL2=-0.001, PERT2=0.002, ALF(1)=0
/
""",
    "e": """\
! Two stacked cases
&NBODY TB=1.E6, VMASS=100, R=7.E6, 0, 0, V=0, 7600, 0, NUMBOD=11, STEPS=10 /
&NBODY TB=2.E6 /
""",
}
DECKS["d"] = DECKS["d"].replace(", ALF(1)=0", "")  # ALF is 2-D only


def _round_trip(case):
    deck = export_case(case)
    again = import_text(deck.text, "exported.nml")
    assert again.messages() == []
    return deck, again


@pytest.mark.parametrize("name", sorted(DECKS))
def test_deck_case_deck_case_is_the_identity(name):
    first = import_text(DECKS[name], f"{name}.nml")
    assert first.messages() == []
    for imported in first.cases:
        deck, again = _round_trip(imported.case)
        assert deck.notes == []
        assert len(again.cases) == 1
        assert differences(case_data(imported.case), case_data(again.cases[0].case)) == []


@pytest.mark.parametrize("deck", sorted(p.name for p in (CASES / "decks").glob("*.nml")))
def test_the_example_decks_round_trip(deck):
    first = import_text((CASES / "decks" / deck).read_text(), deck)
    case = first.cases[0].case
    exported, again = _round_trip(case)
    assert exported.notes == []
    assert differences(case_data(case), case_data(again.cases[0].case)) == []
    # and the exported deck is itself a fixed point
    assert export_case(again.cases[0].case).text.split("\n", 3)[3] == exported.text.split("\n", 3)[3]


def test_the_stacked_decks_become_a_manual_sweep_and_two_cases():
    sweep = import_text(DECKS["b"], "b.nml").cases[0].case.sweep
    assert (sweep.scheme, sweep.parameter, sweep.quantities) == ("manual", "stage[1].isp", ("stage[1].isp", "target.r"))
    assert sweep.values == ((5050.0, 7.0528e11), (5100.0, 7.06e11))  # target.r kept, then changed (fig. 2)
    two = import_text(DECKS["e"], "e.nml").cases
    assert [c.case.inputs["stage[1].duration"] for c in two] == [1e6, 2e6]
    assert two[1].case.inputs["stage[1].mass"] == 100.0  # the second data set changes only TB


@pytest.mark.parametrize("case", [
    "example1_jupiter_rendezvous.yaml", "example1_jupiter_rendezvous_start.yaml", "example2_solar_probe.yaml",
    "example2_solar_probe_isp_sweep.yaml", "example3_jupiter_capture.yaml", "example3_jupiter_capture_level2.yaml"])
def test_hand_written_cases_round_trip_through_a_deck(case):
    original = load_case(CASES / case)
    exported, again = _round_trip(original)
    assert exported.notes == []
    assert differences(case_data(original), case_data(again.cases[0].case)) == []


def test_example4_engine_weights_are_reported_as_not_expressed():
    original = load_case(CASES / "example4_nuclear_shuttle.yaml")
    exported, again = _round_trip(original)
    why = "no NBODY input: NBODY folds the engine masses into STRUCT (l. 2531-2535)"
    assert exported.notes == [("vehicle.stages[1].engine_specific_weight", why),
                              ("vehicle.stages[2].engine_specific_weight", why)]
    assert "!   vehicle.stages[1].engine_specific_weight: " + why in exported.text
    assert differences(case_data(original), case_data(again.cases[0].case)) == [
        "inputs.stage[1].engine_specific_weight: 0.02 != 'missing'",
        "inputs.stage[2].engine_specific_weight: 0.3333333333333333 != 'missing'"]


def test_what_nbody_cannot_say_is_listed():
    text = (CASES / "example1_jupiter_rendezvous_start.yaml").read_text()
    text = text.replace("use: nbody-rk4", "use: dop853").replace(
        "    eref: 1.0e-4        # EREF, NBODY default; ERLIMT = 3 EREF = 3e-4, NBODY's default\n", "")
    text = text.replace("    erlimt: 3.0e-4      # ERLIMT, NBODY default\n", "")
    text = text.replace("    use: nbody-hybrid", "    use: scipy-root")
    exported = export_case(loads_case(text, "x.yaml"))
    assert exported.notes == [("model.integrator", "NBODY integrates with its RK4 only, not 'dop853'"),
                              ("level1.solver", "NBODY's level 1 is its hybrid search, not 'scipy-root'")]


def test_solar_system_cases_export_their_epoch_ephemeris_and_bodies():
    """The solar-system keys as NBODY's: DTOFFJ + TOFFT, EPHEM = T with NUMBOD = 1, departure,
    arrival (l. 1402-1408), and the perturbing bodies after the origin with XMASS."""
    from workbench.case import load_case
    from workbench.nbody_deck import export_case

    mars = export_case(load_case(CASES / "earth_mars_nbody_rendezvous.yaml"))
    assert " DTOFFJ=2.463688E6," in mars.text and " TOFFT=0.5," in mars.text  # 2033-04-01T00 TDB = JD 2463688.5
    assert " EPHEM=T," in mars.text and " NUMBOD=1, 11, 5," in mars.text
    assert any(k == "model.forces.n-body" for k, _ in mars.notes)  # EPHEM is two-body in NBODY
    jupiter = export_case(load_case(CASES / "earth_jupiter_soi_shift.yaml"))
    assert " NUMBOD=11, 1, 6," in jupiter.text and " XMASS=1," in jupiter.text and " KBODYS=3," in jupiter.text


def test_solar_system_decks_import_as_cases():
    """NBODY's EPHEM = T deck (NUMBOD = 1, departure, arrival; DTOFFJ + TOFFT) imports as an
    ephemeris start with the arrival targets on NBODY's own analytic ephemeris, and its
    perturbing bodies as the n-body force with NBODY's origin shifts; orbit elements (MODEI)
    as initial_state.elements and the orbit-element formulation."""
    from workbench import epochs

    mars = import_text(export_case(load_case(CASES / "earth_mars_nbody_rendezvous.yaml")).text, "m.nml")
    assert not mars.problems
    case = mars.cases[0].case
    assert case.initial_form == "ephemeris" and case.departure_body == "earth"
    assert case.level1.arrival.body == "mars" and case.level1.arrival.quantities == ("vx", "vy", "vz", "x", "y", "z")
    assert case.ephemeris.name == "nbody-table1"
    assert case.inputs["epoch"] == pytest.approx(epochs.parse("2033-04-01T00:00:00 TDB"), abs=1e-3)
    jupiter = import_text(export_case(load_case(CASES / "earth_jupiter_soi_shift.yaml")).text, "j.nml")
    assert not jupiter.problems
    force = next(f for f in jupiter.cases[0].case.forces if f.name == "n-body")
    assert force.options["bodies"] == ("sun", "jupiter") and force.options["origin_shifts"] is True
    deck = ("&INPUT NDEM=3, TB=1.E6, VMASS=1000., MODEI=1, E=0.2, OMEGA=0.3, NODE=0.4, INCL=0.5, MA=0.6, RECTUM=1.2E11,"
            " ETOL=0.02 /\n")
    el = import_text(deck, "e.nml")
    assert not el.problems
    c = el.cases[0].case
    assert c.initial_form == "elements" and c.formulation.name == "orbit-elements"
    assert c.formulation.options["e_tol"] == 0.02
    assert c.inputs["elements.node"] == pytest.approx(0.4, abs=1e-15)  # rad, as NBODY's NODE
