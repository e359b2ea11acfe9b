"""The episode horizon of ``RotorSLES-v0``, defined once (rotor_env.envs.config.EnvConfig's defaults). The env
truncates at its own horizon; the registration adds no TimeLimit of its own (rotor_env/__init__.py), so the two
can never disagree. No imports: cheap to read anywhere."""

#: default revolutions per episode (seed 001 runs 20 revolutions to the periodic state)
EPISODE_REVS = 20
#: default control interval, deg of azimuth per env step (two RK4 steps of the seeds' 5 deg)
CONTROL_INTERVAL_DEG = 10.0


def episode_steps(episode_revs: int = EPISODE_REVS, control_interval_deg: float = CONTROL_INTERVAL_DEG) -> int:
    """Env steps in an episode of ``episode_revs`` revolutions at ``control_interval_deg`` per step."""
    return int(episode_revs) * int(round(360.0 / control_interval_deg))
