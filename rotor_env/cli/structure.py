"""The ``rotor-env modes`` and ``rotor-env fan`` subcommands (arguments are declared in rotor_env/cli/__init__.py).

``modes`` prints the blade's natural frequencies (Hz and per rev) with the labels of seed 002 Tab. 2;
``--json`` prints the fixed form read by other tools::

    {"preset": ..., "stiffness_Nm_per_rad": ..., "omega_rad_s": ..., "hub_type": ...,
     "modes": [{"label": "F0", "per_rev": ..., "hz": ..., "motion": "flap", "nodes": 0}, ...]}

``fan`` draws the frequencies per rev against log10 C with the harmonic lines n = 1..8 (seed 000 fig. 7)
and a Southwell plot (Hz against rotor speed), and with ``--json`` prints the curves and the crossings.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

from ..config import ConfigError, Preset, check_integer, load_preset
from ..physics.modes import ModalResult, fan_crossings, solve_modes, southwell_sweep

__all__ = ["run_modes", "run_fan", "modes_payload", "fan_payload", "TAB2_SET"]

#: The modes seed 002 Tab. 2 lists; `modes` always shows them (and whatever else lies below them).
TAB2_SET = ("F0", "F1", "F2", "F3", "C0", "C1", "T0", "T1")
HARMONICS = range(1, 9)
FAN_LOG10_C = np.linspace(3.0, 9.0, 121)
SOUTHWELL_FRACTIONS = np.linspace(0.0, 1.2, 25)


def _selected(res: ModalResult, n_modes: int | None) -> list[int]:
    if n_modes is not None:
        return list(range(min(n_modes, len(res.labels))))
    present = [res.labels.index(lab) for lab in TAB2_SET if lab in res.labels]
    top = max(res.per_rev[i] for i in present)
    return [i for i in range(len(res.labels)) if res.per_rev[i] <= top + 1e-12]


def modes_payload(preset: Preset, stiffness_Nm_per_rad: float | None = None, omega_fraction: float = 1.0,
                  n_modes: int | None = None) -> dict:
    """The JSON object of ``rotor-env modes`` (see the module docstring for its fixed form)."""
    if n_modes is not None:
        check_integer("--n-modes", n_modes, 1, math.inf)
    c = 0.0 if stiffness_Nm_per_rad is None else stiffness_Nm_per_rad
    res = solve_modes(preset, c, omega_fraction, n_per_motion=max(8, n_modes or 0))
    modes = [{"label": res.labels[i], "per_rev": float(res.per_rev[i]), "hz": float(res.freq_hz[i]),
              "motion": res.motions[i], "nodes": int(res.node_counts[i])} for i in _selected(res, n_modes)]
    hingeless = preset.rotor.hub_type == "hingeless"
    return {
        "preset": preset.name,
        "stiffness_Nm_per_rad": float(c),
        "omega_rad_s": float(res.omega_rad_s),
        "omega_fraction": float(omega_fraction),
        "hub_type": preset.rotor.hub_type,
        "root": "clamped (hingeless: the stiffness does not apply)" if hingeless else "flap hinge with spring C",
        "modes": modes,
    }


def run_modes(args: argparse.Namespace) -> int:
    """``rotor-env modes PRESET [--stiffness C] [--omega-fraction F] [--n-modes N] [--json]``."""
    preset = load_preset(args.preset)
    if args.stiffness is not None and preset.rotor.hub_type == "hingeless":
        print(f"rotor-env: note: {preset.name} is hingeless; --stiffness is ignored (clamped root)",
              file=sys.stderr)
    out = modes_payload(preset, args.stiffness, args.omega_fraction, args.n_modes)
    if args.json:
        print(json.dumps(out, indent=2))
        return 0
    om = out["omega_rad_s"]
    print(f"{preset.name}: {preset.description}")
    if preset.rotor.hub_type == "hingeless":
        root = out["root"]
    else:
        root = f"flap hinge, C = {out['stiffness_Nm_per_rad']:g} N·m/rad"
    print(f"Ω = {om:.4g} rad/s ({om * 30 / math.pi:.1f} rpm, {100 * args.omega_fraction:.0f} % of nominal); "
          f"root: {root}")
    print(f"{'label':6s} {'motion':8s} {'nodes':>5s} {'Hz':>9s} {'per rev':>8s}")
    for m in out["modes"]:
        print(f"{m['label']:6s} {m['motion']:8s} {m['nodes']:5d} {m['hz']:9.3f} {m['per_rev']:8.3f}")
    return 0


# ---------------------------------------------------------------------------------------------------
# fan
# ---------------------------------------------------------------------------------------------------


def fan_payload(preset: Preset) -> dict:
    """The data of ``rotor-env fan``: fan curves (articulated only), Southwell curves and crossings."""
    omega = preset.rotor.omega_rad_s
    out: dict = {"preset": preset.name, "hub_type": preset.rotor.hub_type, "omega_rad_s": omega,
                 "harmonics": list(HARMONICS)}
    if preset.rotor.hub_type == "hingeless":
        out["fan"] = None
        out["fan_note"] = "hingeless blade: no flapping hinge, the lock stiffness C does not apply"
    else:
        x, curves, crossings = fan_crossings(preset, HARMONICS, FAN_LOG10_C)
        out["fan"] = {"log10_c": x.tolist(),
                      "per_rev": {k: v.tolist() for k, v in curves.items()},
                      "crossings": crossings,
                      "c_max_Nm_per_rad": preset.lock.c_max_Nm_per_rad}
    fr, hz = southwell_sweep(preset, SOUTHWELL_FRACTIONS, 0.0)
    sw_cross = []
    for lab, y in hz.items():
        # crossing of ω = n Ω: y_hz = n f Ω / 2π; skip f = 0 where both are zero
        ratio = np.where(fr > 0, 2 * math.pi * y / np.maximum(fr * omega, 1e-300), np.inf)
        for n in HARMONICS:
            d = ratio[1:] - n
            for i in np.flatnonzero(np.sign(d[:-1]) * np.sign(d[1:]) < 0):
                t = d[i] / (d[i] - d[i + 1])
                sw_cross.append({"label": lab, "harmonic": int(n),
                                 "omega_fraction": float(fr[i + 1] + t * (fr[i + 2] - fr[i + 1]))})
    sw_cross.sort(key=lambda d: (d["label"], d["omega_fraction"]))
    out["southwell"] = {"omega_fraction": fr.tolist(), "hz": {k: v.tolist() for k, v in hz.items()},
                        "stiffness_Nm_per_rad": 0.0, "crossings": sw_cross}
    return out


def _plot(payload: dict, preset: Preset, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    style = {"F": ("tab:blue", "-"), "C": ("tab:green", "--"), "T": ("tab:red", "-.")}
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(13, 5.5))
    omega = payload["omega_rad_s"]
    sw = payload["southwell"]
    fr = np.asarray(sw["omega_fraction"])
    if payload["fan"] is not None:
        x = np.asarray(payload["fan"]["log10_c"])
        for lab, y in payload["fan"]["per_rev"].items():
            y = np.asarray(y)
            if y.min() > 9.0:
                continue
            col, ls = style[lab[0]]
            ax1.plot(x, y, color=col, ls=ls, lw=1.6)
            j = int(np.argmin(np.abs(y - np.clip(y, None, 8.8))[::-1]))
            ax1.annotate(lab, (x[-1 - j], min(y[-1 - j], 8.8)), fontsize=8, color=col,
                         xytext=(2, 2), textcoords="offset points")
        for c in payload["fan"]["crossings"]:
            if c["label"].startswith("F") and c["harmonic"] >= 2:
                ax1.plot(c["log10_c"], c["harmonic"], "o", ms=5, mfc="none", color="k")
        cmax = payload["fan"]["c_max_Nm_per_rad"]
        ax1.axvline(math.log10(cmax), color="k", lw=0.8, ls=":")
        ax1.text(math.log10(cmax), 0.3, f" C_max = {cmax:.0e}", fontsize=8)
        ax1.set_xlabel("log10 C (flap-hinge stiffness, N·m/rad)")
        ax1.set_title(f"{preset.name}: fan plot at Ω = {omega:.4g} rad/s (seed 000 fig. 7)")
        ax1.set_xlim(x[0], x[-1])
    else:
        # hingeless: per rev against rotor speed (what changes between seed 002 Tab. 2's two rows)
        for lab, y in sw["hz"].items():
            y = np.asarray(y)
            sel = fr > 0.3
            pr = 2 * math.pi * y[sel] / (fr[sel] * omega)
            if pr.min() > 9.0:
                continue
            col, ls = style[lab[0]]
            ax1.plot(fr[sel], pr, color=col, ls=ls, lw=1.6)
            ax1.annotate(lab, (fr[sel][-1], min(pr[-1], 8.8)), fontsize=8, color=col,
                         xytext=(2, 0), textcoords="offset points")
        ax1.set_xlabel("rotor speed / nominal")
        ax1.set_title(f"{preset.name}: frequencies per rev against rotor speed (hingeless)")
        for f in (0.9, 1.0):
            ax1.axvline(f, color="k", lw=0.8, ls=":")
    for n in HARMONICS:
        ax1.axhline(n, color="0.6", lw=0.7)
        ax1.text(ax1.get_xlim()[0], n + 0.05, f" n={n}", fontsize=7, color="0.4")
    ax1.set_ylim(0, 9)
    ax1.set_ylabel("frequency / Ω (per rev)")

    # Southwell: Hz against rotor speed with the n/rev rays
    fmax = 0.0
    for lab, y in sw["hz"].items():
        y = np.asarray(y)
        nom = y[np.argmin(np.abs(fr - 1.0))]
        if nom * 2 * math.pi / omega > 9.0:
            continue
        col, ls = style[lab[0]]
        ax2.plot(fr * omega * 30 / math.pi, y, color=col, ls=ls, lw=1.6)
        ax2.annotate(lab, (fr[-1] * omega * 30 / math.pi, y[-1]), fontsize=8, color=col,
                     xytext=(2, 0), textcoords="offset points")
        fmax = max(fmax, y.max())
    rpm = fr * omega * 30 / math.pi
    top = 1.05 * fmax
    for n in HARMONICS:
        ax2.plot(rpm, n * fr * omega / (2 * math.pi), color="0.6", lw=0.7)
        y_end = n * fr[-1] * omega / (2 * math.pi)
        if y_end <= top:
            ax2.text(rpm[-1], y_end, f"{n}/rev", fontsize=7, color="0.4")
        else:  # where the ray leaves the top of the panel
            ax2.text(top * 2 * math.pi / (n * omega) * omega * 30 / math.pi, top, f"{n}/rev", fontsize=7,
                     color="0.4", va="top", ha="right")
    ax2.axvline(omega * 30 / math.pi, color="k", lw=0.8, ls=":")
    ax2.set_ylim(0, top)
    ax2.set_xlim(0, rpm[-1] * 1.08)
    ax2.set_xlabel("rotor speed, rpm (dotted: nominal)")
    ax2.set_ylabel("natural frequency, Hz")
    root = "clamped root" if preset.rotor.hub_type == "hingeless" else "free hinge, C = 0"
    ax2.set_title(f"Southwell plot ({root})")
    for ax in (ax1, ax2):
        ax.grid(alpha=0.25)
    fig.text(0.01, 0.01, "F: flap (out-of-plane), C: lag (in-plane), T: torsion; digit: nodes (seed 002 Tab. 2)",
             fontsize=8)
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def run_fan(args: argparse.Namespace) -> int:
    """``rotor-env fan PRESET --out fan.png [--json]``."""
    preset = load_preset(args.preset)
    path = Path(args.out)
    if not path.parent.is_dir():
        raise ConfigError(f"--out {str(path)!r}: the folder {str(path.parent)!r} does not exist")
    if path.suffix.lower() not in (".png", ".pdf", ".svg"):
        raise ConfigError(f"--out {str(path)!r}: the file must end in .png, .pdf or .svg")
    payload = fan_payload(preset)
    _plot(payload, preset, path)
    payload["out"] = str(path)
    if args.json:
        print(json.dumps(payload))
    else:
        print(f"wrote {path}")
        if payload["fan"] is not None:
            for c in payload["fan"]["crossings"]:
                if c["label"].startswith("F") and c["harmonic"] >= 2:
                    print(f"  {c['label']} crosses {c['harmonic']}/rev at C = {c['c_Nm_per_rad']:.3g} N·m/rad")
        else:
            print(f"  {payload['fan_note']}")
    return 0
