"""The training run's two writers, each crash-safe: checkpoints and the validation history with its best model.

Why not SB3's CheckpointCallback and EvalCallback (reliability issue, items 3 and 4):

- they write ``rl_model_N_steps.zip``, ``best/best_model.zip`` and ``eval/evaluations.npz`` in place, so a kill
  while writing leaves a truncated file; here every file goes to a temporary name in the same folder and is
  renamed over the old one (``os.replace`` is atomic on POSIX), and a checkpoint's statistics are written
  before its model zip, so a listed zip always has its statistics;
- they count their intervals in calls since ``learn()`` started, which restart at 0 on resume, so a resumed
  run evaluates and checkpoints off its grid; and they fire mid-rollout, so a checkpoint holds the model from
  before the update its rollout feeds (resuming from the last one replays nothing and the final model would be
  a pre-update one: item 1). Here both fire at the start of a rollout, i.e. right after an update, when
  ``num_timesteps`` is a multiple of the interval rounded to whole rollouts (``n_steps · n_envs``): a resume
  from a checkpoint replays exactly the rollouts that followed it, and the final model is always the one the
  last update produced;
- EvalCallback starts from −inf on resume: the best model from before the interruption is overwritten by a
  worse one and ``evaluations.npz`` loses its earlier entries. Here the history is read back, cut to the
  resumed checkpoint's step (what came after belongs to a trajectory that is being replayed), and the best
  model as of that step is put back from ``best/by_step/`` (every new best is kept there by its step);
- the validation episodes are the same at every evaluation (the eval env is re-seeded each time), so the
  history compares one policy with the next on identical conditions and a replayed evaluation after a resume
  gives the value the lost one would have.

Invariants (tests/agents/test_training.py kills runs to check them): the history's timesteps strictly
increase on one grid with no gap; ``best/best_model.zip`` is the model at the history's argmax (first one on
ties), recorded in ``best/best.json``; each checkpoint zip carries the model of its step.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.vec_env import sync_envs_normalization

from rotor_env.io_utils import atomic_copy, atomic_write_json, atomic_write_with

CHECKPOINT_PREFIX = "rl_model"


def grid_interval(freq_steps: int, rollout_steps: int) -> int:
    """An interval of env steps on the grid the run can hit: the requested one rounded to the nearest whole
    number of rollouts (``rollout_steps = n_steps · n_envs``), at least one."""
    return max(1, round(int(freq_steps) / int(rollout_steps))) * int(rollout_steps)


def save_model(model: Any, path: Path) -> None:
    atomic_write_with(path, lambda tmp: model.save(str(tmp)))      # tmp ends in .zip: SB3 keeps the name


def save_statistics(venv: Any, path: Path) -> None:
    atomic_write_with(path, lambda tmp: venv.save(str(tmp)))


def checkpoint_paths(run_dir: Path, steps: int) -> tuple[Path, Path]:
    d = Path(run_dir) / "checkpoints"
    return (d / f"{CHECKPOINT_PREFIX}_{steps}_steps.zip", d / f"{CHECKPOINT_PREFIX}_vecnormalize_{steps}_steps.pkl")


class AtomicCheckpoint(BaseCallback):
    """Model + VecNormalize statistics every ``interval`` env steps (on the ``num_timesteps`` grid), at the
    start of a rollout (after the update)."""

    def __init__(self, run_dir: Path, interval: int) -> None:
        super().__init__()
        self.run_dir, self.interval = Path(run_dir), int(interval)
        self._last = -1

    def _on_training_start(self) -> None:
        self._last = int(self.num_timesteps)          # a resumed run's checkpoint exists already

    def _on_rollout_start(self) -> None:
        step = int(self.model.num_timesteps)
        if step > self._last and step % self.interval == 0:
            zip_path, pkl_path = checkpoint_paths(self.run_dir, step)
            save_statistics(self.model.get_vec_normalize_env(), pkl_path)   # first: a listed zip has its pkl
            save_model(self.model, zip_path)
            self._last = step

    def _on_step(self) -> bool:
        return True


class EvalHistory:
    """The validation history of a run (``eval/evaluations.npz``, SB3's layout: ``timesteps``, ``results``
    (n_evals, n_episodes) episode rewards, ``ep_lengths``) and its best entry."""

    def __init__(self, timesteps=(), results=(), ep_lengths=()) -> None:
        self.timesteps = [int(t) for t in timesteps]
        self.results = [list(map(float, r)) for r in results]
        self.ep_lengths = [list(map(int, r)) for r in ep_lengths]

    @classmethod
    def read(cls, path: Path, up_to_step: int | None = None) -> EvalHistory:
        """The history in ``path`` (empty when there is none), cut to entries at or before ``up_to_step``."""
        if not Path(path).is_file():
            return cls()
        with np.load(path) as d:
            t, r, n = d["timesteps"], d["results"], d["ep_lengths"]
        keep = np.ones(len(t), bool) if up_to_step is None else t <= up_to_step
        return cls(t[keep], r[keep], n[keep])

    def write(self, path: Path) -> None:
        def _w(tmp: Path) -> None:
            with open(tmp, "wb") as fh:
                np.savez(fh, timesteps=np.array(self.timesteps, dtype=np.int64),
                         results=np.array(self.results, dtype=np.float64).reshape(len(self.timesteps), -1),
                         ep_lengths=np.array(self.ep_lengths, dtype=np.int64).reshape(len(self.timesteps), -1))
        atomic_write_with(path, _w)

    def append(self, step: int, rewards: list[float], lengths: list[int]) -> None:
        if self.timesteps and step <= self.timesteps[-1]:
            raise RuntimeError(f"evaluation at step {step} after one at {self.timesteps[-1]}: the history must "
                               "strictly increase")
        self.timesteps.append(int(step))
        self.results.append([float(x) for x in rewards])
        self.ep_lengths.append([int(x) for x in lengths])

    @property
    def means(self) -> np.ndarray:
        return np.array([np.mean(r) for r in self.results])

    def best(self) -> tuple[int, float] | None:
        """(timestep, mean reward) of the best evaluation (the first on ties), or None."""
        if not self.timesteps:
            return None
        i = int(np.argmax(self.means))
        return self.timesteps[i], float(self.means[i])


class Validation(BaseCallback):
    """Evaluates the policy on the validation conditions every ``interval`` env steps (at a rollout's start,
    after the update) and at the end of training; keeps the history and the best model (with its VecNormalize
    statistics, which eval.py needs).

    ``history`` is the restored history on resume (see the module docstring); ``eval_seed`` re-seeds the
    eval env before every evaluation, so every evaluation flies the same episodes.
    """

    def __init__(self, eval_env: Any, run_dir: Path, interval: int, n_episodes: int, eval_seed: int,
                 history: EvalHistory | None = None) -> None:
        super().__init__()
        self.eval_env, self.run_dir, self.interval = eval_env, Path(run_dir), int(interval)
        self.n_episodes, self.eval_seed = int(n_episodes), int(eval_seed)
        self.history = history or EvalHistory()
        best = self.history.best()
        self.best_mean_reward = best[1] if best else -np.inf

    @property
    def best_dir(self) -> Path:
        return self.run_dir / "best"

    def _last(self) -> int:
        return self.history.timesteps[-1] if self.history.timesteps else 0

    def _on_rollout_start(self) -> None:
        # right after an update (a resumed run's first call is at its checkpoint's step: an evaluation lost by a
        # kill between the evaluation and the checkpoint is made here)
        step = int(self.model.num_timesteps)
        if step > self._last() and step % self.interval == 0:
            self._evaluate(step)

    def _on_step(self) -> bool:
        return True

    def _on_training_end(self) -> None:
        step = int(self.model.num_timesteps)
        if step > self._last():                       # the final policy is always evaluated
            self._evaluate(step)

    def _episodes(self) -> tuple[list[float], list[int]]:
        """The validation episodes' rewards and lengths for the current model (RotorSLES-v0: SB3's
        evaluate_policy on the eval env, re-seeded; agents.training_v1 scores the v1 window instead)."""
        sync_envs_normalization(self.training_env, self.eval_env)
        self.eval_env.seed(self.eval_seed)
        rewards, lengths = evaluate_policy(self.model, self.eval_env, n_eval_episodes=self.n_episodes,
                                           deterministic=True, return_episode_rewards=True, warn=False)
        return list(rewards), list(lengths)

    def _evaluate(self, step: int) -> None:
        train_env = self.model.get_vec_normalize_env()
        rewards, lengths = self._episodes()
        mean = float(np.mean(rewards))
        if mean > self.best_mean_reward:              # a new best: keep it by its step, then make it the best
            self.best_mean_reward = mean
            kept_zip = self.best_dir / "by_step" / f"best_model_{step}_steps.zip"
            kept_pkl = self.best_dir / "by_step" / f"vecnormalize_{step}_steps.pkl"
            save_statistics(train_env, kept_pkl)
            save_model(self.model, kept_zip)
            publish_best(self.best_dir, step, mean)
        self.history.append(step, list(rewards), list(lengths))
        self.history.write(self.run_dir / "eval" / "evaluations.npz")
        self.logger.record("eval/mean_reward", mean)
        self.logger.record("eval/best_mean_reward", self.best_mean_reward)


def publish_best(best_dir: Path, step: int, mean_reward: float) -> None:
    """Make the model kept at ``step`` the run's best: ``best/best_model.zip``, ``best/vecnormalize.pkl`` and
    ``best/best.json`` (the step and its mean validation reward), each replaced atomically."""
    src_zip = best_dir / "by_step" / f"best_model_{step}_steps.zip"
    src_pkl = best_dir / "by_step" / f"vecnormalize_{step}_steps.pkl"
    atomic_copy(src_pkl, best_dir / "vecnormalize.pkl")
    atomic_copy(src_zip, best_dir / "best_model.zip")
    atomic_write_json(best_dir / "best.json", {"timesteps": int(step), "mean_reward": float(mean_reward)})


def restore_best(run_dir: Path, history: EvalHistory) -> None:
    """After a resume cut ``history``: make ``best/`` the model at the history's argmax again (a best found after
    the resumed checkpoint belongs to the replayed trajectory); with no history, remove a stale best."""
    best_dir = Path(run_dir) / "best"
    best = history.best()
    if best is None:
        for name in ("best_model.zip", "vecnormalize.pkl", "best.json"):
            (best_dir / name).unlink(missing_ok=True)
        return
    step, mean = best
    if not (best_dir / "by_step" / f"best_model_{step}_steps.zip").is_file():
        raise FileNotFoundError(f"{best_dir}: the best model of step {step} is missing from by_step/; the run's "
                                "best model cannot be restored")
    publish_best(best_dir, step, mean)
    for f in (best_dir / "by_step").glob("*_steps.*"):        # bests of the replayed trajectory
        digits = f.stem.rsplit("_", 2)[-2]
        if digits.isdigit() and int(digits) > history.timesteps[-1]:
            f.unlink()
