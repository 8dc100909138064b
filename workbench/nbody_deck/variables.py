"""The NAMELIST input variables of NBODY's input section (TN D-7543, l. 1265-1544), as data.

Each :class:`Var` gives the FORTRAN type (l. 1265: floating point unless noted; IA, IB,
IAA, IBB, LOOKX, LOOKSW, NBVP, NSWEEP and the other I-N names are integers), the number
of elements, NBODY's default (l. 1265: 0 or F unless noted), the manual lines, and for
the variables that map one to one onto a case-file key the key path and the quantity
that gives its unit. Variables that need more than a key (the stage arrays, NOPT, the
COMMON locations IA ... NSWEEP, the costate sets, the interrupts) are converted by
:mod:`workbench.nbody_deck.importer`; those the case format cannot express yet carry the
reason in ``unsupported`` and are listed as unconverted when a deck sets them to anything
but their default.

The COMMON location of each variable is Table III's (:mod:`workbench.nbody_deck.table3`).
"""

from __future__ import annotations

from typing import NamedTuple

from . import table3

DAY = 86400.0


class Var(NamedTuple):
    name: str
    type: str  # "real", "int" or "logical"
    size: int = 1  # elements; 1 for a scalar
    default: object = 0  # NBODY's default of every element (a tuple: element by element)
    lines: str = ""  # manual lines
    key: tuple[str, ...] = ()  # case-file key path (one-to-one variables)
    quantity: str = ""  # the input quantity behind the key (its unit is the deck's unit)
    unit: str = ""  # the deck's unit where no quantity says it
    unsupported: str = ""  # why the case format cannot express a non-default value

    @property
    def location(self) -> int | None:
        """Table III's absolute COMMON location of the first element."""
        try:
            return table3.by_name(_TABLE_III_SPELLING.get(self.name, self.name)).location
        except KeyError:
            return None

    def default_at(self, index: int):
        """NBODY's default of element ``index`` (1-based)."""
        if isinstance(self.default, tuple):
            return self.default[index - 1] if index <= len(self.default) else 0
        return self.default


_TABLE_III_SPELLING = {"ERLIMT": "ERLMT"}  # Table III, l. 3296
_E = ("vehicle", "electric")
_L = ("vehicle", "launch")
_C = ("vehicle", "capture")
_EF = ("initial_state", "earth_fixed")
_I = ("model", "integrator")

VARIABLES: tuple[Var, ...] = (
    # --- 1.1 solar system and physical model (l. 1265-1290, 1402-1408) ---
    Var("NDEM", "int", default=2, lines="1267-1268", key=("model", "dimensions")),
    Var("NUMBOD", "int", 7, (1, 0, 0, 0, 0, 0, 0), "1272-1281"),
    Var("OBLATE", "logical", default=False, lines="1285-1286"),
    Var("ROTATE", "logical", default=False, lines="1287-1288"),
    Var("EPHEM", "logical", default=False, lines="1402-1408"),
    # --- 1.2 vehicle (l. 1294-1329) ---
    Var("VMASS", "real", 10, (1,) + (0,) * 9, "1296-1299", unit="kg"),
    Var("ISP", "real", 10, lines="1300", unit="s"),
    Var("TB", "real", 10, lines="1301-1302", unit="s"),
    Var("NOPT", "int", 10, lines="1303, 1412"),
    Var("PFLOW", "real", 10, lines="1304-1307", unit="kg/s"),
    Var("TW", "real", 10, lines="1304-1307", unit="1"),
    Var("POWER", "real", lines="1304-1307", key=_E + ("power",), quantity="electric.power"),
    Var("BOOSTM", "real", lines="1319", key=_E + ("reference_mass",), quantity="electric.reference_mass"),
    Var("SOLAR", "logical", default=False, lines="1308-1309", key=_E + ("solar",)),
    Var("KE", "real", lines="1310", quantity="vehicle.tankage_factor"),
    Var("STRUCT", "real", lines="1311", quantity="vehicle.structure_factor"),
    Var("ALFPOW", "real", lines="1312", key=_E + ("alpha_ps",), quantity="electric.alpha_ps"),
    Var("BE", "real", default=0.75, lines="1313", key=_E + ("efficiency", "b"), quantity="electric.efficiency_b"),
    Var("DE", "real", default=14350.0, lines="1313", key=_E + ("efficiency", "d"),
        quantity="electric.efficiency_d"),
    Var("DISPO", "logical", default=False, lines="1314-1315", key=_E + ("jettison",)),
    Var("REFA", "real", 10, lines="1323", unit="m^2"),
    Var("AEXIT", "real", 10, lines="1324", unit="m^2"),
    Var("CD0C", "real", 49, lines="1325"),
    Var("CDIC", "real", 49, lines="1326"),
    Var("CLC", "real", 49, lines="1327-1329"),
    # --- 1.3-1.5 analytic spiral, launch and capture (l. 1331-1357) ---
    Var("SPIR", "logical", default=False, lines="1335"),
    Var("VC1", "real", lines="1336, 1344", unit="m/s"),
    Var("VB1", "real", lines="1342", key=_L + ("speed",), quantity="launch.speed"),
    Var("RRAT1", "real", lines="1343", key=_L + ("soi_ratio",), quantity="launch.soi_ratio"),
    Var("VJET1", "real", lines="1345", key=_L + ("exhaust_speed",), quantity="launch.exhaust_speed"),
    Var("K1", "real", lines="1345", key=_L + ("k",), quantity="launch.k"),
    Var("VB2", "real", lines="1351-1352", key=_C + ("speed",), quantity="capture.speed"),
    Var("RRAT2", "real", lines="1353", key=_C + ("soi_ratio",), quantity="capture.soi_ratio"),
    Var("VC2", "real", lines="1354", key=_C + ("circular_speed",), quantity="capture.circular_speed"),
    Var("VJET2", "real", lines="1355", key=_C + ("exhaust_speed",), quantity="capture.exhaust_speed"),
    Var("K2", "real", lines="1356", key=_C + ("tankage_factor",), quantity="capture.tankage_factor"),
    Var("ECC2", "real", lines="1357", key=_C + ("eccentricity",), quantity="capture.eccentricity"),
    # --- 1.6 departure time (l. 1359-1364): only the ephemeris uses it ---
    Var("DTOFFJ", "real", default=2440000.0, lines="1363"),
    Var("TOFFT", "real", lines="1364"),
    # --- 1.7 initial state (l. 1366-1408) ---
    Var("R", "real", 3, lines="1372", unit="m"),
    Var("V", "real", 3, lines="1373", unit="m/s"),
    Var("E", "real", lines="1377"),
    Var("OMEGA", "real", lines="1378"),
    Var("NODE", "real", lines="1379"),
    Var("INCL", "real", lines="1380"),
    Var("MA", "real", lines="1381"),
    Var("RECTUM", "real", lines="1383"),
    Var("LAT", "real", lines="1387", key=_EF + ("latitude",), quantity="earth_fixed.latitude"),
    Var("LONG", "real", lines="1389", key=_EF + ("longitude",), quantity="earth_fixed.longitude"),
    Var("ALT0", "real", lines="1391", key=_EF + ("altitude",), quantity="earth_fixed.altitude"),
    Var("VEL0", "real", lines="1393", key=_EF + ("speed",), quantity="earth_fixed.speed"),
    Var("ELEV", "real", lines="1395", key=_EF + ("elevation",), quantity="earth_fixed.elevation"),
    Var("AZI", "real", lines="1397", key=_EF + ("azimuth",), quantity="earth_fixed.azimuth"),
    Var("TKICK", "real", lines="1399-1400", key=_EF + ("vertical_rise",), quantity="earth_fixed.vertical_rise"),
    # --- 1.8 thrust programs (l. 1410-1441) ---
    Var("ALFCOE", "real", 49, lines="1416"),
    Var("ALPHAC", "logical", default=False, lines="1418-1419"),
    Var("BETA", "real", lines="1420", unit="deg"),
    Var("COAST", "logical", default=True, lines="1426-1427"),
    Var("KBODYS", "int", default=1, lines="1428"),
    Var("LAMDA", "real", 7, lines="1429"),
    Var("PS", "real", lines="1433", unit="deg"),
    Var("DPS", "real", lines="1434", unit="deg/s"),
    Var("KAPPA", "real", lines="1435", unit="1"),
    Var("DKAPPA", "real", lines="1436", unit="1/s"),
    Var("LAM", "real", default=1.0, lines="1437", unit="kg s/m"),
    Var("ALF", "real", 5, lines="1441", unit="deg"),
    # --- 1.9 integration (l. 1443-1458) ---
    Var("MODEI", "int", default=2, lines="1447-1452"),
    Var("EREF", "real", default=1e-4, lines="1456", key=_I + ("eref",)),
    Var("ERLIMT", "real", default=3e-4, lines="1457", key=_I + ("erlimt",)),
    Var("STEP", "real", 10, lines="1458", unit="s"),
    # --- 1.10 output (l. 1460-1470) ---
    Var("STEPS", "int", lines="1465", key=("output", "steps")),
    Var("DELMAX", "real", default=50 * DAY, lines="1466", key=("output", "interval"), unit="s"),
    Var("NOUT", "int", 5, (1, 0, 0, 0, 0), "1468-1470", unsupported="the workbench prints the first and the "
        "last trajectory in full (NOUT's default); other runs cannot be chosen"),
    # --- 1.11 interrupts (l. 1472-1487) ---
    Var("LOOKX", "int", 5, lines="1476"),
    Var("XLOOK", "real", 5, lines="1477"),
    Var("ENDX", "int", 5, lines="1478-1480"),
    Var("LOOKSW", "int", 5, lines="1484"),
    Var("SWLOOK", "real", 5, lines="1485"),
    # --- 1.12 level 1 (l. 1489-1512) ---
    Var("IA", "int", 10, lines="1493"),
    Var("IB", "int", 10, lines="1494"),
    Var("DESIRE", "real", 10, lines="1496"),
    Var("WEIGHT", "real", 10, lines="1497"),
    Var("TOLER", "real", default=1e-4, lines="1498", key=("level1", "tolerance")),
    Var("ERSTAR", "real", default=1.0, lines="1499", key=("level1", "erstar")),
    Var("NBVP", "int", lines="1500"),
    Var("MAXNUM", "int", default=500, lines="1501, 1521", key=("level1", "maxnum")),
    Var("TSKIP", "real", 2, lines="1505", unsupported="ignoring engine switches in a time interval is not "
        "available yet"),
    Var("OPTA", "logical", default=False, lines="1509"),
    Var("OPTC", "logical", default=False, lines="1510"),
    Var("OPTVB1", "logical", default=False, lines="1511"),
    Var("OPTVB2", "logical", default=False, lines="1512"),
    # --- 1.13 level 2 (l. 1514-1522) ---
    Var("IAA", "int", 10, lines="1518, 1532"),
    Var("IBB", "int", default=437, lines="1519"),
    Var("TOL2", "real", default=0.001, lines="1520", key=("level2", "tolerance")),
    Var("PERT2", "real", 10, (0.001,) * 10, "1522"),
    # --- 1.14 sweeps (l. 1524-1544) ---
    Var("NSWEEP", "int", lines="1528"),
    Var("SVALUE", "real", 10, lines="1533, 1539"),
    Var("MAXPTS", "int", default=2, lines="1534", key=("sweep", "fit_points")),
    Var("MORDER", "int", default=1, lines="1204", key=("sweep", "fit_order")),
    # --- Table III controls the input section does not list (inventory sec. 1.15) ---
    Var("ERRBAR", "real", default=0.1, lines="1202, 3446", key=("sweep", "target_error")),
    Var("STPMX", "int", default=100000, lines="3297", key=_I + ("max_steps",)),
    Var("RECALL", "logical", default=False, lines="3239", unsupported="recalling saved data for later cases "
        "is not available"),
    Var("XMASS", "real", default=1.0, lines="3470"),
    Var("ETOL", "real", lines="3288"),
    Var("DEBUG", "logical", default=False, lines="3250", unsupported="NBODY's debug printout has no counterpart"),
    Var("NBUG", "int", 5, lines="3247", unsupported="NBODY's debug printout has no counterpart"),
    Var("STEP1", "int", lines="3248", unsupported="NBODY's debug printout has no counterpart"),
    Var("STEP2", "int", lines="3249", unsupported="NBODY's debug printout has no counterpart"),
)

BY_NAME = {v.name: v for v in VARIABLES}
# names the OCR of the manual garbles in decks as printed (inventory sec. 0 and 1.7)
OCR_NAMES = {"ALTO": "ALT0", "L00KX": "LOOKX", "CCAST": "COAST", "CGAST": "COAST", "PFLCW": "PFLOW",
             "NBODYS": "KBODYS", "IBR": "IBB", "IER": "IBB", "RMAS": "RMASS"}
# index 1-11 of NUMBOD (l. 1274-1276) -> the body names of the point-mass force (Table I)
BODIES = ("sun", "mercury", "venus", "earth-moon", "mars", "jupiter", "saturn", "uranus", "neptune",
          "pluto", "earth")
