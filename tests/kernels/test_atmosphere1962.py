"""Tests of the 1962 U.S. Standard Atmosphere kernel (NBODY subroutine WICAO).

Sources of the reference numbers (all "published" values are from the tables of
U.S. Standard Atmosphere, 1962, U.S. Government Printing Office):

* GEOMETRIC rows (0, 11, 20, 32 km geometric): the standard's geometric-altitude
  tables. Below 51 km' the 1962 and 1976 standards are identical (same layers, same
  constants), so these rows are also the 1976 table rows.
* LAYER_BASES: the standard's layer table (base pressure of every layer, Table I of
  the standard, in mbar, converted here to Pa) and the tabulated densities at the
  same heights. These are the numbers reproduced in poliastro's COESA62 module
  (``data/coesa62.dat`` and the COESA62 docstring), which we checked against the
  standard's defining gradients.

Tolerances are physical: 0.001-0.05 K in temperature, 0.1 % in pressure and density
(the tables carry 5 significant figures; above 300 km the table and an exact integration
of the hydrostatic equation differ by up to 0.06 %), 0.01 m/s in speed of sound.
"""

import math

import numpy as np
import pytest

from workbench.kernels import atmosphere1962 as atm
from workbench.kernels.atmosphere1962 import R0, atmosphere, atmosphere_array


def z_of_h(h):
    """Geometric altitude (m) of geopotential altitude h (m'): Z = r0 H / (r0 - H)."""
    return R0 * h / (R0 - h)


# (Z m, T K, p Pa, rho kg/m^3, a m/s) -- 1962 standard geometric tables (== 1976 here).
GEOMETRIC = [
    (0.0, 288.150, 1.01325e5, 1.2250, 340.294),
    (11000.0, 216.774, 2.2700e4, 3.6480e-1, 295.154),
    (20000.0, 216.650, 5.5293e3, 8.8910e-2, 295.069),
    (32000.0, 228.490, 8.8906e2, 1.3555e-2, 303.02),
]

# (Z m, T_M K, p Pa, rho kg/m^3 or None) -- 1962 standard layer table. Below 90 km the
# bases are geopotential (11, 20, 32, 47, 52, 61, 79 km'); above, geometric.
LAYER_BASES = [
    (z_of_h(11000.0), 216.65, 2.2632e4, 3.6392e-1),
    (z_of_h(20000.0), 216.65, 5.47487e3, 8.8035e-2),
    (z_of_h(32000.0), 228.65, 8.68014e2, 1.3225e-2),
    (z_of_h(47000.0), 270.65, 1.10905e2, 1.4275e-3),
    (z_of_h(52000.0), 270.65, 5.90005e1, 7.5943e-4),
    (z_of_h(61000.0), 252.65, 1.82099e1, 2.5109e-4),
    (z_of_h(79000.0), 180.65, 1.0377, 2.001e-5),
    (90e3, 180.65, 1.6438e-1, 3.170e-6),
    (100e3, 210.65, 3.0075e-2, 4.974e-7),
    (110e3, 260.65, 7.3544e-3, 9.829e-8),
    (120e3, 360.65, 2.5217e-3, 2.436e-8),
    (150e3, 960.65, 5.0617e-4, 1.836e-9),
    (160e3, 1110.65, 3.6943e-4, 1.159e-9),
    (170e3, 1210.65, 2.7926e-4, 8.036e-10),
    (190e3, 1350.65, 1.6852e-4, 4.347e-10),
    (230e3, 1550.65, 6.9604e-5, 1.564e-10),
    (300e3, 1830.65, 1.8838e-5, 3.585e-11),
    (400e3, 2160.65, 4.0304e-6, 6.498e-12),
    (500e3, 2420.65, 1.0957e-6, 1.577e-12),
    (600e3, 2590.65, 3.4502e-7, 4.640e-13),
    (700e3, 2700.65, 1.1918e-7, 1.537e-13),
]


@pytest.mark.parametrize("z, t_ref, p_ref, rho_ref, a_ref", GEOMETRIC)
def test_geometric_table_rows(z, t_ref, p_ref, rho_ref, a_ref):
    t, p, rho, a = atmosphere(z)
    assert abs(t - t_ref) < 0.001  # K (table has 3 decimals)
    assert p == pytest.approx(p_ref, rel=1e-4)  # 0.01 %: 5 significant figures
    assert rho == pytest.approx(rho_ref, rel=1e-4)
    assert abs(a - a_ref) < 0.01  # m/s


@pytest.mark.parametrize("z, tm_ref, p_ref, rho_ref", LAYER_BASES)
def test_layer_table(z, tm_ref, p_ref, rho_ref):
    t, p, rho, _ = atmosphere(z)
    assert abs(t - tm_ref) < 0.001  # K: molecular-scale temperature is defining
    assert p == pytest.approx(p_ref, rel=1e-3)  # 0.1 %
    assert rho == pytest.approx(rho_ref, rel=1e-3)  # 0.1 %


def test_returns_molecular_scale_not_kinetic_temperature():
    # 1962 tables at 100 km: T_M = 210.65 K, kinetic T = 210.02 K; at 700 km
    # T_M = 2700.65 K, kinetic T = 1507.61 K. The kernel returns T_M (module docstring).
    assert abs(atmosphere(100e3)[0] - 210.65) < 1e-6
    assert abs(atmosphere(700e3)[0] - 2700.65) < 1e-6
    # Speed of sound above 90 km is the T_M formula (a convention for Mach number).
    a = atmosphere(150e3)[3]
    assert a == pytest.approx(math.sqrt(1.4 * 8314.32 * 960.65 / 28.9644), rel=1e-12)


def test_intermediate_altitudes_from_the_defining_layers():
    # 47, 51, 71, 86 km geometric are inside layers of the 1962 standard (its 1976
    # successor has boundaries near them; 1962 does not). T follows from the defining
    # gradients; p from the published base pressure of the layer and the standard's
    # power-law / isothermal formula (hydrostatic constant g0 M0/R* = 34.1632 K/km').
    gmr = 9.80665 * 28.9644 / 8314.32  # K/m'

    def h(z):
        return R0 * z / (R0 + z)

    # 47 km: layer 32 km' (228.65 K, +2.8 K/km', 868.014 Pa).
    t47 = 228.65 + 2.8e-3 * (h(47e3) - 32e3)
    p47 = 868.014 * (t47 / 228.65) ** (-gmr / 2.8e-3)
    # 51 km: isothermal layer 47 km' (270.65 K, 110.905 Pa).
    t51 = 270.65
    p51 = 110.905 * math.exp(-gmr * (h(51e3) - 47e3) / 270.65)
    # 71 km: layer 61 km' (252.65 K, -4.0 K/km', 18.2099 Pa).
    t71 = 252.65 - 4.0e-3 * (h(71e3) - 61e3)
    p71 = 18.2099 * (t71 / 252.65) ** (gmr / 4.0e-3)
    # 86 km: isothermal layer 79 km' (180.65 K, 1.0377 Pa).
    t86 = 180.65
    p86 = 1.0377 * math.exp(-gmr * (h(86e3) - 79e3) / 180.65)
    for z, t_ref, p_ref in [(47e3, t47, p47), (51e3, t51, p51), (71e3, t71, p71),
                            (86e3, t86, p86)]:
        t, p, rho, _ = atmosphere(z)
        assert abs(t - t_ref) < 0.001, z  # K
        assert p == pytest.approx(p_ref, rel=1e-3), z  # 0.1 %
        assert rho == pytest.approx(p * 28.9644 / (8314.32 * t), rel=1e-12)
    assert abs(t47 - 269.684) < 0.001 and abs(t71 - 215.787) < 0.001


def _boundaries():
    lower = [z_of_h(hb) for hb in atm._H_LOW[1:]] + [atm.Z_90]
    upper = list(atm._Z_UP[1:])
    return lower + upper


@pytest.mark.parametrize("zb", _boundaries())
def test_continuity_at_layer_boundaries(zb):
    eps = 1e-6 * max(1.0, zb * 1e-6)  # m; a few micrometres around the boundary
    below, above = atmosphere(zb - eps), atmosphere(zb + eps)
    assert abs(below[0] - above[0]) < 1e-6  # K
    assert below[1] == pytest.approx(above[1], rel=1e-9)  # p
    assert below[2] == pytest.approx(above[2], rel=1e-9)  # rho


def test_pressure_decreases_monotonically():
    z = np.linspace(-5000.0, 700e3, 20001)
    _, p, rho, _ = atmosphere_array(z)
    assert np.all(np.diff(p) < 0.0)
    assert np.all(rho > 0.0)


def test_below_sea_level_extrapolates_first_layer():
    z = -5000.0
    h = R0 * z / (R0 + z)
    t, p, rho, _ = atmosphere(z)
    assert abs(t - (288.15 - 6.5e-3 * h)) < 1e-9  # 320.676 K
    assert abs(t - 320.676) < 0.001
    assert p == pytest.approx(101325.0 * (t / 288.15) ** (-9.80665 * 28.9644 / 8314.32 / -6.5e-3),
                              rel=1e-12)
    assert all(math.isnan(v) for v in atmosphere(-5000.1))


def test_above_700_km_is_vacuum():
    t, p, rho, a = atmosphere(700e3 + 1.0)
    assert p == 0.0 and rho == 0.0
    assert abs(t - 2700.65) < 1e-9 and a > 0.0


def test_vectorised_wrapper_matches_kernel_and_keeps_shape():
    z = np.array([[0.0, 11e3, 86e3], [100e3, 450e3, 700e3]])
    t, p, rho, a = atmosphere_array(z)
    assert t.shape == z.shape
    for idx in np.ndindex(z.shape):
        assert (t[idx], p[idx], rho[idx], a[idx]) == atmosphere(z[idx])
    scalar = atmosphere_array(5000.0)
    assert scalar[0].shape == () and float(scalar[1]) == atmosphere(5000.0)[1]
    with pytest.raises(ValueError, match="-5000"):
        atmosphere_array([0.0, -6000.0])
