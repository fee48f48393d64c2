"""A native vector environment: many e-pucks stepped in one Rust call.

:class:`EpuckVectorEnv` is a ``gymnasium.vector.VectorEnv`` whose ``step`` takes an array of
``num_envs`` actions and returns arrays, so Python's overhead is paid once per batch. It uses
Gymnasium 1.x's default autoreset mode, ``AutoresetMode.NEXT_STEP``: after a sub-environment's
episode ends (here: truncation after ``max_episode_steps``), its *next* ``step`` resets it and
returns the first observation of the new episode with reward 0 and
``terminated = truncated = False``, ignoring that step's action.

Sub-environment ``i``'s episodes are seeded from the seed drawn for it at ``reset`` (from the
vector env's ``np_random``), so a seeded ``reset`` replays every sub-environment exactly,
whether or not the steps run on several threads (``threads=True``).
"""

from __future__ import annotations

from typing import Any, Dict, Optional, Sequence, Tuple, Union

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space

from . import _goalrl
from ._config import actions_json, motor_json, space_json
from .envs import _reward_for
from .errors import ConfigError
from .rewards import RewardFunction

__all__ = ["EpuckVectorEnv"]


class EpuckVectorEnv(gym.vector.VectorEnv):
    """``num_envs`` e-puck environments of one kind (parameters as
    :class:`goalrl.EpuckEnv`, without rendering); ``threads=True`` steps them on Rust threads.
    ``info`` holds ``success`` and ``within`` arrays (with Gymnasium's ``_success``/``_within``
    masks, false where a sub-environment was reset instead of stepped)."""

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(self, num_envs: int = 64, arena: str = "open-5m", space: Any = "section4",
                 actions: Any = "section4", motor: Any = None, reward: Optional[RewardFunction] = None,
                 goal_type: str = "maintenance", goal: Union[str, Sequence[float]] = "G1",
                 catalog: Optional[str] = None, max_episode_steps: int = 1000, threads: bool = False,
                 **reward_kwargs: Any) -> None:
        if int(num_envs) < 1:
            raise ConfigError(f"num_envs: {num_envs}; fix: give at least 1")
        if reward is None:
            reward = _reward_for(space, goal_type, goal, catalog, reward_kwargs)
        self.reward_function = reward
        self._core = _goalrl.VecCore(int(num_envs), str(arena), space_json(space), actions_json(actions),
                                     motor_json(motor), reward._core, int(max_episode_steps), bool(threads))
        lo, hi = self._core.bounds()
        self.num_envs = int(num_envs)
        self.single_observation_space = spaces.Box(np.asarray(lo), np.asarray(hi), dtype=np.float64)
        self.single_action_space = spaces.Discrete(self._core.num_actions)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.render_mode = None

    def reset(self, *, seed: Optional[Union[int, Sequence[int]]] = None,
              options: Optional[Dict[str, Any]] = None) -> Tuple[np.ndarray, Dict[str, Any]]:
        """Resets every sub-environment; ``seed`` seeds ``np_random``, from which each
        sub-environment's seed is drawn."""
        if isinstance(seed, (list, tuple)):
            seed = seed[0]
        super().reset(seed=seed)
        seeds = self.np_random.integers(0, 2**63 - 1, size=self.num_envs)
        return self._core.reset([int(s) for s in seeds]), {}

    def step(self, actions: Any) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, Dict[str, Any]]:
        """Steps every sub-environment (next-step autoreset; see the module)."""
        a = np.ascontiguousarray(actions, dtype=np.int64).reshape(-1)
        obs, rew, term, trunc, success, within, was_reset = self._core.step(a)
        stepped = ~was_reset
        info = {"success": success, "_success": stepped, "within": within, "_within": stepped}
        return obs, rew, term, trunc, info
