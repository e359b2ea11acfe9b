"""Tune a fixed lock law on a RotorSLES-v1 task's TRAIN split with CMA-ES (issue "fixed baselines", item 1).

    python -m agents.tune_v1 --law sector --env-id RotorSLES-v1 --difficulty medium --budget 120
    python -m agents.tune_v1 --law scheduled --env-id RotorSLESTurbulence-v1 --budget 200
    python -m agents.tune_v1 --law fourier --env-id RotorSLESManoeuvre-v1 --budget 200

Easy and hard were tuned from the medium results (``--start-from medium``: the medium law's gains re-expressed on the
split's own feature centre and scale, Features.rebase) on 32 train conditions: sector 40, scheduled 30 (from that
difficulty's sector law) and fourier 50 evaluations, 1.1–1.7 M env steps a law on top of the 4.5–8.1 M of the medium
search each starts from (each file states its budget and command). A warm-started sector search also evaluates the
advancing-half lock and starts from the better of the two (``start_candidates`` in the file): from a medium law at
level 0 (turbulence, manoeuvres) 40 evaluations did not leave the hinged rotor.

Laws (agents.schedules): ``sector`` the best single sector law (the scheduled law's shape with every gain 0: its
four numbers searched), ``scheduled`` the gain-scheduled sector law (16 numbers, started from the tuned sector law
when its file exists, else from the paper's law), ``fourier`` the gain-scheduled two-harmonic schedule (20 numbers,
started from a retreating-half lock). CMA-ES (the ``cma`` package) searches the laws' logit-space coefficients.

Objective (maximised): the mean steady-state score (the env's window: mean unweighted reward per step over the last
12 of 24 revolutions, a divergence counting R_MIN per unflown step, as agents.evaluate_v1 scores it) over the first
``--conditions`` conditions of the task's train split, one seed (``--seed``), flown in one native vector env. Only the
train split is flown here: the validation split selects among the tuned laws (the reference law), the test split
reports. The budget is stated in evaluations and environment steps (evaluations × conditions × 864).

Writes ``agents/policies/<preset>/v1/<task>_<difficulty>_<law>.json`` (``--out``): the law (its kind, coefficients
and feature centre/scale), the command, the budget, the wall time, the objective at the start and at the result,
and the CMA-ES history (best so far per generation). eval.py reads it as the policy name ``<law>``
(``best_sector`` for the sector law).
"""

from __future__ import annotations

import argparse
import math
import shlex
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .base import Policy, PolicyContext
from .schedules import Features, FourierLaw, ScheduledSectorLaw, law_from_dict

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = ROOT / "agents" / "policies"
LAWS = ("sector", "scheduled", "fourier")
#: the eval.py policy name of each tuned law
POLICY_NAME = {"sector": "best_sector", "scheduled": "scheduled", "fourier": "fourier"}
#: the tuned law of each eval.py policy name (POLICY_NAME inverted)
LAW_OF_POLICY = {v: k for k, v in POLICY_NAME.items()}


def task_of(env_id: str) -> str:
    """The v1 task of a registered id (its registered ``task`` kwarg: RotorSLESTurbulence-v1 'turbulence',
    RotorSLESManoeuvre-v1 'manoeuvre', RotorSLES-v1 'level'), whose splits are flown; a ConfigError for an unknown
    id."""
    import gymnasium as gym

    import rotor_env  # noqa: F401  (registers the ids)
    from rotor_env.config import ConfigError
    try:
        spec = gym.spec(env_id.split(":")[-1])
    except gym.error.Error as exc:
        raise ConfigError(f"--env-id {env_id!r}: {exc}") from None
    return str(spec.kwargs.get("task", "level"))


def v1_policy_factory(name: str, preset: str, task: str, difficulty: str, *,
                      trained_without_normalization: bool = False) -> Callable[[PolicyContext], Policy]:
    """A v1 policy by name: the laws tuned on the task's train split (``best_sector``, ``scheduled``, ``fourier``:
    their shipped files for the task and difficulty, read now, so a missing one is refused before any episode),
    ``random``, and v0's names (agents.reporting.policy_factory: hinged, rigid, sector, advancing, optimized,
    ppo)."""
    from .reporting import policy_factory
    from .schedules import RandomLaw

    tuned = LAW_OF_POLICY
    if name in tuned:
        law = load_law(preset, task, difficulty, tuned[name])
        return lambda ctx: law.bind(ctx)
    if name == "random":
        return lambda ctx: RandomLaw().bind(ctx)
    shipped_dir = SHIPPED / preset / "v1" / f"{task}_{difficulty}_{name}"
    if name == "ppo" or name.startswith("ppo:") or (shipped_dir / "model.zip").is_file():
        agent = _v1_agent(name, preset, task, difficulty)
        if agent is not None:
            return lambda ctx: agent.bind(ctx)
    return policy_factory(name, preset, trained_without_normalization=trained_without_normalization)


def _v1_agent(name: str, preset: str, task: str, difficulty: str) -> Policy | None:
    """A revolution-level v1 agent (agents.revolution) for ``ppo`` or another shipped name (the shipped
    ``<preset>/v1/<task>_<difficulty>_<name>/model.zip``, agents.ship_v1) or ``ppo:PATH`` (a model zip, or a run
    folder: its best/best_model.zip, else final/model.zip), with the VecNormalize statistics beside it; None when
    ``ppo:PATH`` holds a v0 (per-step) model, which agents.reporting loads."""
    from .reporting import vecnormalize_beside
    from .revolution import policy_from_run, saved_record

    path = Path(name[4:]) if name.startswith("ppo:") else SHIPPED / preset / "v1" / f"{task}_{difficulty}_{name}"
    if path.is_dir():
        cands = [path / "model.zip", path / "best" / "best_model.zip", path / "final" / "model.zip"]
        model = next((c for c in cands if c.is_file()), None)
    else:
        model = path if path.is_file() else None
    if model is None:
        raise ValueError(f"policy {name!r}: no model at {str(path)!r} (expected model.zip, best/best_model.zip or "
                         "final/model.zip); train one with `python train.py --config agents/configs/ppo_v1.toml`")
    rec = saved_record(model)
    if rec.get("decision") != "revolution":
        if not name.startswith("ppo:"):
            raise ValueError(f"policy {name!r}: {model} is not a revolution-level RotorSLES-v1 agent")
        return None
    if task_of(rec["env_id"]) != task:
        # another task's agent: its observation entries may line up (turbulence and manoeuvres both add four
        # sensors) but mean other things; a difficulty other than the training one is allowed (generalisation)
        raise ValueError(f"policy {name!r} was trained on {rec['env_id']}, not on the {task!r} task")
    vn = vecnormalize_beside(model)
    if vn is None:
        raise ValueError(f"policy {name!r}: no VecNormalize statistics beside {model} (vecnormalize.pkl)")
    return policy_from_run(str(model), str(vn), name=name)


def law_path(preset: str, task: str, difficulty: str, law: str) -> Path:
    return SHIPPED / preset / "v1" / f"{task}_{difficulty}_{law}.json"


# per-step info figures averaged over the scored window by BatchScorer.fly (the reward's stall and root-moment
# terms, unweighted: rotor_env.envs.v1.batch.info_arrays)
WINDOW_MEANS = ("dynamic_stall_area_fraction", "root_moment_exceedance")


class BatchScorer:
    """Steady-state scores of a policy on fixed conditions, flown ``batch`` at a time in one native vector env of
    ``env_id`` (agents.evaluate_v1.run_episode_v1's score: the same physics rotor by rotor, the same window)."""

    def __init__(self, env_id: str, conditions: Sequence[dict], *, difficulty: str = "medium", seed: int = 0,
                 batch: int = 32, preset: str = "mi8_v1") -> None:
        import gymnasium as gym

        self.conditions = [dict(c) for c in conditions]
        self.seed = int(seed)
        self.batch = max(1, min(int(batch), len(self.conditions)))
        full_id = env_id if ":" in env_id else f"rotor_env:{env_id}"
        self.venv = gym.make_vec(full_id, num_envs=self.batch, difficulty=difficulty, preset=preset)
        u = self.venv.unwrapped if hasattr(self.venv, "unwrapped") else self.venv
        one = gym.make(full_id, difficulty=difficulty, preset=preset)
        self.ctx = PolicyContext.from_env(one)        # the env's public description, from one env of the id
        one.close()
        self.h, self.w0, self.r_min = int(u.episode_steps), int(u.window_start_step), float(u.reward_min)
        self.steps = 0                      # environment steps flown (the budget's unit)
        self.first_obs: np.ndarray | None = None

    def scores(self, policy: Policy) -> np.ndarray:
        """(n_conditions,) window scores."""
        return self.fly(policy)["score"]

    def fly(self, policy: Policy | Sequence[Policy]) -> dict[str, np.ndarray]:
        """Every condition flown once; ``policy`` one law for all, or one per condition (the open-loop ceiling).
        Returns (n_conditions,) arrays: ``score`` (the window's mean reward per step), ``transient_cost`` (minus
        the mean over the steps before it) and the window means of ``WINDOW_MEANS`` (``dynamic_stall_area_fraction``,
        ``root_moment_exceedance``: NaN for an episode that diverged before the window)."""
        n = len(self.conditions)
        per = list(policy) if isinstance(policy, Sequence) else None
        if per is not None and len(per) != n:
            raise ValueError(f"policies: {len(per)} given for {n} conditions")
        out = {k: np.empty(n) for k in ("score", "transient_cost", *WINDOW_MEANS)}
        firsts = []
        for lo in range(0, n, self.batch):
            chunk = self.conditions[lo:lo + self.batch]
            pad = chunk + [chunk[-1]] * (self.batch - len(chunk))       # a short last chunk: the last repeated
            pols = None if per is None else per[lo:lo + len(chunk)] + [per[lo + len(chunk) - 1]] * (self.batch -
                                                                                                 len(chunk))
            obs, _ = self.venv.reset(seed=[self.seed] * self.batch, options=[{"condition": c} for c in pad])
            firsts.append(np.array(obs[:len(chunk)], dtype=np.float64))
            for p in (pols if pols is not None else [policy]):
                p.reset(self.seed)
            r = np.full((self.batch, self.h), self.r_min)
            means = {key: np.full((self.batch, self.h), np.nan) for key in WINDOW_MEANS}
            done = np.zeros(self.batch, bool)
            for k in range(self.h):
                act = policy.act(obs) if pols is None else np.stack([p.act(obs[i]) for i, p in enumerate(pols)])
                obs, _, term, trunc, info = self.venv.step(act)
                live = ~done
                raw = np.asarray(info["reward_unweighted"], dtype=np.float64)
                # the env adds R_MIN for every unflown step to the terminating step's reward: counted as R_MIN
                # entries of r instead (run_episode_v1 does the same)
                raw = np.where(term, raw - self.r_min * (self.h - k - 1), raw)
                r[live, k] = raw[live]
                for key, m_k in means.items():
                    m_k[live, k] = np.asarray(info[key])[live]
                done |= term | trunc
                if done.all():
                    break
            self.steps += self.batch * self.h
            m = len(chunk)
            out["score"][lo:lo + m] = r[:m, self.w0:].mean(axis=1)
            out["transient_cost"][lo:lo + m] = -r[:m, :self.w0].mean(axis=1)
            with np.errstate(all="ignore"):
                for key, m_k in means.items():
                    w = m_k[:m, self.w0:]
                    cnt = np.isfinite(w).sum(axis=1)
                    out[key][lo:lo + m] = np.where(cnt > 0, np.nansum(w, axis=1) / np.maximum(cnt, 1), np.nan)
        if self.first_obs is None:
            self.first_obs = np.concatenate(firsts)
        return out

    def features(self) -> Features:
        """The train conditions' feature centre and scale (their first observations; agents.schedules)."""
        if self.first_obs is None:
            from .laws import HingedLaw
            self.scores(HingedLaw().bind(self.ctx))
        base = self.ctx.n_blades * self.ctx.obs_per_blade
        x = self.first_obs[:, [base + 2, base + 3, base + 4]]
        sd = np.maximum(x.std(axis=0), 1e-6)
        return Features(tuple(map(float, x.mean(axis=0))), tuple(map(float, sd)))


def _builders(law: str, feats: Features, start: Policy | None) -> tuple[np.ndarray, Callable[[np.ndarray], Policy]]:
    """The start vector and the vector → policy map of a law."""
    if law == "sector":
        s = start if isinstance(start, ScheduledSectorLaw) else ScheduledSectorLaw.from_sector(180.0, 360.0, 30.0,
                                                                                              0.9, feats)
        x0 = s.coef[:, 0].copy()

        def make(x: np.ndarray) -> Policy:
            c = np.zeros((4, 4))
            c[:, 0] = x
            return ScheduledSectorLaw(c, feats, "best_sector")
        return x0, make
    if law == "scheduled":
        s = start if isinstance(start, ScheduledSectorLaw) else ScheduledSectorLaw.from_sector(180.0, 360.0, 30.0,
                                                                                              0.9, feats)
        return s.coef.ravel().copy(), lambda x: ScheduledSectorLaw(x.reshape(4, 4), feats, "scheduled")
    if isinstance(start, FourierLaw):
        c0 = start.coef.copy()
    else:
        c0 = np.zeros((5, 4))
        c0[0, 0], c0[2, 0] = -1.0, -3.0      # σ(−1 − 3 sin ψ): locked on the retreating half, open on the advancing
    return c0.ravel(), lambda x: FourierLaw(x.reshape(5, 4), feats, "fourier")


def tune(scorer: BatchScorer, law: str, *, budget: int, sigma0: float = 0.5, seed: int = 0,
         start: Policy | None = None, progress: Callable[[str], None] | None = None,
         also_start_advancing: bool = False) -> dict[str, Any]:
    """CMA-ES on the law's coefficients; returns the result document (module docstring). ``also_start_advancing``
    (a sector search started from another difficulty's law, ``--start-from``): the advancing-half lock is evaluated
    too and the better of the two starts the search."""
    import cma

    feats = scorer.features()
    if isinstance(start, ScheduledSectorLaw | FourierLaw) and start.features != feats:
        # a law tuned elsewhere (another difficulty's train split): the same function of the condition on this
        # split's feature centre and scale
        start = type(start)(start.features.rebase(start.coef, feats), feats, start.name)
    x0, make = _builders(law, feats, start)
    f0 = float(scorer.scores(make(x0).bind(scorer.ctx)).mean())
    starts = {"given" if start is not None else "default": f0}
    if law == "sector" and also_start_advancing:
        # a warm-started sector search also considers the advancing-half lock as its start: from a law at level 0
        # (the medium turbulence and manoeuvre laws) 40 evaluations did not leave the hinged rotor, which the
        # advancing law beat in easy manoeuvres
        adv = ScheduledSectorLaw.from_sector(0.0, 180.0, 30.0, 0.9, feats).coef[:, 0]
        f_adv = float(scorer.scores(make(adv).bind(scorer.ctx)).mean())
        starts["advancing-half lock"] = f_adv
        if f_adv > f0:
            x0, f0 = adv, f_adv
    # per-coordinate step sizes (× sigma0): a gain-scheduled law's intercepts start at a tuned optimum, where a
    # half-unit logit step already costs more than a gain can win back (a first 16-D run with one sigma of 0.5 found
    # nothing better than its start in 73 evaluations); its feature gains explore wider
    stds = np.ones(len(x0))
    if law == "scheduled":
        # by number: the edges' (start, width) intercepts and gains small (a width gain of ±0.5 on μ cost 0.14-0.20
        # per step on 32 level conditions), the ramp's and level's wider (a level gain of ±1 changes ≤ 0.003)
        stds = np.array([[0.1, 0.1, 0.1, 0.1], [0.1, 0.1, 0.1, 0.1], [0.3, 0.6, 0.6, 0.6],
                         [0.3, 1.0, 1.0, 1.0]]).ravel()
    elif law == "fourier":
        stds = np.tile([1.0, 0.6, 0.6, 0.6], len(x0) // 4)
    es = cma.CMAEvolutionStrategy(x0, sigma0, {"seed": seed + 1, "maxfevals": budget, "verbose": -9,
                                               "popsize": max(6, 4 + int(3 * math.log(len(x0)))),
                                               "CMA_stds": stds})
    best_x, best_f, hist, n = x0, f0, [], len(starts)
    while not es.stop() and n < budget:
        xs = es.ask()
        fs = [float(scorer.scores(make(np.asarray(x)).bind(scorer.ctx)).mean()) for x in xs]
        n += len(xs)
        es.tell(xs, [-f for f in fs])
        k = int(np.argmax(fs))
        if fs[k] > best_f:
            best_x, best_f = np.asarray(xs[k]), fs[k]
        hist.append(round(best_f, 6))
        if progress:
            progress(f"{law}: {n}/{budget} evaluations, best {best_f:.4f} (start {f0:.4f})")
    pol = make(best_x)
    return {"law": pol.to_dict(), "objective_start": f0, "objective": best_f, "evaluations": n, "history": hist,
            "start_candidates": starts}


def load_law(preset: str, task: str, difficulty: str, law: str) -> Policy:
    """A shipped tuned law (eval.py's ``best_sector``, ``scheduled``, ``fourier``)."""
    import json

    p = law_path(preset, task, difficulty, law)
    if not p.is_file():
        raise ValueError(f"no tuned {law!r} law shipped for {preset}/{task}/{difficulty} ({p.relative_to(ROOT)}); "
                         f"make one with `python -m agents.tune_v1 --law {law} --difficulty {difficulty} ...`")
    return law_from_dict(json.loads(p.read_text())["law"], POLICY_NAME[law])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--law", choices=LAWS, required=True)
    ap.add_argument("--env-id", default="RotorSLES-v1")
    ap.add_argument("--difficulty", choices=("easy", "medium", "hard"), default="medium")
    ap.add_argument("--preset", default="mi8_v1")
    ap.add_argument("--budget", type=int, default=120, help="objective evaluations (default 120)")
    ap.add_argument("--conditions", type=int, default=64, help="the first N train conditions (default 64)")
    ap.add_argument("--batch", type=int, default=32, help="rotors flown at once (default 32)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--start-from", choices=("easy", "medium", "hard"), default=None,
                    help="start from this task's shipped law (the same --law) tuned at that difficulty, re-expressed "
                         "on this split's features (default: scheduled from this difficulty's tuned sector law, "
                         "sector from the paper's law, fourier from a retreating-half lock)")
    ap.add_argument("--out", default=None, help="the result file (default: the shipped path)")
    args = ap.parse_args(argv)
    if args.budget < 2 or args.conditions < 1:
        ap.error("--budget must be >= 2 and --conditions >= 1")
    from rotor_env.envs.v1.conditions import load_split
    from rotor_env.io_utils import atomic_write_json

    task = task_of(args.env_id)
    conds = load_split(args.preset, task, args.difficulty, "train")[:args.conditions]
    scorer = BatchScorer(args.env_id, conds, difficulty=args.difficulty, seed=args.seed, batch=args.batch,
                         preset=args.preset)
    start, started_from = None, "the paper's law" if args.law != "fourier" else "retreating-half lock"
    if args.start_from is not None:
        start = load_law(args.preset, task, args.start_from, args.law)      # refused here if it is not shipped
        started_from = f"the {args.start_from}-difficulty tuned {args.law} law"
    elif args.law == "scheduled" and law_path(args.preset, task, args.difficulty, "sector").is_file():
        start, started_from = load_law(args.preset, task, args.difficulty, "sector"), "tuned sector law"
    t0 = time.perf_counter()
    res = tune(scorer, args.law, budget=args.budget, seed=args.seed, start=start,
               progress=lambda m: print(f"[tune] {m}", file=sys.stderr, flush=True),
               also_start_advancing=args.start_from is not None)
    if res["start_candidates"].get("advancing-half lock", -math.inf) >= res["objective_start"]:
        started_from = "the advancing-half lock (the better start on the train conditions)"
    res.update({"env_id": args.env_id, "task": task, "difficulty": args.difficulty, "preset": args.preset,
                "split": "train", "conditions": len(conds), "seed": args.seed, "env_steps": scorer.steps,
                "wall_s": round(time.perf_counter() - t0, 1), "started_from": started_from,
                "command": "python -m agents.tune_v1 " + shlex.join(argv if argv is not None else sys.argv[1:]),
                "objective_is": "mean steady-state score (window reward per step) over the train conditions"})
    out = Path(args.out) if args.out else law_path(args.preset, task, args.difficulty, args.law)
    out.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_json(out, res)
    print(f"{args.law} on {task}/{args.difficulty}: {res['objective_start']:.4f} -> {res['objective']:.4f} "
          f"({res['evaluations']} evaluations, {scorer.steps} env steps, {res['wall_s']:.0f} s) -> {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
