"""Goal-type rewards for any Gymnasium environment.

:class:`GoalTypeReward` computes a maintenance, approach, avoidance, achievement or compound
reward over chosen components of an environment's observation (optionally binned, so the reward
reads the learning state as the paper's experiments do) and either replaces the environment's
reward with it (``mode="replace"``, the original kept as ``info["env_reward"]``) or adds it to
``info`` (``mode="info"``). It records the metrics M1-M7 (:mod:`goalrl.metrics`) per episode, or
per fixed period of ``period`` steps across episodes (the paper's non-episodic view), and puts
them in ``info["goal_metrics"]`` when an episode or period closes; :attr:`metrics_history`
keeps every closed one.

Example: approach the flag of MountainCar (position 0.5) in 18 bins of position::

    env = GoalTypeReward(gym.make("MountainCar-v0"), "approach", goal=[0.5], components=[0],
                         bins=[(-1.2, 0.6, 18)], rho=0.05)
"""

from __future__ import annotations

from typing import Any, Dict, List, Optional, Sequence, SupportsFloat, Tuple, Union

import gymnasium as gym
import numpy as np

from ._config import plain
from .errors import ConfigError
from .metrics import Accumulator
from .rewards import Compound, Primitive, RewardFunction, make

__all__ = ["GoalTypeReward"]


class GoalTypeReward(gym.Wrapper):
    """Replaces (or adds to ``info``) an environment's reward with a goal-type reward.

    Parameters
    ----------
    env:
        Any environment whose observations flatten to numbers.
    reward:
        A goal type (``maintenance``, ``approach``, ``avoidance``, ``achievement``) with ``goal``,
        or a :class:`goalrl.rewards.RewardFunction` (e.g. a :class:`~goalrl.rewards.Compound`)
        over the chosen components.
    goal:
        The goal, one value per chosen component (with a goal type).
    components:
        Indices into the flattened observation that the reward reads (default: all).
    bins:
        Optional binning, one ``(low, high, n)`` or ``"binary"`` per component: the reward then
        reads the learning state (each component replaced by its bin's centre).
    mode:
        ``"replace"`` or ``"info"`` (``info["goal_reward"]``).
    period:
        ``None``: metrics per episode; ``N``: per ``N`` steps, across episodes.
    reward_kwargs:
        ``rho``, ``sigma``, ``phi``, ``distance``, ``angles``, … as
        :class:`goalrl.rewards.Primitive`.
    """

    def __init__(self, env: gym.Env, reward: Union[str, RewardFunction], goal: Optional[Sequence[float]] = None, *,
                 components: Optional[Sequence[int]] = None, bins: Optional[Sequence[Any]] = None,
                 mode: str = "replace", period: Optional[int] = None, **reward_kwargs: Any) -> None:
        super().__init__(env)
        if mode not in ("replace", "info"):
            raise ConfigError(f"mode: {plain(mode)}; fix: use 'replace' or 'info'")
        if period is not None and int(period) < 1:
            raise ConfigError(f"period: {period}; fix: give at least 1 step, or None for episodes")
        size = int(np.prod(env.observation_space.shape)) if env.observation_space.shape else None
        if components is None:
            if size is None:
                raise ConfigError("components: the observation space has no shape; fix: give components=[...]")
            components = list(range(size))
        idx = np.asarray(list(components), dtype=np.int64)
        if idx.ndim != 1 or len(idx) == 0:
            raise ConfigError("components: give at least one index")
        if size is not None and ((idx < 0) | (idx >= size)).any():
            bad = [int(i) for i in idx if not 0 <= i < size]
            raise ConfigError(f"components: {plain(bad)} outside the observation's {size} values; fix: give indices in "
                              f"0..{size - 1}")
        if isinstance(reward, str):
            if goal is None:
                raise ConfigError(f"goal: a {reward} reward needs a goal, one value per component")
            reward = make(reward, goal, bins=bins, **reward_kwargs)
        elif goal is not None or bins is not None or reward_kwargs:
            raise ConfigError("goal, bins, reward parameters: given with a reward object; fix: set them on the reward")
        if not isinstance(reward, RewardFunction):
            raise ConfigError(f"reward: {plain(reward)}; fix: give a goal type or a goalrl.rewards reward")
        if reward.dim != len(idx):
            raise ConfigError(f"reward: reads {reward.dim} values but components selects {len(idx)}")
        self.goal_reward = reward
        self.components = idx
        self.mode = mode
        self.period = None if period is None else int(period)
        self._acc = Accumulator()
        self._prev: Optional[np.ndarray] = None
        self.metrics_history: List[Dict[str, float]] = []

    def _pick(self, obs: Any) -> np.ndarray:
        return np.ascontiguousarray(np.asarray(obs, dtype=np.float64).reshape(-1)[self.components])

    def reset(self, **kwargs: Any) -> Tuple[Any, Dict[str, Any]]:
        obs, info = self.env.reset(**kwargs)
        self._prev = self._pick(obs)
        if self.period is None:
            self._acc.clear()
        return obs, info

    def step(self, action: Any) -> Tuple[Any, SupportsFloat, bool, bool, Dict[str, Any]]:
        obs, env_reward, terminated, truncated, info = self.env.step(action)
        if self._prev is None:
            raise ConfigError("step: called before reset")
        cur = self._pick(obs)
        o = self.goal_reward.outcome(self._prev, cur)
        self._prev = cur
        self._acc.push(o.success, o.within)
        info = dict(info)
        info["goal_success"] = o.success
        info["goal_within"] = o.within
        if self.mode == "replace":
            info["env_reward"] = env_reward
            reward: SupportsFloat = o.reward
        else:
            info["goal_reward"] = o.reward
            reward = env_reward
        closed = (self.period is None and (terminated or truncated)) or (
            self.period is not None and self._acc.steps >= self.period)
        if closed:
            m = self._acc.result()
            info["goal_metrics"] = m
            self.metrics_history.append(m)
            self._acc.clear()
        return obs, reward, terminated, truncated, info

    @property
    def current_metrics(self) -> Dict[str, float]:
        """M1-M7 of the steps of the open episode or period."""
        return self._acc.result()
