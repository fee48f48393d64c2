"""Gymnasium environments of the e-puck robot.

- :class:`EpuckEnv` (``goalrl/Epuck-v0``): the robot in an arena, seen through a state space
  (the paper's Section 4 or 5, or one of one's own), driven by a discrete action set, rewarded by
  a goal-type reward (default: maintenance of Table 1's G1, "move forward fast").
- :class:`EpuckGoalEnv` (``goalrl/EpuckGoal-v0``): the goal-conditioned variant, with the dict
  observation ``observation`` / ``achieved_goal`` / ``desired_goal`` and a vectorised
  :meth:`EpuckGoalEnv.compute_reward` for hindsight relabelling.

The paper's learning is not episodic: no state ends the task (``terminated`` is always false),
and the environments themselves never truncate. Episodes end where Gymnasium's ``TimeLimit``
wrapper ends them: ``gym.make("goalrl/Epuck-v0")`` registers ``max_episode_steps=1000`` and
``gym.make(..., max_episode_steps=N)`` changes it, as for any Gymnasium environment; an
environment made directly (``EpuckEnv()``) runs until one wraps it
(``gymnasium.wrappers.TimeLimit(env, N)``). Every ``reset`` starts the robot at the arena's start
pose and seeds the simulator from the environment's ``np_random``, so ``reset(seed=s)`` replays
exactly.

Every input is checked where it enters (``goalrl._checks``): actions (integers of the action
space, not floats or booleans), stepping before ``reset`` (:class:`goalrl.errors.ResetNeeded`),
goals (length, finite, within the goal space) at construction, in ``reset(options=...)`` and in
``compute_reward``, and batch shapes; each raises :class:`goalrl.ConfigError` naming the
argument and the fix.
"""

from __future__ import annotations

from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from . import _checks, _goalrl
from ._config import actions_arg, motor_arg, plain, robot_arg, space_arg
from .errors import ConfigError
from .goals import goal_vector, load_catalog
from .rewards import Primitive, RewardFunction, make

__all__ = ["EpuckEnv", "EpuckGoalEnv", "register_envs", "default_catalog"]

_DEFAULT_CATALOGS = {
    ("section4", "state"): "paper-table1",
    ("section4", "event"): "paper-table4",
    ("section5", "state"): "section5-goals",
    ("section5", "event"): "section5-events",
}


def default_catalog(space: Any, goal_type: str) -> str:
    """The built-in catalog of goals for a state-space preset and a goal type."""
    # The space first: a misspelt preset or a bad dict is the error to report, not the catalog.
    _goalrl.state_space(space_arg(space))
    kind = "event" if goal_type == "achievement" else "state"
    key = (space if isinstance(space, str) else "", kind)
    if key not in _DEFAULT_CATALOGS:
        which = f"space {plain(space)}" if isinstance(space, str) else "a space of one's own"
        raise ConfigError(f"catalog: there is no built-in {kind} catalog for {which}; fix: pass goal=[...] or catalog=")
    return _DEFAULT_CATALOGS[key]


def _reward_for(space: Any, goal_type: str, goal: Union[str, Sequence[float]], catalog: Optional[str],
                kwargs: Mapping[str, Any]) -> Primitive:
    free = None
    if isinstance(goal, str):
        cat = load_catalog(catalog or default_catalog(space, goal_type))
        values, free = goal_vector(cat, goal)
    else:
        values = np.asarray(goal, dtype=np.float64)
    opts = dict(kwargs)
    if free is not None and "free" not in opts:
        opts["free"] = free
    return make(goal_type, values, space=space, **opts)


MAX_EPISODE_STEPS = 1000
"""The registered episode limit (``gym.make``'s ``TimeLimit``, and the vector env's default)."""


def _seed(rng: np.random.Generator) -> int:
    return int(rng.integers(0, 2**63 - 1))


class EpuckEnv(gym.Env):
    """The e-puck in an arena (a Gymnasium environment).

    Parameters
    ----------
    arena:
        A preset (``open-5m``, ``small-25cm``, ``maze``, ``obstacles``, ``circular-track``) or
        an arena TOML file.
    space:
        The state space: ``section4`` (wheel speeds, heading, six binary IR sensors),
        ``section4-lr``, ``section5``, or a dict of attributes the robot observes.
    actions:
        ``section4`` (5 wheel increments), ``section5`` (turn left, forward, turn right) or a dict.
    motor:
        ``None`` (first-order lag, tau = 0.1 s), ``"instantaneous"`` or a dict such as
        ``{"kind": "first-order", "tau": 0.05}``.
    reward:
        A :class:`goalrl.rewards.RewardFunction` over the space; when ``None``, one is made of
        ``goal_type`` and ``goal`` (a goal id of ``catalog``, default the built-in catalog of
        the space, or the values) with ``reward_kwargs`` (``rho``, ``sigma``, ``phi``, …).
    robot:
        The e-puck's parameters as an experiment file's ``[robot]`` table (the fields of the
        simulator's ``EpuckParams``: ``motor``, ``ir``, ``dt``, …; bounds in docs/LIMITS.md),
        e.g. ``{"motor": {"speed_noise_sd": 0.05}, "ir": {"noise_rel_sd": 0.02}}`` for wheel
        slip and sensor noise (both off by default, so that without them the seed changes
        nothing); ``None``: Webots' e-puck.
    render_mode:
        ``None`` or ``"rgb_array"`` (the arena with axes in metres and a legend, the robot with
        its IR rays ended at what they hit, and the episode's trail; in arenas too large for the
        robot to read, an inset zooms on it; the goal-conditioned env adds its desired goal).

    There is no ``max_episode_steps`` here: ``gym.make`` wraps the environment in Gymnasium's
    ``TimeLimit`` (1,000 steps unless ``max_episode_steps=`` says otherwise); see the module.

    Observations are the state vector (``float64``, bounds from the attributes: binary sensors
    in ``[0, 1]``, heading in ``[-pi, pi]``, wheel speeds within the motor's limit); ``info``
    holds ``success`` (the reward's condition held), ``within`` (``d(S_t, G) < rho``) and
    ``state_index`` (the learning state's index, the Q-table row).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 15}

    def __init__(self, arena: str = "open-5m", space: Any = "section4", actions: Any = "section4",
                 motor: Any = None, reward: Optional[RewardFunction] = None, goal_type: str = "maintenance",
                 goal: Union[str, Sequence[float]] = "G1", catalog: Optional[str] = None,
                 render_mode: Optional[str] = None, robot: Optional[Mapping[str, Any]] = None,
                 **reward_kwargs: Any) -> None:
        super().__init__()
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ConfigError(f"render_mode: {plain(render_mode)}; fix: use None or 'rgb_array'")
        _refuse_episode_limit(reward_kwargs)
        if reward is None:
            reward = _reward_for(space, goal_type, goal, catalog, reward_kwargs)
        elif reward_kwargs:
            raise ConfigError(f"{', '.join(reward_kwargs)}: reward parameters given with reward=; fix: set them on the reward")
        if not isinstance(reward, RewardFunction):
            raise ConfigError(f"reward: {plain(reward)} is not a goalrl.rewards reward")
        self.reward_function = reward
        self.render_mode = render_mode
        self._core = _goalrl.EpuckCore(str(arena), space_arg(space), actions_arg(actions), motor_arg(motor),
                                       reward._core, None, render_mode is not None, robot_arg(robot))
        lo, hi = self._core.bounds()
        self._low, self._high = np.asarray(lo), np.asarray(hi)
        if not isinstance(goal, str) and reward_kwargs.get("free") is None and isinstance(reward, Primitive):
            glo, ghi = self._goal_bounds(reward.goal_type)
            _checks.goal(goal, "goal", glo, ghi)
        self.observation_space = spaces.Box(self._low, self._high, dtype=np.float64)
        self._num_actions = int(self._core.num_actions)
        self.action_space = spaces.Discrete(self._num_actions)
        self.attribute_names: List[str] = list(self._core.names)
        self.action_names: List[str] = list(self._core.action_names)

    def _goal_bounds(self, goal_type: str) -> Tuple[np.ndarray, np.ndarray]:
        """The goal space's bounds: the observation's, or for achievement (a goal is an event,
        a change in one step) plus or minus the observation's span."""
        if goal_type == "achievement":
            span = self._high - self._low
            return -span, span
        return self._low, self._high

    _OPTIONS: Tuple[str, ...] = ()

    def _check_options(self, options: Optional[Dict[str, Any]]) -> None:
        if not options:
            return
        if not isinstance(options, Mapping):
            raise ConfigError(f"options: {plain(options)} is not a dict; fix: give a dict or None")
        unknown = [k for k in options if k not in self._OPTIONS]
        if unknown:
            known = ", ".join(f"'{k}'" for k in self._OPTIONS) or "none"
            raise ConfigError(f"options: {plain(unknown[0])} is not an option of {type(self).__name__}.reset "
                              f"(its options: {known}); fix: leave it out")

    def reset(self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
              ) -> Tuple[np.ndarray, Dict[str, Any]]:
        """Starts an episode at the arena's start pose; the simulator's seed is drawn from
        ``np_random`` (seeded by ``seed``). ``options`` takes no keys."""
        self._check_options(options)
        super().reset(seed=seed)
        obs = self._core.reset(_seed(self.np_random))
        return obs, {"state_index": self._core.state_index()}

    def step(self, action: Any) -> Tuple[np.ndarray, float, bool, bool, Dict[str, Any]]:
        """Applies ``action`` (an integer in ``0..n-1``; checked: see the module); returns
        ``(observation, reward, terminated, truncated, info)``. ``truncated`` is always false
        here: ``TimeLimit`` sets it."""
        # The common case inline (a plain int in range: about 0.1 µs); anything else is checked
        # and refused or converted by _checks.action.
        a = action if type(action) is int and 0 <= action < self._num_actions else _checks.action(
            action, self._num_actions, self.action_names)
        obs, r, success, within, truncated, index = self._core.step(a)
        return obs, r, False, truncated, {"success": success, "within": within, "state_index": index}

    def render(self) -> Optional[np.ndarray]:  # type: ignore[override]
        """The arena and the robot as an ``(H, W, 3)`` ``uint8`` array (``rgb_array``)."""
        if self.render_mode is None:
            gym.logger.warn("render() without render_mode: make the environment with render_mode='rgb_array'")
            return None
        return self._core.render()

    @property
    def pose(self) -> Tuple[float, float, float]:
        """The robot's ``(x, y, theta)``, metres and radians."""
        return self._core.pose()


class EpuckGoalEnv(EpuckEnv):
    """The goal-conditioned e-puck (a Gymnasium ``GoalEnv``-style environment).

    Observations are dicts: ``observation`` (the state vector ``S_t``), ``desired_goal`` (the
    episode's goal ``G``) and ``achieved_goal``: ``S_t`` for maintenance, approach and avoidance;
    the event ``E_t = S_t - S_{t-1}`` as the reward reads it for achievement (so that a goal
    relabelled with an achieved goal is again an event).

    Approach and avoidance judge a *transition*: their reward needs the previous achieved goal
    too. Every ``info`` carries it as ``info["prev_achieved_goal"]``, and
    :meth:`compute_reward` reads it from there, so hindsight relabelling (Stable-Baselines3's
    ``HerReplayBuffer``, which passes the stored infos) gives the right reward.

    ``goal``: a goal id or values fixes the desired goal; ``None`` (the default) draws one at
    each reset, uniformly from the catalog's goals not marked invalid (and constraining every
    attribute: goals with free attributes are not drawn), with ``np_random``;
    ``reset(options={"goal": values})`` sets it for one episode. Goals are checked wherever
    they enter (length, finite values, within the goal space: the observation's bounds, or for
    achievement plus or minus their span). Other parameters as :class:`EpuckEnv`.
    """

    _OPTIONS = ("goal",)

    def __init__(self, arena: str = "open-5m", space: Any = "section4", actions: Any = "section4",
                 motor: Any = None, goal_type: str = "maintenance", goal: Union[None, str, Sequence[float]] = None,
                 catalog: Optional[str] = None, render_mode: Optional[str] = None,
                 robot: Optional[Mapping[str, Any]] = None, **reward_kwargs: Any) -> None:
        _refuse_episode_limit(reward_kwargs)
        cat_name = catalog or (default_catalog(space, goal_type) if goal is None or isinstance(goal, str) else None)
        self._catalog = load_catalog(cat_name) if cat_name is not None else None
        if goal is None:
            assert self._catalog is not None
            goals = [g for g in self._catalog["goal"] if g.get("valid") is not False and not g.get("free")]
            if not goals:
                raise ConfigError(f"catalog: `{self._catalog['name']}` has no valid goals to draw from")
            self._goals: Optional[np.ndarray] = np.asarray([g["values"] for g in goals], dtype=np.float64)
            first: Union[str, Sequence[float]] = list(self._goals[0])
        else:
            self._goals = None
            first = goal
        super().__init__(arena=arena, space=space, actions=actions, motor=motor, goal_type=goal_type, goal=first,
                         catalog=cat_name, render_mode=render_mode, robot=robot, **reward_kwargs)
        rf = self.reward_function
        assert isinstance(rf, Primitive)
        self.goal_type = goal_type
        self._event = goal_type == "achievement"
        # compute_reward reads events directly: achievement's twin judges E against G.
        self._judge = rf._core.event_twin() if self._event else rf._core
        self._desired = np.asarray(rf.goal, dtype=np.float64)
        glo, ghi = self._goal_bounds(goal_type)
        self._glo, self._ghi = glo, ghi
        box = spaces.Box(glo, ghi, dtype=np.float64)
        self.observation_space = spaces.Dict({
            "observation": spaces.Box(self._low, self._high, dtype=np.float64),
            "achieved_goal": box,
            "desired_goal": spaces.Box(glo, ghi, dtype=np.float64),
        })
        self._prev_achieved = np.zeros(len(self._low))
        self._achieved = np.zeros(len(self._low))

    def _achieved_now(self, obs: np.ndarray) -> np.ndarray:
        return self._core.event() if self._event else obs

    def _obs(self, obs: np.ndarray) -> Dict[str, np.ndarray]:
        return {"observation": obs, "achieved_goal": self._achieved.copy(), "desired_goal": self._desired.copy()}

    def reset(self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
              ) -> Tuple[Dict[str, np.ndarray], Dict[str, Any]]:  # type: ignore[override]
        """Starts an episode and chooses its desired goal (see the class)."""
        self._check_options(options)
        given = None
        if options and "goal" in options:
            given = _checks.goal(options["goal"], "options['goal']", self._glo, self._ghi)
        obs, info = super().reset(seed=seed)
        if given is not None:
            self._desired = given
        elif self._goals is not None:
            self._desired = self._goals[int(self.np_random.integers(len(self._goals)))].copy()
        self._core.set_goal([float(v) for v in self._desired])
        self._achieved = self._achieved_now(obs)
        self._prev_achieved = self._achieved.copy()
        info["prev_achieved_goal"] = self._prev_achieved.copy()
        return self._obs(obs), info

    def step(self, action: Any) -> Tuple[Dict[str, np.ndarray], float, bool, bool, Dict[str, Any]]:  # type: ignore[override]
        obs, r, term, trunc, info = super().step(action)
        self._prev_achieved = self._achieved
        self._achieved = self._achieved_now(obs)
        info["prev_achieved_goal"] = self._prev_achieved.copy()
        return self._obs(obs), r, term, trunc, info

    def render(self) -> Optional[np.ndarray]:  # type: ignore[override]
        """The arena and the robot as an ``(H, W, 3)`` ``uint8`` array (``rgb_array``), and under
        them the episode's desired goal: one column per attribute with its desired value (``any``
        for a free attribute) and the achieved goal's (the observation; for achievement the event
        of the last step). Every frame of an environment has the same size."""
        if self.render_mode is None:
            gym.logger.warn("render() without render_mode: make the environment with render_mode='rgb_array'")
            return None
        return self._core.render(True)

    def compute_reward(self, achieved_goal: Any, desired_goal: Any, info: Any) -> Union[float, np.ndarray]:
        """The reward of achieving ``achieved_goal`` when ``desired_goal`` was wanted.

        Vectorised: ``achieved_goal`` and ``desired_goal`` of shape ``(d,)`` give a float,
        ``(B, d)`` an array ``(B,)``. For approach and avoidance ``info`` must carry the
        previous achieved goal, ``info["prev_achieved_goal"]`` (``(d,)`` or ``(B, d)``), or be a
        sequence of ``B`` such dicts (as HER passes them); other types ignore ``info``. Equal to
        the reward ``step`` returned for the same transition and goal.
        """
        d = self._desired.shape[0]
        single = np.ndim(achieved_goal) == 1
        a2 = _checks.batch(achieved_goal, "achieved_goal", d)
        _checks.finite_rows(a2, "achieved_goal")
        if single and np.ndim(desired_goal) == 2:
            raise ConfigError(f"desired_goal: has shape {np.shape(desired_goal)} for one achieved goal; fix: give "
                              f"({d},), or achieved goals of shape ({np.shape(desired_goal)[0]}, {d})")
        g2 = _checks.goals(desired_goal, "desired_goal", a2.shape[0], self._glo, self._ghi)
        if self._event:
            prev = np.zeros_like(a2)
        elif self.goal_type in ("approach", "avoidance"):
            prev = _prev_from_info(info, a2.shape)
        else:
            prev = a2
        r = self._judge.evaluate_goals(prev, a2, g2)[0]
        return float(r[0]) if single else r


def _refuse_episode_limit(kwargs: Mapping[str, Any]) -> None:
    if "max_episode_steps" in kwargs:
        raise ConfigError("max_episode_steps: the episode limit is Gymnasium's TimeLimit wrapper's; fix: "
                          "gym.make('goalrl/Epuck-v0', max_episode_steps=N), or gymnasium.wrappers.TimeLimit(env, N)")


def _prev_from_info(info: Any, shape: Tuple[int, int]) -> np.ndarray:
    if isinstance(info, Mapping):
        p = info.get("prev_achieved_goal")
    elif isinstance(info, (list, tuple, np.ndarray)):
        if len(info) != shape[0]:
            raise ConfigError(f"info: has {len(info)} dicts for {shape[0]} achieved goals; fix: one info per row")
        try:
            p = np.stack([np.asarray(i["prev_achieved_goal"], dtype=np.float64) for i in info])
        except (KeyError, TypeError, IndexError):
            p = None
    else:
        p = None
    if p is None:
        raise ConfigError("info: has no 'prev_achieved_goal'; fix: pass the step's info (approach and avoidance judge a transition)")
    prev = np.asarray(p, dtype=np.float64)
    try:
        return np.ascontiguousarray(np.broadcast_to(prev, shape))
    except ValueError:
        raise ConfigError(f"info['prev_achieved_goal']: has shape {prev.shape}, the achieved goals {shape}; fix: give "
                          "the infos of the same steps") from None


def register_envs() -> None:
    """Registers ``goalrl/Epuck-v0``, ``goalrl/EpuckGoal-v0`` and the vector entry point (done
    on ``import goalrl``)."""
    from gymnasium.envs.registration import register, registry

    # max_episode_steps: gym.make wraps the env in TimeLimit(1000), or TimeLimit(N) for
    # gym.make(..., max_episode_steps=N); make_vec passes it to the vector env, which counts its
    # own (a vector env has no TimeLimit wrapper).
    if "goalrl/Epuck-v0" not in registry:
        register(id="goalrl/Epuck-v0", entry_point="goalrl.envs:EpuckEnv",
                 vector_entry_point="goalrl.vector:EpuckVectorEnv", max_episode_steps=MAX_EPISODE_STEPS)
    if "goalrl/EpuckGoal-v0" not in registry:
        register(id="goalrl/EpuckGoal-v0", entry_point="goalrl.envs:EpuckGoalEnv",
                 max_episode_steps=MAX_EPISODE_STEPS)
