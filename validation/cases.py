"""The validation report (issue 5): the model's numbers beside every figure statement of the seeds.

    python -m validation                  # every case, writes docs/validation.md + docs/img/val_*.png
    python -m validation --quick          # fewer sweep points and speeds (a few minutes less)
    python -m validation --only sweeps v1_330   # re-run some cases, keep the other sections
    python -m validation --list           # the case names

Every number in docs/validation.md is computed here from the simulator and trim APIs
(:func:`rotor_env.sim.trim.trimmed_state`, :func:`rotor_env.sim.trim.simulate_trimmed`,
:func:`rotor_env.cli.simulate.summarize`, :class:`rotor_env.sim.simulator.Simulator`,
:func:`rotor_env.sim.helicopter.level_flight`, :mod:`rotor_env.physics.structure`); nothing is typed in by hand except
the seeds' own numbers and the reasons. Agreement is decided by the stated criterion of each row
(``_agree_*`` helpers and the ``crit`` texts), never by adjusting the model: where a seed and the model
disagree, the row says so and gives the evidence that explains it.

Each case writes one section of the report between ``<!-- section:NAME -->`` markers, with its rows as JSON
in a comment, so ``--only`` can re-run a case and rebuild the summary table from every section's rows.
Trims are taken from (and stored in) the trim cache (rotor_env.sim.trim_cache): the shipped grid covers mi8_v1 and
mi8_v2; the sweeps and the other presets are trimmed on first use (about 0.3-3 s each) and then cached.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import re
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from rotor_env.config import Preset, load_preset
from rotor_env.io_utils import atomic_write_bytes, atomic_write_text
from rotor_env.physics.loads import BL, EL, ROT
from rotor_env.sim import trim_cache as cache
from rotor_env.sim.simulator import FlightCondition, SimResult, SimulationDiverged, Simulator

__all__ = ["CASES", "Row", "Section", "metrics", "main", "trimmed_run", "pullup_run", "clean_speed_kmh",
           "pareto_front", "harmonics", "DOCS_DIR"]

DOCS_DIR = Path(__file__).resolve().parents[1] / "docs"
KMH = 1.0 / 3.6
SEED = {"000": "000 (SLES)", "001": "001 (light)", "002": "002 (compound)"}


# ---------------------------------------------------------------------------------------------------
# Report building blocks
# ---------------------------------------------------------------------------------------------------


@dataclass
class Row:
    """One seed statement: what the seed says and shows, what the model gives, agreement and why."""

    seed: str            # e.g. "000 fig. 8"
    statement: str
    seed_value: str
    model: str
    agree: str           # yes | partly | no | not yet
    why: str

    def md(self, k: int | None = None) -> str:
        cells = [self.seed, self.statement, self.seed_value, self.model, f"**{self.agree}**", self.why]
        if k is not None:
            cells.insert(0, str(k))
        return "| " + " | ".join(c.replace("|", "/").replace("\n", " ") for c in cells) + " |"


ROW_HEADER = ("| seed, figure | statement | seed's number | model's number | agree? | why |\n"
              "|---|---|---|---|---|---|")


@dataclass
class Section:
    name: str
    title: str
    body: str
    rows: list[Row]
    wall_s: float = 0.0


@dataclass
class Ctx:
    quick: bool
    img: Path
    tmp: Path
    log: Callable[[str], None]
    figures: list[str] = field(default_factory=list)

    def fig(self, name: str) -> Path:
        """Path of a report figure docs/img/val_NAME.png (recorded for the report's figure list)."""
        self.figures.append(f"val_{name}.png")
        return self.img / f"val_{name}.png"

    def copy_plot(self, src: Path, name: str) -> str:
        dst = self.fig(name)
        atomic_write_bytes(dst, Path(src).read_bytes())
        return f"img/{dst.name}"


CASES: dict[str, tuple[str, bool, Callable[[Ctx], Section]]] = {}


def case(name: str, title: str, slow: bool = False):
    def deco(f: Callable[[Ctx], tuple[str, list[Row]]]):
        def run(ctx: Ctx) -> Section:
            t0 = time.perf_counter()
            body, rows = f(ctx)
            return Section(name, title, body, rows, time.perf_counter() - t0)
        CASES[name] = (title, slow, run)
        return f
    return deco


def _fmt(x: float, nd: int = 1) -> str:
    return "n/a" if x is None or not np.isfinite(x) else f"{x:.{nd}f}"


def _kNm(x: float) -> str:
    return _fmt(x / 1e3, 1) + " kN·m"


def _pct(x: float, nd: int = 2) -> str:
    return _fmt(100.0 * x, nd) + " %"


def _table(header: list[str], rows: list[list[str]]) -> str:
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _save(fig, path: Path) -> str:
    import io
    plt = _plt()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100, bbox_inches="tight")
    plt.close(fig)
    atomic_write_bytes(path, buf.getvalue())
    return f"img/{path.name}"


# ---------------------------------------------------------------------------------------------------
# Measurements (all from SimResult / Simulator)
# ---------------------------------------------------------------------------------------------------


def harmonics(y: np.ndarray, n_max: int = 6) -> np.ndarray:
    """Amplitudes of harmonics 0..n_max of one revolution sampled uniformly (mean, then cosine+sine
    amplitude of each n/rev)."""
    c = np.fft.rfft(np.asarray(y, float)) / y.size
    amp = 2.0 * np.abs(c[: n_max + 1])
    amp[0] = abs(c[0].real)
    return amp


def metrics(res: SimResult, sim: Simulator) -> dict:
    """:func:`rotor_env.cli.simulate.summarize` plus the extra figures the report needs (last revolution).

    Added: ψ of the smallest stall margin at r/R 0.98 and 0.91 (retreating side, any blade), flapping
    peak-to-peak on the retreating and the advancing half separately, mean flap angle, blade pitch at
    0.75R at ψ = 270°, largest pitch, the harmonics of blade 0's feathering-hinge moment, the mean roll
    moment per blade over the retreating half, tip torsion of blade 0 against ψ (min, max, value at 90°),
    thrust peak-to-peak and its N_b/rev amplitude, and the peak α over the disk outside reverse and slow
    flow (U_T > 0.1 ΩR, the stall metric's filter) with its ψ and r/R.
    """
    from rotor_env.cli.simulate import summarize
    s = summarize(res, sim)
    sl = res.last_revs(1)
    bl = res.blade[sl]
    psi = bl[:, :, BL.PSI]
    ret = np.sin(psi) < 0.0
    s["psi_min_margin_deg"] = {}
    for st in ("0.91", "0.98"):
        _, m = sim.station_alpha_margin(res, float(st))
        m = np.where(ret, m[sl], np.inf)
        i = np.unravel_index(np.argmin(m), m.shape)
        s["psi_min_margin_deg"][st] = float(np.degrees(psi[i]))
    beta = bl[:, :, BL.BETA]
    s["flap_ptp_retreating_deg"] = float(max(np.degrees(np.ptp(beta[ret[:, b], b])) for b in range(sim.n_blades)))
    s["flap_ptp_advancing_deg"] = float(max(np.degrees(np.ptp(beta[~ret[:, b], b])) for b in range(sim.n_blades)))
    s["flap_mean_deg"] = float(np.degrees(beta.mean()))
    f = sim.flight
    s["pitch_270_deg"] = math.degrees(f.collective_rad - f.cyclic_longitudinal_rad)
    s["pitch_max_deg"] = float(np.degrees(bl[:, :, BL.PITCH].max()))
    s["pitch_max_psi_deg"] = float(np.degrees(psi[:, 0][np.argmax(bl[:, 0, BL.PITCH])]))
    s["hinge_harmonics_Nm"] = harmonics(bl[:, 0, BL.M_HINGE]).tolist()
    s["roll_per_blade_retreating_mean_Nm"] = float(bl[:, :, BL.ROLL][ret].mean())
    phi = np.degrees(bl[:, 0, BL.PHI_TIP])
    p0 = np.degrees(psi[:, 0])
    s["tip_torsion_min_deg"], s["tip_torsion_min_psi_deg"] = float(phi.min()), float(p0[np.argmin(phi)])
    s["tip_torsion_max_deg"], s["tip_torsion_max_psi_deg"] = float(phi.max()), float(p0[np.argmax(phi)])
    order = np.argsort(p0)
    s["tip_torsion_90_deg"] = float(np.interp(90.0, p0[order], phi[order], period=360.0))
    th = res.rotor[sl, ROT.THRUST]
    s["thrust_ptp_N"] = float(np.ptp(th))
    s["thrust_nb_amp_N"] = float(harmonics(th, sim.n_blades)[sim.n_blades])
    s["torque_ptp_Nm"] = float(np.ptp(res.rotor[sl, ROT.TORQUE]))
    a = res.element[sl, :, :, EL.ALPHA]
    ut = res.element[sl, :, :, EL.UT]
    a_ok = np.where(ut > 0.1, a, -np.inf)
    i = np.unravel_index(np.argmax(a_ok), a_ok.shape)
    s["disk_alpha_max_deg"] = float(np.degrees(a_ok[i]))
    s["disk_alpha_max_psi_deg"] = float(np.degrees(psi[i[0], i[1]]))
    s["disk_alpha_max_r"] = float(res.r_el_m[i[2]] / res.radius_m)
    flags = res.element[sl, :, :, EL.FLAGS].astype(int)
    st = (flags & 1) > 0
    s["stall_r_min"] = float(res.r_el_m[st.any(axis=(0, 1))].min() / res.radius_m) if st.any() else None
    return s


def trimmed_run(preset: Preset, v_kmh: float, law: str = "hinged", lock_model: str | None = None,
                stiffness: float | None = None, n_revs: int = 2, warm=None, ladder: bool = False):
    """(TrimResult, Simulator | None, SimResult | None, metrics | None) of a trimmed case.

    ``warm``: a converged TrimResult of a compatible simulator (same basis) to start from; if that solve
    fails, the trim's own cold path (hinged first, stiffness and speed continuation) is tried. With
    ``ladder`` a failed warm solve first tries the stiffness in steps of ¼ from the warm state. Failed trims
    are stored flagged in the cache and returned with their last finite state (metrics None if even that
    diverges)."""
    from rotor_env.sim.trim import simulate_trimmed, trim, trim_cache_key, trimmed_state
    v = v_kmh * KMH
    key = trim_cache_key(preset, v, law, lock_model, stiffness)
    hit = cache.load(key)
    if hit is not None or warm is None:
        tr = trimmed_state(preset, v, law, lock_model, stiffness_Nm_per_rad=stiffness)
    else:
        tr = trim(preset, v, law, lock_model=lock_model, stiffness_Nm_per_rad=stiffness,
                  x0=warm.control_vector, state0=warm.state)
        if not tr.trim_converged and ladder and law != "hinged":
            c_full = preset.lock.c_max_Nm_per_rad if stiffness is None else stiffness
            r = warm
            for frac in (0.25, 0.5, 0.75, 1.0):
                r = trim(preset, v, law, lock_model=lock_model, stiffness_Nm_per_rad=frac * c_full,
                         x0=r.control_vector, state0=r.state)
                if not r.trim_converged:
                    break
            if r.trim_converged:
                tr = r
                tr.stiffness_Nm_per_rad = float(c_full)
        if not tr.trim_converged:
            tr2 = trim(preset, v, law, lock_model=lock_model, stiffness_Nm_per_rad=stiffness)
            if tr2.trim_converged or not np.all(np.isfinite(tr.residual_vector)):
                tr = tr2
        cache.store(key, tr.to_arrays())
    try:
        sim, res = simulate_trimmed(preset, tr, n_revs)
        return tr, sim, res, metrics(res, sim)
    except (SimulationDiverged, ValueError):
        return tr, None, None, None


def speed_march(preset: Preset, speeds_kmh: list[float], law: str, lock_model: str | None, log) -> dict:
    """Trims at ascending speeds, each warm-started from the previous converged one (like
    scripts/make_trim_cache.py); {speed: (TrimResult, metrics | None)}."""
    out = {}
    prev = None
    for v in sorted(speeds_kmh):
        tr, _, _, m = trimmed_run(preset, v, law, lock_model, warm=prev)
        out[v] = (tr, m)
        log(f"    {preset.name} {v:5.0f} km/h {law:6s} {lock_model or '':9s} "
            f"{'ok' if tr.trim_converged else 'FAILED'}")
        prev = tr if tr.trim_converged else None
    return out


def clean_speed_kmh(speeds: list[float], margins: list[float | None]) -> tuple[str, float | None]:
    """The speed up to which the stall margin stays ≥ 0 (linear interpolation of the first sign change
    along ascending speeds; None entries are failed trims). Returns (text, value)."""
    pts = [(v, m) for v, m in zip(speeds, margins, strict=True)]
    prev = None
    for v, m in pts:
        if m is None:
            if prev is None:
                return (f"no trim at {v:.0f} km/h", None)
            return (f"> {prev[0]:.0f} (no trim beyond)", prev[0])
        if m < 0.0:
            if prev is None:
                return (f"< {v:.0f}", None)
            v0, m0 = prev
            x = v0 + (v - v0) * m0 / (m0 - m)
            return (f"{x:.0f}", x)
        prev = (v, m)
    return (f"> {pts[-1][0]:.0f}", pts[-1][0])


def pareto_front(points: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """Non-dominated (x, y) points, both to be minimised, sorted by x."""
    pts = sorted(set(points))
    front, best = [], math.inf
    for x, y in pts:
        if y < best - 1e-15:
            front.append((x, y))
            best = y
    return front


def pullup_run(preset: Preset, collective_deg: float, shaft_pitch_deg: float, cyclics_rad: tuple[float, float],
               speed_kmh: float = 180.0, n_revs: int = 20):
    """An untrimmed run at given controls (seed 001's pull-ups): (Simulator, SimResult, metrics)."""
    fl = FlightCondition.level(preset, speed_kmh * KMH, collective_rad=math.radians(collective_deg),
                               shaft_pitch_rad=math.radians(shaft_pitch_deg), cyclic_lateral_rad=cyclics_rad[0],
                               cyclic_longitudinal_rad=cyclics_rad[1])
    sim = Simulator(preset, fl)
    res = sim.run("hinged", n_revs)
    return sim, res, metrics(res, sim)


def _twist_at(preset: Preset, r_over_R: float) -> float:
    return float(np.interp(r_over_R, preset.blade.r_over_R, preset.blade.twist_deg))


def _alpha_budget(preset: Preset, tr, sim: Simulator, res: SimResult, psi_deg: float, r: float = 0.98) -> dict:
    """α at station r of blade 0 split as α = θ(r, ψ) + φ_tip − φ_inflow (seed 001 eq. 2): the control pitch
    with twist, the elastic tip torsion (the station's torsion ≈ the tip's) and the inflow angle
    atan(U_P/U_T), which carries the flapping velocity."""
    sl = res.last_revs(1)
    b = res.blade[sl, 0]
    p = np.degrees(b[:, BL.PSI])
    i = int(np.argmin(np.abs((p - psi_deg + 180.0) % 360.0 - 180.0)))
    a, _ = sim.station_alpha_margin(res, r)
    c = tr.controls
    ps = math.radians(p[i])
    th = math.degrees(c["collective_rad"] + c["cyclic_lateral_rad"] * math.cos(ps)
                      + c["cyclic_longitudinal_rad"] * math.sin(ps)) + _twist_at(preset, r) - _twist_at(preset, 0.75)
    phi = math.degrees(b[i, BL.PHI_TIP])
    al = math.degrees(a[sl][i, 0])
    return {"theta": th, "phi": phi, "alpha": al, "inflow": th + phi - al, "beta": math.degrees(b[i, BL.BETA])}


def _lock_variant(preset: Preset, **lock_changes) -> Preset:
    return preset.replace(lock=dataclasses.replace(preset.lock, **lock_changes))


def _sector_variant(preset: Preset, **changes) -> Preset:
    return preset.replace(sector_law=dataclasses.replace(preset.sector_law, **changes))


def _per_blade_curves(runs, channel: int, scale: float = 1.0):
    out = []
    for lab, res, _sim in runs:
        sl = res.last_revs(1)
        p = np.degrees(res.blade[sl, 0, BL.PSI])
        o = np.argsort(p)
        out.append((lab, p[o], res.blade[sl, 0, channel][o] * scale))
    return out


# ---------------------------------------------------------------------------------------------------
# Case: seed 000, Version I at 330 km/h (figs. 8-15)
# ---------------------------------------------------------------------------------------------------

V1_RUNS = (("hinged", "hinged", None), ("sector, spring", "sector", "spring"),
           ("sector, hydraulic", "sector", "hydraulic"))


@case("v1_330", "Seed 000, Version I (mi8_v1) at 330 km/h: hinged rotor against the half-disk sector law, "
      "figs. 8-15")
def case_v1_330(ctx: Ctx) -> tuple[str, list[Row]]:
    from rotor_env.cli.simulate import write_plots
    p = load_preset("mi8_v1")
    C = p.lock.c_max_Nm_per_rad
    out, runs = {}, []
    for lab, law, lm in V1_RUNS:
        tr, sim, res, m = trimmed_run(p, 330.0, law, lm)
        out[lab] = (tr, sim, res, m)
        runs.append((lab, res, sim))
    h, sp, hy = (out[k][3] for k in ("hinged", "sector, spring", "sector, hydraulic"))
    trs = {k: v[0] for k, v in out.items()}
    conv = all(t.trim_converged for t in trs.values())
    plots = Path(write_plots(runs, ctx.tmp / "v1", f"mi8_v1, {p.helicopter.mass_kg:.0f} kg, 330 km/h, trimmed; "
                             f"sector C = {C:.0e} N·m/rad")[0]).parent
    figs = {}
    for name in ("alpha_098", "alpha_091", "flapping", "pitch", "root_moment", "moment_054", "hinge_moment",
                 "roll_moment"):
        figs[name] = ctx.copy_plot(plots / f"sim_{name}.png", f"v1_330_{name}")
    for lab in ("hinged", "sectorspring", "sectorhydraulic"):
        figs[f"disk_{lab}"] = ctx.copy_plot(plots / f"sim_disk_margin_{lab}.png", f"v1_330_disk_margin_{lab}")

    # α budget at the azimuths of the worst tip margins (why the tip stays stalled)
    bud = {lab: {ps: _alpha_budget(p, out[lab][0], out[lab][1], out[lab][2], ps) for ps in (270.0, 300.0)}
           for lab in out}
    dth = bud["sector, spring"][270.0]["theta"] - bud["hinged"][270.0]["theta"]
    din = bud["sector, spring"][270.0]["inflow"] - bud["hinged"][270.0]["inflow"]
    dal = bud["sector, spring"][270.0]["alpha"] - bud["hinged"][270.0]["alpha"]
    d_th1c = math.degrees(trs["sector, spring"].controls["cyclic_lateral_rad"]
                          - trs["hinged"].controls["cyclic_lateral_rad"])
    d_th1s = math.degrees(trs["sector, spring"].controls["cyclic_longitudinal_rad"]
                          - trs["hinged"].controls["cyclic_longitudinal_rad"])
    # sensitivity: the same half disk 30° earlier in phase (the sweeps section varies this systematically)
    _, _, _, mph = trimmed_run(_sector_variant(p, start_deg=150.0, end_deg=330.0), 330.0, "sector", "spring",
                               warm=trs["hinged"], ladder=True)
    ph_txt = ("" if mph is None else
              f" The same law 30° earlier (150°-330°) gives margin {mph['stall_margin_min_deg']['0.98']:+.1f}° and "
              f"stall area {_pct(mph['stall_area_fraction'])} (root {_kNm(mph['root_moment_peak_Nm'])}): the "
              f"sector's phase matters more than its level.")

    rows: list[Row] = []
    mh98, ms98, my98 = (x["stall_margin_min_deg"]["0.98"] for x in (h, sp, hy))
    mh91, ms91, my91 = (x["stall_margin_min_deg"]["0.91"] for x in (h, sp, hy))
    rows.append(Row("000 fig. 8", "hinged rotor at 330 km/h: retreating tip (r/R 0.98) in deep stall",
                    "deep stall (α well above α_crit near ψ = 270°)",
                    f"α_max {h['max_alpha_deg']['0.98']:.1f}°, margin {mh98:+.1f}° at ψ = "
                    f"{h['psi_min_margin_deg']['0.98']:.0f}°; stall area {_pct(h['stall_area_fraction'])}",
                    "yes" if mh98 <= -2.0 else ("partly" if mh98 < 0 else "no"),
                    "criterion: margin ≤ −2° (deep). The 12,000 kg mass was chosen in the trim issue for this "
                    "(docs/trim.md: 11,100 kg gives −1.9°)."))
    for lab, m_, mm in (("spring", sp, ms98), ("hydraulic", hy, my98)):
        rows.append(Row("000 fig. 8", f"sector law C = 1e6 ({lab} lock): the tip leaves the stall",
                        "margin ≥ 0 at C = 1e6",
                        f"α_max {m_['max_alpha_deg']['0.98']:.1f}°, margin {mm:+.1f}° (hinged {mh98:+.1f}°); "
                        f"stall area {_pct(m_['stall_area_fraction'])} (hinged {_pct(h['stall_area_fraction'])})",
                        "yes" if mm >= 0 else ("partly" if mm > mh98 + 0.25 else "no"),
                        (f"the valve freezes the hinge at its angle on entry (near the coning), so it carries "
                         f"only the moment of the flapping away from that angle (root peak "
                         f"{_kNm(m_['root_moment_peak_Nm'])}, against {_kNm(sp['root_moment_peak_Nm'])} for the "
                         f"spring); the margin improves by {mm - mh98:+.1f}°"
                         if lab == "hydraulic" else
                         f"the trim moves θ1c by {d_th1c:+.1f}° and θ1s by {d_th1s:+.1f}°; at ψ = 270° the pitch "
                         f"at r/R 0.98 falls {dth:+.1f}° but the inflow angle falls {din:+.1f}° (the locked blade "
                         f"no longer flaps up on the retreating side, the relief seed 000 sec. 1 describes), "
                         f"net α {dal:+.1f}° there; the worst margin moves from ψ = "
                         f"{h['psi_min_margin_deg']['0.98']:.0f}° to {m_['psi_min_margin_deg']['0.98']:.0f}°. "
                         "Stiffer locks do not remove it (section 'sweeps')." + ph_txt)))
    rows.append(Row("000 fig. 9", "r/R 0.91 (high-lift section) also leaves the stall with SLES",
                    "margin ≥ 0 with SLES",
                    f"margin hinged {mh91:+.1f}°, spring {ms91:+.1f}°, hydraulic {my91:+.1f}°",
                    "yes" if min(ms91, my91) >= 0 and mh91 < 0 else ("partly" if max(ms91, my91) >= 0 else "no"),
                    "the 0.91 station is only just stalled on the hinged rotor (α_crit of the NACA 23012 "
                    "stand-in is higher than the tip section's), so the lock's small α change suffices there"))
    rows.append(Row("000 figs. 8-9", "the tip (0.98) is deeper in stall than 0.91", "yes (both laws)",
                    f"margin 0.98 − 0.91: hinged {mh98 - mh91:+.1f}°, spring {ms98 - ms91:+.1f}°, "
                    f"hydraulic {my98 - my91:+.1f}°",
                    "yes" if max(mh98 - mh91, ms98 - ms91, my98 - my91) < 0 else "no",
                    "lower α_crit of the tip section at the same Mach, and α peaks near the tip"))
    fr = {k: out[k][3] for k in out}
    rows.append(Row("000 fig. 10", "SLES reduces the flapping drastically (spring lock)",
                    "drastic reduction",
                    f"peak-to-peak over the revolution {h['flap_peak_to_peak_deg']:.1f}° → "
                    f"{sp['flap_peak_to_peak_deg']:.1f}°; on the locked half {h['flap_ptp_retreating_deg']:.1f}° → "
                    f"{sp['flap_ptp_retreating_deg']:.1f}°, mean {h['flap_mean_deg']:.1f}° → "
                    f"{sp['flap_mean_deg']:.1f}°",
                    "yes" if sp["flap_peak_to_peak_deg"] < 0.5 * h["flap_peak_to_peak_deg"] else "no",
                    "the spring holds the blade about the hub plane (β_ref = 0): on the locked half it is pulled "
                    f"from the coning (~{h['flap_mean_deg']:.0f}°) to ~0°, and released at the sector's end it "
                    "swings up on the advancing side; the seed's calculation presumably holds it about a reference "
                    "near the coning (its eq. 5 leaves the reference open)"))
    rows.append(Row("000 fig. 10", "SLES reduces the flapping drastically (hydraulic lock)",
                    "drastic reduction",
                    f"peak-to-peak over the revolution {h['flap_peak_to_peak_deg']:.1f}° → "
                    f"{hy['flap_peak_to_peak_deg']:.1f}°; on the locked half {h['flap_ptp_retreating_deg']:.1f}° → "
                    f"{hy['flap_ptp_retreating_deg']:.1f}°",
                    "yes" if hy["flap_peak_to_peak_deg"] < 0.5 * h["flap_peak_to_peak_deg"] else
                    ("partly" if hy["flap_ptp_retreating_deg"] < 0.5 * h["flap_ptp_retreating_deg"] else "no"),
                    "the valve freezes the hinge at its angle on entry, so the flapping on the locked half all "
                    "but stops; the free half flaps as before, so the full-revolution peak-to-peak stays"))
    pit = [(k, out[k][0].controls["collective_rad"], fr[k]["pitch_270_deg"], fr[k]["pitch_max_deg"]) for k in out]
    dcol = [math.degrees(c - pit[0][1]) for _, c, _, _ in pit[1:]]
    rows.append(Row("000 fig. 11", "the required blade settings (pitch) decrease with SLES", "decrease",
                    "θ_0.75 " + ", ".join(f"{k} {math.degrees(c):.2f}°" for k, c, _, _ in pit)
                    + "; pitch at ψ = 270° " + ", ".join(f"{x:.1f}°" for _, _, x, _ in pit)
                    + "; peak pitch " + ", ".join(f"{x:.1f}°" for _, _, _, x in pit),
                    "yes" if max(dcol) < 0 and all(pit[0][2] > x for _, _, x, _ in pit[1:]) else "partly",
                    f"collective {dcol[0]:+.2f}° / {dcol[1]:+.2f}° and retreating-side pitch down, as the seed "
                    f"says; but the larger lateral cyclic (θ1c {d_th1c:+.1f}°, spring) raises the pitch near "
                    f"ψ ≈ {sp['pitch_max_psi_deg']:.0f}°, so the peak setting grows for the spring lock"))
    for nm, key, seedtxt in (("root", "root_moment_peak_Nm", "increases significantly (fig. 12)"),
                             ("r/R 0.54", "moment_054_peak_Nm", "increases slightly (fig. 13)")):
        rows.append(Row("000 figs. 12-13", f"flapwise moment at the {nm} with SLES", seedtxt,
                        f"peak hinged {_kNm(h[key])}, spring {_kNm(sp[key])}, hydraulic {_kNm(hy[key])}",
                        "", ""))
    dr = [sp["root_moment_peak_Nm"] - h["root_moment_peak_Nm"], hy["root_moment_peak_Nm"] - h["root_moment_peak_Nm"]]
    d54 = [sp["moment_054_peak_Nm"] - h["moment_054_peak_Nm"], hy["moment_054_peak_Nm"] - h["moment_054_peak_Nm"]]
    rows[-2].agree = "yes" if min(dr) > 5e3 else ("partly" if max(dr) > 5e3 else "no")
    rows[-2].why = (f"a free hinge carries no moment; the lock takes {_kNm(dr[0])} (spring) and {_kNm(dr[1])} "
                    "(hydraulic: only the moment of the flapping away from the frozen angle). Criterion: > 5 kN·m")
    r54 = [d / max(x, 1.0) for d, x in zip(d54, dr, strict=True)]
    rows[-1].agree = "yes" if all(0 <= d and rr < 0.25 for d, rr in zip(d54, r54, strict=True)) else (
        "partly" if any(0 <= d for d in d54) else "no")
    rows[-1].why = (f"increase {_kNm(d54[0])} (spring, {100 * d54[0] / h['moment_054_peak_Nm']:+.0f} %), "
                    f"{_kNm(d54[1])} (hydraulic, {100 * d54[1] / h['moment_054_peak_Nm']:+.0f} %); criterion "
                    "'slight': ≥ 0 and under a quarter of the root's increase")
    hh = [x["hinge_moment_peak_Nm"] for x in (h, sp, hy)]
    har = [np.array(x["hinge_harmonics_Nm"]) for x in (h, sp, hy)]
    dh = max(abs(hh[1] / hh[0] - 1), abs(hh[2] / hh[0] - 1))
    dharm = max(float(np.max(np.abs(har[k][1:4] - har[0][1:4]) / max(har[0][1:4].max(), 1.0))) for k in (1, 2))
    rows.append(Row("000 fig. 14", "feathering-hinge (control) moment: insignificant change in magnitude and "
                    "harmonic content", "insignificant",
                    f"peak hinged {hh[0]:.0f}, spring {hh[1]:.0f}, hydraulic {hh[2]:.0f} N·m; 1-3/rev amplitudes "
                    + "; ".join("/".join(f"{v:.0f}" for v in a[1:4]) for a in har) + " N·m",
                    "yes" if dh < 0.15 and dharm < 0.25 else ("partly" if dh < 0.3 else "no"),
                    f"criterion: peak within 15 % (here {100 * dh:.0f} %) and the 1-3/rev amplitudes within 25 % of "
                    f"the largest (here {100 * dharm:.0f} %). The hinge moment is K_pl·φ(e): torsion is driven by "
                    "c_m and the propeller moment, which the lock barely changes"))
    rr = [x["roll_moment_per_blade_270_Nm"] for x in (h, sp, hy)]
    rows.append(Row("000 fig. 15", "roll moment per blade: SLES adds a significant moment from the retreating "
                    "toward the advancing side", "significant, retreating → advancing (negative here)",
                    f"at ψ = 270°: hinged {_kNm(rr[0])}, spring {_kNm(rr[1])}, hydraulic {_kNm(rr[2])}; mean "
                    "over the retreating half " + ", ".join(_kNm(x["roll_per_blade_retreating_mean_Nm"])
                                                          for x in (h, sp, hy)),
                    "yes" if rr[1] < 1.5 * rr[0] and rr[2] < 1.5 * rr[0] else
                    ("partly" if min(rr[1:]) < 1.5 * rr[0] else "no"),
                    "sign: the roll moment is about +x, positive lifting the advancing side, so a moment acting "
                    "from the retreating toward the advancing side is negative (docs/simulator.md). Criterion: at "
                    "least 1.5 × the hinged value (which comes from the hinge offset alone) for both lock models; "
                    f"spring {rr[1] / rr[0]:.2f}×, hydraulic {rr[2] / rr[0]:.2f}× (the valve holds the coning angle "
                    "and so transmits only the moment of deviations). The hub mean stays trimmed to 0"))

    budget_rows = []
    for lab in out:
        for ps in (270.0, 300.0):
            b = bud[lab][ps]
            budget_rows.append([lab, f"{ps:.0f}", f"{b['theta']:.2f}", f"{b['phi']:+.2f}", f"{b['inflow']:.2f}",
                                f"{b['alpha']:.2f}", f"{b['beta']:.2f}"])
    ctrl_rows = [[lab, *(f"{math.degrees(t.controls[k]):.2f}" for k in
                        ("collective_rad", "cyclic_lateral_rad", "cyclic_longitudinal_rad", "shaft_pitch_rad")),
                  "yes" if t.trim_converged else "**no**",
                  ", ".join(f"{v:.0f}" for v in t.residual_vector), f"{fr[lab]['power_kW']:.0f}"]
                 for lab, t in trs.items()]
    body = f"""mi8_v1 at {p.helicopter.mass_kg:.0f} kg, 330 km/h, every rotor trimmed (rotor_env.sim.trim: vertical and
propulsive force, hub roll and pitch moment), the sector law 180°-360° with
{p.sector_law.ramp_width_deg:.0f}° cosine ramps at C = {C:.0e} N·m/rad, fully faded in; the spring lock about the
hub plane and the hydraulic lock (valve model,
docs/simulator.md). Last of two revolutions from the trimmed periodic state, blade 0 in the curves. All trims
converged: **{'yes' if conv else 'NO'}**.

{_table(['rotor', 'θ_0.75, deg', 'θ1c, deg', 'θ1s, deg', 'α_s, deg', 'trimmed', 'residuals N, N, N·m, N·m',
         'power, kW'], ctrl_rows)}

Why the tip does not leave the stall — α at r/R 0.98 of blade 0 split as α = θ + φ − φ_inflow (seed 001 eq. 2;
θ: control pitch with twist at 0.98, φ: elastic tip torsion, φ_inflow = atan(U_P/U_T), which carries the flapping
velocity):

{_table(['rotor', 'ψ, deg', 'θ(0.98), deg', 'φ_tip, deg', 'φ_inflow, deg', 'α, deg', 'β, deg'], budget_rows)}

On the hinged rotor the blade flaps up through the retreating side (β rises from its minimum near ψ ≈ 200°
to its maximum near 300°); that upward velocity is part of U_P and keeps α lower (seed 000 sec. 1: "the
flapping motion results in such a redistribution ..."). The locked blade loses this relief, and the trimmed
cyclic does not take back more pitch than the relief it lost. The trim puts most of the change into lateral
cyclic θ1c (cos ψ, acting at ψ = 0°/180°), not into the sin ψ offload of ψ = 270°.

![α 0.98]({figs['alpha_098']}) ![α 0.91]({figs['alpha_091']})
![flapping]({figs['flapping']}) ![pitch]({figs['pitch']})
![root moment]({figs['root_moment']}) ![0.54 moment]({figs['moment_054']})
![hinge moment]({figs['hinge_moment']}) ![roll moment]({figs['roll_moment']})

Stall-margin disk maps (seed 001 style; red = stalled; blank = reverse flow): hinged, spring, hydraulic.

![hinged]({figs['disk_hinged']}) ![spring]({figs['disk_sectorspring']}) ![hydraulic]({figs['disk_sectorhydraulic']})
"""
    return body, rows


# ---------------------------------------------------------------------------------------------------
# Case: the trade-off sweeps of the fixed sector family (issue item 2)
# ---------------------------------------------------------------------------------------------------


def _sweep_plan(quick: bool) -> dict[str, list]:
    if quick:
        return {"C": [1e5, 1e6, 3e6, 1e7], "ramp": [10.0, 30.0, 90.0], "edges": [(180.0, 360.0), (150.0, 330.0),
                                                                              (210.0, 390.0), (225.0, 315.0)]}
    # edges: the half disk shifted in phase (120...210° start), narrowed, and cut at one end
    return {"C": [1e5, 3e5, 1e6, 2e6, 3e6, 1e7], "ramp": [0.0, 10.0, 30.0, 60.0, 90.0],
            "edges": [(180.0, 360.0), (120.0, 300.0), (135.0, 315.0), (150.0, 330.0), (165.0, 345.0),
                      (210.0, 390.0), (200.0, 340.0), (225.0, 315.0), (180.0, 330.0), (210.0, 360.0)]}


def _basis_check(preset: Preset, c: float) -> float:
    """Largest relative error of the reduced model's first three flap frequencies at stiffness C against the
    full FE eigen-analysis (docs/simulator.md's accuracy statement), for the basis spanning 0..C_max."""
    from rotor_env.physics.kernel import basis_flap_frequencies
    from rotor_env.physics.structure import solve_modes
    sim = Simulator(preset, FlightCondition.level(preset, 330.0 * KMH))
    red = basis_flap_frequencies(sim.basis, c)[:3]
    full = solve_modes(preset, stiffness_Nm_per_rad=c)
    fe = np.sort(2.0 * np.pi * full.freq_hz[[i for i, m in enumerate(full.motions) if m == "flap"]])[:3]
    return float(np.max(np.abs(red / fe - 1.0)))


@case("sweeps", "The trade-off the agent faces: the fixed sector family at 330 and 360 km/h (issue item 2)")
def case_sweeps(ctx: Ctx) -> tuple[str, list[Row]]:
    from rotor_env.sim.trim import trim, trim_cache_key
    plt = _plt()
    base = load_preset("mi8_v1")
    plan = _sweep_plan(ctx.quick)
    m_allow = base.helicopter.root_moment_allow_Nm
    c0 = base.lock.c_max_Nm_per_rad
    s0 = base.sector_law
    points = []          # dicts: speed, lock, family, label, C, ramp, start, end, converged, metrics...
    hinged = {}
    basis_err = {}
    for v in (330.0, 360.0):
        th, _, _, mh = trimmed_run(base, v, "hinged")
        hinged[v] = (th, mh)
        ctx.log(f"  sweeps {v:.0f} km/h hinged: {'ok' if th.trim_converged else 'FAILED'}")
        for lm in ("spring", "hydraulic"):
            specs = []
            for c in plan["C"]:
                specs.append(("C", f"C {c:.0e}", c, s0.ramp_width_deg, s0.start_deg, s0.end_deg))
            for w in plan["ramp"]:
                if w != s0.ramp_width_deg:
                    specs.append(("ramp", f"ramp {w:.0f}°", c0, w, s0.start_deg, s0.end_deg))
            for a, b in plan["edges"]:
                if (a, b) != (s0.start_deg, s0.end_deg):
                    specs.append(("edges", f"{a:.0f}-{b:.0f}°", c0, s0.ramp_width_deg, a, b))
            for fam, lab, c, w, a, b in specs:
                p = _sector_variant(_lock_variant(base, c_max_Nm_per_rad=c), ramp_width_deg=w, start_deg=a, end_deg=b)
                if c != c0:
                    # another basis (spans 0..C): its own hinged trim, warm-started from the base one's controls
                    if c not in basis_err:
                        basis_err[c] = _basis_check(p, c)
                    if cache.load(trim_cache_key(p, v * KMH, "hinged")) is None:
                        hw = trim(p, v * KMH, "hinged", x0=th.control_vector)
                        cache.store(trim_cache_key(p, v * KMH, "hinged"), hw.to_arrays())
                    hw, _, _, _ = trimmed_run(p, v, "hinged")
                    warm = hw if hw.trim_converged else None
                else:
                    warm = th if th.trim_converged else None
                try:
                    tr, _, _, m = trimmed_run(p, v, "sector", lm, warm=warm, ladder=True)
                except Exception as exc:  # noqa: BLE001 - a configuration the simulator refuses is a flagged point
                    ctx.log(f"    {lab}: {exc}")
                    tr, m = None, None
                ok = bool(tr is not None and tr.trim_converged and m is not None)
                points.append({"speed": v, "lock": lm, "family": fam, "label": lab, "C": c, "ramp": w, "start": a,
                               "end": b, "converged": ok, "m": m, "tr": tr,
                               "msg": "" if tr is None else tr.message[:80]})
                ctx.log(f"  sweeps {v:.0f} km/h {lm:9s} {lab:12s} {'ok' if ok else 'FAILED'}"
                        + (f" stall {m['stall_area_fraction']:.4f} root {m['root_moment_peak_Nm']:.0f}" if m else ""))

    # figures: stall area against peak root moment (and against M_allow), one panel per lock model
    figs = []
    marker = {"C": "o", "ramp": "s", "edges": "^"}
    fronts = {}
    for v in (330.0, 360.0):
        fig, axes = plt.subplots(1, 2, figsize=(12, 4.6), sharey=True)
        for ax, lm in zip(axes, ("spring", "hydraulic"), strict=True):
            pts = [q for q in points if q["speed"] == v and q["lock"] == lm]
            th, mh = hinged[v]
            if mh is not None:
                ax.axhline(100 * mh["stall_area_fraction"], color="k", ls=":", lw=1)
                ax.plot([0], [100 * mh["stall_area_fraction"]], "k*", ms=11, label="hinged")
            fr = pareto_front([(q["m"]["root_moment_peak_Nm"], q["m"]["stall_area_fraction"])
                               for q in pts if q["converged"]]
                              + ([(0.0, mh["stall_area_fraction"])] if mh is not None else []))
            on_front = set(fr)
            for fam in ("C", "ramp", "edges"):
                ok = [q for q in pts if q["family"] == fam and q["converged"]]
                ax.plot([q["m"]["root_moment_peak_Nm"] / 1e3 for q in ok],
                        [100 * q["m"]["stall_area_fraction"] for q in ok],
                        marker[fam], ls="", ms=7, label={"C": "stiffness level C", "ramp": "ramp width",
                                                          "edges": "sector edges"}[fam])
                for q in ok:   # label the Pareto points and the stiffness levels (the table lists every point)
                    xy = (q["m"]["root_moment_peak_Nm"], q["m"]["stall_area_fraction"])
                    if xy in on_front or fam == "C":
                        ax.annotate(q["label"], (xy[0] / 1e3, 100 * xy[1]), fontsize=6.5, xytext=(3, 3),
                                    textcoords="offset points")
            bad = [q for q in pts if not q["converged"] and q["m"] is not None]
            if bad:
                ax.plot([q["m"]["root_moment_peak_Nm"] / 1e3 for q in bad],
                        [100 * q["m"]["stall_area_fraction"] for q in bad],
                        "rx", ms=9, label="trim failed (last iterate)")
                for q in bad:
                    ax.annotate(q["label"], (q["m"]["root_moment_peak_Nm"] / 1e3, 100 * q["m"]["stall_area_fraction"]),
                                fontsize=6.5, color="r", xytext=(3, -9), textcoords="offset points")
            fronts[(v, lm)] = fr
            if fr:
                xs = [x / 1e3 for x, _ in fr]
                ys = [100 * y for _, y in fr]
                ax.step(xs, ys, where="post", color="0.3", lw=1.2, label="Pareto front (fixed laws)")
            ax.axvline(m_allow / 1e3, color="r", ls="--", lw=1, label=f"M_allow = {m_allow / 1e3:.0f} kN·m")
            ax.set_xlabel("peak flapwise root moment, kN·m")
            ax.set_title(f"mi8_v1 {v:.0f} km/h, {lm} lock", fontsize=10)
            ax.grid(alpha=0.3)
            sec = ax.secondary_xaxis("top", functions=(lambda x: x * 1e3 / m_allow, lambda x: x * m_allow / 1e3))
            sec.set_xlabel("peak root moment / M_allow", fontsize=8)
        axes[0].set_ylabel("stall area fraction, % of the disk")
        axes[0].legend(fontsize=7, loc="best")
        figs.append(_save(fig, ctx.fig(f"sweep_{v:.0f}")))

    # stall area and root moment against C (the stiffness-level sweep)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for v in (330.0, 360.0):
        for lm, ls in (("spring", "-"), ("hydraulic", "--")):
            q = sorted([q for q in points if q["speed"] == v and q["lock"] == lm and q["family"] == "C"],
                       key=lambda q: q["C"])
            okq = [x for x in q if x["converged"]]
            axes[0].semilogx([x["C"] for x in okq], [100 * x["m"]["stall_area_fraction"] for x in okq], "o" + ls,
                             label=f"{v:.0f} km/h {lm}")
            axes[1].semilogx([x["C"] for x in okq], [x["m"]["root_moment_peak_Nm"] / 1e3 for x in okq], "o" + ls,
                             label=f"{v:.0f} km/h {lm}")
            for x in q:
                if not x["converged"]:
                    axes[0].axvline(x["C"], color="r", lw=0.6, alpha=0.5)
        if hinged[v][1] is not None:
            axes[0].axhline(100 * hinged[v][1]["stall_area_fraction"], color="k", ls=":", lw=1)
    axes[1].axhline(m_allow / 1e3, color="r", ls="--", lw=1, label="M_allow")
    axes[0].set_ylabel("stall area fraction, %")
    axes[1].set_ylabel("peak root moment, kN·m")
    for ax in axes:
        ax.set_xlabel("sector-law level C, N·m/rad")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    axes[0].set_title("dotted: hinged; red lines: failed trims", fontsize=8)
    figs.append(_save(fig, ctx.fig("sweep_stiffness")))

    # table of every point
    trows = []
    for q in points:
        m = q["m"]
        cells = [f"{q['speed']:.0f}", q["lock"], q["label"], "yes" if q["converged"] else "**no**"]
        if m is not None:
            cells += [_pct(m["stall_area_fraction"]), f"{m['stall_margin_min_deg']['0.98']:+.1f}",
                      f"{m['root_moment_peak_Nm'] / 1e3:.1f}", f"{m['root_moment_peak_Nm'] / m_allow:.2f}",
                      f"{m['controls']['cyclic_lateral_deg']:.1f}", f"{m['power_kW']:.0f}"]
        else:
            cells += ["diverged"] + [""] * 5
        trows.append(cells)
    hrows = [[f"{v:.0f}", "hinged", "-", "yes" if hinged[v][0].trim_converged else "**no**",
              _pct(hinged[v][1]["stall_area_fraction"]), f"{hinged[v][1]['stall_margin_min_deg']['0.98']:+.1f}",
              "0", "0",
              f"{hinged[v][1]['controls']['cyclic_lateral_deg']:.1f}", f"{hinged[v][1]['power_kW']:.0f}"]
             for v in (330.0, 360.0) if hinged[v][1] is not None]

    # rows: what the trade-off says about seed 000's statements
    rows = []
    for v in (330.0, 360.0):
        for lm in ("spring", "hydraulic"):
            ok = [q for q in points if q["speed"] == v and q["lock"] == lm and q["converged"]]
            if not ok or hinged[v][1] is None:
                continue
            best = min(ok, key=lambda q: q["m"]["stall_area_fraction"])
            allow = [q for q in ok if q["m"]["root_moment_peak_Nm"] <= m_allow]
            best_a = min(allow, key=lambda q: q["m"]["stall_area_fraction"]) if allow else None
            h0 = hinged[v][1]["stall_area_fraction"]
            free = [q for q in ok if q["m"]["stall_margin_min_deg"]["0.98"] >= 0]
            rows.append(Row("000 sec. 5.2 (sweep)",
                            f"{v:.0f} km/h, {lm} lock: some fixed sector law removes the tip stall",
                            "C = 1e6 removes it (fig. 8)",
                            f"best {best['label']}: stall area {_pct(best['m']['stall_area_fraction'])} "
                            f"(hinged {_pct(h0)}), margin {best['m']['stall_margin_min_deg']['0.98']:+.1f}°, root "
                            f"{_kNm(best['m']['root_moment_peak_Nm'])}; best within M_allow: "
                            + (f"{best_a['label']} {_pct(best_a['m']['stall_area_fraction'])}" if best_a else "none"),
                            "yes" if free else "no",
                            f"{len(free)} of {len(ok)} converged laws reach margin ≥ 0 at r/R 0.98; the stall area "
                            f"falls by at most {100 * (1 - best['m']['stall_area_fraction'] / max(h0, 1e-12)):.0f} %"))
    from rotor_env.physics.structure import solve_modes
    f2 = {c: solve_modes(base, stiffness_Nm_per_rad=c).by_label()["F2"] for c in plan["C"]}
    for v in (330.0, 360.0):
        for lm in ("spring", "hydraulic"):
            cq = {q["C"]: q for q in points if q["speed"] == v and q["lock"] == lm and q["family"] == "C"
                  and q["converged"]}
            if c0 not in cq:
                continue
            above = [c for c in cq if 1.5 * c0 <= c <= 3.0 * c0]
            worse = [c for c in above if cq[c]["m"]["stall_area_fraction"] > cq[c0]["m"]["stall_area_fraction"]]
            rows.append(Row("000 sec. 5.2, fig. 7", f"{v:.0f} km/h, {lm}: a lock stiffer than 1e6 runs into the "
                            "F2 = 5/rev "
                            "(and F3 = 8/rev) resonance, so C_max = 1e6 was taken", "resonance slightly above 1e6",
                            "stall area " + ", ".join(f"C {c:.0e}: {_pct(cq[c]['m']['stall_area_fraction'])}"
                                                      for c in sorted(cq)) + "; F2 " + ", ".join(
                                f"{f2[c]:.2f}" for c in sorted(cq)) + "/rev",
                            "not yet" if not above else ("yes" if worse else "no"),
                            "criterion: the stall area at 2e6-3e6 exceeds that at 1e6. F2 crosses 5/rev at 1.14e6 "
                            "(docs/structure.md); the stiffer locks also drive the peak root moment past M_allow"))
    front_rows = []
    for (v, lm), fr in fronts.items():
        lab_of = {(q["m"]["root_moment_peak_Nm"], q["m"]["stall_area_fraction"]): q["label"] for q in points
                  if q["speed"] == v and q["lock"] == lm and q["converged"]}
        front_rows.append([f"{v:.0f}", lm, "; ".join(f"{lab_of.get((x, y), 'hinged')}: {x / 1e3:.1f} kN·m, "
                                                     f"{_pct(y)}" for x, y in fr)])
    n_fail = sum(not q["converged"] for q in points)
    f2_txt = ", ".join(f"{c:.0e}: {x:.2f}" for c, x in f2.items())
    be = ", ".join(f"C = {c:.0e}: {100 * e:.2f} %" for c, e in sorted(basis_err.items()))
    body = f"""mi8_v1 ({base.helicopter.mass_kg:.0f} kg), trimmed at every point. One parameter of the preset's
half-disk law (C = {c0:.0e} N·m/rad, {s0.start_deg:.0f}°-{s0.end_deg:.0f}°, {s0.ramp_width_deg:.0f}° ramps) is varied
at a time:
the stiffness level C, the ramp width, and the sector edges (start-end, shifted and narrowed). For C ≠ {c0:.0e} the
lock's C_max is set to C, so the simulator's Ritz basis spans 0…C (docs/simulator.md) and the hydraulic valve
closes at C; the reduced model's first three flap frequencies at C then differ from the full FE eigen-analysis by
{be} (docs/simulator.md states < 0.5 % for 0…3e6; this is the check beyond). Above C ≈ 1.14e6 F2 passes 5/rev
(seed 000 fig. 7): the seed's reason for C_max = 1e6; F2 per rev at the swept C: {f2_txt}.
{n_fail} of {len(points)} points did not trim (red ×
where a last iterate exists; the table says which). The Pareto front joins the fixed laws (and the hinged rotor)
not beaten on both stall area and root moment: a learned policy can be placed against it.

Pareto fronts of the fixed sector family (peak root moment, stall area), for placing a learned policy:

{_table(['km/h', 'lock', 'front (law: root moment, stall area)'], front_rows)}

![sweep 330]({figs[0]})
![sweep 360]({figs[1]})
![stiffness sweep]({figs[2]})

{_table(['km/h', 'lock', 'law', 'trimmed', 'stall area', 'margin 0.98, deg', 'root peak, kN·m', 'root / M_allow',
         'θ1c, deg', 'power, kW'], hrows + trows)}
"""
    return body, rows


# ---------------------------------------------------------------------------------------------------
# Case: seed 000, Version II at 360 and 400 km/h (figs. 16-19) and the paper's headline
# ---------------------------------------------------------------------------------------------------

V2_CONFIGS = ("mi8_v1", "mi8_v2", "mi8_v2_stiff_swept")
V2_LAWS = (("hinged", "hinged", None), ("SLES spring", "sector", "spring"), ("SLES hydraulic", "sector", "hydraulic"))


def _march(preset: Preset, speeds: list[float], law: str, lm: str | None, log, stop_after_fail: bool) -> dict:
    out, prev = {}, None
    for v in sorted(speeds):
        tr, sim, res, m = trimmed_run(preset, v, law, lm, warm=prev)
        out[v] = (tr, sim, res, m)
        ok = tr.trim_converged and m is not None
        log(f"    {preset.name} {v:5.0f} km/h {law:6s} {lm or '':9s} {'ok' if ok else 'FAILED'}")
        prev = tr if ok else None
        if not ok and stop_after_fail:
            break
    return out


@case("v2", "Seed 000, Version II (mi8_v2) at 360 and 400 km/h, the stiffer blade with the swept tip (figs. 16-19), "
      "and the headline: speed to which each configuration stays out of stall")
def case_v2(ctx: Ctx) -> tuple[str, list[Row]]:
    plt = _plt()
    grid = [float(v) for v in range(250, 421, 10)]
    speeds = {"mi8_v1": grid, "mi8_v2": grid,
              "mi8_v2_stiff_swept": [330.0, 360.0, 380.0, 400.0, 420.0] if ctx.quick else grid}
    data = {}
    for name in V2_CONFIGS:
        p = load_preset(name)
        for lab, law, lm in V2_LAWS:
            # the shipped grid holds mi8_v1 and mi8_v2; the stiff-swept variant is trimmed here (stop at its
            # first failed trim: the speeds above it cannot be flown)
            data[(name, lab)] = _march(p, speeds[name], law, lm, ctx.log,
                                       stop_after_fail=(name == "mi8_v2_stiff_swept"))

    def m_at(name, lab, v):
        e = data[(name, lab)].get(v)
        return e[3] if e is not None and e[0].trim_converged else None

    sw = load_preset("mi8_v2_stiff_swept")
    sim_sw = Simulator(sw, FlightCondition.level(sw, 100.0))
    swept_used = bool(np.any(sim_sw.swept_elements))

    # α curves at 360 and 400 km/h (figs. 16-19)
    figs = {}
    for v, members in ((360.0, [("mi8_v2", lab) for lab, _, _ in V2_LAWS]),
                       (400.0, [("mi8_v2", lab) for lab, _, _ in V2_LAWS]
                        + [("mi8_v2_stiff_swept", lab) for lab, _, _ in V2_LAWS])):
        for st in ("0.98", "0.91"):
            fig, ax = plt.subplots(figsize=(6.4, 3.8))
            crit_drawn = False
            for name, lab in members:
                e = data[(name, lab)].get(v)
                if e is None or e[3] is None:
                    continue
                tr, sim, res, _m = e
                sl = res.last_revs(1)
                a, mg = sim.station_alpha_margin(res, float(st))
                p_ = np.degrees(res.blade[sl, 0, BL.PSI])
                o = np.argsort(p_)
                ls = "-" if name == "mi8_v2" else "--"
                tag = "" if tr.trim_converged else " (trim FAILED)"
                line, = ax.plot(p_[o], np.degrees(a[sl, 0])[o], ls, lw=1.5, label=f"{name} {lab}{tag}")
                if not crit_drawn:
                    ax.plot(p_[o], np.degrees(a[sl, 0] + mg[sl, 0])[o], ":", color="k", lw=1, label="α_crit(M)")
                    crit_drawn = True
            ax.set_xlim(0, 360)
            ax.set_xticks(range(0, 361, 90))
            ax.set_xlabel("azimuth ψ, deg")
            ax.set_ylabel(f"α at r/R = {st}, deg")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
            fig_no = {(360.0, "0.98"): 16, (360.0, "0.91"): 17, (400.0, "0.98"): 18, (400.0, "0.91"): 19}[(v, st)]
            ax.set_title(f"{v:.0f} km/h, trimmed (seed 000 fig. {fig_no})", fontsize=9)
            figs[(v, st)] = _save(fig, ctx.fig(f"v2_alpha_{st.replace('.', '')}_{v:.0f}"))

    # headline: margin at 0.98 against speed
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    head = {}
    for name in V2_CONFIGS:
        for lab, _, _ in V2_LAWS:
            d = data[(name, lab)]
            vs = sorted(d)
            mg98 = [(d[v][3]["stall_margin_min_deg"]["0.98"] if d[v][0].trim_converged and d[v][3] else None)
                    for v in vs]
            mg91 = [(d[v][3]["stall_margin_min_deg"]["0.91"] if d[v][0].trim_converged and d[v][3] else None)
                    for v in vs]
            sa = [(d[v][3]["stall_area_fraction"] if d[v][0].trim_converged and d[v][3] else None) for v in vs]
            head[(name, lab)] = (clean_speed_kmh(vs, mg98), clean_speed_kmh(vs, mg91),
                                 max([v for v, m in zip(vs, mg98, strict=True) if m is not None], default=None))
            ls = {"hinged": ":", "SLES spring": "-", "SLES hydraulic": "--"}[lab]
            col = {"mi8_v1": "C0", "mi8_v2": "C1", "mi8_v2_stiff_swept": "C2"}[name]
            ok = [(v, m, s) for v, m, s in zip(vs, mg98, sa, strict=True) if m is not None]
            if ok:
                axes[0].plot([x[0] for x in ok], [x[1] for x in ok], ls, color=col, marker=".", label=f"{name} {lab}")
                axes[1].plot([x[0] for x in ok], [100 * x[2] for x in ok], ls, color=col, marker=".")
    axes[0].axhline(0, color="k", lw=0.8)
    axes[0].set_ylim(-12, 6)
    axes[0].set_ylabel("min stall margin at r/R 0.98, deg")
    axes[1].set_ylabel("stall area fraction, %")
    axes[1].set_ylim(0, 15)
    for ax in axes:
        ax.set_xlabel("speed, km/h")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, ncol=1)
    axes[0].set_title("trimmed; SLES switched on from 300 km/h (preset)", fontsize=9)
    figs["headline"] = _save(fig, ctx.fig("v2_headline"))

    # which of the two changes does what (the seed gives neither number): stiffness alone, sweep alone
    v2p = load_preset("mi8_v2")
    parts = {"mi8_v2": v2p,
             "sweep only": v2p.replace(blade=dataclasses.replace(v2p.blade, tip_sweep_deg=sw.blade.tip_sweep_deg,
                                                                 tip_sweep_start_r_over_R=sw.blade.tip_sweep_start_r_over_R)),
             "stiffer only": sw.replace(blade=dataclasses.replace(sw.blade, tip_sweep_deg=0.0)),
             "stiffer + swept": sw}
    dec, dec_rows = {}, []
    dec_speeds = [400.0] if ctx.quick else [340.0, 360.0, 380.0, 400.0]
    for nm, pp in parts.items():
        for lab, law, lm in V2_LAWS[:2]:
            d = _march(pp, [340.0] + dec_speeds if ctx.quick else dec_speeds, law, lm, ctx.log, stop_after_fail=True)
            dec[(nm, lab)] = d
            for v in dec_speeds:
                e = d.get(v)
                if e is None or e[3] is None or not e[0].trim_converged:
                    dec_rows.append([nm, lab, f"{v:.0f}", "no trim", "", "", "", ""])
                    continue
                m = e[3]
                dec_rows.append([nm, lab, f"{v:.0f}", f"{m['stall_margin_min_deg']['0.98']:+.1f}",
                                 f"{m['stall_margin_min_deg']['0.91']:+.1f}", _pct(m["stall_area_fraction"], 1),
                                 f"{m['controls']['collective_deg']:.2f}", f"{m['power_kW']:.0f}"])

    def dm(nm, v=400.0, lab="SLES spring"):
        e = dec[(nm, lab)].get(v)
        return None if e is None or e[3] is None or not e[0].trim_converged else e[3]
    dtxt = "; ".join(f"{nm} {dm(nm)['stall_margin_min_deg']['0.98']:+.1f}°" for nm in parts if dm(nm) is not None)
    ms_h, m2_h = dm("sweep only", lab="hinged"), dm("mi8_v2", lab="hinged")
    dcol = ("" if ms_h is None or m2_h is None else
            f"{ms_h['controls']['collective_deg'] - m2_h['controls']['collective_deg']:+.1f}°")

    rows = []

    def mar(name, lab, v, st):
        m = m_at(name, lab, v)
        return None if m is None else m["stall_margin_min_deg"][st]

    def mtxt(name, lab, v):
        m = m_at(name, lab, v)
        if m is None:
            return "no trim"
        return (f"margin 0.98 {m['stall_margin_min_deg']['0.98']:+.1f}°, "
                f"0.91 {m['stall_margin_min_deg']['0.91']:+.1f}°, "
                f"α_max 0.98 {m['max_alpha_deg']['0.98']:.1f}°")

    h360 = mar("mi8_v2", "hinged", 360.0, "0.98")
    rows.append(Row("000 figs. 16-17", "mi8_v2 at 360 km/h without SLES: in retreating-blade stall (implied: 360 km/h "
                    "is reached 'due to the stall elimination')", "stalled", mtxt("mi8_v2", "hinged", 360.0),
                    "not yet" if h360 is None else ("yes" if h360 < 0 else "no"),
                    "criterion: margin < 0 at r/R 0.98"))
    for lab in ("SLES spring", "SLES hydraulic"):
        a98, a91 = mar("mi8_v2", lab, 360.0, "0.98"), mar("mi8_v2", lab, 360.0, "0.91")
        rows.append(Row("000 figs. 16-17", f"mi8_v2 at 360 km/h with SLES ({lab.split()[1]} lock): out of stall at "
                        "r/R 0.98 and 0.91", "margin ≥ 0 at both", mtxt("mi8_v2", lab, 360.0),
                        "not yet" if a98 is None else ("yes" if min(a98, a91) >= 0 else ("partly" if max(a98, a91) >= 0
                                                                                         else "no")),
                        "the 0.91 station clears, the tip does not: the same limited α reduction as at 330 km/h "
                        "(section v1_330: the locked blade loses its flap-velocity relief)"))
        b98 = mar("mi8_v2", lab, 400.0, "0.98")
        b91 = mar("mi8_v2", lab, 400.0, "0.91")
        rows.append(Row("000 figs. 18-19", f"mi8_v2 at 400 km/h with SLES ({lab.split()[1]}): stall at the tip and at "
                        "r/R 0.91", "stalled at both", mtxt("mi8_v2", lab, 400.0),
                        "not yet" if b98 is None else ("yes" if max(b98, b91) < 0 else "partly"),
                        "criterion: margin < 0 at both stations"))
    h400 = m_at("mi8_v2", "hinged", 400.0)
    rows.append(Row("000 sec. 5.3", "mi8_v2 at 400 km/h without SLES: 'angles of attack very great'", "very great",
                    mtxt("mi8_v2", "hinged", 400.0), "not yet" if h400 is None else
                    ("yes" if h400["stall_margin_min_deg"]["0.98"] < -5 else "partly"),
                    "criterion: margin below −5° at r/R 0.98"))
    for lab in ("SLES spring", "SLES hydraulic"):
        c98, c91 = mar("mi8_v2_stiff_swept", lab, 400.0, "0.98"), mar("mi8_v2_stiff_swept", lab, 400.0, "0.91")
        v98 = mar("mi8_v2", lab, 400.0, "0.98")
        rows.append(Row("000 figs. 18-19", f"stiffer blade + swept tip at 400 km/h with SLES ({lab.split()[1]}): the "
                        "blade leaves the stall", "margin ≥ 0",
                        mtxt("mi8_v2_stiff_swept", lab, 400.0)
                        + ("" if v98 is None or c98 is None else f" (mi8_v2: {v98:+.1f}°)"),
                        "not yet" if c98 is None else ("yes" if min(c98, c91) >= 0 else
                                                       ("partly" if v98 is not None and c98 > v98 + 0.5 else "no")),
                        ("swept tip modelled (simple sweep theory, docs/simulator.md: blade.tip_sweep_deg "
                         f"{sw.blade.tip_sweep_deg:.0f}° from r/R {sw.blade.tip_sweep_start_r_over_R:.2f}, "
                         f"{int(np.sum(sim_sw.swept_elements))} of {sim_sw.swept_elements.size} elements). "
                         if swept_used else "the simulator does not use blade.tip_sweep_deg yet. ")
                        + f"Split at 400 km/h (SLES spring, margin at 0.98): {dtxt}. The stiffer blade helps a little "
                        "(the seed's mechanism: a larger equivalent hinge offset); the sweep hurts: it relieves only "
                        "the "
                        "advancing tip (normal Mach, power), while its lift per streamwise α (∝ cos Λ) and normal-"
                        f"section dynamic pressure cost lift that the trim restores with collective ({dcol} at "
                        "400 km/h "
                        "hinged), raising the retreating α. Radial-flow stall delay, which swept tips are credited "
                        "with, is not modelled (docs/simulator.md). Neither the EI factor 1.5 nor the 20° sweep is "
                        "the seed's (chosen, docs/presets.md)"))
    seed_head = {("mi8_v1", "hinged"): "< 330 (deep stall at 330)", ("mi8_v1", "SLES spring"): "≥ 330",
                 ("mi8_v1", "SLES hydraulic"): "≥ 330", ("mi8_v2", "hinged"): "< 360 (implied)",
                 ("mi8_v2", "SLES spring"): "≥ 360, < 400", ("mi8_v2", "SLES hydraulic"): "≥ 360, < 400",
                 ("mi8_v2_stiff_swept", "hinged"): "not stated", ("mi8_v2_stiff_swept", "SLES spring"): "≥ 400",
                 ("mi8_v2_stiff_swept", "SLES hydraulic"): "≥ 400"}
    lo_hi = {("mi8_v1", "hinged"): (None, 330), ("mi8_v1", "SLES spring"): (330, None),
             ("mi8_v1", "SLES hydraulic"): (330, None), ("mi8_v2", "hinged"): (None, 360),
             ("mi8_v2", "SLES spring"): (360, 400), ("mi8_v2", "SLES hydraulic"): (360, 400),
             ("mi8_v2_stiff_swept", "hinged"): (None, None), ("mi8_v2_stiff_swept", "SLES spring"): (400, None),
             ("mi8_v2_stiff_swept", "SLES hydraulic"): (400, None)}
    head_rows = []
    for key, ((t98, x98), (t91, _x91), vmax) in head.items():
        lo, hi = lo_hi[key]
        if x98 is None and not t98.startswith("<"):
            ag = "not yet"
        elif lo is None and hi is None:
            ag = "-"
        else:
            val = x98 if x98 is not None else 0.0
            ok_lo = lo is None or val >= lo
            ok_hi = hi is None or val < hi
            ag = "yes" if ok_lo and ok_hi else "no"
        head_rows.append([key[0], key[1], t98, t91, "-" if vmax is None else f"{vmax:.0f}", seed_head[key], ag])
        if ag != "-":
            hinged_x = head[(key[0], "hinged")][0][1]
            gain = ("" if key[1] == "hinged" or x98 is None or hinged_x is None
                    else f"; SLES gain {x98 - hinged_x:+.0f} km/h")
            rows.append(Row("000 headline", f"{key[0]} {key[1]}: speed up to which the blade stays out of "
                            "retreating-blade stall", seed_head[key] + " km/h",
                            f"{t98} km/h (r/R 0.98), {t91} km/h (r/R 0.91){gain}", ag,
                            "threshold: the trimmed rotor's smallest stall margin at r/R 0.98 (the tip, deeper in "
                            "stall than 0.91) ≥ 0, linear between the 10 km/h trim points; SLES is switched on from "
                            "300 km/h. The SLES gain is small for the reason of section v1_330"
                            + ("; for the stiff-swept variant see the split of the two changes above"
                               if key[0] == "mi8_v2_stiff_swept" else "")))
    h1, h2 = load_preset("mi8_v1").helicopter, v2p.helicopter
    body = f"""Trimmed mi8_v1 ({h1.mass_kg:.0f} kg), mi8_v2 ({h2.mass_kg:.0f} kg, drag area {h2.drag_area_m2:g} m²) and
mi8_v2_stiff_swept (flap EI × 1.5, {sw.blade.tip_sweep_deg:.0f}° tip sweep from r/R
{sw.blade.tip_sweep_start_r_over_R:.2f}; both chosen, seed 000 gives no numbers) at 250-420 km/h, hinged and with the
half-disk law at C = 1e6 N·m/rad (spring and hydraulic lock). mi8_v1 and mi8_v2 come from the shipped trim grid;
the stiff-swept variant is trimmed here ({'quick: 330-420 km/h only' if ctx.quick else 'every 10 km/h'}), each speed
warm-started from the last. Swept tip used by the simulator: **{'yes' if swept_used else 'no'}**. Note for the
stiff variant: its F2 reaches 5/rev already at C ≈ 1.9e5 N·m/rad (docs/structure.md), so C_max = 1e6 lies past that
crossing (F2 = 5.35/rev at 1e6), not below it as for Version I.

**Headline threshold** ("out of retreating-blade stall"): the trimmed rotor's smallest stall margin on the
retreating side at r/R 0.98 is ≥ 0 (the column for 0.91 uses the same rule at that station); the speed is
interpolated linearly between the 10 km/h points. "Trim limit": highest speed with a converged trim.

{_table(['configuration', 'law', 'out of stall to (0.98), km/h', 'out of stall to (0.91), km/h', 'trim limit, km/h',
         "seed 000", 'agree?'], head_rows)}

![headline]({figs['headline']})

The two changes of the stiff-swept variant taken apart (trimmed, speed-marched; margin in degrees):

{_table(['variant', 'law', 'km/h', 'margin 0.98', 'margin 0.91', 'stall area', 'θ_0.75, deg', 'power, kW'], dec_rows)}

![α 0.98 at 360]({figs[(360.0, '0.98')]}) ![α 0.91 at 360]({figs[(360.0, '0.91')]})
![α 0.98 at 400]({figs[(400.0, '0.98')]}) ![α 0.91 at 400]({figs[(400.0, '0.91')]})
"""
    return body, rows


# ---------------------------------------------------------------------------------------------------
# Case: seed 001, light helicopter at 180 km/h: pull-ups (figs. 6-12) and power against speed (fig. 2)
# ---------------------------------------------------------------------------------------------------

PULLUP_COLLECTIVE_DEG = 21.44      # seed 001 figs. 10-11 ("blade collective pitch 21.44 deg")
PULLUP_SHAFT_DEG = {"collective pull-up": -3.96, "mixed pull-up": 0.0}
PULLUP_PEAK_ALPHA_DEG = 12.5       # seed 001: "the maximum attack angles reach value of 12-13°"


def _match_collective(p: Preset, cyc: tuple[float, float], lo: float, hi: float, target: float) -> float:
    """θ_0.75 (deg) at which the collective pull-up's peak disk α (U_T > 0.1 ΩR) is ``target`` (bisection)."""
    f = {}

    def peak(x):
        if x not in f:
            f[x] = pullup_run(p, x, PULLUP_SHAFT_DEG["collective pull-up"], cyc)[2]["disk_alpha_max_deg"]
        return f[x]
    if peak(lo) > target or peak(hi) < target:
        return math.nan
    for _ in range(12):
        mid = 0.5 * (lo + hi)
        if peak(mid) < target:
            lo = mid
        else:
            hi = mid
        if hi - lo < 0.02:
            break
    return 0.5 * (lo + hi)


@case("light", "Seed 001, light helicopter (light_3blade) at 180 km/h: collective and mixed pull-ups (figs. 6-12), "
      "power against speed (fig. 2)")
def case_light(ctx: Ctx) -> tuple[str, list[Row]]:
    from rotor_env.cli.simulate import write_plots
    from rotor_env.sim.helicopter import level_flight
    plt = _plt()
    p = load_preset("light_3blade")
    tr, sim_l, res_l, ml = trimmed_run(p, 180.0, "hinged")
    cyc = (tr.controls["cyclic_lateral_rad"], tr.controls["cyclic_longitudinal_rad"])
    col_level = math.degrees(tr.controls["collective_rad"])
    tw0, tw75 = _twist_at(p, 0.0), _twist_at(p, 0.75)
    # twist sensitivity (seed 001 gives no twist): the same blade with the twist removed, collective matched again
    p_nt = p.replace(blade=dataclasses.replace(p.blade, twist_deg=[0.0] * len(p.blade.twist_deg)))
    col_match = _match_collective(p, cyc, col_level, 16.0, PULLUP_PEAK_ALPHA_DEG)
    col_match_nt = _match_collective(p_nt, cyc, col_level - 4.0, 16.0, PULLUP_PEAK_ALPHA_DEG)
    readings = {"literal (θ_0.75 = 21.44°)": (p, PULLUP_COLLECTIVE_DEG),
                "21.44° at the blade root": (p, PULLUP_COLLECTIVE_DEG + tw75 - tw0),
                "matched (collective pull-up peak α 12.5°)": (p, col_match),
                "matched, twist removed (sensitivity)": (p_nt, col_match_nt)}
    runs, res_tab = {}, []
    for rd, (pp, col) in readings.items():
        if not np.isfinite(col):
            continue
        for man, sp in PULLUP_SHAFT_DEG.items():
            sim, res, m = pullup_run(pp, col, sp, cyc)
            runs[(rd, man)] = (sim, res, m)
            res_tab.append([rd, man, f"{col:.2f}", f"{sp:+.2f}", f"{m['disk_alpha_max_deg']:.1f}",
                            f"{m['disk_alpha_max_psi_deg']:.0f}", f"{m['disk_alpha_max_r']:.2f}",
                            _pct(m["stall_area_fraction"], 1),
                            "-" if m["stall_r_min"] is None else f"{m['stall_r_min']:.2f}",
                            f"{m['thrust_N'] / 1e3:.1f}", f"{m['thrust_ptp_N'] / 1e3:.1f}",
                            f"{m['tip_torsion_max_deg'] - m['tip_torsion_min_deg']:.2f}", f"{m['periodicity']:.3f}"])

    figs = {}
    key = "matched (collective pull-up peak α 12.5°)"
    if (key, "collective pull-up") in runs:
        rl = [(man.split()[0], runs[(key, man)][1], runs[(key, man)][0]) for man in PULLUP_SHAFT_DEG]
        folder = Path(write_plots(rl, ctx.tmp / "light", f"light_3blade 180 km/h, θ_0.75 = {col_match:.2f}°")[0]).parent
        for man in ("collective", "mixed"):
            figs[f"alpha_{man}"] = ctx.copy_plot(folder / f"sim_disk_alpha_{man}.png", f"light_disk_alpha_{man}")
            figs[f"margin_{man}"] = ctx.copy_plot(folder / f"sim_disk_margin_{man}.png", f"light_disk_margin_{man}")
        klit = "literal (θ_0.75 = 21.44°)"
        lit = [(man.split()[0], runs[(klit, man)][1], runs[(klit, man)][0]) for man in PULLUP_SHAFT_DEG]
        folder2 = Path(write_plots(lit[:1], ctx.tmp / "light_lit",
                                   "light_3blade 180 km/h, literal θ_0.75 = 21.44°")[0]).parent
        figs["margin_literal"] = ctx.copy_plot(folder2 / "sim_disk_margin.png", "light_disk_margin_literal")
        knt = "matched, twist removed (sensitivity)"
        if (knt, "collective pull-up") in runs:
            rn = [(man.split()[0], runs[(knt, man)][1], runs[(knt, man)][0]) for man in PULLUP_SHAFT_DEG]
            folder3 = Path(write_plots(rn, ctx.tmp / "light_nt", f"light_3blade, twist removed, θ_0.75 = "
                                       f"{col_match_nt:.2f}°")[0]).parent
            for man in ("collective", "mixed"):
                figs[f"margin_nt_{man}"] = ctx.copy_plot(folder3 / f"sim_disk_margin_{man}.png",
                                                         f"light_disk_margin_notwist_{man}")
        # time plots: thrust, shaft torque, tip torsion (figs. 6-8, 12)
        fig, axes = plt.subplots(1, 3, figsize=(14, 3.6))
        for man in PULLUP_SHAFT_DEG:
            sim, res, _m = runs[(key, man)]
            sl = res.last_revs(2)
            rev = (res.t[sl] - res.t[sl][0]) * sim.omega / (2 * math.pi)
            axes[0].plot(rev, res.rotor[sl, ROT.THRUST] / 1e3, label=man)
            axes[1].plot(rev, res.rotor[sl, ROT.TORQUE] / 1e3, label=man)
            axes[2].plot(rev, np.degrees(res.blade[sl, 0, BL.PHI_TIP]), label=man)
        for ax, yl in zip(axes, ("thrust, kN (figs. 6a-7a)", "shaft torque, kN·m (figs. 6b-7b)",
                                 "tip torsion, deg (figs. 8b, 12)"), strict=True):
            ax.set_xlabel("revolutions (last two)")
            ax.set_ylabel(yl)
            ax.grid(alpha=0.3)
        axes[0].legend(fontsize=8)
        figs["time"] = _save(fig, ctx.fig("light_time"))

    # power against speed (fig. 2): the simplified helicopter, and the trimmed elastic rotor at a few speeds
    vs = np.arange(0.0, 251.0, 5.0)
    lf = [level_flight(p, v * KMH) for v in vs]
    pw = np.array([x.total_power_W for x in lf]) / 1e3
    i_min = int(np.argmin(pw))
    tv = [100.0, 180.0] if ctx.quick else [60.0, 100.0, 140.0, 180.0, 220.0]
    tpw = []
    for v in tv:
        t2, _, _, m2 = trimmed_run(p, v, "hinged")
        tpw.append((v, m2["power_kW"] if (m2 is not None and t2.trim_converged) else None,
                    math.degrees(t2.controls["shaft_pitch_rad"]) if t2.trim_converged else None))
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8))
    axes[0].plot(vs, pw, label="simplified helicopter (rotor_env.sim.helicopter)")
    ok = [(v, x) for v, x, _ in tpw if x is not None]
    axes[0].plot([v for v, _ in ok], [x for _, x in ok], "o", label="trimmed elastic rotor (shaft power)")
    axes[0].axvline(vs[i_min], color="k", ls=":", lw=1)
    axes[0].set_ylabel("power required, kW (seed 001 fig. 2a)")
    axes[1].plot(vs, [math.degrees(x.shaft_pitch_rad) for x in lf], label="simplified helicopter")
    ok2 = [(v, s) for v, _, s in tpw if s is not None]
    axes[1].plot([v for v, _ in ok2], [s for _, s in ok2], "o", label="trimmed elastic rotor")
    axes[1].plot([180.0], [PULLUP_SHAFT_DEG["collective pull-up"]], "r*", ms=10, label="seed 001: −3.96° at 180 km/h")
    axes[1].set_ylabel("shaft pitch, deg (fig. 2b)")
    for ax in axes:
        ax.set_xlabel("speed, km/h")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    figs["power"] = _save(fig, ctx.fig("light_power"))

    rows = []
    lit_c = runs.get(("literal (θ_0.75 = 21.44°)", "collective pull-up"))
    lit_m = runs.get(("literal (θ_0.75 = 21.44°)", "mixed pull-up"))
    rows.append(Row("001 fig. 10", "collective pull-up, controls as given (shaft −3.96°, collective 21.44°, read at "
                    "our reference radius 0.75R): peak α 12-13° near ψ = 270°, narrow tip stall", "12-13°, narrow",
                    f"peak α {lit_c[2]['disk_alpha_max_deg']:.0f}° at ψ {lit_c[2]['disk_alpha_max_psi_deg']:.0f}°, "
                    f"stall area {_pct(lit_c[2]['stall_area_fraction'], 0)}; "
                    f"thrust {lit_c[2]['thrust_N'] / 1e3:.0f} kN "
                    f"= {lit_c[2]['thrust_N'] / (p.helicopter.mass_kg * 9.80665):.1f} × weight",
                    "no",
                    f"seed 001 does not say where its collective is measured, nor its twist. Our trimmed level flight "
                    f"at 180 km/h needs θ_0.75 = {col_level:.2f}°: 21.44° is {PULLUP_COLLECTIVE_DEG - col_level:.0f}° "
                    f"more and stalls most of the retreating disk. Read at the root (θ_0.75 = "
                    f"{readings['21.44° at the blade root'][1]:.2f}° with our twist) it is still "
                    f"{runs[('21.44° at the blade root', 'collective pull-up')][2]['disk_alpha_max_deg']:.0f}°; the "
                    f"seed's number must include an offset we cannot reconstruct (reference radius, twist, zero-lift "
                    f"angle of the ILH sections or the swashplate's kinematics)"))
    if np.isfinite(col_match):
        mc, mm = runs[(key, "collective pull-up")][2], runs[(key, "mixed pull-up")][2]
        narrow = mc["stall_area_fraction"] <= 0.03 and (mc["stall_r_min"] is None or mc["stall_r_min"] >= 0.75)
        rows.append(Row("001 fig. 10", f"collective pull-up, collective matched to the peak α (θ_0.75 = "
                        f"{col_match:.2f}°, {col_match - col_level:+.2f}° above level flight): where the peak lies "
                        "and how large the stall zone is", "near ψ = 270°, narrow zone at the tip",
                        f"peak α {mc['disk_alpha_max_deg']:.1f}° at ψ {mc['disk_alpha_max_psi_deg']:.0f}°, r/R "
                        f"{mc['disk_alpha_max_r']:.2f}; stall area {_pct(mc['stall_area_fraction'], 1)}"
                        + ("" if mc["stall_r_min"] is None else f", stalled from r/R {mc['stall_r_min']:.2f}"),
                        "yes" if narrow and abs(mc["disk_alpha_max_psi_deg"] - 270) <= 45 else "partly",
                        "one number (the collective) is matched to the seed's peak α, because its reference is "
                        "unknown; "
                        "the location is then a prediction. Ours peaks inboard on the early retreating side, where "
                        "U_T is small (μ = {:.2f}) and the −8.5° twist unloads the tip. Criterion 'narrow': stall area "
                        "≤ 3 % and no stall inboard of 0.75R".format(runs[(key, "collective pull-up")][0].mu)))
        vast = mm["stall_area_fraction"] >= 0.10
        rows.append(Row("001 fig. 11", "mixed pull-up (shaft pitch 0°, same collective): peak α 18-20° near the "
                        "retreating blade, a vast stall zone", "18-20°, vast",
                        f"peak α {mm['disk_alpha_max_deg']:.1f}° at ψ {mm['disk_alpha_max_psi_deg']:.0f}°, r/R "
                        f"{mm['disk_alpha_max_r']:.2f}; stall area {_pct(mm['stall_area_fraction'], 1)} (collective "
                        f"pull-up {_pct(mc['stall_area_fraction'], 1)})",
                        "yes" if 17.0 <= mm["disk_alpha_max_deg"] <= 21.0 and vast else
                        ("partly" if mm["disk_alpha_max_deg"] > mc["disk_alpha_max_deg"] + 3 else "no"),
                        "the +3.96° of shaft pitch adds inflow up through the disk, which raises α most where U_T is "
                        "small (inboard, early retreating side): peak α {:+.1f}° (seed: about +6.5°), but the stall "
                        "zone stays inboard and small because the twisted tip is unloaded. Criterion 'vast': ≥ 10 % of "
                        "the disk. The literal controls give a vast zone ({}) but both pull-ups then stall"
                        .format(mm["disk_alpha_max_deg"] - mc["disk_alpha_max_deg"],
                                _pct(lit_m[2]["stall_area_fraction"], 0))))
        knt = "matched, twist removed (sensitivity)"
        if (knt, "collective pull-up") in runs:
            nc, nm_ = runs[(knt, "collective pull-up")][2], runs[(knt, "mixed pull-up")][2]
            rows.append(Row("001 figs. 10-11", "sensitivity, twist removed (collective matched again, θ_0.75 = "
                            f"{col_match_nt:.2f}°): peak place and stall zones of both pull-ups",
                            "12-13° near 270°, narrow tip zone; 18-20°, vast zone",
                            f"collective: {nc['disk_alpha_max_deg']:.1f}° at ψ {nc['disk_alpha_max_psi_deg']:.0f}°, "
                            f"r/R {nc['disk_alpha_max_r']:.2f}, stall {_pct(nc['stall_area_fraction'], 1)}"
                            + ("" if nc["stall_r_min"] is None else f" from r/R {nc['stall_r_min']:.2f}")
                            + f"; mixed: {nm_['disk_alpha_max_deg']:.1f}° at ψ {nm_['disk_alpha_max_psi_deg']:.0f}°, "
                            f"stall {_pct(nm_['stall_area_fraction'], 1)}",
                            "yes" if (abs(nc["disk_alpha_max_psi_deg"] - 270) <= 45
                                      and nc["stall_area_fraction"] <= 0.03
                                      and nm_["stall_area_fraction"] >= 0.10 and 17 <= nm_["disk_alpha_max_deg"] <= 21)
                            else "partly",
                            "not a calibration: it shows the peak's place and the zones' size hang on the twist, which "
                            "seed 001 does not give (our preset's −8.5° is chosen, docs/presets.md)"))
        rows.append(Row("001 figs. 6-7", "mixed pull-up: higher thrust, higher thrust amplitude and higher "
                        "shaft-torque "
                        "amplitude than the collective pull-up", "higher, higher, higher",
                        f"thrust {mc['thrust_N'] / 1e3:.1f} → {mm['thrust_N'] / 1e3:.1f} kN, peak-to-peak "
                        f"{mc['thrust_ptp_N'] / 1e3:.2f} → {mm['thrust_ptp_N'] / 1e3:.2f} kN; shaft torque "
                        f"peak-to-peak {mc['torque_ptp_Nm'] / 1e3:.2f} → {mm['torque_ptp_Nm'] / 1e3:.2f} kN·m",
                        "yes" if (mm["thrust_N"] > mc["thrust_N"] and mm["thrust_ptp_N"] > mc["thrust_ptp_N"]
                                  and mm["torque_ptp_Nm"] > mc["torque_ptp_Nm"]) else
                        ("partly" if mm["thrust_N"] > mc["thrust_N"] else "no"),
                        "matched collective, untrimmed, 20 revolutions (the seed's), last revolution"))
        tor_c = mc["tip_torsion_max_deg"] - mc["tip_torsion_min_deg"]
        tor_m = mm["tip_torsion_max_deg"] - mm["tip_torsion_min_deg"]
        rows.append(Row("001 figs. 8, 12", "mixed pull-up: larger blade torsion oscillations and control moments",
                        "larger",
                        f"tip torsion peak-to-peak {tor_c:.2f}° → {tor_m:.2f}°; hinge moment peak "
                        f"{mc['hinge_moment_peak_Nm']:.0f} → {mm['hinge_moment_peak_Nm']:.0f} N·m",
                        "yes" if tor_m > tor_c and mm["hinge_moment_peak_Nm"] > mc["hinge_moment_peak_Nm"]
                        else "partly",
                        "the torsion disk map of fig. 12 is shown as the tip torsion against time (the simulator "
                        "records torsion at the tip only)"))
    h3 = harmonics(res_l.rotor[res_l.last_revs(1), ROT.THRUST], 6)
    rows.append(Row("001 fig. 3", "level flight: the thrust oscillates three cycles per revolution", "3/rev",
                    f"largest thrust harmonic at 180 km/h: {int(np.argmax(h3[1:]) + 1)}/rev "
                    f"({h3[3]:.0f} N of {ml['thrust_N']:.0f} N)",
                    "yes" if int(np.argmax(h3[1:]) + 1) == 3 else "no", "trimmed level flight; N_b/rev filtering of a "
                    "three-bladed rotor"))
    rows.append(Row("001 fig. 2a", "power against speed: a bucket near the economical speed of about 100 km/h",
                    "≈ 100 km/h", f"minimum power {pw[i_min]:.0f} kW at {vs[i_min]:.0f} km/h (hover {pw[0]:.0f} kW)",
                    "yes" if 80 <= vs[i_min] <= 130 else "no",
                    "simplified helicopter (induced + profile + parasite power, κ = 1.15); criterion 80-130 km/h. The "
                    "trimmed elastic rotor's shaft power at " + ", ".join(
                        f"{v:.0f} km/h {x:.0f} kW" for v, x, _ in tpw if x is not None) + " follows the same curve"))
    lf180 = level_flight(p, 180.0 * KMH)
    f_imp = (math.tan(math.radians(3.96)) * p.helicopter.mass_kg * 9.80665
             / (0.5 * lf180.density_kg_m3 * (180 * KMH) ** 2))
    rows.append(Row("001 fig. 2b, fig. 10", "shaft (fuselage) pitch in level flight at 180 km/h (the collective "
                    "pull-up keeps it: −3.96°)", "−3.96°",
                    f"simplified helicopter {math.degrees(lf180.shaft_pitch_rad):.2f}°, trimmed elastic rotor "
                    f"{math.degrees(tr.controls['shaft_pitch_rad']):.2f}°",
                    "no" if abs(math.degrees(tr.controls["shaft_pitch_rad"]) + 3.96) > 1.0 else "yes",
                    f"our drag area {p.helicopter.drag_area_m2:g} m² is chosen (seed 001 gives none); −3.96° with "
                    f"the fuselage drag alone implies about {f_imp:.2f} m², and the rotor's own H-force tilts the "
                    "trimmed shaft further. The pull-ups above use the seed's −3.96° and 0°, not ours"))
    body = f"""light_3blade (1,100 kg, three blades, NACA 23012 stand-in for the ILH sections) at 180 km/h. Level flight
is trimmed (θ_0.75 {col_level:.2f}°, θ1c {math.degrees(cyc[0]):.2f}°, θ1s {math.degrees(cyc[1]):.2f}°, α_s
{math.degrees(tr.controls['shaft_pitch_rad']):.2f}°); the pull-ups then keep those cyclics ("constant swashplate
pitch", seed 001 fig. 6) and fly the seed's shaft pitch (−3.96° collective pull-up, 0° mixed pull-up) and a
collective, untrimmed, for 20 revolutions (the seed's), last revolution shown. **Reference radius of the collective:
ours is θ_0.75, at 0.75R** (docs/simulator.md); seed 001 does not state its own. Three readings of the seed's 21.44°:
literal at 0.75R, at the blade root, and matched (the θ_0.75 at which the collective pull-up's peak α is 12.5°, by
bisection). Peak α is over the whole disk outside reverse and slow flow (U_T > 0.1 ΩR).

{_table(['reading', 'manoeuvre', 'θ_0.75, deg', 'α_s, deg', 'peak α, deg', 'at ψ, deg', 'at r/R', 'stall area',
         'stalled from r/R', 'thrust, kN', 'thrust p-p, kN', 'tip torsion p-p, deg', 'periodicity'], res_tab)}

Disk maps (matched collective): α and stall margin, collective pull-up then mixed pull-up (seed 001 figs. 10-11);
then the stall margin with the literal controls (collective pull-up).

![α collective]({figs.get('alpha_collective', '')}) ![margin collective]({figs.get('margin_collective', '')})
![α mixed]({figs.get('alpha_mixed', '')}) ![margin mixed]({figs.get('margin_mixed', '')})
![margin literal]({figs.get('margin_literal', '')})

Twist removed (sensitivity, collective matched again): stall margin, collective then mixed pull-up.

![margin no twist collective]({figs.get('margin_nt_collective', '')})
![margin no twist mixed]({figs.get('margin_nt_mixed', '')})

![time plots]({figs.get('time', '')})

![power]({figs['power']})
"""
    return body, rows


# ---------------------------------------------------------------------------------------------------
# Case: seed 002, the hingeless compound rotor at 200-400 km/h, 100 % and 90 % rotor speed (figs. 3, 6-11)
# ---------------------------------------------------------------------------------------------------

SEED002_INSTALLED_KW = 2000.0   # seed 002 fig. 3a: the compound's total power at 400 km/h (taken as installed)


def _omega_variant(p: Preset, frac: float) -> Preset:
    return p if frac == 1.0 else p.replace(rotor=dataclasses.replace(p.rotor, omega_rad_s=p.rotor.omega_rad_s * frac))


def _hingeless_run(p: Preset, v_kmh: float, n_revs: int):
    """Trimmed (if the trim meets its residuals) or first-guess run of ``n_revs`` revolutions; returns
    (how, TrimResult | None, Simulator, SimResult, metrics)."""
    from rotor_env.sim.trim import simulate_trimmed, trimmed_state
    tr = trimmed_state(p, v_kmh * KMH, "hinged")
    resid_ok = bool(np.all(np.abs(tr.residual_vector) <= tr.tolerances.vector()))
    if tr.trim_converged:
        how = "trimmed"
    elif resid_ok:
        how = f"trim residuals met, periodicity {tr.periodicity:.3f} after 10 settling revs"
    else:
        how = None
    if how is not None:
        sim, res = simulate_trimmed(p, tr, n_revs)
    else:
        how = "FIRST-GUESS controls (trim failed: " + tr.message[:60] + ")"
        sim = Simulator(p, FlightCondition.level(p, v_kmh * KMH))
        res = sim.run("hinged", n_revs)
        tr = None
    return how, tr, sim, res, metrics(res, sim)


@case("hingeless", "Seed 002, hingeless six-bladed compound (hingeless_6blade) at 200, 300, 400 km/h, 100 % and 90 % "
      "rotor speed (figs. 6-11), and the conventional version's power (fig. 3)")
def case_hingeless(ctx: Ctx) -> tuple[str, list[Row]]:
    from rotor_env.cli.simulate import write_plots
    from rotor_env.physics.airfoils import load_airfoil, lookup_numpy, pack_airfoils
    from rotor_env.sim.helicopter import level_flight
    plt = _plt()
    base = load_preset("hingeless_6blade")
    n_revs = 20 if ctx.quick else 40
    runs = {}
    for frac in (1.0, 0.9):
        p = _omega_variant(base, frac)
        for v in (200.0, 300.0, 400.0):
            runs[(frac, v)] = _hingeless_run(p, v, n_revs)
            ctx.log(f"  hingeless {frac:.0%} {v:.0f} km/h: {runs[(frac, v)][0]}")
    tab = []
    for (frac, v), (how, _tr, _sim, _res, m) in runs.items():
        tab.append([f"{frac:.0%}", f"{v:.0f}", how, f"{m['controls']['collective_deg']:.2f}",
                    f"{m['controls']['shaft_pitch_deg']:.2f}", f"{m['thrust_N'] / 1e3:.2f}",
                    f"{m['thrust_ptp_N'] / 1e3:.2f}", f"{m['thrust_nb_amp_N'] / 1e3:.2f}",
                    f"{m['tip_torsion_90_deg']:+.2f}",
                    f"{m['tip_torsion_min_deg']:+.2f} @ {m['tip_torsion_min_psi_deg']:.0f}°",
                    f"{m['tip_torsion_max_deg']:+.2f} @ {m['tip_torsion_max_psi_deg']:.0f}°",
                    f"{m['power_kW']:.0f}", f"{m['periodicity']:.3f}"])

    # time runs (figs. 6-7), blade 0's last two revolutions
    figs = {}
    fig, axes = plt.subplots(2, 2, figsize=(12, 7), sharex=True)
    for j, frac in enumerate((1.0, 0.9)):
        for v in (200.0, 300.0, 400.0):
            _how, _tr, sim, res, _m = runs[(frac, v)]
            sl = res.last_revs(2)
            rev = (res.t[sl] - res.t[sl][0]) * sim.omega / (2 * math.pi)
            axes[0, j].plot(rev, res.rotor[sl, ROT.THRUST] / 1e3, label=f"{v:.0f} km/h")
            axes[1, j].plot(rev, np.degrees(res.blade[sl, 0, BL.PHI_TIP]), label=f"{v:.0f} km/h")
        axes[0, j].set_title(f"Ω = {base.rotor.omega_rad_s * frac:.2f} rad/s ({frac:.0%})", fontsize=9)
        axes[0, j].set_ylabel("rotor thrust, kN (fig. 6)")
        axes[1, j].set_ylabel("tip torsion, deg (fig. 7)")
        axes[1, j].set_xlabel("revolutions (last two)")
        for ax in axes[:, j]:
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    figs["time"] = _save(fig, ctx.fig("hingeless_time"))
    rl = [(f"{frac:.0%}", runs[(frac, 400.0)][3], runs[(frac, 400.0)][2]) for frac in (1.0, 0.9)]
    folder = Path(write_plots(rl, ctx.tmp / "hl", "hingeless_6blade 400 km/h")[0]).parent
    for lab in ("100", "90"):
        figs[f"disk_{lab}"] = ctx.copy_plot(folder / f"sim_disk_alpha_{lab}.png", f"hingeless_disk_alpha_400_{lab}")

    # the tip section's c_l and c_m at ψ = 90° at 400 km/h (why the torsion there has the sign it has)
    tip_aero = {}
    for frac in (1.0, 0.9):
        _how, _tr, sim, res, _m = runs[(frac, 400.0)]
        sl = res.last_revs(1)
        p_ = np.degrees(res.blade[sl, 0, BL.PSI])
        i = int(np.argmin(np.abs(p_ - 90.0)))
        a = res.element[sl][i, 0, -1, EL.ALPHA]
        mach = res.element[sl][i, 0, -1, EL.MACH]
        names = sorted(set(base.blade.airfoil))
        af = base.blade.airfoil[int(np.searchsorted(base.blade.r_over_R, res.r_el_m[-1] / res.radius_m, "right") - 1)]
        pk = pack_airfoils([load_airfoil(n) for n in names])
        cl, _cd, cm = lookup_numpy(pk, names.index(af), a, mach)
        tip_aero[frac] = (math.degrees(float(a)), float(mach), float(cl), float(cm), af)
    harm_t = harmonics(np.degrees(runs[(1.0, 400.0)][3].blade[runs[(1.0, 400.0)][3].last_revs(1), 0, BL.PHI_TIP]), 8)
    n_dom = int(np.argmax(harm_t[2:]) + 2)
    from rotor_env.physics.structure import solve_modes
    t0 = solve_modes(base).by_label()["T0"]

    rows = []
    m100, m90 = runs[(1.0, 400.0)][4], runs[(0.9, 400.0)][4]
    for frac, m, seedv in ((1.0, m100, -4.0), (0.9, m90, -2.25)):
        ta = tip_aero[frac]
        rows.append(Row("002 figs. 7-8", f"400 km/h, {frac:.0%} rotor speed: tip torsion at ψ = 90°", f"{seedv:+.2f}°",
                        f"{m['tip_torsion_90_deg']:+.2f}° (range {m['tip_torsion_min_deg']:+.2f}° at ψ "
                        f"{m['tip_torsion_min_psi_deg']:.0f}° … {m['tip_torsion_max_deg']:+.2f}° at ψ "
                        f"{m['tip_torsion_max_psi_deg']:.0f}°)",
                        "yes" if abs(m["tip_torsion_90_deg"] - seedv) <= 1.0 else
                        ("partly" if m["tip_torsion_90_deg"] < 0 else "no"),
                        f"criterion ±1°. The model's blade has no chordwise offsets (c.g., elastic axis and a.c. "
                        f"coincide: docs/structure.md § 5), so torsion comes from c_m and the propeller moment only. "
                        "At "
                        f"ψ = 90° the tip ({ta[4]}, M {ta[1]:.2f}) sits at α {ta[0]:+.1f}° with c_l {ta[2]:+.2f} and "
                        f"c_m {ta[3]:+.3f}: a symmetric section has c_m0 = 0, and the transonic a.c. shift "
                        f"(c_m = −Δx·c_l) is nose-up for the advancing tip's negative lift. The seed's −4° needs a "
                        f"nose-down moment the tables and the straight blade do not have (a cambered or reflexed tip "
                        f"c_m0, or an a.c. ahead of the elastic axis)"))
    rows.append(Row("002 figs. 7-8", "400 km/h: the reduced rotor speed limits the advancing-side tip torsion",
                    "−4° → −2.25° (range 4.05° → 2.2°)",
                    f"range {m100['tip_torsion_max_deg'] - m100['tip_torsion_min_deg']:.2f}° → "
                    f"{m90['tip_torsion_max_deg'] - m90['tip_torsion_min_deg']:.2f}°",
                    "yes" if (m90['tip_torsion_max_deg'] - m90['tip_torsion_min_deg']) <
                    (m100['tip_torsion_max_deg'] - m100['tip_torsion_min_deg']) else "no",
                    f"lower advancing-tip Mach ({tip_aero[1.0][1]:.2f} → {tip_aero[0.9][1]:.2f}): less transonic "
                    "moment and drag on the advancing tip, as the seed reasons"))
    rows.append(Row("002 fig. 8", "torsion cycles per revolution follow the first torsion mode",
                    "T0 = 4.55/rev (Tab. 2)",
                    f"largest tip-torsion harmonic above 1/rev at 400 km/h, 100 %: {n_dom}/rev "
                    f"(model T0 = {t0:.2f}/rev)",
                    "yes" if abs(n_dom - t0) <= 1.0 else "no", "harmonics 2-8 of blade 0's tip torsion"))
    rows.append(Row("002 fig. 6", "400 km/h: smaller thrust oscillation at 90 % rotor speed", "smaller",
                    f"thrust peak-to-peak {m100['thrust_ptp_N'] / 1e3:.2f} kN → {m90['thrust_ptp_N'] / 1e3:.2f} kN "
                    f"(6/rev amplitude {m100['thrust_nb_amp_N'] / 1e3:.2f} → {m90['thrust_nb_amp_N'] / 1e3:.2f} kN), "
                    f"mean {m100['thrust_N'] / 1e3:.1f} / {m90['thrust_N'] / 1e3:.1f} kN",
                    "yes" if m90["thrust_ptp_N"] < m100["thrust_ptp_N"] else "no",
                    f"at 100 % the advancing tip reaches M {tip_aero[1.0][1]:.2f}, where the tables' lift slope falls "
                    "and the wave drag rises steeply (docs/airfoils.md); at 90 % (M "
                    f"{tip_aero[0.9][1]:.2f}) the oscillation all but vanishes. Its size at 100 % (6/rev amplitude "
                    f"{100 * m100['thrust_nb_amp_N'] / m100['thrust_N']:.0f} % of the mean thrust) is far above what "
                    "a six-bladed rotor usually shows and is not explained further here: a check for the "
                    "simulator's transonic tip (the seed gives no number)"))
    for v in (200.0, 300.0, 400.0):
        a, b = runs[(1.0, v)][4], runs[(0.9, v)][4]
        rows.append(Row("002 sec. 3, figs. 9, 11", f"{v:.0f} km/h: at 90 % rotor speed the same thrust needs more "
                        "collective and a larger coning", "more collective, larger cone",
                        f"θ_0.75 {a['controls']['collective_deg']:.2f}° → {b['controls']['collective_deg']:.2f}°; mean "
                        f"flap {a['flap_mean_deg']:.2f}° → {b['flap_mean_deg']:.2f}°",
                        "yes" if b["controls"]["collective_deg"] > a["controls"]["collective_deg"] and
                        b["flap_mean_deg"] > a["flap_mean_deg"] else
                        ("partly" if b["flap_mean_deg"] > a["flap_mean_deg"] or
                         b["controls"]["collective_deg"] > a["controls"]["collective_deg"] else "no"),
                        "hingeless: 'flap' is w_tip/(R − e). At 400 km/h the 100 % rotor loses lift on the transonic "
                        "advancing tip, which the trim makes up with collective" if v == 400.0 else
                        "hingeless: 'flap' is w_tip/(R − e)"))
    # power (fig. 3): compound and conventional with the simplified helicopter, the elastic rotor where it trims
    conv = base.replace(helicopter=dataclasses.replace(base.helicopter, wing_lift_share=0.0,
                                                       propeller_thrust_share=0.0))
    vs = np.arange(0.0, 401.0, 10.0)
    curves = {}
    for lab, pp in (("compound 100 %", base), ("compound 90 %", _omega_variant(base, 0.9)),
                    ("conventional 100 %", conv), ("conventional 90 %", _omega_variant(conv, 0.9))):
        curves[lab] = np.array([level_flight(pp, v * KMH).total_power_W for v in vs]) / 1e3
    conv_pts = []
    for v in ([250.0, 300.0, 350.0] if ctx.quick else [200.0, 250.0, 280.0, 300.0, 320.0, 340.0, 360.0, 380.0, 400.0]):
        how, _tr, _sim, _res, m = _hingeless_run(conv, v, 20)
        usable = not how.startswith("FIRST-GUESS")
        conv_pts.append((v, m["power_kW"] if usable else None, m["stall_area_fraction"] if usable else None, usable))
        ctx.log(f"  conventional {v:.0f} km/h: {how}")
    comp_pts = []
    for frac in (1.0, 0.9):
        pp = _omega_variant(base, frac)
        for v in (200.0, 300.0, 400.0):
            m = runs[(frac, v)][4]
            comp_pts.append((frac, v, m["power_kW"] + level_flight(pp, v * KMH).propeller_power_W / 1e3))
    fig, ax = plt.subplots(figsize=(7.5, 4.4))
    for lab, y in curves.items():
        ax.plot(vs, y, "-" if "100" in lab else "--", label=f"{lab} (simplified helicopter)")
    ok = [(v, x) for v, x, _, c in conv_pts if x is not None]
    ax.plot([v for v, _ in ok], [x for _, x in ok], "ks", label="conventional, trimmed elastic rotor")
    for frac, mk in ((1.0, "o"), (0.9, "v")):
        q = [(v, x) for f_, v, x in comp_pts if f_ == frac]
        ax.plot([v for v, _ in q], [x for _, x in q], "k" + mk, mfc="none",
                label=f"compound {frac:.0%}, trimmed rotor + propellers")
    ax.axhline(SEED002_INSTALLED_KW, color="r", ls=":", lw=1, label="2,000 kW (seed 002: compound at 400 km/h)")
    ax.set_xlabel("speed, km/h")
    ax.set_ylabel("total power required, kW (seed 002 fig. 3a)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6.5)
    figs["power"] = _save(fig, ctx.fig("hingeless_power"))
    i300 = int(np.argmin(np.abs(vs - 300.0)))
    c400 = [x for f_, v, x in comp_pts if f_ == 1.0 and v == 400.0][0]
    # in hover the wing carries nothing: the compound's hover power is the conventional one (level_flight applies
    # wing_lift_share at every speed, also at V = 0)
    hover = curves["conventional 100 %"][0]
    ratio = c400 / hover
    rows.append(Row("002 fig. 3a", "compound (wings + propellers) at 400 km/h: total power about 2,000 kW",
                    "2,000 kW", f"{c400:.0f} kW (trimmed rotor {m100['power_kW']:.0f} kW + propellers, η = 0.8); "
                    f"simplified helicopter {curves['compound 100 %'][-1]:.0f} kW",
                    "yes" if abs(c400 / SEED002_INSTALLED_KW - 1) <= 0.25 else "no",
                    f"criterion ±25 %. The drag area {base.helicopter.drag_area_m2:g} m² and the shares (wing "
                    f"{base.helicopter.wing_lift_share:g}, propeller {base.helicopter.propeller_thrust_share:g}) are "
                    "chosen (seed 002 gives none), and the propeller power is thrust × V / 0.8"))
    rows.append(Row("002 sec. 4", "power at 400 km/h ≈ three times the hover power", "≈ 3×",
                    f"{ratio:.2f}× (hover {hover:.0f} kW, simplified helicopter without wing lift)",
                    "yes" if 2.2 <= ratio <= 3.8 else "no",
                    "criterion 2.2-3.8×; the 400 km/h power is the trimmed rotor's plus the propellers', and depends "
                    "on the chosen drag area. Hover without wing lift (level_flight applies the wing share at every "
                    "speed, also at V = 0, which would give "
                    f"{curves['compound 100 %'][0]:.0f} kW)"))
    rows.append(Row("002 fig. 3a", "less total power at the reduced rotor speed",
                    "less", "; ".join(f"{v:.0f} km/h {a:.0f} → {b:.0f} kW" for (f1, v, a), (_f2, _v, b) in
                                      zip(comp_pts[:3], comp_pts[3:], strict=True)),
                    "yes" if all(b < a for (_f1, _v, a), (_f2, _v2, b) in zip(comp_pts[:3], comp_pts[3:], strict=True))
                    else "partly", "trimmed elastic rotor plus propellers; less profile power (Ω³) and, at 400 km/h, "
                    "less compressibility drag"))
    conv_txt = "; ".join(f"{v:.0f} km/h " + (f"{x:.0f} kW" if x is not None else "no trim")
                         + ("" if s_ is None else f" (stall {_pct(s_, 1)})") for v, x, s_, _c in conv_pts)
    over = [v for v, x, _s, _c in conv_pts if x is None or x > SEED002_INSTALLED_KW]
    within = [v for v, x, _s, _c in conv_pts if x is not None and x <= SEED002_INSTALLED_KW]
    okc = [(v, x) for v, x, _s, _c in conv_pts if x is not None]
    stall_on = [v for v, x, s_, _c in conv_pts if s_ is not None and s_ >= 0.01]
    grow = [(okc[i + 1][1] - okc[i][1]) / (okc[i + 1][0] - okc[i][0]) for i in range(len(okc) - 1)]
    comp_grow = (curves["compound 100 %"][i300] - curves["compound 100 %"][i300 - 5]) / 50.0
    rows.append(Row("002 fig. 3b", "conventional version (no wing, no propeller): maximum speed below 300 km/h, "
                    "limited by the growth of rotor power", "< 300 km/h",
                    f"trimmed elastic rotor: {conv_txt}; growth between the trimmed points "
                    + ", ".join(f"{g:.1f}" for g in grow) + " kW per km/h",
                    "yes" if over and min(over) <= 300.0 else "no",
                    f"installed power assumed = {SEED002_INSTALLED_KW:.0f} kW (the seed's compound at 400 km/h, the "
                    "same engines); limit = first speed whose trimmed power exceeds it or which does not trim: "
                    + (f"{min(over):.0f} km/h" if over else f"none up to {max(within):.0f} km/h")
                    + f". The simplified helicopter's compound grows {comp_grow:.1f} kW per km/h at 250-300 km/h. Our "
                    f"conventional rotor carries the whole drag of a chosen {base.helicopter.drag_area_m2:g} m² and "
                    "its power grows steeply only once the retreating blade stalls (stall area ≥ 1 % from "
                    + (f"{min(stall_on):.0f} km/h" if stall_on else "none of the speeds")
                    + "): the seed's limit below 300 km/h is not reproduced with this drag area and installed power"))
    sp400 = [runs[(f_, 400.0)][4]["controls"]["shaft_pitch_deg"] for f_ in (1.0, 0.9)]
    h400 = [runs[(f_, 400.0)][4]["hub_loads_mean"]["H_N"] for f_ in (1.0, 0.9)]
    rows.append(Row("002 fig. 5a", "compound with wings and propellers at high speed: fuselage (shaft) pitch close to "
                    "level", "close to 0°", f"400 km/h: α_s {sp400[0]:+.1f}° (100 %), {sp400[1]:+.1f}° (90 %)",
                    "yes" if max(abs(x) for x in sp400) <= 2.0 else "no",
                    f"criterion |α_s| ≤ 2°. With propeller share {base.helicopter.propeller_thrust_share:g} the rotor "
                    "is trimmed to zero propulsive force, so its own drag (hub H-force in shaft axes "
                    f"{h400[0] / 1e3:.1f} / {h400[1] / 1e3:.1f} kN: profile and transonic drag at μ ≈ 0.5) must be "
                    "cancelled by tilting the thrust forward. The seed's propellers presumably also overcome the "
                    "rotor's drag (a share above 1 in our terms); our shares are chosen"))
    a_disk = math.pi * base.rotor.radius_m ** 2
    t_h = base.helicopter.mass_kg * 9.80665
    p_ideal = t_h ** 1.5 / math.sqrt(2 * 1.225 * a_disk) / 1e3
    k3 = next(i for i, r in enumerate(rows) if r.seed == "002 sec. 4")
    rows[k3] = dataclasses.replace(rows[k3], why=rows[k3].why + f"; ideal induced hover power T^1.5/√(2ρA) = "
                                   f"{p_ideal:.0f} kW, figure of merit {p_ideal / hover:.2f}")
    body = f"""hingeless_6blade (2,500 kg; structure fitted to seed 002 Tab. 2 within 2.2 %, docs/structure.md) in its
compound form (wing lift share {base.helicopter.wing_lift_share:g}, propeller thrust share
{base.helicopter.propeller_thrust_share:g}: the rotor's targets are 70 % of the weight and no propulsive force). Each
case is trimmed by the simulator's trim (rotor_env.sim.trim) and then run {n_revs} revolutions (the seed's 40) from the
trimmed state; the lightly damped lag mode of the hingeless blade (no lag damper) decays slowly, so a few trims
meet their residuals but not the periodicity test after their 10 settling revolutions: they are flown with the
trimmed controls and marked so (the periodicity after the {n_revs} revolutions is in the last column).
90 % rotor speed: Ω = {0.9 * base.rotor.omega_rad_s:.2f} rad/s (seed 002: 39.96).

{_table(['Ω', 'km/h', 'controls', 'θ_0.75, deg', 'α_s, deg', 'thrust, kN', 'thrust p-p, kN', '6/rev amp, kN',
         'tip torsion at 90°, deg', 'min', 'max', 'rotor power, kW', 'periodicity'], tab)}

![time runs]({figs['time']})

Disk maps of α at 400 km/h (fig. 11), 100 % and 90 %:

![α 100]({figs['disk_100']}) ![α 90]({figs['disk_90']})

Power against speed (fig. 3a); the conventional version is the same preset with wing_lift_share = 0 and
propeller_thrust_share = 0. The simplified helicopter has no stall or compressibility; the trimmed elastic rotor
has both.

![power]({figs['power']})
"""
    return body, rows


# ---------------------------------------------------------------------------------------------------
# Case: the structural statements (seed 000 fig. 7, seed 002 Tab. 2): a short recheck of docs/structure.md
# ---------------------------------------------------------------------------------------------------

TAB2 = {1.0: {"F0": 1.072, "F1": 2.659, "F2": 4.941, "F3": 7.497, "C0": 0.616, "C1": 3.884, "T0": 4.553, "T1": 11.191},
        0.9: {"F0": 1.076, "F1": 2.682, "F2": 4.963, "F3": 7.519, "C0": 0.675, "C1": 4.101, "T0": 4.913, "T1": 12.094}}


@case("structure", "Blade structure: seed 000 fig. 7 (resonances of the locked blade) and seed 002 Tab. 2 (recheck)")
def case_structure(ctx: Ctx) -> tuple[str, list[Row]]:
    from rotor_env.physics.structure import fan_crossings, solve_modes
    p = load_preset("mi8_v1")
    _x, _c, cr = fan_crossings(p, harmonics=[5, 8], n_per_motion=5)
    f2 = [c["c_Nm_per_rad"] for c in cr if c["label"] == "F2" and c["harmonic"] == 5]
    f3 = [c["c_Nm_per_rad"] for c in cr if c["label"] == "F3" and c["harmonic"] == 8]
    ok = bool(f2 and f3 and 1e6 < f2[0] < 1.5e6 and 1e6 < f3[0] < 1.5e6)
    rows = [Row("000 fig. 7", "F2 and F3 (2nd, 3rd flap bending) reach 5/rev and 8/rev at a stiffness slightly above "
                "1e6 N·m/rad", "slightly above 1e6",
                f"F2 = 5/rev at {f2[0]:.3g}, F3 = 8/rev at {f3[0]:.3g} N·m/rad" if f2 and f3 else "no crossing",
                "yes" if ok else "no", "fitted by scripts/calibrate_mi8.py (docs/structure.md § 3): a calibration "
                "target, so agreement is by construction; criterion 1e6 < C < 1.5e6")]
    hl = load_preset("hingeless_6blade")
    errs, trows = [], []
    for frac, tab in TAB2.items():
        got = solve_modes(hl, omega_fraction=frac).by_label()
        for lab, ref in tab.items():
            e = got[lab] / ref - 1.0
            errs.append(abs(e))
            trows.append([f"{frac:.0%}", lab, f"{ref:.3f}", f"{got[lab]:.3f}", f"{100 * e:+.2f} %"])
    worst = max(errs)
    rows.append(Row("002 Tab. 2", "modal frequencies F0-F3, C0, C1, T0, T1 at 100 % and 90 % rotor speed",
                    "Tab. 2", f"worst error {100 * worst:.2f} % over the 16 entries", "yes" if worst <= 0.03 else "no",
                    "fitted within physical bounds (docs/structure.md § 3, criterion 3 %); the torsion modes' speed "
                    "dependence cannot be followed exactly (propeller moment gives a Southwell coefficient of 1)"))
    body = f"""A recheck of docs/structure.md with the current code: the fan crossings of mi8_v1
(rotor_env.physics.structure.fan_crossings) and Tab. 2 of seed 002 for hingeless_6blade (solve_modes at 100 % and
90 % rotor
speed).

{_table(['Ω', 'mode', 'Tab. 2', 'model', 'error'], trows)}
"""
    return body, rows


# ---------------------------------------------------------------------------------------------------
# The report file
# ---------------------------------------------------------------------------------------------------

HEADER = """# Validation: the model beside the seeds' figure statements

Generated by `python -m validation` (validation/); do not edit by hand, edit the generator
and re-run it. `--quick` uses fewer sweep points and speeds, `--only NAME ...` re-runs some sections and keeps
the others, `--slow` adds the long cases. Every number comes from the simulator and trim APIs of this
repository; the seeds' numbers are quoted from their text (the figures themselves are not in the seeds: their
captions and the sentences around them say what they show).

Trims come from the trim cache (rotor_env.sim.trim_cache: the user folder first, then the grid shipped in the package)
or are solved and stored there. A trim converges anywhere inside its tolerances (0.5 % of weight, 1 kN·m), so a
trim stored earlier from another warm start can move a figure in its last digit (e.g. a stall area of 2.70 % against
2.74 %); `--fresh` trims into an empty temporary cache and reads only the shipped grid, as on a fresh clone. This
file was generated that way when the last line below says so.

Conventions: ψ = 90° advancing, 270° retreating; "stall margin" = α_crit(M) − α (negative: stalled) on the
retreating side (180° < ψ < 360°); "stall area" = rotor_env.physics.loads' one metric (share of the disk, weighted by
r·dr·dψ, of retreating elements with U_T > 0.1 ΩR above α_crit(M)); moments are peaks over the blades in the
last revolution; every mi8 rotor is trimmed (vertical and propulsive force, hub roll and pitch moments) unless a
row says otherwise. Agreement: **yes** = the seed's statement holds in the model by the row's stated
criterion, **partly** = direction right but short of it (or one of two readings), **no** = it does not hold,
**not yet** = not computed (reason given).
"""


def _section_md(sec: Section) -> str:
    rows_json = json.dumps([dataclasses.asdict(r) for r in sec.rows], ensure_ascii=False)
    table = "\n".join([ROW_HEADER] + [r.md() for r in sec.rows]) if sec.rows else "(no seed statements here)"
    return (f"<!-- section:{sec.name} -->\n## {sec.title}\n\n{table}\n\n{sec.body.strip()}\n\n"
            f"_Computed in {sec.wall_s:.0f} s._\n<!-- rows:{sec.name} {rows_json} -->\n<!-- /section:{sec.name} -->\n")


def _parse_sections(text: str) -> dict[str, tuple[str, list[Row]]]:
    out = {}
    for m in re.finditer(r"<!-- section:(\w+) -->\n(.*?)<!-- /section:\1 -->\n", text, re.S):
        name, chunk = m.group(1), m.group(0)
        rm = re.search(r"<!-- rows:" + name + r" (\[.*?\]) -->", chunk, re.S)
        rows = [Row(**d) for d in json.loads(rm.group(1))] if rm else []
        out[name] = (chunk, rows)
    return out


def _summary(all_rows: list[tuple[str, Row]]) -> str:
    counts = {k: sum(r.agree == k for _, r in all_rows) for k in ("yes", "partly", "no", "not yet")}
    lines = ["## Summary: every seed statement", "",
             "Agreement counts: " + ", ".join(f"{k} {v}" for k, v in counts.items()) + ". Details and figures in "
             "the sections below.", "",
             "| # | seed, figure | statement | seed's number | model's number | agree? | why |",
             "|---|---|---|---|---|---|---|"]
    lines += [r.md(k + 1) for k, (_, r) in enumerate(all_rows)]
    return "\n".join(lines) + "\n"


def write_report(path: Path, new: dict[str, Section], quick: bool, fresh: bool = False) -> None:
    old = _parse_sections(path.read_text(encoding="utf-8")) if path.is_file() else {}
    chunks, all_rows = [], []
    for name, (title, slow, _f) in CASES.items():
        if name in new:
            chunks.append(_section_md(new[name]))
            all_rows += [(name, r) for r in new[name].rows]
        elif name in old:
            chunks.append(old[name][0])
            all_rows += [(name, r) for r in old[name][1]]
        else:
            why = "a slow case: run with --slow" if slow else "not run yet"
            r = Row("-", title, "-", "-", "not yet", why)
            chunks.append(_section_md(Section(name, title, f"Not computed: {why}.", [r])))
            all_rows.append((name, r))
    mode = ("quick (--quick)" if quick else "full") + (", fresh trim cache (--fresh)" if fresh else ", user trim cache")
    text = (HEADER + f"\nLast run: sections {', '.join(new) or '-'} in {mode} mode.\n\n" + _summary(all_rows) + "\n"
            + "\n".join(chunks))
    atomic_write_text(path, text)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m validation", description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer sweep points and speeds")
    ap.add_argument("--only", nargs="+", metavar="NAME", help="run only these cases (others kept from the file)")
    ap.add_argument("--slow", action="store_true", help="include the slow cases")
    ap.add_argument("--list", action="store_true", help="list the cases and exit")
    ap.add_argument("--fresh", action="store_true",
                    help="trim into an empty temporary cache (only the shipped grid is read), as on a fresh clone")
    ap.add_argument("--docs", default=str(DOCS_DIR), help="docs folder (default: the repository's docs/)")
    args = ap.parse_args(argv)
    if args.list:
        for name, (title, slow, _f) in CASES.items():
            print(f"{name:12s} {'(slow) ' if slow else ''}{title}")
        return 0
    names = args.only or [n for n, (_t, slow, _f) in CASES.items() if args.slow or not slow]
    unknown = [n for n in names if n not in CASES]
    if unknown:
        print(f"unknown case(s) {unknown}; known: {', '.join(CASES)}", file=sys.stderr)
        return 2
    docs = Path(args.docs)
    done = {}
    with tempfile.TemporaryDirectory() as tmp:
        if args.fresh:
            import os
            os.environ["ROTOR_ENV_CACHE_DIR"] = str(Path(tmp) / "trim_cache")
        ctx = Ctx(quick=args.quick, img=docs / "img", tmp=Path(tmp), log=lambda s: print(s, flush=True))
        for n in names:
            print(f"[validation] {n}: {CASES[n][0]}", flush=True)
            done[n] = CASES[n][2](ctx)
            print(f"[validation] {n} done in {done[n].wall_s:.0f} s", flush=True)
            write_report(docs / "validation.md", done, args.quick, args.fresh)
    print(f"wrote {docs / 'validation.md'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
