"""train.py: a tiny PPO run writes its artifacts, an interrupted run resumes from its last checkpoint
(tested by killing it), and a two-trial Ray Tune sweep runs locally."""

from __future__ import annotations

import json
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
    ckpts = out / "seed_0" / "checkpoints"
    deadline = time.time() + 400
    while time.time() < deadline and not list(ckpts.glob("rl_model_vecnormalize_*_steps.pkl")):
        if proc.poll() is not None:
            pytest.fail(f"training ended before its first checkpoint: {proc.stderr.read()[-800:]}")
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGKILL)          # an interruption, not a clean stop
    proc.wait()
    assert not (out / "seed_0" / "final" / "model.zip").exists()
    from agents.training import latest_checkpoint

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
    (reliability issue, item 1). Now the run is left as it is, with exit 0 and a message; a run shorter than one
    evaluation interval writes best_mean_reward null, not -Infinity."""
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
    assert before_summary["best_mean_reward"] is None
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
