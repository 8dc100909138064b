"""The COMMON map: Tables II and III (TN D-7543 l. 3159-3544; inventory sec. 2) against the
quantity catalogue, the one source of the location -> quantity table."""

import pytest

from workbench import quantities as Q
from workbench.nbody_deck import locations as L
from workbench.nbody_deck import table3
from workbench.nbody_deck.variables import BY_NAME, VARIABLES

# Table II (l. 3159-3192): (FORTRAN name, locations, the use it is listed for)
TABLE_II = [
    ("TB", range(1, 11), "IA"), ("ELEV", [48], "IA"), ("PS", [343], "IA"), ("DPS", [344], "IA"),
    ("KAPPA", [345], "IA"), ("DKAPPA", [346], "IA"), ("LAMDA", range(347, 354), "IA"),
    ("PFLOW", range(383, 393), "IA"), ("POWER", [397], "IA"), ("TW", range(408, 418), "IA"),
    ("VB1", [429], "IA"), ("VB2", [430], "IA"), ("ALFCOE", range(1458, 1507), "IA"),
    ("V", [2161, 2163, 2165], "IA"), ("R", [2167, 2169, 2171], "IA"),
    ("ORBELS", range(447, 453), "IB"), ("ENERGY", [462], "IB"), ("PATH", [479], "IB"), ("RADIUS", [480], "IB"),
    ("THETA", [485], "IB"), ("TRU", [486], "IB"), ("X", [487], "IB"), ("Y", [488], "IB"), ("Z", [489], "IB"),
    ("VX", [490], "IB"), ("VY", [491], "IB"), ("VZ", [492], "IB"), ("VEL", [493], "IB"),
]
# Table II entries with no quantity of the case format yet, and why
NOT_SUPPORTED = {
    "ALFCOE": "the words of the thrust-angle table are not level-1 unknowns of the case format",
    "ORBELS": "no orbit-element outputs yet",
    "TRU": "no true-anomaly output yet",
}


@pytest.mark.parametrize("name,locations,use", TABLE_II)
def test_every_table_ii_entry_maps_to_a_quantity_or_is_listed_as_not_supported(name, locations, use):
    for loc in locations:
        assert table3.word(loc).name == name  # Table III agrees with Table II
        if name in NOT_SUPPORTED:
            with pytest.raises(L.LocationError, match="names no supported quantity"):
                L.quantity_at(loc, use)
        else:
            q = Q.get(L.quantity_at(loc, use))  # exists in the catalogue, of a kind the use takes
            assert q.kind in L.USES[use]


def test_how_many_table_ii_locations_map():
    supported = sum(len(list(locs)) for name, locs, _ in TABLE_II if name not in NOT_SUPPORTED)
    total = sum(len(list(locs)) for _, locs, _ in TABLE_II)
    # X: TB 10 + ELEV + PS, DPS, KAPPA, DKAPPA 4 + LAMDA 7 + PFLOW 10 + POWER + TW 10 + VB1, VB2 2
    # + V 3 + R 3 = 51 of 100 (ALFCOE's 49 words are not); Y: ENERGY, PATH, RADIUS, THETA,
    # X, Y, Z, VX, VY, VZ, VEL = 11 of 18 (ORBELS' 6 and TRU are not)
    assert (supported, total) == (51 + 11, 100 + 18)


def test_the_locations_the_examples_use():
    """IA/IB/IAA/IBB/LOOKX of the four decks (l. 1663, 1855-1860, 2242-2243, 2579-2580)."""
    expect = {(343, "IA"): "psi0", (344, "IA"): "psi_dot0", (345, "IA"): "kappa0", (429, "IA"): "launch.speed",
              (2, "IA"): "stage[2].duration", (480, "IB"): "r", (1255, "IB"): "r", (493, "IB"): "v",
              (479, "IB"): "gamma", (363, "IB"): "primer_over_lambda_m.x", (364, "IB"): "primer_over_lambda_m.y",
              (1263, "IB"): "altitude", (418, "IAA"): "stage[1].isp", (48, "IAA"): "earth_fixed.elevation",
              (1, "IAA"): "stage[1].duration", (437, "IBB"): "payload_ratio", (479, "LOOKX"): "gamma",
              (2159, "IBB"): "mass"}
    for (loc, use), name in expect.items():
        assert L.quantity_at(loc, use) == name
    assert L.quantity_at(867, "IAA", ("r", "v", "gamma", "theta")) == "target.v"  # DESIRE(2)


def test_every_catalogue_location_is_the_table_iii_word_of_the_same_name():
    """152 COMMON words name a quantity (DTOFFJ, 11: the departure epoch); each quantity exists and its catalogue entry names
    the FORTRAN variable Table III puts at that location."""
    assert len(L.BY_LOCATION) == 152
    for loc, name in L.BY_LOCATION.items():
        Q.get(name)
        assert table3.word(loc).name == L.FORTRAN_NAME[loc], (loc, name)


def test_shared_words_resolve_to_the_first_quantity():
    assert L.SHARED == {**{398 + i: [f"stage[{i + 1}].mass", f"stage[{i + 1}].mass_drop"] for i in range(10)},
                        464: ["launch.circular_speed", "spiral.circular_speed"], 2159: ["mass", "final_mass"]}


def test_input_variables_and_their_quantities_agree_on_the_location():
    """Every one-to-one input variable's Table III location addresses its own quantity."""
    checked = 0
    for var in VARIABLES:
        if var.quantity and var.location:
            assert L.quantity_at(var.location, "IA") == var.quantity, var.name
            checked += 1
    assert checked == 24  # POWER, BOOSTM, KE, STRUCT, ALFPOW, BE, DE, VB1, RRAT1, VJET1, K1, VB2, RRAT2,
    # VC2, VJET2, K2, ECC2, LAT, LONG, ALT0, VEL0, ELEV, AZI, TKICK


def test_wrong_kind_and_unknown_locations_explain_themselves():
    with pytest.raises(L.LocationError) as exc:
        L.quantity_at(480, "IA")
    assert str(exc.value) == "location 480 (RADIUS) is 'r', a trajectory quantity, but IA takes an input"
    with pytest.raises(L.LocationError) as exc:
        L.quantity_at(5000, "IB")
    assert str(exc.value) == ("location 5000 (outside COMMON: Table III runs from 1 to 2758) names no supported "
                              "quantity; IB takes a trajectory quantity or a vehicle quantity (`workbench "
                              "quantities` lists them with their COMMON locations)")
    with pytest.raises(L.LocationError, match=r"DESIRE\(3\), but the case has 2 level-1 end condition"):
        L.quantity_at(868, "IAA", ("r", "v"))


def test_variables_have_table_iii_locations():
    missing = [v.name for v in VARIABLES if v.location is None]
    # the orbit elements of MODEI -1 and 1 are not in Table III (l. 1377-1383)
    assert missing == ["E", "OMEGA", "NODE", "INCL", "MA", "RECTUM"]
    assert BY_NAME["ERLIMT"].location == 142  # spelled ERLMT in Table III (l. 3296)
