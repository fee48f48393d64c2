"""A native vector environment: many e-pucks stepped in one Rust call.

:class:`EpuckVectorEnv` is a ``gymnasium.vector.VectorEnv`` whose ``step`` takes an array of
``num_envs`` actions and returns arrays, so Python's overhead is paid once per batch. It uses
Gymnasium 1.x's default autoreset mode, ``AutoresetMode.NEXT_STEP``: after a sub-environment's
episode ends (here: truncation after ``max_episode_steps``), its *next* ``step`` resets it and
returns the first observation of the new episode with reward 0 and
``terminated = truncated = False``, ignoring that step's action.

Seeds follow Gymnasium's vector environments: ``reset(seed=[s0, s1, ...])`` (one per
sub-environment, ``None`` entries drawn) starts sub-environment ``i`` as ``EpuckEnv``'s
``reset(seed=s_i)`` starts (the same first episode, step for step), and ``reset(seed=s)`` means
``[s, s + 1, ...]``, as in ``SyncVectorEnv``. Later episodes of sub-environment ``i`` (after an
autoreset) are seeded from its first, so a seeded ``reset`` replays every sub-environment exactly,
whether or not the steps run on several threads.

From 1,024 sub-environments a step runs on Rust threads, one slice of the environments per
core; below that, on the calling thread, where it is faster (a step of 64 environments takes
about as long as waking the threads: measured in docs/PYTHON.md). The former ``threads=``
argument is ignored, with a ``DeprecationWarning``. The episode limit is the
vector env's own ``max_episode_steps`` (``gym.make_vec`` passes the registered 1,000): Gymnasium
has no ``TimeLimit`` for vector envs.

Actions are checked as the single env checks them (``goalrl._checks``): shape ``(num_envs,)``,
integers in range, no floats or booleans; stepping before ``reset`` raises
:class:`goalrl.errors.ResetNeeded`.
"""

from __future__ import annotations

import warnings
from typing import Any, Dict, Mapping, Optional, Sequence, Tuple, Union

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space

from gymnasium.utils import seeding

from . import _checks, _goalrl
from ._config import actions_arg, motor_arg, plain, robot_arg, space_arg
from .envs import MAX_EPISODE_STEPS, _reward_for, _seed
from .errors import ConfigError, ResetNeeded
from .rewards import RewardFunction

__all__ = ["EpuckVectorEnv"]


class EpuckVectorEnv(gym.vector.VectorEnv):
    """``num_envs`` e-puck environments of one kind (parameters as
    :class:`goalrl.EpuckEnv`, without rendering, plus ``max_episode_steps``: the vector env's own
    episode limit); from 1,024 environments they step on Rust threads (see the module).
    ``info`` holds ``success`` and ``within`` arrays (with Gymnasium's ``_success``/``_within``
    masks, false where a sub-environment was reset instead of stepped)."""

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(self, num_envs: int = 64, arena: str = "open-5m", space: Any = "section4",
                 actions: Any = "section4", motor: Any = None, reward: Optional[RewardFunction] = None,
                 goal_type: str = "maintenance", goal: Union[str, Sequence[float]] = "G1",
                 catalog: Optional[str] = None, max_episode_steps: int = MAX_EPISODE_STEPS,
                 robot: Optional[Mapping[str, Any]] = None, **reward_kwargs: Any) -> None:
        if "threads" in reward_kwargs:
            reward_kwargs = dict(reward_kwargs)
            del reward_kwargs["threads"]
            warnings.warn("EpuckVectorEnv(threads=...) is ignored: from 1,024 environments the steps run on threads "
                          "by themselves, below that one thread is faster (docs/PYTHON.md)", DeprecationWarning,
                          stacklevel=2)
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) or int(num_envs) < 1:
            raise ConfigError(f"num_envs: {plain(num_envs)}; fix: give an integer of at least 1")
        if (isinstance(max_episode_steps, bool) or not isinstance(max_episode_steps, (int, np.integer))
                or int(max_episode_steps) < 1):
            raise ConfigError(f"max_episode_steps: {plain(max_episode_steps)}; fix: give an integer of at least 1")
        if reward is None:
            reward = _reward_for(space, goal_type, goal, catalog, reward_kwargs)
        self.reward_function = reward
        self._core = _goalrl.VecCore(int(num_envs), str(arena), space_arg(space), actions_arg(actions),
                                     motor_arg(motor), reward._core, int(max_episode_steps), robot_arg(robot))
        self.max_episode_steps = int(max_episode_steps)
        self._started = False
        lo, hi = self._core.bounds()
        self.num_envs = int(num_envs)
        self.single_observation_space = spaces.Box(np.asarray(lo), np.asarray(hi), dtype=np.float64)
        self.single_action_space = spaces.Discrete(self._core.num_actions)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.render_mode = None

    def reset(self, *, seed: Optional[Union[int, Sequence[int]]] = None,
              options: Optional[Dict[str, Any]] = None) -> Tuple[np.ndarray, Dict[str, Any]]:
        """Resets every sub-environment: ``seed`` a list of one seed (or ``None``) per
        sub-environment, an int ``s`` (``[s, s + 1, ...]``) or ``None`` (seeds drawn from
        ``np_random``); see the module. ``options`` takes no keys."""
        if options:
            raise ConfigError(f"options: {plain(list(options))} are not options of EpuckVectorEnv.reset (it has "
                              "none); fix: leave them out")
        if seed is None or isinstance(seed, (int, np.integer)) and not isinstance(seed, bool):
            per_env: list = [None] * self.num_envs if seed is None else [int(seed) + i for i in range(self.num_envs)]
            super().reset(seed=None if seed is None else int(seed))
        elif isinstance(seed, (list, tuple, np.ndarray)):
            per_env = list(seed)
            if len(per_env) != self.num_envs:
                raise ConfigError(f"seed: {len(per_env)} seeds for {self.num_envs} sub-environments; fix: give one "
                                  "per sub-environment (None to draw one), or one int")
            super().reset(seed=None)
        else:
            raise ConfigError(f"seed: {plain(seed)}; fix: give an int, a list of one int (or None) per "
                              "sub-environment, or None")
        seeds = []
        for i, s in enumerate(per_env):
            if s is None:
                seeds.append(_seed(self.np_random))
                continue
            if isinstance(s, bool) or not isinstance(s, (int, np.integer)) or int(s) < 0:
                raise ConfigError(f"seed[{i}]: {plain(s)}; fix: give a non-negative int or None")
            # As EpuckEnv.reset(seed=s) seeds its np_random and draws the simulator's seed.
            rng, _ = seeding.np_random(int(s))
            seeds.append(_seed(rng))
        self._started = True
        return self._core.reset(seeds), {}

    def step(self, actions: Any) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, Dict[str, Any]]:
        """Steps every sub-environment (next-step autoreset; see the module)."""
        if not self._started:
            raise ResetNeeded("step: called before reset(); fix: call envs.reset() (or envs.reset(seed=...)) first")
        a = _checks.actions(actions, self.num_envs, self.single_action_space.n)
        obs, rew, term, trunc, success, within, was_reset = self._core.step(a)
        stepped = ~was_reset
        info = {"success": success, "_success": stepped, "within": within, "_within": stepped}
        return obs, rew, term, trunc, info
