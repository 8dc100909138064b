"""The deck reader: NAMELIST groups, values read by f90nml, each assignment with its line."""

from workbench.nbody_deck import namelist


def test_groups_values_lines_and_title():
    deck = namelist.read(
        "! Title\n! reference\n&NBODY\n TB=4.32E7  ! mission time\n R=1.49597893D11, 0, 0,\n"
        " DESIRE=7.778E11, 13050, 5*0, WEIGHT(3)=365, PFLOW(2)=140, 150, IA=343, , 2\n"
        " COAST=T, OPTA=.FALSE.\n/\n$INPUT TB=1 $END\n", "d.nml")
    assert deck.title == ("Title", "reference")
    assert [(ds.group, ds.line) for ds in deck.data_sets] == [("NBODY", 3), ("INPUT", 9)]
    got = {a.name: (a.start, a.values, a.line) for a in deck.data_sets[0].assignments}
    assert got == {
        "TB": (1, (43200000.0,), 4),
        "R": (1, (149597893000.0, 0, 0), 5),  # D exponent
        "DESIRE": (1, (777800000000.0, 13050, 0, 0, 0, 0, 0), 6),  # repeat count 5*0
        "WEIGHT": (3, (365,), 6),  # a subscript starts at that element
        "PFLOW": (2, (140, 150), 6),  # and, as in Fortran, fills the ones after it
        "IA": (1, (343, None, 2), 6),  # a skipped element keeps its value
        "COAST": (1, (True,), 7),
        "OPTA": (1, (False,), 7),
    }
    assert deck.problems == ()


def test_the_manual_s_printed_form_without_groups_reads_as_one_data_set():
    deck = namelist.read("TB=4.32E7  ! mission time\nNOPT=2\n")
    assert [(a.name, a.values, a.line) for a in deck.data_sets[0].assignments] == [
        ("TB", (43200000.0,), 1), ("NOPT", (2,), 2)]


def test_quoted_strings_are_values_and_comment_marks_inside_them_are_text():
    deck = namelist.read("&G LBODY='EARTH ! not a comment', ISP='fast' /\n")
    assert [(a.name, a.values) for a in deck.data_sets[0].assignments] == [
        ("LBODY", ("EARTH ! not a comment",)), ("ISP", ("fast",))]


def test_unreadable_items_are_problems_with_their_lines():
    deck = namelist.read("&G\n TB=1.0\n A(1,2)=3\n B=-\n/\n", "d.nml")
    assert [p.text("d.nml") for p in deck.problems] == [
        "d.nml:3: A(1,2): expected one whole-number subscript, as in WEIGHT(3)=365",
        "d.nml:4: B: cannot read the value '-' (not a Fortran constant)"]
    assert [a.name for a in deck.data_sets[0].assignments] == ["TB"]
