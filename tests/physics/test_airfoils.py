"""Airfoil tables and lookup (rotor_env/physics/airfoils.py, data/airfoils/*.csv, scripts/make_airfoil_tables.py).

Published values the tables are checked against (sources also in docs/airfoils.md):
* thin-airfoil theory, lift slope 2π/rad, with the Prandtl–Glauert factor 1/√(1 − M²);
* Leishman & Beddoes (1989) NACA 0012 separation angles α_1 = 15.25, 12.5, 10.5, 8.5, 5.6° at
  M = 0.3…0.7, and their NACA 0012 normal-force slope 0.113/deg at M = 0.3;
* Sheldahl & Klimas, SAND80-2114 (1981), NACA 0012 post-stall and reverse-flow c_l, c_d;
* Sheldahl & Klimas NACA 0012 drag at Re = 5e6: c_d(12°) − c_d(0°) = 0.0130 − 0.0064;
* Korn's equation (κ_A = 0.87, t/c = 0.12): M_dd = 0.75 at c_l = 0 (published NACA 0012: 0.75–0.80);
* Abbott & von Doenhoff / NACA Report 824, NACA 23012: α_0 ≈ −1.2°, c_m,c/4 ≈ −0.01;
* flat plate normal to the flow: centre of pressure at mid-chord, so c_m,c/4 = −c_n/4.
"""

from __future__ import annotations

import importlib.util
import math
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

from rotor_env.config import ConfigError, known_airfoils, load_preset
from rotor_env.physics.airfoils import (
    AirfoilTable,
    load_airfoil,
    load_packed,
    lookup,
    lookup_numpy,
    pack_airfoils,
    stall_onset,
    stall_onset_numpy,
    write_airfoil,
)

ROOT = Path(__file__).resolve().parents[2]
LB_MACH = (0.3, 0.4, 0.5, 0.6, 0.7)
LB_ALPHA1_DEG = (15.25, 12.5, 10.5, 8.5, 5.6)
NAMES = ("naca0012", "naca23012")


@pytest.fixture(scope="module")
def tables() -> dict[str, AirfoilTable]:
    return {n: load_airfoil(n) for n in NAMES}


@pytest.fixture(scope="module")
def packed(tables):
    return pack_airfoils([tables[n] for n in NAMES])


def _cl(packed, name, alpha_deg, mach):
    return lookup_numpy(packed, packed.index(name), np.deg2rad(alpha_deg), mach)[0]


def _col(t: AirfoilTable, mach: float) -> int:
    j = int(np.argmin(np.abs(t.mach - mach)))
    assert abs(t.mach[j] - mach) < 1e-12
    return j


# --------------------------------------------------------------------------------------------------
# Shipped data
# --------------------------------------------------------------------------------------------------


def test_shipped_tables_are_the_presets_airfoils(tables):
    assert known_airfoils() == set(NAMES)  # the placeholders are gone, the real tables are found
    for preset in ("mi8_v1", "light_3blade", "hingeless_6blade"):
        p = load_preset(preset)
        assert set(p.blade.airfoil) <= set(NAMES)
    for t in tables.values():
        assert "Sheldahl" in t.source and "Leishman" in t.source
        assert t.mach[0] == 0.0 and t.mach[-1] == 1.0  # advancing tip M ≈ 0.90–0.96 is inside


def test_lift_slope_m03_against_thin_airfoil_and_prandtl_glauert(packed):
    # secant over ±1° about the zero-lift angle at M = 0.3
    beta = math.sqrt(1.0 - 0.3 ** 2)
    for name, alpha0 in (("naca0012", 0.0), ("naca23012", -1.2)):
        slope = (_cl(packed, name, alpha0 + 1.0, 0.3) - _cl(packed, name, alpha0 - 1.0, 0.3)) / 2.0
        thin = 2.0 * math.pi / beta * math.pi / 180.0   # 0.1150/deg
        assert slope == pytest.approx(thin, rel=0.03)   # thickness/viscous loss of a real section ≤ 3 %
        assert slope == pytest.approx(0.113, rel=0.015)  # L–B NACA 0012 C_Nα at M = 0.3
        assert abs(_cl(packed, name, alpha0, 0.3)) < 2e-3  # zero-lift angle (A&vD: 0 and −1.2°)


def test_lift_slope_follows_prandtl_glauert_then_falls(packed):
    def slope(m):
        return (_cl(packed, "naca0012", 1.0, m) - _cl(packed, "naca0012", -1.0, m)) / 2.0

    s0 = slope(0.0)
    for m in (0.3, 0.5, 0.6, 0.7, 0.75, 0.8):
        assert slope(m) / s0 == pytest.approx(1.0 / math.sqrt(1.0 - m * m), rel=0.02), m
    assert slope(0.85) < slope(0.8) and slope(0.9) < slope(0.85) and slope(1.0) < slope(0.9)


def test_alpha_crit_is_the_leishman_beddoes_value(tables, packed):
    t = tables["naca0012"]
    i = packed.index("naca0012")
    for m, a1 in zip(LB_MACH, LB_ALPHA1_DEG, strict=True):
        assert t.alpha_crit_deg[_col(t, m)] == pytest.approx(a1, abs=0.1)
        assert math.degrees(stall_onset(packed.alpha_crit_rad, packed.mach, i, m)) == pytest.approx(a1, abs=0.1)
        assert math.degrees(stall_onset(packed.alpha_crit_neg_rad, packed.mach, i, m)) == pytest.approx(-a1,
                                                                                                     abs=0.1)
    # low Mach held near 15–16° (documented), linear in Mach between grid values, held beyond the grid
    assert 15.0 <= t.alpha_crit_deg[0] <= 16.5
    mid = math.degrees(stall_onset(packed.alpha_crit_rad, packed.mach, i, 0.35))
    assert mid == pytest.approx(0.5 * (15.25 + 12.5), abs=1e-9)
    assert math.degrees(stall_onset(packed.alpha_crit_rad, packed.mach, i, 1.15)) == pytest.approx(5.6, abs=1e-9)
    assert stall_onset(packed.alpha_crit_rad, packed.mach, i, -0.1) == packed.alpha_crit_rad[i, 0]
    m = np.linspace(-0.1, 1.2, 57)
    ref = [stall_onset(packed.alpha_crit_rad, packed.mach, i, x) for x in m]
    np.testing.assert_allclose(stall_onset_numpy(packed, i, m), ref, rtol=0, atol=1e-15)
    ref = [stall_onset(packed.alpha_crit_neg_rad, packed.mach, i, x) for x in m]
    np.testing.assert_allclose(stall_onset_numpy(packed, i, m, negative=True), ref, rtol=0, atol=1e-15)


@pytest.mark.parametrize("name", NAMES)
def test_cl_peaks_at_alpha_crit_then_drops(tables, packed, name):
    t = tables[name]
    for m in LB_MACH:
        j = _col(t, m)
        for ac, sgn in ((t.alpha_crit_deg[j], 1.0), (t.alpha_crit_neg_deg[j], -1.0)):
            a = ac + sgn * np.arange(-4.0, 4.0, 0.05)
            cl = sgn * _cl(packed, name, a, m)
            peak = a[np.argmax(cl)]
            assert abs(peak - ac) <= 0.5, (m, ac, peak)  # table nodes are 0.5° apart here
            cl_max = cl.max()
            after = sgn * _cl(packed, name, ac + sgn * 3.0, m)
            assert after < 0.8 * cl_max, (m, ac, cl_max, after)  # a fast drop, not a plateau


def test_high_lift_section_has_higher_cl_max_at_low_mach(packed):
    a = np.arange(0.0, 25.0, 0.05)
    for m in (0.0, 0.2, 0.3, 0.4):
        assert _cl(packed, "naca23012", a, m).max() > 1.05 * _cl(packed, "naca0012", a, m).max()


@pytest.mark.parametrize("name", NAMES)
def test_sheldahl_klimas_post_stall(tables, name):
    # SAND80-2114 NACA 0012, Reynolds-independent above 27°: c_l(45°) = 1.050, c_d(90°) = 1.800,
    # c_l(135°) = −0.930, c_d(135°) = 1.085; the tables reproduce the nodes (±0.005, the M ≥ 0.7 wave
    # drag fades out by 60° and is zero there)
    t = tables[name]
    i = {a: int(np.flatnonzero(np.isclose(t.alpha_deg, a))[0]) for a in (45.0, -45.0, 90.0, -90.0, 135.0)}
    for j in range(t.n_mach):
        assert t.cl[j, i[45.0]] == pytest.approx(1.050, abs=0.005)
        assert t.cl[j, i[-45.0]] == pytest.approx(-1.050, abs=0.005)
        assert t.cd[j, i[90.0]] == pytest.approx(1.800, abs=0.005)
        assert t.cd[j, i[-90.0]] == pytest.approx(1.800, abs=0.005)
        assert t.cl[j, i[135.0]] == pytest.approx(-0.930, abs=0.005)
        assert t.cd[j, i[135.0]] == pytest.approx(1.085, abs=0.005)
        # flat plate normal to the flow: centre of pressure at mid-chord, c_m,c/4 = −c_n/4
        cn90 = t.cd[j, i[90.0]]  # c_n = c_l cos α + c_d sin α = c_d at 90°
        assert t.cm[j, i[90.0]] == pytest.approx(-0.25 * cn90, abs=0.01)


def test_reverse_flow_is_a_flat_plate_trailing_edge_first(tables, packed):
    t = tables["naca0012"]
    j = _col(t, 0.2)
    for m in (0.0, 0.2):
        cl_below = _cl(packed, "naca0012", 178.0, m)   # just short of 180°: negative lift
        cl_above = _cl(packed, "naca0012", -178.0, m)  # just past it (wrapped): positive lift
        assert cl_below < 0.0 < cl_above
        slope = (cl_above - cl_below) / 4.0
        # same sign as forward flow; thin-airfoil flat plate 2π/rad = 0.110/deg, S&K secant 175°→180°
        # 0.66/5 = 0.132/deg: the table lies within 25 % of the S&K secant
        assert slope == pytest.approx(0.132, rel=0.25)
    i170 = int(np.flatnonzero(np.isclose(t.alpha_deg, 170.0))[0])
    assert t.cl[j, i170] == pytest.approx(-0.85, abs=0.005)      # S&K reverse-flow stall, TE first
    assert t.cl[j, -1 - i170] == pytest.approx(0.85, abs=0.005)
    # attached reverse flow: aerodynamic centre at the quarter chord from the leading (trailing) edge,
    # i.e. 0.75 c: c_m,c/4 = −0.5 c_n
    a = np.deg2rad(178.0)
    cl, cd, cm = lookup_numpy(packed, packed.index("naca0012"), a, 0.2)
    cn = cl * math.cos(a) + cd * math.sin(a)
    assert cm == pytest.approx(-0.5 * cn, rel=0.02)
    # the cambered section seen backwards: its camber lifts the other way (negative c_l at 180°)
    assert _cl(packed, "naca23012", 180.0, 0.2) < -0.05


@pytest.mark.parametrize("name", NAMES)
def test_tables_periodic_and_continuous(tables, packed, name):
    t = tables[name]
    for arr in (t.cl, t.cd, t.cm):
        np.testing.assert_array_equal(arr[:, 0], arr[:, -1])
    i = packed.index(name)
    for m in (0.0, 0.35, 0.9):
        a = lookup(packed.coef, packed.alpha_rad, packed.mach, i, math.pi - 1e-9, m)
        b = lookup(packed.coef, packed.alpha_rad, packed.mach, i, -math.pi + 1e-9, m)
        np.testing.assert_allclose(a, b, atol=1e-7)
    # no jumps: the steepest change anywhere (the stall drop) stays below 6× the attached slope
    # 2π/rad = 0.11/deg for c_l and 0.2/deg for c_d, c_m
    da = np.diff(t.alpha_deg)
    assert np.max(np.abs(np.diff(t.cl, axis=1)) / da) < 0.66
    assert np.max(np.abs(np.diff(t.cd, axis=1)) / da) < 0.2
    assert np.max(np.abs(np.diff(t.cm, axis=1)) / da) < 0.2


def test_drag_bucket_and_drag_divergence(tables):
    t = tables["naca0012"]
    i0 = int(np.flatnonzero(t.alpha_deg == 0.0)[0])
    i12 = int(np.flatnonzero(t.alpha_deg == 12.0)[0])
    i4 = int(np.flatnonzero(t.alpha_deg == 4.0)[0])
    for m in (0.0, 0.3, 0.6):
        j = _col(t, m)
        assert t.cd[j, i0] == pytest.approx(0.008, abs=2e-4)  # c_d0 chosen in 0.008–0.01 (issue)
        # profile-drag growth from Sheldahl & Klimas Re = 5e6: 0.0072 − 0.0064 at 4°
        assert t.cd[j, i4] - t.cd[j, i0] == pytest.approx(0.0008, abs=2e-4)
    for m in (0.0, 0.3):  # below stall at 12°: 0.0130 − 0.0064
        j = _col(t, m)
        assert t.cd[j, i12] - t.cd[j, i0] == pytest.approx(0.0066, abs=5e-4)
    # drag divergence (dc_d/dM = 0.1) at α = 0: between the 0.70 and 0.80 Mach columns
    cd0 = t.cd[:, i0]
    slope = np.diff(cd0) / np.diff(t.mach)
    m_dd = t.mach[1:][np.argmax(slope >= 0.1)]  # upper Mach of the first segment steeper than 0.1
    assert 0.75 <= m_dd <= 0.80
    assert np.all(np.diff(cd0[t.mach >= 0.6]) > 0.0)  # wave drag keeps rising to M = 1


def test_pitching_moment_of_the_sections(tables):
    t12, t230 = tables["naca0012"], tables["naca23012"]
    sel = np.abs(t12.alpha_deg) <= 4.0
    for m in (0.0, 0.3, 0.6):
        np.testing.assert_allclose(t12.cm[_col(t12, m), sel], 0.0, atol=1e-9)     # symmetric: a.c. at c/4
        np.testing.assert_allclose(t230.cm[_col(t230, m), sel], -0.010, atol=1e-9)  # A&vD c_m0 ≈ −0.01
    # moment break after stall: Sheldahl & Klimas NACA 0012 c_m,c/4 at 20° (Lazauskas' copy of their
    # tables, Re = 3.6e5…1.76e6) lies between −0.099 and −0.063
    i20 = int(np.flatnonzero(t12.alpha_deg == 20.0)[0])
    for m in (0.0, 0.3):
        assert -0.10 <= t12.cm[_col(t12, m), i20] <= -0.06
    # above drag divergence the centre of pressure moves aft: nose-down c_m grows with lift
    i4 = int(np.flatnonzero(t12.alpha_deg == 4.0)[0])
    assert t12.cm[_col(t12, 0.9), i4] < -0.02


# --------------------------------------------------------------------------------------------------
# Lookup
# --------------------------------------------------------------------------------------------------


def test_lookup_returns_table_values_at_nodes(packed):
    rng = np.random.default_rng(1)
    for _ in range(300):
        k = int(rng.integers(packed.coef.shape[0]))
        j = int(rng.integers(packed.mach.size))
        i = int(rng.integers(packed.alpha_rad.size - 1))
        got = lookup(packed.coef, packed.alpha_rad, packed.mach, k, packed.alpha_rad[i], packed.mach[j])
        assert got == tuple(packed.coef[k, :, j, i])


def test_packed_surface_is_the_tables_own_bilinear_surface(tables, packed):
    # an independent bilinear interpolation on each table's own (non-uniform) grid
    rng = np.random.default_rng(2)
    a_deg = rng.uniform(-180.0, 180.0, 2000)
    m = rng.uniform(0.0, 1.0, 2000)
    for name in NAMES:
        t = tables[name]
        j = np.clip(np.searchsorted(t.mach, m, side="right") - 1, 0, t.n_mach - 2)
        w = (m - t.mach[j]) / (t.mach[j + 1] - t.mach[j])
        for c, arr in enumerate((t.cl, t.cd, t.cm)):
            lo = np.array([np.interp(a_deg[n], t.alpha_deg, arr[j[n]]) for n in range(a_deg.size)])
            hi = np.array([np.interp(a_deg[n], t.alpha_deg, arr[j[n] + 1]) for n in range(a_deg.size)])
            ref = (1.0 - w) * lo + w * hi
            got = lookup_numpy(packed, packed.index(name), np.deg2rad(a_deg), m)[c]
            np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12)


def test_lookup_is_bilinear_between_nodes(packed):
    rng = np.random.default_rng(3)
    for _ in range(300):
        k = int(rng.integers(2))
        j = int(rng.integers(packed.mach.size - 1))
        i = int(rng.integers(packed.alpha_rad.size - 1))
        ta, tm = rng.uniform(0.0, 1.0, 2)
        a = packed.alpha_rad[i] + ta * (packed.alpha_rad[i + 1] - packed.alpha_rad[i])
        m = packed.mach[j] + tm * (packed.mach[j + 1] - packed.mach[j])
        c = packed.coef[k, :, :, :]
        ref = ((1 - tm) * ((1 - ta) * c[:, j, i] + ta * c[:, j, i + 1])
               + tm * ((1 - ta) * c[:, j + 1, i] + ta * c[:, j + 1, i + 1]))
        np.testing.assert_allclose(lookup(packed.coef, packed.alpha_rad, packed.mach, k, a, m), ref,
                                   rtol=0, atol=1e-13)


def test_lookup_clamps_mach_and_wraps_alpha(packed):
    a = math.radians(7.3)
    for k in range(2):
        top = lookup(packed.coef, packed.alpha_rad, packed.mach, k, a, 1.0)
        bottom = lookup(packed.coef, packed.alpha_rad, packed.mach, k, a, 0.0)
        assert lookup(packed.coef, packed.alpha_rad, packed.mach, k, a, 1.15) == top
        assert lookup(packed.coef, packed.alpha_rad, packed.mach, k, a, -0.2) == bottom
        for turns in (-2, 1, 3):
            np.testing.assert_allclose(
                lookup(packed.coef, packed.alpha_rad, packed.mach, k, a + 2 * math.pi * turns, 0.42),
                lookup(packed.coef, packed.alpha_rad, packed.mach, k, a, 0.42), rtol=0, atol=1e-12)


def test_jitted_lookup_equals_numpy_reference(packed):
    rng = np.random.default_rng(4)
    a = rng.uniform(-4 * math.pi, 4 * math.pi, 20000)
    m = rng.uniform(-0.2, 1.3, 20000)
    a[:50] = packed.alpha_rad[rng.integers(packed.alpha_rad.size, size=50)]  # exactly on nodes
    m[:50] = packed.mach[rng.integers(packed.mach.size, size=50)]
    for k in range(2):
        ref = np.array(lookup_numpy(packed, k, a, m))
        got = np.array([lookup(packed.coef, packed.alpha_rad, packed.mach, k, a[n], m[n])
                        for n in range(a.size)]).T
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12)


def test_bad_input_gives_nan_in_kernels_and_errors_in_python(packed):
    # the jitted kernels do not raise (a raise path costs ~25 ns per call, docs/airfoils.md): bad input
    # can only give NaN, never a finite wrong number or an out-of-bounds read
    args = (packed.coef, packed.alpha_rad, packed.mach)
    for alpha, mach, i_af in ((math.nan, 0.3, 0), (0.1, math.inf, 0), (math.inf, 0.3, 1), (0.1, 0.3, 2),
                              (0.1, 0.3, -1), (0.1, math.nan, 1)):
        assert all(math.isnan(v) for v in lookup(*args, i_af, alpha, mach)), (alpha, mach, i_af)
    assert math.isnan(stall_onset(packed.alpha_crit_rad, packed.mach, 0, math.nan))
    assert math.isnan(stall_onset(packed.alpha_crit_rad, packed.mach, 2, 0.3))
    assert math.isnan(stall_onset(packed.alpha_crit_neg_rad, packed.mach, -1, 0.3))
    # the NumPy twin and the Python API raise clear errors
    with pytest.raises(ValueError, match="finite"):
        lookup_numpy(packed, 0, np.array([0.1, np.nan]), 0.3)
    with pytest.raises(ValueError, match=r"i_af = 5 is out of range: must be an integer in \[0, 2\)"):
        lookup_numpy(packed, 5, 0.1, 0.3)
    with pytest.raises(ValueError, match="finite"):
        stall_onset_numpy(packed, 0, np.inf)
    with pytest.raises(ConfigError, match="not in this pack"):
        packed.index("naca9999")


def test_packed_arrays_are_flat_contiguous_float64(packed):
    for arr in (packed.alpha_rad, packed.mach, packed.coef, packed.alpha_crit_rad, packed.alpha_crit_neg_rad):
        assert arr.dtype == np.float64 and arr.flags.c_contiguous
    assert packed.coef.shape == (2, 3, packed.mach.size, packed.alpha_rad.size)
    d = np.diff(packed.alpha_rad)
    np.testing.assert_allclose(d, d[0], rtol=1e-9)  # uniform: the O(1) cell search relies on it
    assert packed.alpha_rad[0] == pytest.approx(-math.pi) and packed.alpha_rad[-1] == pytest.approx(math.pi)
    assert load_packed(["naca23012", "naca0012", "naca23012"]).names == ("naca23012", "naca0012")
    # the Mach grid is uniform (O(1) cell search) and holds every table Mach number exactly
    dm = np.diff(packed.mach)
    np.testing.assert_allclose(dm, 0.05, rtol=1e-9)
    for t in (load_airfoil("naca0012"),):
        assert np.all(np.isin(t.mach, packed.mach))


def test_single_mach_table_is_mach_independent(tmp_path):
    text = SMALL.replace("# mach: 0.0, 0.5", "# mach: 0.3").replace("# alpha_crit_deg: 10, 8", "# alpha_crit_deg: 10")
    lines = text.splitlines()
    head = [x for x in lines if x.startswith("#")]
    rows = ["alpha_deg, cl_M0.30, cd_M0.30, cm_M0.30", "-180, 0.0, 0.02, 0.0", "-90, 0.0, 1.9, 0.45",
            "0, 0.0, 0.01, 0.0", "90, 0.0, 1.9, -0.45", "180, 0.0, 0.02, 0.0"]
    p = tmp_path / "one.csv"
    p.write_text("\n".join(head + rows) + "\n")
    pk = pack_airfoils([load_airfoil(p)])
    assert pk.mach.size == 2
    for m in (0.0, 0.3, 0.9, 2.0):
        assert lookup(pk.coef, pk.alpha_rad, pk.mach, 0, math.radians(45.0), m)[1] == pytest.approx(0.955)
        assert math.degrees(stall_onset(pk.alpha_crit_rad, pk.mach, 0, m)) == pytest.approx(10.0)


# --------------------------------------------------------------------------------------------------
# Files
# --------------------------------------------------------------------------------------------------

SMALL = """\
# my own section, written by hand
# name: plate
# source: test table: a thin flat plate, c_l = 2 pi sin(a) cos(a) near zero, made up for the test
# mach: 0.0, 0.5
# alpha_crit_deg: 10, 8
alpha_deg, cl_M0.00, cl_M0.50, cd_M0.00, cd_M0.50, cm_M0.00, cm_M0.50
-180, 0.0, 0.0, 0.02, 0.03, 0.0, 0.0
-90, 0.0, 0.0, 1.9, 2.0, 0.45, 0.46
0, 0.0, 0.0, 0.01, 0.02, 0.0, 0.0
90, 0.0, 0.0, 1.9, 2.0, -0.45, -0.46
180, 0.0, 0.0, 0.02, 0.03, 0.0, 0.0
"""


def test_user_file_loads_like_a_shipped_one(tmp_path, tables):
    p = tmp_path / "plate.csv"
    p.write_text(SMALL)
    t = load_airfoil(p)
    assert t.name == "plate" and t.n_alpha == 5 and t.n_mach == 2
    np.testing.assert_array_equal(t.alpha_crit_neg_deg, [-10.0, -8.0])  # default −alpha_crit_deg
    assert t.cd[1, 1] == 2.0 and t.cm[0, 3] == -0.45
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # nodes on the common 0.5° grid: no resampling warning
        pk = pack_airfoils([tables["naca0012"], t])
    # the user table's own bilinear value at α = 45°, M = 0.25
    cl, cd, cm = lookup(pk.coef, pk.alpha_rad, pk.mach, pk.index("plate"), math.radians(45.0), 0.25)
    assert cd == pytest.approx(0.5 * (0.5 * (0.01 + 1.9) + 0.5 * (0.02 + 2.0)), abs=1e-12)
    assert cm == pytest.approx(0.5 * (-0.225 - 0.23), abs=1e-12)
    # a user node off the common grid is resampled, with a warning
    off = SMALL.replace("\n0, 0.0", "\n0.3, 0.0")
    p2 = tmp_path / "off.csv"
    p2.write_text(off)
    with pytest.warns(UserWarning, match="off the common"):
        pack_airfoils([tables["naca0012"], load_airfoil(p2)])


def test_write_then_load_round_trip(tmp_path, tables):
    for t in tables.values():
        p = write_airfoil(t, tmp_path / f"{t.name}_copy.csv")
        u = load_airfoil(p)
        assert u.name == t.name and u.source == t.source
        for f in ("alpha_deg", "mach", "alpha_crit_deg", "alpha_crit_neg_deg"):
            np.testing.assert_allclose(getattr(u, f), getattr(t, f), atol=1e-9)
        for f in ("cl", "cd", "cm"):
            np.testing.assert_allclose(getattr(u, f), getattr(t, f), atol=5.1e-7)


def _mutate(text: str, old: str, new: str) -> str:
    assert old in text
    return text.replace(old, new, 1)


BAD = [
    ("non-increasing alpha", lambda s: _mutate(s, "\n90, 0.0", "\n-95, 0.0"), "alpha_deg must be strictly increasing"),
    ("wrong row length", lambda s: _mutate(s, "0, 0.0, 0.0, 0.01, 0.02, 0.0, 0.0", "0, 0.0, 0.0, 0.01"),
     r"has 4 values; every row needs 7"),
    ("NaN", lambda s: _mutate(s, "1.9, 2.0, -0.45", "nan, 2.0, -0.45"), "cd at mach = 0, alpha_deg = 90 is nan"),
    ("not a number", lambda s: _mutate(s, "1.9, 2.0, -0.45", "1.9, two, -0.45"), "cd_M0.50: 'two' is not a number"),
    ("missing source", lambda s: _mutate(s, "# source:", "# origin:"), "'source' is missing"),
    ("mach beyond 1.2", lambda s: _mutate(s, "# mach: 0.0, 0.5", "# mach: 0.0, 1.5"), r"within \[0, 1.2\]"),
    ("mach not increasing", lambda s: _mutate(s, "# mach: 0.0, 0.5", "# mach: 0.5, 0.5"), "mach must be strictly"),
    ("alpha_crit count", lambda s: _mutate(s, "# alpha_crit_deg: 10, 8", "# alpha_crit_deg: 10"),
     "alpha_crit_deg has 1 values"),
    ("alpha_crit range", lambda s: _mutate(s, "# alpha_crit_deg: 10, 8", "# alpha_crit_deg: 10, -8"),
     r"alpha_crit_deg\[1\] \(mach = 0.5\) = -8.0 is out of range"),
    ("not periodic", lambda s: _mutate(s, "180, 0.0, 0.0, 0.02, 0.03", "180, 0.0, 0.0, 0.02, 0.04"),
     "cd is not periodic"),
    ("not covering", lambda s: _mutate(s, "\n180, 0.0", "\n170, 0.0"), "cover -180..180"),
    ("negative drag", lambda s: _mutate(s, "0, 0.0, 0.0, 0.01", "0, 0.0, 0.0, -0.01"), "must be >= 0"),
    ("columns", lambda s: _mutate(s, "cd_M0.00", "cd_M0.10"), "expected 'cd_M0.00'"),
    ("no column row", lambda s: "\n".join(x for x in s.splitlines() if not x.startswith("alpha_deg")),
     "alpha_deg"),
]


@pytest.mark.parametrize("label,mutate,match", BAD, ids=[b[0] for b in BAD])
def test_bad_files_raise_clear_errors(tmp_path, label, mutate, match):
    p = tmp_path / "bad.csv"
    p.write_text(mutate(SMALL))
    with pytest.raises(ConfigError, match=match) as info:
        load_airfoil(p)
    assert str(p) in str(info.value)  # the message names the file


def test_unknown_names_and_missing_files():
    with pytest.raises(ConfigError, match=r"unknown airfoil 'naca9999'; known airfoils: \['naca0012', 'naca23012'\]"):
        load_airfoil("naca9999")
    with pytest.raises(ConfigError, match="does not exist"):
        load_airfoil("no/such/file.csv")


def test_direct_construction_is_validated(tables):
    t = tables["naca0012"]
    with pytest.raises(ConfigError, match=r"cl has shape \(13, 241\)"):
        AirfoilTable(name="x", source="s", alpha_deg=t.alpha_deg, mach=t.mach, cl=t.cl[1:], cd=t.cd, cm=t.cm,
                     alpha_crit_deg=t.alpha_crit_deg, alpha_crit_neg_deg=t.alpha_crit_neg_deg)
    with pytest.raises(ConfigError, match="source must be a non-empty string"):
        AirfoilTable(name="x", source=" ", alpha_deg=t.alpha_deg, mach=t.mach, cl=t.cl, cd=t.cd, cm=t.cm,
                     alpha_crit_deg=t.alpha_crit_deg, alpha_crit_neg_deg=t.alpha_crit_neg_deg)
    assert not t.cl.flags.writeable  # tables are immutable once validated


def test_shipped_tables_are_reproduced_by_the_generator(tables):
    spec = importlib.util.spec_from_file_location("make_airfoil_tables", ROOT / "scripts" / "make_airfoil_tables.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules["make_airfoil_tables"] = mod
    try:
        spec.loader.exec_module(mod)
        built = {t.name: t for t in mod.build_tables()}
    finally:
        sys.modules.pop("make_airfoil_tables", None)
    assert set(built) == set(NAMES)
    for name in NAMES:
        b, t = built[name], tables[name]
        assert b.source == t.source
        np.testing.assert_array_equal(b.alpha_deg, t.alpha_deg)
        np.testing.assert_allclose(b.alpha_crit_deg, t.alpha_crit_deg, atol=5e-5)
        for f in ("cl", "cd", "cm"):
            np.testing.assert_allclose(getattr(b, f), getattr(t, f), atol=5.1e-7)
