"""Generate the trim grid shipped in rotor_env/data/trim_cache (trim issue, item 5).

For each preset, weight, lock law and lock model it trims speeds 250 … 420 km/h in ascending order, each
warm-started from the previous speed's trim (continuation), and stores every result, converged or
flagged, under its content hash (rotor_env.sim.trim.trimmed_state / rotor_env.sim.trim_cache). A speed whose trim
fails is stored flagged (trim_converged false) and the next speed starts cold again.

    .venv/bin/python scripts/make_trim_cache.py                 # the default grid into the package
    .venv/bin/python scripts/make_trim_cache.py --presets mi8_v1 --speeds-kmh 330 --out some_folder

Each entry is a few kB (periodic state, controls, residuals, Jacobian); the default grid stays ~1 MB.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from rotor_env.config import load_preset
from rotor_env.sim import trim_cache as cache
from rotor_env.sim.trim import condition_preset, trim_cache_key, trimmed_state

# weights per preset, kg: the preset's own and ±~8 % within the published Mi-8 range (11,100 - 13,000 kg)
# and Version II's 1,500 kgf less (seed 000 sec. 5.3)
DEFAULT_WEIGHTS = {"mi8_v1": (11100.0, 12000.0, 13000.0), "mi8_v2": (9600.0, 10500.0, 11500.0)}
DEFAULT_SPEEDS_KMH = tuple(float(v) for v in range(250, 421, 10))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--presets", nargs="+", default=list(DEFAULT_WEIGHTS))
    ap.add_argument("--speeds-kmh", nargs="+", type=float, default=list(DEFAULT_SPEEDS_KMH))
    ap.add_argument("--weights-kg", nargs="+", type=float, default=None, help="default: per preset")
    ap.add_argument("--laws", nargs="+", default=["hinged", "sector"])
    ap.add_argument("--lock-models", nargs="+", default=["spring", "hydraulic"])
    ap.add_argument("--out", default=None, help="folder (default: the shipped rotor_env/data/trim_cache)")
    args = ap.parse_args(argv)
    folder = cache.shipped_cache_dir() if args.out is None else args.out
    # look up and store in the target folder only: an entry in the user's cache must not stand in for a
    # missing shipped one (rotor_env.sim.trim_cache.load reads $ROTOR_ENV_CACHE_DIR first)
    os.environ["ROTOR_ENV_CACHE_DIR"] = str(folder)
    n_ok = n_all = 0
    t0 = time.perf_counter()
    for name in args.presets:
        base = load_preset(name)
        for m in args.weights_kg or DEFAULT_WEIGHTS.get(name, (base.helicopter.mass_kg,)):
            preset = condition_preset(base, mass_kg=m)
            for law in args.laws:
                for lm in args.lock_models if law != "hinged" else [base.lock.model]:
                    prev = None
                    for v in sorted(args.speeds_kmh):
                        warm = {} if prev is None else {"x0": prev.control_vector, "state0": prev.state}
                        if cache.load(trim_cache_key(preset, v / 3.6, law, lm)) is None and warm:
                            r = trimmed_state(preset, v / 3.6, law, lm, folder=folder, **warm)
                            if not r.trim_converged:   # warm start failed: the cold path with its continuations
                                r = trimmed_state(preset, v / 3.6, law, lm, folder=folder, store=False)
                                cache.store(trim_cache_key(preset, v / 3.6, law, lm), r.to_arrays(), folder=folder)
                        else:
                            r = trimmed_state(preset, v / 3.6, law, lm, folder=folder)
                        n_all += 1
                        n_ok += int(r.trim_converged)
                        print(f"{name} {m:7.0f} kg {v:5.0f} km/h {law:6s} {lm:9s} "
                              f"{'ok ' if r.trim_converged else 'FAIL'} {r.wall_time_s:5.2f} s {r.n_revs:4d} revs "
                              f"ctrl {np.round(np.degrees(r.control_vector), 2)}", flush=True)
                        prev = r if r.trim_converged else None
    print(f"{n_ok}/{n_all} converged in {time.perf_counter() - t0:.0f} s -> {folder}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
