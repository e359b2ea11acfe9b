#!/usr/bin/env python
"""Build the shipped airfoil tables (rotor_env/data/airfoils/*.csv) from a documented parametric model.

Rerun after changing a number here:

    .venv/bin/python scripts/make_airfoil_tables.py            # writes the tables
    .venv/bin/python scripts/make_airfoil_tables.py --plots    # also docs/img/airfoil_*.png

The model (docs/airfoils.md has the full sources table; every number below carries its source):

* attached flow, |α| below stall: c_l = a(M) (α − α_0) ((1 + √f)/2)², the Kirchhoff flow of the
  Leishman–Beddoes model with a trailing-edge separation point f(α) = 1 − 0.3 exp((|α − α_0| − α_1′)/S_1)
  (Leishman & Beddoes 1989), f = 0.7 at α_1′ = α_crit + 1° (constructed offset); a(M) = a_0/√(1 − M²)
  (Prandtl–Glauert) up to M_cap, then falling linearly to a_0 at M = 1;
  c_d = c_d0 + k α² + Δc_d,wave(M, c_l); c_m = c_m0 − Δx_ac(M) c_l (aft shift of the aerodynamic centre
  above drag divergence);
* static stall: a C² ("smootherstep") blend over Δ_stall = 3° from the attached values to the separated
  backbone, placed so that c_l peaks at the tabulated α_crit(M);
* separated and reverse flow, the backbone, Mach-independent: Sheldahl & Klimas (SAND80-2114) NACA 0012
  c_l and c_d at 30°…180° (5° steps), below 30° a flat plate with Hoerner's normal-force law
  c_n = c_d,90 sin α/(0.56 + 0.44 sin α) (as used by Lindenburg, ECN-C--03-025), mirrored for α < 0
  (c_l odd, c_d even); c_m from the normal force and a centre of pressure that moves from 0.33c after
  stall to 0.5c at 90° (x_cp = 0.5 − 0.175 cos α, constructed) and to 0.75c in attached reverse flow
  (|α| ≥ 170°, blended from 155°; the trailing edge leads, and thin-airfoil theory puts the
  aerodynamic centre a quarter chord from the edge that leads); plus the transonic a.c. shift up to
  |α| = 15°, faded out by 30°;
* wave drag: Korn's equation for the drag-divergence Mach number M_dd = κ_A − t/c − |c_l|/10 with
  κ_A = 0.87 and Lock's fourth-power law Δc_d = 20 (M − M_cr)⁴, M_cr = M_dd − (0.1/80)^(1/3) (Gur, Mason
  & Schetz 2010), continued linearly where its slope reaches 0.5 per unit Mach (constructed);
  faded out between |α| = 30° and 60° (separated flow: not modelled).

Where a value is constructed rather than published the comment says so.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.interpolate import PchipInterpolator

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from rotor_env.physics.airfoils import AirfoilTable, write_airfoil  # noqa: E402

OUT_DIR = ROOT / "rotor_env" / "data" / "airfoils"
IMG_DIR = ROOT / "docs" / "img"

# --------------------------------------------------------------------------------------------------
# Grids
# --------------------------------------------------------------------------------------------------

#: Mach columns. 0.05 spacing through drag divergence; the advancing tip reaches M ≈ 0.90–0.96 at
#: 330–400 km/h (issue text), so the table goes to 1.0 and the lookup holds M = 1.0 beyond.
MACH = np.array([0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0])


def alpha_grid_deg() -> np.ndarray:
    """0.5° steps for |α| ≤ 30° (stall, α_crit down to 5.6°), 2.5° beyond (every Sheldahl & Klimas node)."""
    outer = np.arange(32.5, 180.0 + 1e-9, 2.5)
    inner = np.arange(-30.0, 30.0 + 1e-9, 0.5)
    return np.concatenate([-outer[::-1], inner, outer])


# --------------------------------------------------------------------------------------------------
# Published numbers
# --------------------------------------------------------------------------------------------------

#: Sheldahl & Klimas, SAND80-2114 (1981), NACA 0012, α = 30°…180° in 5° steps: c_l and c_d. Above 27°
#: their tables do not depend on the Reynolds number. Transcribed from two independent public copies of
#: the table (found with the project's search tool; both agree digit for digit).
SK_ALPHA_DEG = np.arange(30.0, 180.0 + 1e-9, 5.0)
SK_CL = np.array([0.855, 0.980, 1.035, 1.050, 1.020, 0.955, 0.875, 0.760, 0.630, 0.500, 0.365, 0.230,
                  0.090, -0.050, -0.185, -0.320, -0.450, -0.575, -0.670, -0.760, -0.850, -0.930, -0.980,
                  -0.900, -0.770, -0.670, -0.635, -0.680, -0.850, -0.660, 0.000])
SK_CD = np.array([0.570, 0.745, 0.920, 1.075, 1.215, 1.345, 1.470, 1.575, 1.665, 1.735, 1.780, 1.800,
                  1.800, 1.780, 1.750, 1.700, 1.635, 1.555, 1.465, 1.350, 1.225, 1.085, 0.925, 0.755,
                  0.575, 0.420, 0.320, 0.230, 0.140, 0.055, 0.025])
#: Flat-plate drag at 90°: Sheldahl & Klimas 1.80 (chosen: it is the table the backbone comes from;
#: Critzos et al., NACA TN 3361, measured 2.08 smooth / 2.02 rough at Re = 1.8e6).
CD90 = 1.80
#: Nodes of the flat-plate fill below 30°: Hoerner's law is used up to 24°, Sheldahl & Klimas from 30°.
FP_ALPHA_DEG = np.arange(0.0, 24.0 + 1e-9, 2.0)

#: Static stall onset (separation angle α_1) of NACA 0012, Leishman & Beddoes (1989) parameter sets:
#: 15.25°, 12.5°, 10.5°, 8.5°, 5.6° at M = 0.3, 0.4, 0.5, 0.6, 0.7 (issue text).
LB_MACH = np.array([0.3, 0.4, 0.5, 0.6, 0.7])
LB_ALPHA1_DEG = np.array([15.25, 12.5, 10.5, 8.5, 5.6])
#: Low-Mach value: constructed. NACA 0012 stalls near 16° at low speed and Re ≈ 6e6 (Abbott & von
#: Doenhoff, Theory of Wing Sections, app. IV); linear from 16.0° at M = 0 to the L–B 15.25° at M = 0.3.
ALPHA_CRIT_M0_DEG = 16.0
#: Above M = 0.7: held at 5.6° (constructed; shock-induced separation beyond is represented by the
#: wave drag and the falling lift slope, not by a smaller stall angle).


def naca0012_alpha_crit(mach: np.ndarray) -> np.ndarray:
    """α_crit(M) of the NACA 0012 table, deg: L–B values at 0.3…0.7, held beyond, 16° at M = 0."""
    m = np.concatenate([[0.0], LB_MACH])
    a = np.concatenate([[ALPHA_CRIT_M0_DEG], LB_ALPHA1_DEG])
    return np.interp(mach, m, a)


@dataclass(frozen=True)
class SectionModel:
    """Parameters of one section's attached-flow model (sources in the field comments below)."""

    name: str
    source: str
    a0_per_deg: float        # incompressible lift-curve slope, 1/deg
    alpha0_deg: float        # zero-lift angle, deg
    cm0: float               # quarter-chord moment at zero lift
    cd0: float               # minimum profile drag
    k_cd_per_deg2: float     # profile-drag growth with α², 1/deg²
    t_over_c: float          # thickness ratio (Korn equation)
    alpha_crit_deg: np.ndarray       # (n_mach,) positive stall onset
    alpha_crit_neg_deg: np.ndarray   # (n_mach,) negative stall onset
    reverse_camber_cl: float  # c_l increment in attached reverse flow (camber seen backwards)


#: Lift slope a_0 = 0.108/deg at M → 0 for NACA 0012: the Leishman–Beddoes NACA 0012 parameter set
#: (C_Nα = 0.108/deg at M ≤ 0.11 and 0.113/deg at M = 0.3, i.e. Prandtl–Glauert-consistent; public
#: transcription used by L. Pla Olea's dynamic-stall code), between Sheldahl & Klimas' 0.110/deg and
#: thin-airfoil theory's 2π/rad = 0.1097/deg less a thickness/viscous loss.
A0_PER_DEG = 0.108
#: Prandtl–Glauert holds to the drag-divergence region; capped at M = 0.8 (constructed, issue text:
#: "cap near M ~0.8–0.85"), then the slope falls linearly to a_0 at M = 1.0 (constructed).
M_CAP = 0.8
#: Trailing-edge separation spread S_1 of f(α), deg: constructed. With the offset below it gives
#: c_l,max = 1.57 at M = 0 and 1.56 at M = 0.3 (low-speed NACA 0012 data at Re ≈ 6e6 show about 1.5–1.6;
#: Abbott & von Doenhoff, not re-checked here), 1.03 at M = 0.6 and 0.75 at M = 0.7.
S1_DEG = 2.0
#: Width of the stall blend, deg: constructed (a fast but C² drop; the RK4 integrator sees no jump).
STALL_WIDTH_DEG = 3.0
#: The Kirchhoff separation point reaches f = 0.7 this far past α_crit (constructed): the attached curve
#: alone would peak just after α_crit, and the stall blend, starting just before, puts c_l,max at α_crit.
KIRCHHOFF_OFFSET_DEG = 1.0
#: Korn equation technology factor for conventional (non-supercritical) sections (Gur, Mason & Schetz
#: 2010 use 0.87 for NACA 6-series); with t/c = 0.12 it gives M_dd = 0.75 at c_l = 0, within the
#: published NACA 0012 range 0.75–0.80.
KAPPA_A = 0.87
#: Lock's law slope where the linear continuation starts (constructed).
WAVE_SLOPE_MAX = 0.5
#: Aft shift of the aerodynamic centre above drag divergence: 0 at M ≤ 0.75, linear to 0.20c at M = 1
#: (constructed; toward the supersonic thin-airfoil value 0.5c).
DXAC_MACH0, DXAC_AT_M1 = 0.75, 0.20

#: NACA 0012 drag: c_d0 = 0.008 (chosen between Sheldahl & Klimas' smooth 0.0064 at Re = 5e6 and the
#: ~0.010 of a rough or production blade; issue text 0.008–0.01); k = 4.6e-5/deg² fitted to Sheldahl &
#: Klimas Re = 5e6: c_d(12°) − c_d(0°) = 0.0130 − 0.0064 (it then gives 0.0093 at 8° vs 0.0092 tabulated).
NACA0012 = SectionModel(
    name="naca0012",
    source="",  # filled in by build_tables()
    a0_per_deg=A0_PER_DEG, alpha0_deg=0.0, cm0=0.0, cd0=0.008, k_cd_per_deg2=4.6e-5, t_over_c=0.12,
    alpha_crit_deg=naca0012_alpha_crit(MACH), alpha_crit_neg_deg=-naca0012_alpha_crit(MACH),
    reverse_camber_cl=0.0)

#: NACA 23012, the public stand-in for seed 000's TsAGI high-lift section: α_0 = −1.2°, c_m,c/4 = −0.010
#: (Abbott & von Doenhoff / NACA Report 824 summary values, as given in the issue text); a_0, c_d0, k as
#: NACA 0012 (same 12 % thickness; assumed, not looked up). α_crit: constructed, NACA 0012 + 1.0° at
#: M ≤ 0.3 tapering linearly to + 0 at M = 0.7 (the high-lift section stalls later at low Mach, with the
#: same shock-limited onset at high Mach). Negative stall: constructed, at 0.75 of the positive stall's
#: angle from zero lift (cambered sections reach a smaller |c_l| at negative stall).
_DELTA_23012 = np.interp(MACH, [0.3, 0.7], [1.0, 0.0])
_AC_23012 = naca0012_alpha_crit(MACH) + _DELTA_23012
NACA23012 = SectionModel(
    name="naca23012",
    source="",
    a0_per_deg=A0_PER_DEG, alpha0_deg=-1.2, cm0=-0.010, cd0=0.008, k_cd_per_deg2=4.6e-5, t_over_c=0.12,
    alpha_crit_deg=_AC_23012, alpha_crit_neg_deg=-1.2 - 0.75 * (_AC_23012 + 1.2),
    # reverse flow: the camber line seen trailing edge first bulges the other way; thin-airfoil estimate
    # with the same |α_0| (fore-aft symmetric camber, constructed): Δc_l = −a_0 |α_0|
    reverse_camber_cl=-A0_PER_DEG * 1.2)


# --------------------------------------------------------------------------------------------------
# Model
# --------------------------------------------------------------------------------------------------


def smootherstep(t: np.ndarray) -> np.ndarray:
    """C² step: 0 for t ≤ 0, 1 for t ≥ 1, 6t⁵ − 15t⁴ + 10t³ between."""
    t = np.clip(t, 0.0, 1.0)
    return t * t * t * (t * (6.0 * t - 15.0) + 10.0)


def _pchip_backbone() -> tuple[PchipInterpolator, PchipInterpolator]:
    """c_l(α), c_d(α) of the separated/reverse-flow backbone on α ∈ [0°, 180°] (odd/even extension)."""
    a = np.deg2rad(FP_ALPHA_DEG)
    cn = CD90 * np.sin(a) / (0.56 + 0.44 * np.sin(a))
    cl_fp = cn * np.cos(a)
    cd_fp = cn * np.sin(a) + NACA0012.cd0
    alpha = np.concatenate([FP_ALPHA_DEG, SK_ALPHA_DEG])
    cl = np.concatenate([cl_fp, SK_CL])
    cd = np.concatenate([cd_fp, SK_CD])
    # odd (c_l) / even (c_d) extension about 0° and about 180°, so that the interpolant's slopes at the
    # ends are those of a periodic, symmetric function
    lo = alpha[1:6]
    hi = alpha[-6:-1]
    ext_alpha = np.concatenate([-lo[::-1], alpha, 360.0 - hi[::-1]])
    ext_cl = np.concatenate([-cl[1:6][::-1], cl, -cl[-6:-1][::-1]])
    ext_cd = np.concatenate([cd[1:6][::-1], cd, cd[-6:-1][::-1]])
    return PchipInterpolator(ext_alpha, ext_cl), PchipInterpolator(ext_alpha, ext_cd)


_BB_CL, _BB_CD = _pchip_backbone()


def backbone(alpha_deg: np.ndarray, reverse_camber_cl: float,
             mach: float = 0.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Separated and reverse-flow (c_l, c_d, c_m) at α (deg, in [−180, 180]).

    c_l and c_d do not depend on Mach; c_m takes the transonic aft shift of the centre of pressure up to
    |α| = 15°, faded out by 30° (the shift of the attached flow, so that c_m does not jump back at stall).
    """
    s = np.sign(alpha_deg)
    x = np.abs(alpha_deg)
    cl = s * _BB_CL(x)
    cl = np.where(x == 0.0, 0.0, cl)
    cd = _BB_CD(x)
    # attached reverse flow (trailing edge first) within ~20° of 180°
    w_rev = smootherstep((x - 155.0) / 15.0)
    cl = cl + reverse_camber_cl * w_rev
    a = np.deg2rad(alpha_deg)
    cn = cl * np.cos(a) + cd * np.sin(a)
    x_cp = ((1.0 - w_rev) * (0.5 - 0.175 * np.cos(a)) + w_rev * 0.75
            + ac_shift(mach) * forward_fade(alpha_deg, 15.0, 30.0))
    cm = -cn * (x_cp - 0.25)
    return cl, cd, cm


def ac_shift(mach: float) -> float:
    """Aft shift of the aerodynamic centre (fraction of chord) above drag divergence (constructed)."""
    return DXAC_AT_M1 * float(np.clip((mach - DXAC_MACH0) / (1.0 - DXAC_MACH0), 0.0, 1.0))


def forward_fade(alpha_deg: np.ndarray, start_deg: float = 30.0, end_deg: float = 60.0) -> np.ndarray:
    """1 for |α| ≤ start, 0 for |α| ≥ end: where a compressibility term acts (constructed limits)."""
    return 1.0 - smootherstep((np.abs(alpha_deg) - start_deg) / (end_deg - start_deg))


def lift_slope_per_deg(a0: float, mach: float) -> float:
    """a(M): Prandtl–Glauert to M_CAP, then linear down to a0 at M = 1.0; held beyond."""
    if mach <= M_CAP:
        return a0 / np.sqrt(1.0 - mach * mach)
    a_cap = a0 / np.sqrt(1.0 - M_CAP * M_CAP)
    t = min((mach - M_CAP) / (1.0 - M_CAP), 1.0)
    return a_cap + t * (a0 - a_cap)


def wave_drag(mach: float, cl: np.ndarray, t_over_c: float) -> np.ndarray:
    """Δc_d,wave from Korn's M_dd and Lock's fourth-power law, continued linearly (see module doc)."""
    m_dd = KAPPA_A - t_over_c - np.abs(cl) / 10.0
    m_cr = m_dd - (0.1 / 80.0) ** (1.0 / 3.0)
    x = np.maximum(mach - m_cr, 0.0)
    x_lin = (WAVE_SLOPE_MAX / 80.0) ** (1.0 / 3.0)  # where d(20 x⁴)/dx = WAVE_SLOPE_MAX
    return np.where(x <= x_lin, 20.0 * x ** 4, 20.0 * x_lin ** 4 + WAVE_SLOPE_MAX * (x - x_lin))


def attached(sec: SectionModel, alpha_deg: np.ndarray, mach: float, acrit: float, acrit_neg: float):
    """Attached-flow (c_l, c_d, c_m) and the c_l used for drag divergence, at α (deg)."""
    a = lift_slope_per_deg(sec.a0_per_deg, mach)
    x1p = acrit - sec.alpha0_deg + KIRCHHOFF_OFFSET_DEG
    x1n = sec.alpha0_deg - acrit_neg + KIRCHHOFF_OFFSET_DEG

    def lift(alpha: np.ndarray) -> np.ndarray:
        # Kirchhoff flow with a trailing-edge separation point f (Leishman & Beddoes 1989, static form)
        x = alpha - sec.alpha0_deg
        ep = np.exp(np.minimum((x - x1p) / S1_DEG, 50.0))
        en = np.exp(np.minimum((-x - x1n) / S1_DEG, 50.0))
        f = np.clip(1.0 - 0.3 * (ep + en), 0.0, 1.0)
        return a * x * (0.5 * (1.0 + np.sqrt(f))) ** 2

    cl = lift(alpha_deg)
    # the c_l that sets M_dd: the attached c_l, held at its stall-onset values beyond them (so that the
    # wave drag does not fall again where the attached curve rolls over)
    cl_dd = np.where(alpha_deg >= acrit, lift(np.array(acrit)),
                     np.where(alpha_deg <= acrit_neg, lift(np.array(acrit_neg)), cl))
    cd = sec.cd0 + sec.k_cd_per_deg2 * alpha_deg ** 2
    cm = sec.cm0 - ac_shift(mach) * cl
    return cl, cd, cm, cl_dd


def _blend(sec: SectionModel, alpha_deg: np.ndarray, mach: float, acrit: float, acrit_neg: float,
           start_pos: float, start_neg: float):
    cl_a, cd_a, cm_a, cl_dd = attached(sec, alpha_deg, mach, acrit, acrit_neg)
    cl_b, cd_b, cm_b = backbone(alpha_deg, sec.reverse_camber_cl, mach)
    w = np.maximum(smootherstep((alpha_deg - start_pos) / STALL_WIDTH_DEG),
                   smootherstep((start_neg - alpha_deg) / STALL_WIDTH_DEG))
    cl = (1.0 - w) * cl_a + w * cl_b
    cd = (1.0 - w) * cd_a + w * cd_b
    cm = (1.0 - w) * cm_a + w * cm_b
    cd = cd + forward_fade(alpha_deg) * wave_drag(mach, cl_dd, sec.t_over_c)
    return cl, cd, cm


#: (airfoil, Mach, side) columns where the stall has no lift drop (filled by _stall_start, reported).
NO_LIFT_DROP: list[tuple[str, float, str]] = []


def _stall_start(sec: SectionModel, mach: float, acrit: float, acrit_neg: float, positive: bool) -> float:
    """Start of the stall blend such that c_l peaks (positive) or dips (negative) at the stall onset."""
    target = acrit if positive else acrit_neg
    sgn = 1.0 if positive else -1.0
    # the peak is local: past the blend the separated backbone rises again (second peak near 45°), so
    # the search window ends where the blend is complete
    fine = target + sgn * np.arange(-4.0, STALL_WIDTH_DEG + 0.5 + 1e-9, 0.002)

    def peak_of(start: float) -> float:
        sp, sn = (start, -90.0) if positive else (90.0, start)
        cl = _blend(sec, fine, mach, acrit, acrit_neg, sp, sn)[0]
        return float(fine[np.argmax(sgn * cl)])

    lo, hi = target - sgn * STALL_WIDTH_DEG, target + sgn * KIRCHHOFF_OFFSET_DEG  # bracket of the start
    for _ in range(24):  # bracket 4° wide: 24 halvings reach 2.4e-7°
        mid = 0.5 * (lo + hi)
        if sgn * (peak_of(mid) - target) < 0.0:
            lo = mid
        else:
            hi = mid
    start = 0.5 * (lo + hi)
    if abs(peak_of(start) - target) > 0.01:
        # no lift drop at all: the separated backbone is above the attached c_l at the stall onset (at
        # transonic Mach, where the attached slope has fallen back towards a_0). The blend is then
        # centred on α_crit, so that α_crit still marks where the flow separates.
        start = target - sgn * 0.5 * STALL_WIDTH_DEG
        NO_LIFT_DROP.append((sec.name, float(mach), "positive" if positive else "negative"))
    return start


def build_table(sec: SectionModel, source: str) -> AirfoilTable:
    """The table of one section on the shipped α and Mach grids."""
    alpha = alpha_grid_deg()
    cl = np.empty((MACH.size, alpha.size))
    cd = np.empty_like(cl)
    cm = np.empty_like(cl)
    for j, m in enumerate(MACH):
        ac, an = sec.alpha_crit_deg[j], sec.alpha_crit_neg_deg[j]
        sp = _stall_start(sec, m, ac, an, positive=True)
        sn = _stall_start(sec, m, ac, an, positive=False)
        cl[j], cd[j], cm[j] = _blend(sec, alpha, m, ac, an, sp, sn)
    # exact periodicity: the −180° and +180° rows are the same physical state
    for arr in (cl, cd, cm):
        arr[:, 0] = arr[:, -1]
    return AirfoilTable(name=sec.name, source=source, alpha_deg=alpha, mach=MACH, cl=cl, cd=cd, cm=cm,
                        alpha_crit_deg=sec.alpha_crit_deg, alpha_crit_neg_deg=sec.alpha_crit_neg_deg)


_COMMON_SOURCE = [
    "Parametric model built by scripts/make_airfoil_tables.py (rerunnable); sources in",
    "rotor_env/data/airfoils/README.md and docs/airfoils.md. Static coefficients, one Reynolds number",
    "(full-scale rotor, ~5e6), no dynamic stall.",
    "Separated and reverse flow (|alpha| >= 30 deg): Sheldahl & Klimas, SAND80-2114 (1981), NACA 0012;",
    "16..24 deg: flat plate, Hoerner normal-force law with c_d90 = 1.80.",
    "Attached flow: Kirchhoff/Leishman-Beddoes separation point, Prandtl-Glauert lift slope (capped at",
    "M = 0.8), Korn M_dd (kappa_A = 0.87) with Lock's 4th-power wave drag.",
]


def build_tables() -> list[AirfoilTable]:
    """Both shipped tables."""
    s12 = ["NACA 0012-type tip section. Stall onset alpha_crit(M): Leishman & Beddoes (1989) NACA 0012",
           "separation angles 15.25/12.5/10.5/8.5/5.6 deg at M = 0.3..0.7; 16 deg at M = 0 and held",
           "5.6 deg above M = 0.7 (constructed). a0 = 0.108/deg (L-B parameter set)."] + _COMMON_SOURCE
    s230 = ["NACA 23012-type high-lift section: public stand-in for seed 000's TsAGI high-lift airfoil",
            "(inboard and mid span). alpha_0 = -1.2 deg, c_m0 = -0.010 (Abbott & von Doenhoff, NACA",
            "Report 824). alpha_crit(M): NACA 0012 values + 1.0 deg at M <= 0.3 tapering to + 0 at",
            "M = 0.7 (constructed); negative stall at 0.75 of the positive angle from zero lift",
            "(constructed)."] + _COMMON_SOURCE
    return [build_table(NACA0012, "\n".join(s12)), build_table(NACA23012, "\n".join(s230))]


# --------------------------------------------------------------------------------------------------
# Plots
# --------------------------------------------------------------------------------------------------


def make_plots(tables: list[AirfoilTable], img_dir: Path) -> list[Path]:
    """c_l, c_d, c_m against α at several Mach numbers per table, and α_crit(M); returns the PNG paths."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    img_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    show_mach = (0.3, 0.5, 0.7, 0.9)
    for t in tables:
        fig, axes = plt.subplots(3, 2, figsize=(11, 10), sharex="col")
        for col, (lo, hi) in enumerate(((-180.0, 180.0), (-25.0, 25.0))):
            sel = (t.alpha_deg >= lo) & (t.alpha_deg <= hi)
            for m in show_mach:
                j = int(np.argmin(np.abs(t.mach - m)))
                for row, (arr, lab) in enumerate(((t.cl, "$c_l$"), (t.cd, "$c_d$"), (t.cm, "$c_{m,c/4}$"))):
                    ax = axes[row, col]
                    ax.plot(t.alpha_deg[sel], arr[j, sel], label=f"M = {t.mach[j]:.2f}")
                    ax.set_ylabel(lab)
                    ax.grid(True, alpha=0.3)
            if col == 0:
                axes[0, 0].plot(SK_ALPHA_DEG, SK_CL, "k.", label="Sheldahl & Klimas")
                axes[0, 0].plot(-SK_ALPHA_DEG, -SK_CL, "k.")
                axes[1, 0].plot(SK_ALPHA_DEG, SK_CD, "k.")
                axes[1, 0].plot(-SK_ALPHA_DEG, SK_CD, "k.")
            else:
                for j, m in enumerate(t.mach):
                    if any(abs(m - s) < 1e-9 for s in show_mach):
                        axes[0, 1].axvline(t.alpha_crit_deg[j], color="0.6", lw=0.6, ls="--")
                axes[1, 1].set_ylim(0.0, 0.4)
            axes[2, col].set_xlabel("angle of attack α, deg")
        axes[0, 0].legend(fontsize=8)
        axes[0, 0].set_title(f"{t.name}: full range (dots: SAND80-2114)")
        axes[0, 1].set_title(f"{t.name}: around stall (dashed: α_crit(M))")
        fig.tight_layout()
        p = img_dir / f"airfoil_{t.name}.png"
        fig.savefig(p, dpi=110)
        plt.close(fig)
        paths.append(p)
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for t in tables:
        ax.plot(t.mach, t.alpha_crit_deg, "-o", ms=3, label=f"{t.name} α_crit")
        ax.plot(t.mach, -t.alpha_crit_neg_deg, "--", label=f"{t.name} −α_crit,neg")
    ax.plot(LB_MACH, LB_ALPHA1_DEG, "ks", mfc="none", ms=8, label="Leishman–Beddoes α₁ (NACA 0012)")
    ax.set_xlabel("Mach number")
    ax.set_ylabel("static stall onset, deg")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    p = img_dir / "airfoil_alpha_crit.png"
    fig.savefig(p, dpi=110)
    plt.close(fig)
    paths.append(p)
    return paths


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--plots", action="store_true", help="also write docs/img/airfoil_*.png")
    p.add_argument("--out-dir", type=Path, default=OUT_DIR, help="where to write the tables")
    args = p.parse_args(argv)
    tables = build_tables()
    for name, mach, side in NO_LIFT_DROP:
        print(f"note: {name} at M = {mach:g}: no lift drop at the {side} stall onset (blend centred on it)")
    for t in tables:
        path = write_airfoil(t, args.out_dir / f"{t.name}.csv")
        print(f"wrote {path}")
    if args.plots:
        for path in make_plots(tables, IMG_DIR):
            print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
