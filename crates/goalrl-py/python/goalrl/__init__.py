"""goalrl: intrinsic goal-type rewards for reinforcement learning, from the Rust library.

The system of Dhakan, Merrick, Rano & Siddique, "Intrinsic Rewards for Maintenance, Approach,
Avoidance, and Achievement Goal Types" (Frontiers in Neurorobotics, 2018), as a Python package:

- :class:`EpuckEnv` (``goalrl/Epuck-v0``), :class:`EpuckGoalEnv` (``goalrl/EpuckGoal-v0``) and
  :class:`EpuckVectorEnv`: Gymnasium environments of the e-puck robot;
- :mod:`goalrl.rewards`: the four goal-type rewards (Equations 4-7) and compound rules;
- :class:`goalrl.wrappers.GoalTypeReward`: those rewards, and metrics M1-M7, for any environment;
- :mod:`goalrl.metrics`, :mod:`goalrl.sart`, :mod:`goalrl.goals`: metrics, SART clustering,
  goal catalogs and generation;
- :func:`run`: the paper's experiments, or one's own, with the command line's results;
- :func:`sweep`: grids of changes to an experiment, here or on a Ray cluster, with the same
  results either way.

Errors are :class:`GoalrlError` subclasses (:mod:`goalrl.errors`). docs/PYTHON.md is the guide.
"""

from __future__ import annotations

from . import _goalrl, errors, goals, metrics, rewards, sart
from .envs import EpuckEnv, EpuckGoalEnv, register_envs
from .errors import ConfigError, FileError, GoalrlError, RenderError
from .experiments import Results, builtin_experiments, run
from .sweeps import sweep
from .vector import EpuckVectorEnv
from .wrappers import GoalTypeReward

__version__: str = _goalrl.__version__

__all__ = [
    "EpuckEnv",
    "EpuckGoalEnv",
    "EpuckVectorEnv",
    "GoalTypeReward",
    "run",
    "sweep",
    "Results",
    "builtin_experiments",
    "GoalrlError",
    "ConfigError",
    "FileError",
    "RenderError",
    "rewards",
    "metrics",
    "sart",
    "goals",
    "errors",
    "register_envs",
]

register_envs()
