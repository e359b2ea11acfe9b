"""The installed ``rotor-env`` command: the library's commands (rotor_env.cli) plus the main job ``run``,
which trains and evaluates agents and therefore lives on the agents side of the layers.

    rotor-env run --out out          # the same as: python -m agents run --out out (what `make run` calls)
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from rotor_env import cli


def _run_arguments(r: argparse.ArgumentParser) -> None:
    r.add_argument("--out", default="out", help="output folder (default out/)")
    r.add_argument("--preset", default="mi8_v1", help="preset (default mi8_v1)")
    r.add_argument("--train-timesteps", type=int, default=None, metavar="N",
                   help="env steps of the short PPO run (default 65536)")
    r.add_argument("--resume", action="store_true", help="continue an interrupted main job's training")


def _run(args: argparse.Namespace) -> int:
    from .main_job import run_main_job
    return run_main_job(args)


RUN = cli.Command("run", "the README's main job: modes, trim, a short PPO training run and its evaluation "
                         "against the sector law; writes OUT/report.md with plots", _run_arguments, _run)


def main(argv: Sequence[str] | None = None) -> int:
    return cli.main(argv, extra_commands=(RUN,))


if __name__ == "__main__":
    sys.exit(main())
