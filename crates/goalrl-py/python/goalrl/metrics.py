"""Metrics M1-M7 (the paper's Section 3) over a sequence of steps.

With "success" meaning the step was rewarded sigma and a *period* a maximal run of consecutive
successes: M1 periods of two or more steps, M2 successes, M3 mean period length, M4 longest
period, M5 = 100 M2 / T, M6 = 100 M1 / T, M7 steps with ``d(S_t, G) < rho``. How the project reads
the paper's M1 is in docs/DEFINITIONS.md. Results are dicts with ``M1`` ... ``M7``,
``consecutive_steps`` (the paper's literal M1 formula), ``periods`` and ``steps``.
"""

from __future__ import annotations

from typing import Any, Dict, Optional, Sequence

import numpy as np

from . import _goalrl
from .errors import ConfigError

__all__ = ["metrics", "from_rewards", "Accumulator", "summary", "NAMES"]

NAMES = ("M1", "M2", "M3", "M4", "M5", "M6", "M7")


def _flags(x: Any, name: str) -> np.ndarray:
    a = np.ascontiguousarray(x, dtype=bool)
    if a.ndim != 1:
        raise ConfigError(f"{name}: has shape {a.shape}; fix: give one flag per step")
    return a


def metrics(success: Any, within: Optional[Any] = None) -> Dict[str, float]:
    """M1-M7 of steps whose successes are ``success[t]`` and whose within-rho flags are
    ``within[t]`` (M7; all false when omitted)."""
    return _goalrl.metrics(_flags(success, "success"), None if within is None else _flags(within, "within"))


def from_rewards(rewards: Any, sigma: float = 1.0, within: Optional[Any] = None) -> Dict[str, float]:
    """M1-M7 of a reward sequence: a step is a success when its reward equals ``sigma``."""
    r = np.asarray(rewards, dtype=np.float64)
    if r.ndim != 1:
        raise ConfigError(f"rewards: has shape {r.shape}; fix: give one reward per step")
    return metrics(r == sigma, within)


class Accumulator:
    """M1-M7 accumulated step by step (``push``), read with ``result()``."""

    def __init__(self) -> None:
        self._core = _goalrl.MetricsAccumulator_()

    def push(self, success: bool, within: bool = False) -> None:
        """Records one step."""
        self._core.push(bool(success), bool(within))

    @property
    def steps(self) -> int:
        """Steps recorded."""
        return self._core.steps

    def result(self) -> Dict[str, float]:
        """The metrics of the steps recorded so far."""
        return self._core.result()

    def clear(self) -> None:
        """Forgets every step."""
        self._core.clear()


def summary(values: Sequence[float]) -> Dict[str, float]:
    """Mean, sample standard deviation, 95% confidence half-width (Student's t) and count of
    values, as the reports give them."""
    return _goalrl.summary([float(v) for v in values])
