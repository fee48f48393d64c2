"""Goal-type rewards: the paper's Equations 4-7 and compound if-then rules.

A reward is a function of a *transition* ``(prev, cur)`` = ``(S_{t-1}, S_t)``, with ``d`` the
distance to the goal ``G``, ``rho`` the threshold, ``sigma`` the reward on success and ``phi``
otherwise:

==============  ============================================  ========
type            success at step t                             paper
==============  ============================================  ========
maintenance     ``d(S_t, G) < rho``                           Eq. 4
approach        ``d(S_t, G) < d(S_{t-1}, G)`` and ``> rho``   Eq. 5
avoidance       ``d(S_t, G) > d(S_{t-1}, G)``, ``d(S_{t-1}, G) > rho``  Eq. 6
achievement     ``d(E_t, G) < rho``, ``E_t = S_t - S_{t-1}``  Eq. 7
==============  ============================================  ========

Every class evaluates in Rust (the core library's own reward functions). ``reward(prev, cur)``
is one transition; ``batch(prev, cur)`` takes arrays of shape ``(B, d)`` and loops in Rust, so the
two agree exactly.

Vectors of any length work (``goal`` gives the length); ``space="section4"`` (or another preset)
makes a reward over the e-puck's state space instead, computed on the learning state as the
paper's experiments are. ``bins`` discretises a vector of one's own the same way (rewards on the
learning state: each attribute replaced by its bin's centre).
"""

from __future__ import annotations

import json
from typing import Any, List, Mapping, NamedTuple, Optional, Sequence, Tuple, Union

import numpy as np

from . import _checks, _goalrl
from ._config import SpaceLike, generic_space, params_arg, plain, space_arg
from .errors import ConfigError

__all__ = [
    "Outcome",
    "RewardFunction",
    "Primitive",
    "Maintenance",
    "Approach",
    "Avoidance",
    "Achievement",
    "Compound",
    "make",
]


class Outcome(NamedTuple):
    """One step's reward: ``reward`` (sigma or phi), ``success`` (the goal type's condition
    held) and ``within`` (``d(S_t, G) < rho``, counted by M7)."""

    reward: float
    success: bool
    within: bool


def _vec(x: Any, name: str, dim: Optional[int] = None) -> np.ndarray:
    try:
        a = np.ascontiguousarray(x, dtype=np.float64)
    except (TypeError, ValueError):
        raise ConfigError(f"{name}: {plain(x)} is not a vector of numbers; fix: give a list or array of numbers") from None
    if a.ndim != 1 or (dim is not None and a.shape[0] != dim):
        want = f"({dim},)" if dim is not None else "a vector"
        raise ConfigError(f"{name}: has shape {a.shape}; fix: give {want}")
    return a


_mat = _checks.batch


class RewardFunction:
    """A reward over vectors of length :attr:`dim`; see the module's documentation."""

    _core: Any
    _space: Any

    @property
    def dim(self) -> int:
        """Length of the vectors the reward reads."""
        return self._core.dim

    @property
    def goal_type(self) -> str:
        """``maintenance``, ``approach``, ``avoidance``, ``achievement`` or ``compound``."""
        return self._core.goal_type

    @property
    def names(self) -> List[str]:
        """The attribute names (``x0``, … for vectors of one's own)."""
        return list(self._core.names)

    def outcome(self, prev: Any, cur: Any) -> Outcome:
        """The :class:`Outcome` of the transition ``prev -> cur``."""
        r, s, w = self._core.evaluate(_vec(prev, "prev", self.dim), _vec(cur, "cur", self.dim))
        return Outcome(r, s, w)

    def reward(self, prev: Any, cur: Any) -> float:
        """The reward (sigma or phi) of the transition ``prev -> cur``."""
        return self.outcome(prev, cur).reward

    __call__ = reward

    def batch(self, prev: Any, cur: Any) -> np.ndarray:
        """Rewards of ``B`` transitions, arrays ``(B, d)`` in, ``(B,)`` out."""
        return self.batch_outcomes(prev, cur)[0]

    def batch_outcomes(self, prev: Any, cur: Any) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(rewards, successes, within)`` of ``B`` transitions, each ``(B,)``."""
        p, c = _mat(prev, "prev", self.dim), _mat(cur, "cur", self.dim)
        _checks.same_rows(prev=p, cur=c)
        return self._core.evaluate_batch(p, c)

    def __repr__(self) -> str:
        return repr(self._core)


class Primitive(RewardFunction):
    """One goal-type reward for one goal.

    Parameters
    ----------
    goal_type:
        ``maintenance``, ``approach``, ``avoidance`` or ``achievement``.
    goal:
        The goal ``G``: a state (an event, a change in one step, for achievement).
    rho, sigma, phi:
        Threshold, reward on success, reward otherwise (the paper's 0.9, 1, -1); ``phi < sigma``.
    distance:
        ``euclidean`` (the paper's), ``manhattan``, ``angle-aware`` (angle attributes' differences
        wrapped to ``[-pi, pi]``) or ``weighted`` with ``weights``.
    space:
        A state-space preset (``section4``, ``section4-lr``, ``section5``) or dict, for rewards
        over the e-puck's state; ``None`` for vectors of one's own, with optional ``bins``,
        ``angles`` and ``names``.
    on:
        ``learning-state`` (rewards read each attribute's bin centre) or ``state-vector``;
        default: the learning state when there are bins (a preset space, or ``bins``), else the
        state vector.
    events:
        Achievement only: ``every`` step is an event (Eq. 7 as printed) or only steps that
        change the state (``on-change``).
    free:
        One flag per attribute: ``True`` leaves it out of every distance.
    avoidance:
        Which halves of Eq. 6 count: ``combined`` (the paper's), ``moving-away`` or
        ``staying-away``.
    """

    def __init__(self, goal_type: str, goal: Sequence[float], *, rho: float = 0.9, sigma: float = 1.0,
                 phi: float = -1.0, distance: Union[str, Mapping[str, Any]] = "euclidean",
                 weights: Optional[Sequence[float]] = None, space: Optional[SpaceLike] = None,
                 bins: Optional[Sequence[Any]] = None, angles: Optional[Sequence[bool]] = None,
                 names: Optional[Sequence[str]] = None, on: Optional[str] = None, events: str = "every",
                 free: Optional[Sequence[bool]] = None, avoidance: str = "combined") -> None:
        g = _vec(goal, "goal")
        if space is None:
            sp: Union[str, dict] = generic_space(len(g), bins, angles, names)
            default_on = "learning-state" if bins is not None else "state-vector"
        else:
            if bins is not None or angles is not None or names is not None:
                raise ConfigError("bins, angles, names: come from the state space when space= is given; fix: give one or the other")
            sp = space_arg(space)
            default_on = "learning-state"
        self._space = space_arg(sp)
        self._core = _goalrl.Reward.primitive(
            goal_type, [float(v) for v in g],
            params_arg(rho, sigma, phi, distance, weights, on or default_on, events),
            self._space, None if free is None else [bool(f) for f in free], avoidance)

    @property
    def goal(self) -> np.ndarray:
        """The goal."""
        return self._core.goal

    @property
    def params(self) -> dict:
        """rho, sigma, phi, the distance, ``on`` and ``events``."""
        return self._core.params

    def distance(self, states: Any) -> np.ndarray:
        """``d(s, G)`` of each row of ``states`` (``(B, d)``), as the reward reads states."""
        return self._core.distance(_mat(states, "states", self.dim))

    def events(self, prev: Any, cur: Any) -> np.ndarray:
        """The events ``E = S_t - S_{t-1}`` of ``B`` transitions as the reward reads them (on its
        learning state or state vector), ``(B, d)``: achievement's achieved goals."""
        p, c = _mat(prev, "prev", self.dim), _mat(cur, "cur", self.dim)
        _checks.same_rows(prev=p, cur=c)
        return self._core.events(p, c)

    def relabelled(self, prev: Any, cur: Any, goals: Any) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(rewards, successes, within)`` of ``B`` transitions, row ``i`` judged against
        ``goals[i]`` instead of :attr:`goal` (hindsight relabelling)."""
        d = self.dim
        p, c, g = _mat(prev, "prev", d), _mat(cur, "cur", d), _mat(goals, "goals", d)
        _checks.same_rows(prev=p, cur=c, goals=g)
        _checks.finite_rows(g, "goals")
        return self._core.evaluate_goals(p, c, g)


class _Typed(Primitive):
    TYPE = ""

    def __init__(self, goal: Sequence[float], **kwargs: Any) -> None:
        super().__init__(self.TYPE, goal, **kwargs)


class Maintenance(_Typed):
    """Stay at a goal state: success when ``d(S_t, G) < rho`` (Eq. 4). Keywords as
    :class:`Primitive`."""

    TYPE = "maintenance"


class Approach(_Typed):
    """Move toward a goal state: success when ``d(S_t, G) < d(S_{t-1}, G)`` and
    ``d(S_t, G) > rho`` (Eq. 5). Keywords as :class:`Primitive`."""

    TYPE = "approach"


class Avoidance(_Typed):
    """Move away from a goal state: success when ``d(S_t, G) > d(S_{t-1}, G)`` and
    ``d(S_{t-1}, G) > rho`` (Eq. 6). Keywords as :class:`Primitive`."""

    TYPE = "avoidance"


class Achievement(_Typed):
    """Cause a goal event: success when ``d(E_t, G) < rho``, ``E_t = S_t - S_{t-1}`` (Eq. 7).
    Keywords as :class:`Primitive`."""

    TYPE = "achievement"


_TYPES = {"maintenance": Maintenance, "approach": Approach, "avoidance": Avoidance, "achievement": Achievement}


def make(goal_type: str, goal: Sequence[float], **kwargs: Any) -> Primitive:
    """The primitive reward of ``goal_type`` for ``goal`` (keywords as :class:`Primitive`)."""
    if goal_type not in _TYPES:
        import difflib

        close = difflib.get_close_matches(str(goal_type), list(_TYPES), n=1)
        hint = f"did you mean '{close[0]}'? " if close else ""
        raise ConfigError(f"goal_type: {plain(goal_type)} is not a goal type; fix: {hint}use one of {', '.join(_TYPES)}")
    return _TYPES[goal_type](goal, **kwargs)


class Compound(RewardFunction):
    """If-then rules: the first rule whose condition holds gives the step's reward, ``phi`` when
    none holds (the paper's Section 5).

    ``rules`` is a built-in rule set (``wall-following``, ``obstacle-avoidance``,
    ``track-following``) or a rules file, read with ``rho``/``sigma``/``phi``/``on`` (keywords as
    :class:`Primitive`; the file's rules are checked when they load); or a list of
    ``(condition, reward)`` pairs of one's own, conditions such as ``"x0 > 0.5 and x1 == 1"`` over
    the rewards' attribute names (all rewards in one space). Rules of one's own are checked as
    rules files are: a rule that can never fire (earlier rules always hold first) or never reward
    raises :class:`ConfigError` naming ``rule[i]``.
    """

    def __init__(self, rules: Union[str, Sequence[Tuple[str, Primitive]]], *, rho: float = 0.9,
                 sigma: float = 1.0, phi: float = -1.0, on: Optional[str] = None, name: str = "rules",
                 distance: Union[str, Mapping[str, Any]] = "euclidean") -> None:
        if isinstance(rules, str):
            self._core = _goalrl.Reward.compound_file(
                rules, params_arg(rho, sigma, phi, distance, None, on or "learning-state", "every"))
            self._space = {"name": "rules"}
            return
        pairs = list(rules)
        if not pairs:
            raise ConfigError("rules: none given; fix: give at least one (condition, reward) pair")
        # A key per space, to compare them (dicts are not hashable).
        spaces = {json.dumps(r._space, sort_keys=True) for _, r in pairs if isinstance(r, Primitive)}
        if len(spaces) != 1 or not all(isinstance(r, Primitive) for _, r in pairs):
            raise ConfigError("rules: every rule's reward must be a Primitive over the same space")
        self._space = pairs[0][1]._space
        first = pairs[0][1]
        self._core = _goalrl.Reward.compound_rules(
            name, [(str(c), r._core) for c, r in pairs], float(phi),
            on or first.params["on"], self._space)
