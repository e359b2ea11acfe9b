"""PPO training of one seed on a RotorSLES-v1 task, top to bottom (train.py is its command line; issue "learned
agents").

Data flow: config (agents/configs/ppo_v1.toml + overrides, checked here) ─► the natively batched v1 adapter
(rotor_env.envs.vector_env.RotorSLESV1SB3VecEnv, the task's TRAIN split) ─► agents.revolution.RevolutionVecEnv
(one decision a revolution: offsets on the base law) ─► VecMonitor ─► VecNormalize ─► PPO (MlpPolicy) with the
run's two crash-safe writers (agents/callbacks.py): checkpoints, and the validation history with its best model,
where every evaluation flies the first ``train.eval_conditions`` conditions of the task's VALIDATION split with the
deterministic agent and scores each episode's window (agents.tune_v1.BatchScorer: the steady-state score eval.py
reports) ─► ``final/`` ─► ``summary.json`` (last). The test split is never flown here.

Units: SB3's ``num_timesteps`` (checkpoint names, ``eval/evaluations.npz``) counts decisions; one decision is one
revolution, 36 env steps. The config's ``total_timesteps``, ``checkpoint_freq`` and ``eval_freq`` are env steps (the
unit every budget in the project is stated in) and the summary states both.

The base law: ``train.base_law = "reference"`` is the task's reference fixed law (the best on the validation split,
agents/policies/<preset>/v1/baselines_<difficulty>.json), or a tuned law by its eval.py name (best_sector,
scheduled, fourier). Its parameters are saved in every model zip's ``rotor_sles_env`` record, so a shipped agent is
self-contained (agents.revolution.policy_from_run).
"""

from __future__ import annotations

import copy
import json
import time
from pathlib import Path
from typing import Any

import numpy as np

from rotor_env.envs.v1.batch import PRE_WINDOW_WEIGHT as PRE_WINDOW_DEFAULT  # the env's own, when [env] sets none

from . import training as t0
from .callbacks import Validation

DEFAULT_CONFIG_V1 = Path(__file__).parent / "configs" / "ppo_v1.toml"
V1_IDS = ("RotorSLES-v1", "RotorSLESTurbulence-v1", "RotorSLESManoeuvre-v1")
_TRAIN_INT = (("total_timesteps", 1), ("n_envs", 1), ("checkpoint_freq", 1), ("eval_freq", 1),
              ("eval_conditions", 1))


#: train.algo -> the config table holding its keyword arguments
ALGOS = ("ppo", "sac", "recurrent_ppo")


def algo_class(name: str) -> Any:
    """The SB3 class of ``train.algo``: PPO and SAC (stable-baselines3), RecurrentPPO (sb3-contrib: an LSTM policy,
    the recurrent agent of issue "learned agents")."""
    if name == "ppo":
        from stable_baselines3 import PPO
        return PPO
    if name == "sac":
        from stable_baselines3 import SAC
        return SAC
    if name == "recurrent_ppo":
        from sb3_contrib import RecurrentPPO
        return RecurrentPPO
    raise ValueError(f"train.algo = {name!r} is not allowed: one of {list(ALGOS)}")


def is_v1_config(cfg: dict[str, Any]) -> bool:
    return str(cfg.get("env", {}).get("env_id", "RotorSLES-v0")) != "RotorSLES-v0"


def check_config_v1(cfg: dict[str, Any]) -> dict[str, Any]:
    """The v1 config's [env] and [train] tables checked (named fields, allowed values); [ppo] as v0's."""
    from rotor_env.envs.v1.conditions import DIFFICULTIES

    env, t = cfg.setdefault("env", {}), cfg.setdefault("train", {})
    if env.get("env_id") not in V1_IDS:
        raise ValueError(f"env.env_id = {env.get('env_id')!r} is not allowed: one of {list(V1_IDS)} (or "
                         "RotorSLES-v0 with agents/configs/ppo.toml)")
    if env.get("difficulty", "medium") not in DIFFICULTIES:
        raise ValueError(f"env.difficulty = {env.get('difficulty')!r} is not allowed: one of {list(DIFFICULTIES)}")
    unknown = sorted(set(env) - {"env_id", "difficulty", "preset", "pre_window_weight"})
    if unknown:
        raise ValueError(f"[env] unknown key(s) {unknown}: env_id, difficulty, preset, pre_window_weight")
    for k, lo in _TRAIN_INT:
        if not isinstance(t.get(k), int) or isinstance(t.get(k), bool) or t[k] < lo:
            raise ValueError(f"train.{k} = {t.get(k)!r} must be an integer >= {lo}")
    if t.get("decision", "revolution") != "revolution":
        raise ValueError(f"train.decision = {t.get('decision')!r} is not allowed: 'revolution'")
    if t.get("base_law", "reference") not in ("reference", "best_sector", "scheduled", "fourier"):
        raise ValueError(f"train.base_law = {t.get('base_law')!r} is not allowed: 'reference', 'best_sector', "
                         "'scheduled' or 'fourier'")
    scale = t.get("action_scale", "auto")
    nums = scale if isinstance(scale, list) else [scale]
    if scale != "auto" and not all(isinstance(x, (int, float)) and not isinstance(x, bool) and 0.0 < float(x) <= 10.0
                                   for x in nums):
        raise ValueError(f"train.action_scale = {scale!r} must be 'auto', a number in (0, 10] or a list of them, one "
                         "per offset (logit units per unit action)")
    pw = env.get("pre_window_weight", None)
    if pw is not None and not (isinstance(pw, (int, float)) and not isinstance(pw, bool) and 0.0 <= pw <= 1.0):
        raise ValueError(f"env.pre_window_weight = {pw!r} must be a number in [0, 1] (the training reward's weight "
                         "before the scoring window; the score is the window's alone)")
    if not isinstance(t.get("paired_baseline", False), bool):
        raise ValueError(f"train.paired_baseline = {t.get('paired_baseline')!r} must be true or false")
    algo = t.get("algo", "ppo")
    t0._check_ppo_section(cfg, algo, algo_class(algo))
    return cfg


def reference_law_name(preset: str, task: str, difficulty: str) -> str:
    """The task's reference fixed law (agents.baselines' validation choice), from its shipped baselines file."""
    from .tune_v1 import SHIPPED

    p = SHIPPED / preset / "v1" / f"baselines_{difficulty}.json"
    if not p.is_file():
        raise ValueError(f"train.base_law = 'reference': no baselines file {p.name} for {preset}/{difficulty} "
                         f"(make it with `python -m agents.baselines --difficulty {difficulty}`), or name the law")
    doc = json.loads(p.read_text())
    if task not in doc.get("tasks", {}):
        raise ValueError(f"train.base_law = 'reference': {p.name} has no task {task!r}")
    return str(doc["tasks"][task]["reference"])


def base_law_of(cfg: dict[str, Any]) -> tuple[str, Any]:
    """(eval.py name, unbound law) of the run's base law."""
    from .tune_v1 import LAW_OF_POLICY, load_law, task_of

    env, name = cfg["env"], cfg["train"].get("base_law", "reference")
    preset, diff, task = env.get("preset", "mi8_v1"), env.get("difficulty", "medium"), task_of(env["env_id"])
    if name == "reference":
        name = reference_law_name(preset, task, diff)
    law = LAW_OF_POLICY.get(name)
    if law is None:
        raise ValueError(f"the base law {name!r} is not a tuned law (best_sector, scheduled, fourier): a revolution-"
                         "level agent needs one with offsets")
    return name, load_law(preset, task, diff, law)


def env_metadata_v1(venv: Any, cfg: dict[str, Any], base_name: str, base: Any) -> dict[str, Any]:
    """What the agent's observations and actions mean (saved in every model zip; eval.py and resume check it)."""
    env = cfg["env"]
    return {"env_id": env["env_id"], "difficulty": env.get("difficulty", "medium"),
            "preset": env.get("preset", "mi8_v1"), "n_blades": int(venv.get_attr("n_blades")[0]),
            "obs_per_blade": int(venv.get_attr("obs_per_blade")[0]),
            "obs_rotor_width": int(venv.get_attr("obs_rotor_width")[0]),
            "obs_names": list(venv.get_attr("obs_names")[0]),
            "decision": "revolution", "base_law_name": base_name, "base_law": base.to_dict(),
            "scale": [float(x) for x in run_scale(cfg, base)],
            "pre_window_weight": float(env.get("pre_window_weight", PRE_WINDOW_DEFAULT)),
            "algo": str(cfg["train"].get("algo", "ppo")),
            "paired_baseline": bool(cfg["train"].get("paired_baseline", False))}


def run_scale(cfg: dict[str, Any], base: Any) -> np.ndarray:
    """The run's offset scale per offset: train.action_scale ('auto': agents.revolution.default_scale)."""
    from .revolution import _offsets_of, check_scale, default_scale

    s = cfg["train"].get("action_scale", "auto")
    return default_scale(base) if s == "auto" else check_scale(s, _offsets_of(base))


class WindowValidation(Validation):
    """Validation on the v1 validation split's first conditions: the deterministic agent's window scores (one per
    condition, the env's steady-state score) are the history's episode rewards."""

    def __init__(self, scorer: Any, base: Any, scale: float, run_dir: Path, interval: int, history: Any) -> None:
        super().__init__(None, run_dir, interval, len(scorer.conditions), 0, history)
        self.scorer, self.base, self.scale = scorer, base, scale

    def _on_training_start(self) -> None:
        if not self.history.timesteps and int(self.model.num_timesteps) == 0:
            self._evaluate(0)                         # the start: the base law (the residual is zero)

    def _episodes(self) -> tuple[list[float], list[int]]:
        from .revolution import ModelPredictor, RevolutionPolicy, obs_normalizer

        vn = self.model.get_vec_normalize_env()
        rms = copy.deepcopy(vn.obs_rms)
        pol = RevolutionPolicy(ModelPredictor(self.model), obs_normalizer(rms, vn.clip_obs, vn.epsilon), self.base,
                               self.scale)
        scores = self.scorer.scores(pol.bind(self.scorer.ctx))
        return [float(x) for x in scores], [self.scorer.h] * len(scores)


def training_env(cfg: dict[str, Any], base: Any, ctx: Any, seed: int) -> tuple[Any, Any]:
    """(VecMonitor-wrapped training env, the inner batched env) of a checked v1 config: n_envs agent rotors (and as
    many twins with the paired baseline) on the task's train split (benchmarks/bench_train.py times the same)."""
    from stable_baselines3.common.vec_env import VecMonitor

    from rotor_env.envs.v1.conditions import SPLITS, load_split
    from rotor_env.envs.vector_env import RotorSLESV1SB3VecEnv

    from .revolution import PairedRevolutionVecEnv, RevolutionVecEnv
    from .tune_v1 import task_of

    t_cfg, env = cfg["train"], cfg["env"]
    preset, diff, task = env.get("preset", "mi8_v1"), env.get("difficulty", "medium"), task_of(env["env_id"])
    paired = bool(t_cfg.get("paired_baseline", False))
    inner = RotorSLESV1SB3VecEnv(t_cfg["n_envs"] * (2 if paired else 1), preset=preset, task=task, difficulty=diff,
                                 info_keys=(), pre_window_weight=float(env.get("pre_window_weight",
                                                                               PRE_WINDOW_DEFAULT)))
    inner.seed(seed)
    scale = run_scale(cfg, base)
    if paired:                             # the reward: the improvement over the base law on the same episode
        wrapped: Any = PairedRevolutionVecEnv(inner, base, ctx, scale, load_split(preset, task, diff, SPLITS[0]),
                                              seed=seed)
    else:
        wrapped = RevolutionVecEnv(inner, base, ctx, scale)
    return VecMonitor(wrapped), inner


def _refuse_other_record(run_dir: Path, meta: dict[str, Any]) -> None:
    """A resume into a run trained with another env record (algorithm, base law, task, scale…) is refused, naming
    both, before any checkpoint is loaded: loading one algorithm's zip with another's class fails, which would
    otherwise read as a corrupt checkpoint and start the run afresh over its files."""
    from .revolution import saved_record

    for _, model_zip, _ in t0.checkpoints(run_dir):
        try:
            rec = saved_record(model_zip)
        except Exception:  # noqa: BLE001 - an unreadable zip: the loader skips it, saying why
            continue
        if rec and rec != meta:
            diff = sorted(k for k in set(rec) | set(meta) if rec.get(k) != meta.get(k))
            raise ValueError(f"{run_dir}: its checkpoints were trained with another set-up (differing: {diff}; "
                             f"e.g. algo {rec.get('algo')!r} against {meta.get('algo')!r}): resume with the run's own "
                             "config, or train into a new folder")
        return


def train_one_v1(cfg: dict[str, Any], run_dir: str | Path, seed: int, *, resume: bool = False,
                 progress_bar: bool | None = None, command: str | None = None) -> dict[str, Any]:
    """Train one seed into ``run_dir`` (module docstring); returns the summary (also run_dir/summary.json)."""
    import torch
    from stable_baselines3.common.vec_env import VecNormalize

    from rotor_env.envs.v1.conditions import SPLITS, load_split
    from rotor_env.io_utils import atomic_write_json

    from . import callbacks as cb
    from .revolution import steps_per_revolution
    from .tune_v1 import BatchScorer, task_of

    check_config_v1(cfg)
    torch.set_num_threads(1)               # numba holds the cores (benchmarks/bench_train.py)
    run_dir = Path(run_dir)
    t_cfg, env = cfg["train"], cfg["env"]
    preset, diff, env_id = env.get("preset", "mi8_v1"), env.get("difficulty", "medium"), env["env_id"]
    base_name, base = base_law_of(cfg)
    scale = run_scale(cfg, base)
    val_conds = load_split(preset, task_of(env_id), diff, SPLITS[1])[:t_cfg["eval_conditions"]]
    scorer = BatchScorer(env_id, val_conds, difficulty=diff, seed=10_000, batch=min(len(val_conds), 50),
                         preset=preset)
    base.bind(scorer.ctx)
    spr = steps_per_revolution(scorer.ctx)
    total_dec = -(-t_cfg["total_timesteps"] // spr)                  # decisions, rounded up
    finished = t0._finished_summary(run_dir, total_dec) if resume else None
    if finished is not None:
        print(f"{run_dir}: already finished at {finished['total_timesteps']} decisions: left as it is", flush=True)
        return finished
    run_dir.mkdir(parents=True, exist_ok=True)
    venv, inner = training_env(cfg, base, scorer.ctx, seed)
    meta = env_metadata_v1(inner, cfg, base_name, base)
    earlier_walls: list[float] = []
    if resume:
        t0._remove_partial_writes(run_dir)
        _refuse_other_record(run_dir, meta)
        if (run_dir / "summary.json").is_file():      # a finished run extended: its wall time is spent already
            prev = json.loads((run_dir / "summary.json").read_text())
            earlier_walls = [float(w) for w in prev.get("wall_time_runs_s", [prev.get("wall_time_s", 0.0)])]
    algo = str(t_cfg.get("algo", "ppo"))
    cls = algo_class(algo)
    ckpt = t0._load_newest_intact(run_dir, venv, meta, cls) if resume else None
    if resume and ckpt is None:
        print(f"{run_dir}: no checkpoint that loads: starting this seed fresh", flush=True)
    if ckpt is not None:
        done, venv, model = ckpt
        if algo == "sac":
            # the replay buffer is not checkpointed (about 200 MB): the resumed run refills it with a new warm-up
            # before it updates again, rather than update on a few dozen samples
            model.learning_starts = int(model.num_timesteps) + int(cfg.get("sac", {}).get("learning_starts", 100))
        history = cb.EvalHistory.read(run_dir / "eval" / "evaluations.npz", up_to_step=done)
        cb.restore_best(run_dir, history)
    else:
        done, history = 0, cb.EvalHistory()
        venv = VecNormalize(venv, norm_obs=True, norm_reward=True, clip_obs=10.0,
                            gamma=float(cfg.get(algo, {}).get("gamma", 0.99)))      # the return the algorithm sees
        pk = dict(cfg.get("policy_kwargs", {}))
        model = cls("MlpLstmPolicy" if algo == "recurrent_ppo" else "MlpPolicy", venv, seed=seed, device="cpu",
                    verbose=0, policy_kwargs=pk, tensorboard_log=str(run_dir / "tb"), **cfg.get(algo, {}))
        # the residual starts at zero: the deterministic agent is the base law exactly at step 0 (its validation
        # entry), and exploration spreads around it (PPO's gSDE, log_std_init; SAC's gSDE at warm-up too)
        head = model.actor.mu if algo == "sac" else model.policy.action_net
        if isinstance(head, torch.nn.Sequential):     # SAC with gSDE: Linear then Hardtanh (which keeps 0 at 0)
            head = head[0]
        with torch.no_grad():
            head.weight.zero_()
            head.bias.zero_()
    model.rotor_sles_env = meta
    # the writers fire at a rollout's start: PPO's rollout is n_steps decisions per rotor, SAC's train_freq
    rollout = int(getattr(model, "n_steps", 0) or model.train_freq.frequency) * int(t_cfg["n_envs"])
    validation = WindowValidation(scorer, base, scale, run_dir,
                                  cb.grid_interval(max(1, t_cfg["eval_freq"] // spr), rollout), history)
    callbacks = [validation, cb.AtomicCheckpoint(run_dir, cb.grid_interval(max(1, t_cfg["checkpoint_freq"] // spr),
                                                                           rollout))]
    remaining = max(0, total_dec - done)
    wall0 = time.perf_counter()
    if remaining > 0:
        model.learn(total_timesteps=remaining, callback=callbacks, reset_num_timesteps=ckpt is None,
                    tb_log_name=algo, progress_bar=t_cfg.get("progress_bar", True) if progress_bar is None
                    else progress_bar)
    wall = time.perf_counter() - wall0
    cb.save_statistics(venv, run_dir / "final" / "vecnormalize.pkl")
    cb.save_model(model, run_dir / "final" / "model.zip")
    best = validation.history.best()
    base_score = float(np.mean(scorer.scores(base)))
    summary = {"seed": seed, "total_timesteps": int(model.num_timesteps), "unit": "decisions (one a revolution)",
               "env_steps": int(model.num_timesteps) * spr, "steps_per_decision": spr,
               "resumed_from": done if ckpt else None,
               # the wall time spent on this seed: this call's, plus every earlier call's that finished this run (an
               # extension resumes from the last checkpoint, so the segment after it is paid twice)
               "wall_time_s": float(sum(earlier_walls) + wall), "wall_time_runs_s": [*earlier_walls, wall],
               "config": copy.deepcopy(cfg), "env": meta,
               "base_law_validation_score": base_score,
               "best_mean_reward": None if best is None else t0._finite_or_none(best[1]),
               "best_timesteps": None if best is None else best[0],
               "evaluations": len(validation.history.timesteps),
               "final_policy_sha256": t0._policy_hash(model), "command": command}
    atomic_write_json(run_dir / "summary.json", summary)
    venv.close()
    return json.loads(json.dumps(summary))
