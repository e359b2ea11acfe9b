"""PPO training of one seed, top to bottom (train.py is its command line).

Data flow: config (agents/configs/ppo.toml + overrides, checked here: the env's own validation, PPO's argument
names and ranges) ─► batched env (rotor_env.envs.vector_env, SB3 VecEnv adapter) ─► VecNormalize ─► PPO
(MlpPolicy or agents.ppo.BladeSymmetricPolicy) with the run's two crash-safe writers (agents/callbacks.py):
the validation history with its best model (``eval/evaluations.npz``, ``best/``) and the checkpoints (model +
VecNormalize statistics), both on a grid of whole rollouts, taken right after an update ─► ``final/model.zip``
+ ``final/vecnormalize.pkl`` ─► ``summary.json`` (written last: it marks the run finished). Every file is
written atomically; every model zip carries the env it was trained on (``env_metadata``), which eval.py checks.

``resume=True`` continues an interrupted run from its newest checkpoint that loads (same step counter, same
normalisation statistics; the validation history is cut to that step and the best model as of it restored);
a finished run is left as it is. The run folder holds one continuous TensorBoard log.
"""

from __future__ import annotations

import copy
import json
import math
import re
import time
from pathlib import Path
from typing import Any

DEFAULT_CONFIG = Path(__file__).parent / "configs" / "ppo.toml"
_CKPT = re.compile(r"rl_model_(\d+)_steps\.zip")


def load_config(path: str | Path | None = None, overrides: list[str] | None = None) -> dict[str, Any]:
    """The RotorSLES-v0 TOML config with ``section.key=value`` overrides (value parsed as TOML), checked."""
    return check_config(read_config(path, overrides))


def read_config(path: str | Path | None = None, overrides: list[str] | None = None) -> dict[str, Any]:
    """A TOML config with ``section.key=value`` overrides (value parsed as TOML), not yet checked (v0's
    check_config, agents.training_v1.check_config_v1)."""
    import tomllib

    p = Path(path) if path else DEFAULT_CONFIG
    if not p.is_file():
        raise ValueError(f"config file {str(p)!r} does not exist")
    cfg = tomllib.loads(p.read_text())
    for item in overrides or []:
        if "=" not in item or "." not in item.split("=", 1)[0]:
            raise ValueError(f"--set {item!r}: expected section.key=value (e.g. ppo.learning_rate=1e-4)")
        key, raw = item.split("=", 1)
        section, name = key.split(".", 1)
        if section not in cfg:
            raise ValueError(f"--set {item!r}: unknown section {section!r}; sections: {sorted(cfg)}")
        try:
            value = tomllib.loads(f"v = {raw}")["v"]
        except tomllib.TOMLDecodeError:
            value = raw                                   # a bare string
        cfg[section][name] = value
    return cfg


def check_config(cfg: dict[str, Any]) -> dict[str, Any]:
    """A RotorSLES-v0 config checked: [train]'s counts and policy, [env] as the env takes it, [ppo]."""
    t = cfg["train"]
    for k, lo in (("total_timesteps", 1), ("n_envs", 1), ("checkpoint_freq", 1), ("eval_freq", 1),
                  ("eval_episodes", 1)):
        if not isinstance(t.get(k), int) or t[k] < lo:
            raise ValueError(f"train.{k} = {t.get(k)!r} must be an integer >= {lo}")
    if t.get("policy") not in ("mlp", "blade_symmetric"):
        raise ValueError(f"train.policy = {t.get('policy')!r} is not allowed: 'mlp' or 'blade_symmetric'")
    _check_env_section(cfg)
    _check_ppo_section(cfg)
    return cfg


def _check_env_section(cfg: dict[str, Any]) -> None:
    """The [env] table (and the validation speeds) as the env will take them, checked before anything is built:
    ``env.episode_revs=0`` used to surface as a traceback from inside the vector env (reliability issue, item 7)."""
    from rotor_env.config import ConfigError
    from rotor_env.envs.config import EnvConfig

    env_kw = dict(cfg.get("env", {}))
    for label, kw in (("env", env_kw), ("train.eval_speed_range_kmh", dict(
            env_kw, speed_range_kmh=cfg["train"].get("eval_speed_range_kmh", env_kw.get("speed_range_kmh",
                                                                                      (300.0, 330.0)))))):
        if "speed_range_kmh" in kw and not isinstance(kw["speed_range_kmh"], (list, tuple)):
            raise ValueError(f"{label}: speed_range_kmh = {kw['speed_range_kmh']!r} must be a list [lo, hi] in km/h")
        try:
            EnvConfig.make(**kw)
        except ConfigError as exc:
            raise ValueError(f"[{label.split('.')[0]}] {exc}") from None
        except TypeError as exc:                       # an unknown keyword
            raise ValueError(f"[env] {exc}".replace("EnvConfig.make()", "the env")) from None


# SB3 PPO arguments with a numeric range checked here (the rest are passed through as SB3 documents them):
# name -> (kind, lo, hi, lo_open)
_PPO_RANGES = {"learning_rate": ("float", 0.0, 1.0, True), "n_steps": ("int", 2, 100_000, False),
               "batch_size": ("int", 2, 1_000_000, False), "n_epochs": ("int", 1, 10_000, False),
               "gamma": ("float", 0.0, 1.0, True), "gae_lambda": ("float", 0.0, 1.0, False),
               "clip_range": ("float", 0.0, 10.0, True), "ent_coef": ("float", 0.0, 10.0, False),
               "vf_coef": ("float", 0.0, 100.0, False), "max_grad_norm": ("float", 0.0, 1e6, True)}


def _check_ppo_section(cfg: dict[str, Any], section: str = "ppo", algo: Any = None) -> None:
    """[ppo] holds stable_baselines3.PPO keyword arguments (``section``/``algo``: another algorithm's table and
    class, agents.training_v1): unknown names and out-of-range values are refused here, with the allowed names or
    range, rather than as a traceback (or NaN) from inside SB3."""
    import inspect

    from stable_baselines3 import PPO

    from rotor_env.config import ConfigError, check_integer, check_number

    cls = algo or PPO
    allowed = set(inspect.signature(cls.__init__).parameters) - {"self", "policy", "env", "policy_kwargs", "seed",
                                                                   "device", "verbose", "tensorboard_log",
                                                                   "_init_setup_model"}
    unknown = sorted(set(cfg.get(section, {})) - allowed)
    if unknown:
        raise ValueError(f"[{section}] unknown {cls.__name__} argument(s) {unknown}; allowed: {sorted(allowed)}")
    for name, value in cfg.get(section, {}).items():
        if name not in _PPO_RANGES or (isinstance(value, str) and value.startswith("auto")):   # SAC's ent_coef
            continue
        kind, lo, hi, lo_open = _PPO_RANGES[name]
        try:
            if kind == "int":
                check_integer(f"{section}.{name}", value, lo, hi)
            else:
                check_number(f"{section}.{name}", value, lo, hi, lo_open=lo_open)
        except ConfigError as exc:
            raise ValueError(str(exc)) from None
    for name in ("hidden", "layers"):
        if name in cfg.get("policy_kwargs", {}):
            try:
                check_integer(f"policy_kwargs.{name}", cfg["policy_kwargs"][name], 1, 4096)
            except ConfigError as exc:
                raise ValueError(str(exc)) from None


def checkpoints(run_dir: Path) -> list[tuple[int, Path, Path]]:
    """(steps, model zip, VecNormalize pkl) of every complete checkpoint, newest first (the names are
    agents.callbacks.checkpoint_paths')."""
    from .callbacks import checkpoint_paths

    out = []
    for f in (Path(run_dir) / "checkpoints").glob("rl_model_*_steps.zip"):
        m = _CKPT.fullmatch(f.name)
        if m:
            zip_path, vn = checkpoint_paths(Path(run_dir), int(m.group(1)))
            if zip_path == f and vn.is_file():
                out.append((int(m.group(1)), f, vn))
    return sorted(out, key=lambda c: -c[0])


def latest_checkpoint(run_dir: Path) -> tuple[int, Path, Path] | None:
    """(steps, model zip, VecNormalize pkl) of the newest complete checkpoint, or None."""
    found = checkpoints(run_dir)
    return found[0] if found else None


def _load_newest_intact(run_dir: Path, venv: Any, meta: dict[str, Any], algo: Any = None
                        ) -> tuple[int, Any, Any] | None:
    """(steps, VecNormalize-wrapped env, PPO model) from the newest checkpoint that loads; a truncated or
    unreadable newer one (a kill while it was written, before writes were atomic) is skipped with a line saying
    which and why. A checkpoint that loads but was trained on another env (``meta``, agents.training.env_metadata)
    is an error, not a file to skip: resuming it with this config would start the run afresh over it."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize

    cls = algo or PPO
    for steps, model_zip, vn_pkl in checkpoints(run_dir):
        try:
            saved = cls.load(str(model_zip), device="cpu")
            wrapped = VecNormalize.load(str(vn_pkl), venv)
        except Exception as exc:  # noqa: BLE001 - any unreadable file: a corrupt zip, pickle or array
            print(f"{run_dir}: skipped the checkpoint at {steps} steps ({model_zip.name}): "
                  f"{type(exc).__name__}: {exc}", flush=True)
            continue
        trained_on = getattr(saved, "rotor_sles_env", None)
        if (trained_on is not None and trained_on != meta) or saved.observation_space != venv.observation_space:
            raise ValueError(f"{run_dir}: its checkpoints were trained on {trained_on or saved.observation_space}, "
                             f"the config now gives {meta}: resume with the run's own config, or train into a new "
                             "folder")
        return steps, wrapped, cls.load(str(model_zip), env=wrapped, device="cpu")
    return None


def _remove_partial_writes(run_dir: Path) -> None:
    """A SIGKILL in the middle of an atomic write leaves its temporary file (``.NAME.XXXXXXXX.ext``, never the target:
    rotor_env.io_utils.atomic_write_with cannot clean up after a kill). A resume removes them, saying so."""
    for folder in ("checkpoints", "best", "best/by_step", "eval", "final"):
        for f in (run_dir / folder).glob(".*"):
            if f.is_file():
                f.unlink()
                print(f"{run_dir}: removed {folder}/{f.name}, a write interrupted by the kill", flush=True)


def _finite_or_none(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def _finished_summary(run_dir: Path, total_timesteps: int) -> dict[str, Any] | None:
    """The summary of a run in ``run_dir`` that already reached ``total_timesteps`` (its final model written),
    else None."""
    path = run_dir / "summary.json"
    if not (path.is_file() and (run_dir / "final" / "model.zip").is_file()):
        return None
    try:
        summary = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    return summary if int(summary.get("total_timesteps", -1)) >= int(total_timesteps) else None


def env_metadata(venv: Any, env_kw: dict[str, Any]) -> dict[str, Any]:
    """What a trained policy's observations and actions mean, saved inside every model zip (as the model
    attribute ``rotor_sles_env``; SB3 saves a model's plain attributes) so that eval.py can refuse a policy
    flown on another preset or observation layout (reliability issue, item 7)."""
    from rotor_env.envs.config import OBS_BLADE_NAMES, OBS_ROTOR_NAMES

    nb = int(venv.get_attr("n_blades")[0])
    meta = {"env_id": "RotorSLES-v0", "preset": str(env_kw.get("preset", "mi8_v1")), "n_blades": nb,
            "obs_per_blade": int(venv.get_attr("obs_per_blade")[0]),
            "obs_rotor_width": int(venv.get_attr("obs_rotor_width")[0]),
            "obs_blade_names": list(OBS_BLADE_NAMES), "obs_rotor_names": list(OBS_ROTOR_NAMES),
            "action_mode": str(venv.get_attr("action_mode")[0]), "lock_model": str(venv.get_attr("lock_model")[0])}
    # the rotor model's options, only when the env has any (a v0 run's record, and so its resume check, is unchanged)
    opts = model_options_record(env_kw.get("model_options"))
    if opts:
        meta["model_options"] = opts
    return meta


def model_options_record(model_options: Any) -> dict[str, str]:
    """The env's model options as the saved record compares them: {name: repr(value)}, lists as tuples (a TOML
    table and the env's own tuple pairs give the same record)."""
    items = dict(model_options or {})
    return {str(k): repr(tuple(v) if isinstance(v, list) else v) for k, v in sorted(items.items())}


def _policy_hash(model: Any) -> str:
    """A digest of the policy's parameters (the summary records the final model's, so a test or a user can
    check that final/model.zip is the model the last update produced)."""
    import hashlib

    h = hashlib.sha256()
    for name, t in sorted(model.policy.state_dict().items()):
        h.update(name.encode())
        h.update(t.detach().cpu().numpy().tobytes())
    return h.hexdigest()


def policy_hash_of(model_zip: str | Path) -> str:
    from stable_baselines3 import PPO

    return _policy_hash(PPO.load(str(model_zip), device="cpu"))


def train_one(cfg: dict[str, Any], run_dir: str | Path, seed: int, *, resume: bool = False,
              progress_bar: bool | None = None) -> dict[str, Any]:
    """Train one seed into ``run_dir``; returns a summary (also written to run_dir/summary.json).

    Size: one run top to bottom (environments, resume or a fresh model, the two writers, the final artifacts)
    reads best in one piece."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    from rotor_env.envs.vector_env import make_sb3_vec_env
    from rotor_env.io_utils import atomic_write_json

    from . import callbacks as cb
    from .ppo import BladeSymmetricPolicy

    run_dir = Path(run_dir)
    t_cfg, env_kw = cfg["train"], dict(cfg["env"])
    finished = _finished_summary(run_dir, t_cfg["total_timesteps"]) if resume else None
    if finished is not None:
        # a finished run is left as it is: its final model is newer than any checkpoint (reliability issue)
        print(f"{run_dir}: already finished at {finished['total_timesteps']} steps (asked for "
              f"{t_cfg['total_timesteps']}): left as it is; ask for more steps to continue it", flush=True)
        return finished
    run_dir.mkdir(parents=True, exist_ok=True)
    env_kw["speed_range_kmh"] = tuple(env_kw.get("speed_range_kmh", (300.0, 330.0)))
    venv = VecMonitor(make_sb3_vec_env(t_cfg["n_envs"], seed=seed, **env_kw))   # episode stats to TensorBoard
    eval_kw = dict(env_kw, speed_range_kmh=tuple(t_cfg.get("eval_speed_range_kmh", env_kw["speed_range_kmh"])))
    eval_seed = seed + 10_000
    eval_env = VecNormalize(VecMonitor(make_sb3_vec_env(1, seed=eval_seed, **eval_kw)), training=False,
                            norm_reward=False)
    meta = env_metadata(venv, env_kw)

    if resume:
        _remove_partial_writes(run_dir)
    ckpt = _load_newest_intact(run_dir, venv, meta) if resume else None
    if resume and ckpt is None:
        print(f"{run_dir}: no checkpoint that loads: starting this seed fresh", flush=True)
    if ckpt is not None:
        steps_done, venv, model = ckpt
        # the history up to the checkpoint; what came after is replayed (agents/callbacks.py)
        history = cb.EvalHistory.read(run_dir / "eval" / "evaluations.npz", up_to_step=steps_done)
        cb.restore_best(run_dir, history)
    else:
        steps_done, history = 0, cb.EvalHistory()
        venv = VecNormalize(venv, norm_obs=True, norm_reward=True, clip_obs=10.0)
        if t_cfg["policy"] == "blade_symmetric":
            pk = dict(n_blades=meta["n_blades"], obs_per_blade=meta["obs_per_blade"],
                      obs_rotor_width=meta["obs_rotor_width"], **cfg.get("policy_kwargs", {}))
            policy: Any = BladeSymmetricPolicy
        else:
            pk, policy = {}, "MlpPolicy"
        model = PPO(policy, venv, seed=seed, device="cpu", verbose=0, policy_kwargs=pk,
                    tensorboard_log=str(run_dir / "tb"), **cfg["ppo"])
    model.rotor_sles_env = meta                       # saved inside every zip the run writes

    rollout = int(model.n_steps) * int(t_cfg["n_envs"])
    validation = cb.Validation(eval_env, run_dir, cb.grid_interval(t_cfg["eval_freq"], rollout), t_cfg["eval_episodes"],
                            eval_seed, history)
    # validation first: a checkpoint at step S is written after S's evaluation, so resuming from it never
    # needs an evaluation it lacks
    callbacks = [validation, cb.AtomicCheckpoint(run_dir, cb.grid_interval(t_cfg["checkpoint_freq"], rollout))]
    remaining = max(0, t_cfg["total_timesteps"] - steps_done)
    t0 = time.perf_counter()
    if remaining > 0:
        model.learn(total_timesteps=remaining, callback=callbacks, reset_num_timesteps=ckpt is None,
                    tb_log_name="ppo", progress_bar=t_cfg.get("progress_bar", True) if progress_bar is None
                    else progress_bar)
    wall = time.perf_counter() - t0
    # final artifacts, each written atomically; the summary last (it marks the run finished)
    cb.save_statistics(venv, run_dir / "final" / "vecnormalize.pkl")
    cb.save_model(model, run_dir / "final" / "model.zip")
    best = validation.history.best()
    summary = {"seed": seed, "total_timesteps": int(model.num_timesteps), "resumed_from": steps_done if ckpt else None,
               "wall_time_s": wall, "config": copy.deepcopy(cfg), "env": meta,
               # strict JSON: None until an evaluation ran
               "best_mean_reward": None if best is None else _finite_or_none(best[1]),
               "best_timesteps": None if best is None else best[0],
               "evaluations": len(validation.history.timesteps),
               "final_policy_sha256": _policy_hash(model)}
    atomic_write_json(run_dir / "summary.json", summary)
    venv.close()
    eval_env.close()
    return json.loads(json.dumps(summary))
