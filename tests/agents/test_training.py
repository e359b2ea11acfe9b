"""train.py: a tiny PPO run writes its artifacts, an interrupted run resumes from its last checkpoint
(tested by killing it), and a two-trial Ray Tune sweep runs locally."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
TINY = ["--set", "train.n_envs=2", "--set", "ppo.n_steps=64", "--set", "ppo.batch_size=64",
        "--set", "ppo.n_epochs=2", "--set", "train.checkpoint_freq=128", "--set", "train.eval_freq=256",
        "--set", "train.eval_episodes=1", "--set", "env.episode_revs=2", "--set", "train.eval_speed_range_kmh=[330.0, 330.0]",
        "--no-progress"]


def _train(args, **kw):
    return subprocess.run([sys.executable, str(ROOT / "train.py"), *args, *TINY], capture_output=True, text=True,
                          cwd=ROOT, timeout=600, **kw)


def test_config_errors_are_clear(tmp_path):
    from agents.training import load_config

    with pytest.raises(ValueError, match=r"train\.n_envs = 0 must be an integer >= 1"):
        load_config(None, ["train.n_envs=0"])
    with pytest.raises(ValueError, match="unknown section 'nope'"):
        load_config(None, ["nope.x=1"])
    with pytest.raises(ValueError, match=r"train\.policy = 'cnn' is not allowed"):
        load_config(None, ['train.policy="cnn"'])


def test_resume_after_kill(tmp_path):
    out = tmp_path / "run"
    total = 1024
    proc = subprocess.Popen([sys.executable, str(ROOT / "train.py"), "--out", str(out), "--total-timesteps",
                             str(total), *TINY], cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            start_new_session=True)
    from agents.training import latest_checkpoint

    deadline = time.time() + 400
    # a checkpoint is complete once its zip is renamed into place (its statistics are written first)
    while time.time() < deadline and _newest_step(out / "seed_0") == 0:
        if proc.poll() is not None:
            pytest.fail(f"training ended before its first checkpoint: {proc.stderr.read()[-800:]}")
        time.sleep(0.01)
    os.killpg(proc.pid, signal.SIGKILL)          # an interruption, not a clean stop
    proc.wait()
    assert not (out / "seed_0" / "final" / "model.zip").exists()
    done, _, _ = latest_checkpoint(out / "seed_0")
    assert 0 < done < total
    res = _train(["--out", str(out), "--total-timesteps", str(total), "--resume"])
    assert res.returncode == 0, res.stderr[-1500:]
    summary = json.loads((out / "seed_0" / "summary.json").read_text())
    assert summary["resumed_from"] == done
    assert summary["total_timesteps"] >= total            # the step counter continued, not restarted
    assert (out / "seed_0" / "final" / "vecnormalize.pkl").is_file()


def test_two_trial_local_sweep(tmp_path):
    sweep = tmp_path / "sweep.toml"
    sweep.write_text('[grid]\n"ppo.learning_rate" = [1e-4, 3e-4]\n[set]\n"train.total_timesteps" = 128\n')
    res = _train(["--sweep", str(sweep), "--out", str(tmp_path / "sweep")])
    assert res.returncode == 0, res.stderr[-2000:]
    rows = json.loads(res.stdout[res.stdout.index("["):])
    assert len(rows) == 2 and {r["point"]["ppo.learning_rate"] for r in rows} == {1e-4, 3e-4}
    for r in rows:
        assert (Path(r["run_dir"]) / "final" / "model.zip").is_file()


def _strict_json(path):
    def refuse(name):
        raise ValueError(f"non-standard JSON constant {name}")
    return json.loads(Path(path).read_text(), parse_constant=refuse)


def test_resume_of_a_finished_run_leaves_it_as_it_is(tmp_path):
    """`--resume` on a finished run used to replace the final model with the last checkpoint (older than the last
    PPO update) and rewrite summary.json with best_mean_reward -Infinity (invalid JSON) and wall time 0
    (reliability issue, item 1). Now the run is left as it is, with exit 0 and a message. A run shorter than one
    evaluation interval used to write -Infinity too (item 7): the final policy is now always evaluated, so its
    summary holds that one evaluation's finite reward."""
    out = tmp_path / "run"
    args = ["--out", str(out), "--total-timesteps", "256"]

    def run(extra):
        # the override after TINY's, so that no evaluation falls inside the run
        return subprocess.run([sys.executable, str(ROOT / "train.py"), *args, *extra, *TINY, "--set",
                               "train.eval_freq=100000"], capture_output=True, text=True, cwd=ROOT, timeout=600)

    res = run([])
    assert res.returncode == 0, res.stderr[-1500:]
    final = out / "seed_0" / "final" / "model.zip"
    before_model, before_summary = final.read_bytes(), _strict_json(out / "seed_0" / "summary.json")
    assert before_summary["evaluations"] == 1 and before_summary["best_timesteps"] == 256
    assert math.isfinite(before_summary["best_mean_reward"])
    res = run(["--resume"])
    assert res.returncode == 0, res.stderr[-1500:]
    assert "already finished" in res.stdout + res.stderr
    assert final.read_bytes() == before_model
    assert _strict_json(out / "seed_0" / "summary.json") == before_summary


def test_eval_refuses_a_model_without_its_normalisation_statistics(tmp_path):
    """eval.py used to drop the observation normalisation silently for best/best_model.zip, a checkpoint zip or
    any model without vecnormalize.pkl beside it (the same weights scored -0.460 with and -0.339 without;
    reliability issue, item 2). Now the statistics are saved beside the best model too, checkpoints find
    theirs, and a model without any is refused unless --trained-without-normalization says so."""
    import shutil

    out = tmp_path / "run"
    res = _train(["--out", str(out), "--total-timesteps", "512"])
    assert res.returncode == 0, res.stderr[-1500:]
    best = out / "seed_0" / "best"
    assert (best / "best_model.zip").is_file() and (best / "vecnormalize.pkl").is_file()
    ev = [sys.executable, str(ROOT / "eval.py"), "--speed-kmh", "330", "--episodes", "1", "--episode-revs", "2",
          "--warmup-revs", "1", "--quiet", "--policies"]
    ok = subprocess.run([*ev, f"ppo:{best / 'best_model.zip'}"], capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert ok.returncode == 0, ok.stderr[-1500:]
    ckpt = sorted((out / "seed_0" / "checkpoints").glob("rl_model_*_steps.zip"))[-1]
    ok = subprocess.run([*ev, f"ppo:{ckpt}"], capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert ok.returncode == 0, ok.stderr[-1500:]
    lone = tmp_path / "lone"
    lone.mkdir()
    shutil.copy(best / "best_model.zip", lone / "model.zip")
    bad = subprocess.run([*ev, f"ppo:{lone}"], capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert bad.returncode == 2 and "normalisation statistics" in bad.stderr
    flag = subprocess.run([*ev, f"ppo:{lone}", "--trained-without-normalization"], capture_output=True, text=True,
                          cwd=ROOT, timeout=600)
    assert flag.returncode == 0, flag.stderr[-1500:]


def test_resume_skips_a_truncated_newest_checkpoint(tmp_path):
    """A truncated newest checkpoint (a kill while SB3 wrote it) made --resume fail with a raw traceback
    although older intact ones existed (reliability issue, item 3): now it is skipped with a line saying
    which and why, and the run resumes from the newest checkpoint that loads."""
    import shutil

    out = tmp_path / "run"
    res = _train(["--out", str(out), "--total-timesteps", "512"])
    assert res.returncode == 0, res.stderr[-1500:]
    run = out / "seed_0"
    from agents.training import checkpoints

    found = checkpoints(run)
    assert len(found) >= 2
    newest_steps, newest_zip, _ = found[0]
    newest_zip.write_bytes(newest_zip.read_bytes()[:100])          # truncated
    shutil.rmtree(run / "final")                                   # as if the run had been killed
    (run / "summary.json").unlink()
    res = _train(["--out", str(out), "--total-timesteps", "640", "--resume"])
    assert res.returncode == 0, res.stderr[-1500:]
    assert f"skipped the checkpoint at {newest_steps} steps" in res.stdout
    summary = json.loads((run / "summary.json").read_text())
    assert summary["resumed_from"] == found[1][0] and summary["total_timesteps"] >= 640


# --- kills at random moments (reliability issue, "Done when") ----------------------------------------------------
# TINY's grid: rollouts of 2 envs x 64 steps = 128 env steps; a checkpoint every rollout, an evaluation every two.
KILL_TOTAL, ROLLOUT, EVAL_EVERY = 2048, 128, 256


def _start(out, total, *extra):
    return subprocess.Popen([sys.executable, str(ROOT / "train.py"), "--out", str(out), "--total-timesteps",
                             str(total), *extra, *TINY], cwd=ROOT, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, start_new_session=True)


def _newest_step(run):
    from agents.training import latest_checkpoint

    found = latest_checkpoint(run) if (run / "checkpoints").is_dir() else None
    return found[0] if found else 0


def _kill_at_random(proc, run, rng, total):
    """SIGKILL ``proc`` at a random moment: once its newest checkpoint passes a random step one or two rollouts
    ahead of where it (re)started, after a further random fraction of a rollout's time (so kills also land while
    a checkpoint, an evaluation or the best model is being written). Returns whether it was killed (False: it
    finished first)."""
    target = _newest_step(run) + ROLLOUT * int(rng.integers(1, 3))
    if target >= total:
        return False
    deadline = time.time() + 400
    while time.time() < deadline and proc.poll() is None and _newest_step(run) < target:
        time.sleep(0.005)
    time.sleep(float(rng.uniform(0.0, 0.25)))
    if proc.poll() is not None:
        return False
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    return True


def _assert_intact(run, total):
    """The issue's definition: evaluation timesteps strictly increase with no gap over one interval, the best
    model is the argmax of that history, the final model is the one the last update produced."""
    import numpy as np

    from agents.training import checkpoints, policy_hash_of

    summary = _strict_json(run / "summary.json")
    assert summary["total_timesteps"] == total
    with np.load(run / "eval" / "evaluations.npz") as d:
        steps, results = d["timesteps"], d["results"]
    assert steps.tolist() == list(range(EVAL_EVERY, total + 1, EVAL_EVERY))     # no gap, no repeat
    means = results.mean(axis=1)
    best = json.loads((run / "best" / "best.json").read_text())
    assert best["timesteps"] == int(steps[int(np.argmax(means))]) == summary["best_timesteps"]
    assert best["mean_reward"] == pytest.approx(float(means.max()), rel=1e-12)
    # the best model is the model of that step: the checkpoint of the same rollout start (or the final model, for
    # the final evaluation) holds the same weights
    ckpt = {s: z for s, z, _ in checkpoints(run)}
    ckpt[total] = run / "final" / "model.zip"
    assert policy_hash_of(run / "best" / "best_model.zip") == policy_hash_of(ckpt[best["timesteps"]])
    assert (run / "best" / "vecnormalize.pkl").is_file()
    assert policy_hash_of(run / "final" / "model.zip") == summary["final_policy_sha256"]
    assert max(s for s, _, _ in checkpoints(run)) < total   # taken after updates: none is the final model's step
    assert not list(run.rglob(".*.zip")) and not list(run.rglob(".*.pkl"))          # no temporary file left over


def _kill_resume_cycle(tmp_path, n_kills, total, seed):
    import numpy as np

    rng = np.random.default_rng(seed)
    out, killed = tmp_path / "run", 0
    run = out / "seed_0"
    proc = _start(out, total)
    for k in range(n_kills):
        killed += _kill_at_random(proc, run, rng, total)
        if proc.poll() is not None and proc.returncode == 0:
            break
        if k < n_kills - 1:
            proc = _start(out, total, "--resume")
    if proc.poll() is None:
        assert proc.wait(timeout=600) == 0, proc.stderr.read()[-1500:]
    res = _train(["--out", str(out), "--total-timesteps", str(total), "--resume"])   # finishes, or says so
    assert res.returncode == 0, res.stderr[-1500:]
    _assert_intact(run, total)
    return killed


def test_a_kill_at_a_random_moment_resumes_to_an_intact_run(tmp_path):
    # on a loaded machine the run can finish before the kill lands: then it is tried again in a fresh folder
    # (each attempt's finished run is checked as intact too)
    seed = int(time.time())
    for attempt in range(3):
        if _kill_resume_cycle(tmp_path / f"attempt_{attempt}", n_kills=1, total=KILL_TOTAL, seed=seed + attempt):
            return
    pytest.fail(f"seeds {seed}..{seed + 2}: no kill landed inside training in 3 attempts")


@pytest.mark.slow
def test_ten_kills_at_random_moments_resume_to_an_intact_run(tmp_path):
    seed = int(time.time())
    killed = _kill_resume_cycle(tmp_path, n_kills=10, total=2 * KILL_TOTAL, seed=seed)
    assert killed == 10, f"seed {seed}: only {killed} of 10 kills landed inside training"


def test_resume_restores_the_evaluation_history_and_the_best_model(tmp_path):
    """A resume used to restart EvalCallback from -inf: the best model from before the interruption was overwritten
    by a worse one and evaluations.npz lost its earlier entries (reliability issue, item 4). Here a finished run is
    turned into one killed after its checkpoint at 1024 steps (later checkpoints, final model and summary removed;
    its history and best/ still hold the later evaluations, as a kill leaves them; a partial write left behind) and
    resumed."""
    import shutil

    import numpy as np

    from agents.training import checkpoints

    out = tmp_path / "run"
    run = out / "seed_0"
    res = _train(["--out", str(out), "--total-timesteps", str(KILL_TOTAL)])
    assert res.returncode == 0, res.stderr[-1500:]
    with np.load(run / "eval" / "evaluations.npz") as d:
        before = {int(t): r.tolist() for t, r in zip(d["timesteps"], d["results"], strict=True)}
    for s, z, p in checkpoints(run):
        if s > 1024:
            z.unlink()
            p.unlink()
    shutil.rmtree(run / "final")
    (run / "summary.json").unlink()
    # and a write the kill interrupted: its temporary file (seen in CI when a kill landed inside a checkpoint's save)
    (run / "checkpoints" / ".rl_model_1152_steps.k1ll3d.zip").write_bytes(b"PK\x03\x04 half a zip")
    res = _train(["--out", str(out), "--total-timesteps", str(KILL_TOTAL), "--resume"])
    assert res.returncode == 0, res.stderr[-1500:]
    assert "a write interrupted by the kill" in res.stdout
    _assert_intact(run, KILL_TOTAL)
    with np.load(run / "eval" / "evaluations.npz") as d:
        after = {int(t): r.tolist() for t, r in zip(d["timesteps"], d["results"], strict=True)}
    assert {t: after[t] for t in after if t <= 1024} == {t: before[t] for t in before if t <= 1024}
    # the best from before the interruption is never replaced by a worse one
    best_up_to_the_kill = max(float(np.mean(before[t])) for t in before if t <= 1024)
    assert json.loads((run / "best" / "best.json").read_text())["mean_reward"] >= best_up_to_the_kill


# --- tracebacks where a message belongs (reliability issue, item 7) ---------------------------------------------
@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("tiny") / "run"
    res = _train(["--out", str(out), "--total-timesteps", "256"])
    assert res.returncode == 0, res.stderr[-1500:]
    return out / "seed_0"


def _eval(policy, preset="mi8_v1"):
    return subprocess.run([sys.executable, str(ROOT / "eval.py"), "--preset", preset, "--speed-kmh", "330",
                           "--episodes", "1", "--episode-revs", "2", "--warmup-revs", "1", "--quiet", "--policies",
                           policy], capture_output=True, text=True, cwd=ROOT, timeout=600)


def test_eval_refuses_a_garbage_or_truncated_model_with_a_message(tiny_run, tmp_path):
    """Used to end in a raw traceback from inside SB3's zip reader."""
    import shutil

    for name, data in (("garbage", b"not a zip at all" * 10),
                       ("truncated", (tiny_run / "final" / "model.zip").read_bytes()[:2000])):
        d = tmp_path / name
        d.mkdir()
        (d / "model.zip").write_bytes(data)
        shutil.copy(tiny_run / "final" / "vecnormalize.pkl", d / "vecnormalize.pkl")
        res = _eval(f"ppo:{d}")
        assert res.returncode == 2 and "Traceback" not in res.stderr, res.stderr[-1500:]
        assert "cannot load" in res.stderr and "PPO model" in res.stderr


def test_eval_refuses_a_policy_trained_for_another_preset(tiny_run):
    """Another blade count used to fail deep inside numpy (`operands could not be broadcast together with shapes
    (37,) (55,)`); another preset with the same blade count (mi8_v2) ran with no check at all. The preset and the
    observation layout are now saved in the model zip and checked."""
    from stable_baselines3 import PPO

    assert PPO.load(str(tiny_run / "final" / "model.zip"), device="cpu").rotor_sles_env["preset"] == "mi8_v1"
    for preset, words in (("hingeless_6blade", "6 blades"), ("mi8_v2", "differ in preset")):
        res = _eval(f"ppo:{tiny_run}", preset=preset)
        assert res.returncode == 2 and "Traceback" not in res.stderr, res.stderr[-1500:]
        assert "trained on preset 'mi8_v1'" in res.stderr and words in res.stderr, res.stderr[-800:]
    assert _eval(f"ppo:{tiny_run}").returncode == 0


@pytest.mark.parametrize("override, message", [
    ("env.episode_revs=0", "episode_revs = 0 is out of range"),
    ("ppo.learning_rate=-1", "ppo.learning_rate = -1 is out of range"),
    ('ppo.learning_rate="fast"', "ppo.learning_rate = 'fast' must be a number"),
    ("ppo.gamma=1.5", "ppo.gamma = 1.5 is out of range"),
    ("ppo.no_such_argument=1", "unknown PPO argument(s) ['no_such_argument']"),
    ("env.no_such_field=1", "unexpected keyword argument 'no_such_field'"),
])
def test_train_refuses_bad_settings_with_a_message(override, message):
    """Each used to end in a traceback from inside the env or SB3 (or, for a negative learning rate, to train)."""
    from agents.training import load_config

    with pytest.raises(ValueError) as exc:
        load_config(None, [override])
    assert message in str(exc.value)


def test_train_refuses_to_resume_a_folder_that_does_not_exist(tmp_path):
    """`--resume` on a missing folder (a typo in --out) used to start a fresh run silently."""
    res = subprocess.run([sys.executable, str(ROOT / "train.py"), "--out", str(tmp_path / "typo"), "--resume"],
                         capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert res.returncode == 2 and "no run folder" in res.stderr
    assert not (tmp_path / "typo").exists()


def test_a_policy_trained_on_other_model_options_is_refused(tiny_run):
    """A run whose env had model_options (e.g. the unsteady model) records them in the zip (only then: a v0 run's
    record is unchanged); binding it to an env with other options is refused with both named."""
    from agents.base import PolicyContext
    from agents.ppo import SB3Policy
    from agents.training import model_options_record
    from rotor_env import ConfigError
    from rotor_env.envs.rotor_sles import RotorSLESEnv

    pol = SB3Policy(tiny_run / "final" / "model.zip", tiny_run / "final" / "vecnormalize.pkl")
    assert "model_options" not in pol.trained_on                       # a v0 run
    assert model_options_record({"modes": [6, 2, 2]}) == model_options_record({"modes": (6, 2, 2)})
    env = RotorSLESEnv(speed_range_kmh=(330.0, 330.0))
    pol.bind(PolicyContext.from_env(env))                              # v0 policy, v0 env: fine
    pol.trained_on = {**pol.trained_on, "model_options": model_options_record({"aero": "unsteady"})}
    with pytest.raises(ConfigError, match=r"options \{'aero': \"'unsteady'\"\}.*none \(v0\)"):
        pol.bind(PolicyContext.from_env(env))


def test_sweep_table_ranks_trials_by_their_best_validation_score(tmp_path):
    """agents.sweep.table reads each trial's eval/evaluations.npz (decisions of 36 env steps) by the folder name
    train.py --sweep gives it: two hand-made trials, one missing; the values are the means written here."""
    import numpy as np

    from agents.sweep import main, table, trial_name

    sweep = tmp_path / "sweep.toml"
    sweep.write_text('[grid]\n"ppo.learning_rate" = [1e-4, 3e-4, 1e-3]\n')
    curves = {1e-4: [[-1.0, -1.0], [-0.9, -0.9]], 3e-4: [[-1.0, -1.0], [-0.8, -0.6]]}
    for lr, results in curves.items():
        run = tmp_path / "out" / trial_name({"ppo.learning_rate": lr}) / "seed_0"
        (run / "eval").mkdir(parents=True)
        np.savez(run / "eval" / "evaluations.npz", timesteps=np.array([0, 3072]), results=np.array(results))
        (run / "summary.json").write_text(json.dumps({"steps_per_decision": 36}))
    lines = table(sweep, tmp_path / "out").splitlines()
    assert lines[0] == "| learning_rate | seed | 0.00 M | 0.11 M | best | best − base |"
    assert lines[2] == "| 0.0003 | 0 | -1.0000 | -0.7000 | -0.7000 | +0.3000 |"      # 3072 x 36 = 110,592 env steps
    assert lines[3] == "| 0.0001 | 0 | -1.0000 | -0.9000 | -0.9000 | +0.1000 |"
    assert lines[-1] == "Not finished: learning_rate-0.001"
    assert main([str(sweep), str(tmp_path / "nothing")]) == 2
