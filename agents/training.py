"""PPO training of one seed, top to bottom (train.py is its command line).

Data flow: config (agents/configs/ppo.toml + overrides) ─► batched env (rotor_env.envs.vector_env, SB3 VecEnv
adapter) ─► VecNormalize ─► PPO (MlpPolicy or agents.ppo.BladeSymmetricPolicy) with a CheckpointCallback
(model + VecNormalize statistics every ``checkpoint_freq`` steps) and an EvalCallback on the validation
conditions (keeps the best model) ─► ``final/model.zip`` + ``final/vecnormalize.pkl``, written atomically.

``resume=True`` continues an interrupted run from its newest checkpoint (same step counter, same
normalisation statistics); the run folder then holds one continuous TensorBoard log.
"""

from __future__ import annotations

import copy
import json
import math
import os
import re
import shutil
import tempfile
import time
from pathlib import Path
from typing import Any

DEFAULT_CONFIG = Path(__file__).parent / "configs" / "ppo.toml"
_CKPT = re.compile(r"rl_model_(\d+)_steps\.zip$")


def load_config(path: str | Path | None = None, overrides: list[str] | None = None) -> dict[str, Any]:
    """The TOML config with ``section.key=value`` overrides (value parsed as TOML)."""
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
    t = cfg["train"]
    for k, lo in (("total_timesteps", 1), ("n_envs", 1), ("checkpoint_freq", 1), ("eval_freq", 1),
                  ("eval_episodes", 1)):
        if not isinstance(t.get(k), int) or t[k] < lo:
            raise ValueError(f"train.{k} = {t.get(k)!r} must be an integer >= {lo}")
    if t.get("policy") not in ("mlp", "blade_symmetric"):
        raise ValueError(f"train.policy = {t.get('policy')!r} is not allowed: 'mlp' or 'blade_symmetric'")
    return cfg


def checkpoints(run_dir: Path) -> list[tuple[int, Path, Path]]:
    """(steps, model zip, VecNormalize pkl) of every complete checkpoint, newest first."""
    out = []
    for f in (run_dir / "checkpoints").glob("rl_model_*_steps.zip"):
        m = _CKPT.search(f.name)
        vn = f.with_name(f"rl_model_vecnormalize_{m.group(1)}_steps.pkl") if m else None
        if m and vn.is_file():
            out.append((int(m.group(1)), f, vn))
    return sorted(out, key=lambda c: -c[0])


def latest_checkpoint(run_dir: Path) -> tuple[int, Path, Path] | None:
    """(steps, model zip, VecNormalize pkl) of the newest complete checkpoint, or None."""
    found = checkpoints(run_dir)
    return found[0] if found else None


def _load_newest_intact(run_dir: Path, venv: Any) -> tuple[int, Any, Any] | None:
    """(steps, VecNormalize-wrapped env, PPO model) from the newest checkpoint that loads; a truncated or
    unreadable newer one (a kill while SB3 wrote it) is skipped with a line saying which and why."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize

    for steps, model_zip, vn_pkl in checkpoints(run_dir):
        try:
            wrapped = VecNormalize.load(str(vn_pkl), venv)
            return steps, wrapped, PPO.load(str(model_zip), env=wrapped, device="cpu")
        except Exception as exc:  # noqa: BLE001 - any unreadable file: a corrupt zip, pickle or array
            print(f"{run_dir}: skipped the checkpoint at {steps} steps ({model_zip.name}): "
                  f"{type(exc).__name__}: {exc}", flush=True)
    return None


def _atomic_copy(src: Path, dst: Path) -> None:
    dst.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{dst.name}.", dir=dst.parent)
    os.close(fd)
    shutil.copyfile(src, tmp)
    os.replace(tmp, dst)


def _save_statistics_callback(venv: Any, path: Path) -> Any:
    """An SB3 callback (for EvalCallback's callback_on_new_best) that saves the training VecNormalize statistics
    beside the new best model, atomically: a best model is useless to eval.py without them. Built here because
    stable_baselines3 is imported lazily (``train.py --help`` stays fast)."""
    from stable_baselines3.common.callbacks import BaseCallback

    class SaveStatistics(BaseCallback):
        def _on_step(self) -> bool:
            with tempfile.TemporaryDirectory(dir=Path(path).parent) as tmp:
                venv.save(str(Path(tmp) / Path(path).name))
                _atomic_copy(Path(tmp) / Path(path).name, Path(path))
            return True

    return SaveStatistics()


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


def train_one(cfg: dict[str, Any], run_dir: str | Path, seed: int, *, resume: bool = False,
              progress_bar: bool | None = None) -> dict[str, Any]:
    """Train one seed into ``run_dir``; returns a summary (also written to run_dir/summary.json)."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import CheckpointCallback, EvalCallback
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    from rotor_env.envs.vector_env import make_sb3_vec_env
    from rotor_env.io_utils import atomic_write_json

    from .ppo import BladeSymmetricPolicy

    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    t_cfg, env_kw = cfg["train"], dict(cfg["env"])
    finished = _finished_summary(run_dir, t_cfg["total_timesteps"]) if resume else None
    if finished is not None:
        # a finished run is left as it is: its final model is newer than any checkpoint (reliability issue)
        print(f"{run_dir}: already finished at {finished['total_timesteps']} steps (asked for "
              f"{t_cfg['total_timesteps']}): left as it is; ask for more steps to continue it", flush=True)
        return finished
    env_kw["speed_range_kmh"] = tuple(env_kw.get("speed_range_kmh", (300.0, 330.0)))
    venv = VecMonitor(make_sb3_vec_env(t_cfg["n_envs"], seed=seed, **env_kw))   # episode stats to TensorBoard
    eval_kw = dict(env_kw, speed_range_kmh=tuple(t_cfg.get("eval_speed_range_kmh", env_kw["speed_range_kmh"])))
    eval_env = VecNormalize(VecMonitor(make_sb3_vec_env(1, seed=seed + 10_000, **eval_kw)), training=False,
                            norm_reward=False)

    ckpt = _load_newest_intact(run_dir, venv) if resume else None
    if ckpt is not None:
        steps_done, venv, model = ckpt
    else:
        steps_done = 0
        venv = VecNormalize(venv, norm_obs=True, norm_reward=True, clip_obs=10.0)
        if t_cfg["policy"] == "blade_symmetric":
            one = venv.venv.venv
            pk = dict(n_blades=one.get_attr("n_blades")[0], obs_per_blade=one.get_attr("obs_per_blade")[0],
                      obs_rotor_width=one.get_attr("obs_rotor_width")[0], **cfg.get("policy_kwargs", {}))
            policy: Any = BladeSymmetricPolicy
        else:
            pk, policy = {}, "MlpPolicy"
        model = PPO(policy, venv, seed=seed, device="cpu", verbose=0, policy_kwargs=pk,
                    tensorboard_log=str(run_dir / "tb"), **cfg["ppo"])

    n_envs = t_cfg["n_envs"]
    callbacks = [
        CheckpointCallback(save_freq=max(1, t_cfg["checkpoint_freq"] // n_envs), save_path=str(run_dir / "checkpoints"),
                           name_prefix="rl_model", save_vecnormalize=True),
        EvalCallback(eval_env, n_eval_episodes=t_cfg["eval_episodes"], eval_freq=max(1, t_cfg["eval_freq"] // n_envs),
                     best_model_save_path=str(run_dir / "best"), log_path=str(run_dir / "eval"), deterministic=True,
                     verbose=0,
                     callback_on_new_best=_save_statistics_callback(venv, run_dir / "best" / "vecnormalize.pkl")),
    ]
    remaining = max(0, t_cfg["total_timesteps"] - steps_done)
    t0 = time.perf_counter()
    if remaining > 0:
        model.learn(total_timesteps=remaining, callback=callbacks, reset_num_timesteps=ckpt is None,
                    tb_log_name="ppo", progress_bar=t_cfg.get("progress_bar", True) if progress_bar is None
                    else progress_bar)
    wall = time.perf_counter() - t0
    # final artifacts, atomically: save to a temporary folder, then rename file by file
    with tempfile.TemporaryDirectory(dir=run_dir) as tmp:
        model.save(str(Path(tmp) / "model.zip"))
        venv.save(str(Path(tmp) / "vecnormalize.pkl"))
        for name in ("model.zip", "vecnormalize.pkl"):
            _atomic_copy(Path(tmp) / name, run_dir / "final" / name)
    summary = {"seed": seed, "total_timesteps": int(model.num_timesteps), "resumed_from": steps_done if ckpt else None,
               "wall_time_s": wall, "config": copy.deepcopy(cfg),
               # strict JSON: None until an evaluation ran (it starts at -inf, which JSON cannot hold)
               "best_mean_reward": _finite_or_none(callbacks[1].best_mean_reward)}
    atomic_write_json(run_dir / "summary.json", summary)
    venv.close()
    eval_env.close()
    return json.loads(json.dumps(summary))
