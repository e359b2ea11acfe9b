"""The episode horizon of ``RotorSLES-v0``, defined once (rotor_env.envs.config.EnvConfig's defaults). The env
truncates at its own horizon; the registration adds no TimeLimit of its own (rotor_env/__init__.py), so the two
can never disagree. No imports: cheap to read anywhere."""

#: default revolutions per episode (seed 001 runs 20 revolutions to the periodic state)
EPISODE_REVS = 20
#: default control interval, deg of azimuth per env step (two RK4 steps of the seeds' 5 deg)
CONTROL_INTERVAL_DEG = 10.0

