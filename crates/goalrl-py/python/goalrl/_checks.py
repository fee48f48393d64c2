"""Checks of what a user hands the environments and rewards at run time: actions, goals and
batches. Each refuses bad input with a :class:`goalrl.ConfigError` that names the argument, what
is wrong (in plain numbers, not numpy reprs) and the fix, before anything reaches the Rust side.

The rules follow Gymnasium's spaces: an action of a ``Discrete(n)`` space is a Python or numpy
integer (or a 0-d integer array) in ``0..n-1``, so floats and booleans are refused even when they
would convert (``1.9`` is not action 1, nor is ``True``). docs/PYTHON.md lists every check with
its message.
"""

from __future__ import annotations

from typing import Any, Optional, Sequence

import numpy as np

from ._config import plain
from .errors import ConfigError

_NAMED_FIX = "give an integer in 0..{last} ({names})"


def _fix(n: int, names: Optional[Sequence[str]]) -> str:
    listed = ", ".join(f"{i} {a}" for i, a in enumerate(names)) if names else f"{n} actions"
    return _NAMED_FIX.format(last=n - 1, names=listed)


# The integer types an action may have, for the fast path of :func:`action` (a set lookup of the
# exact type: about 0.1 µs, where the isinstance chain below costs about 1.5 µs a step).
_INTS = frozenset({int, np.int64, np.int32, np.int16, np.int8, np.uint64, np.uint32, np.uint16, np.uint8, np.intp})


def action(a: Any, n: int, names: Optional[Sequence[str]] = None) -> int:
    """One action of ``Discrete(n)``, as an ``int``."""
    if type(a) in _INTS and 0 <= a < n:
        return int(a)
    return _action(a, n, names)


def _action(a: Any, n: int, names: Optional[Sequence[str]]) -> int:
    if isinstance(a, (bool, np.bool_)):
        raise ConfigError(f"action: {a} is a bool, not an action; fix: {_fix(n, names)}")
    if isinstance(a, np.ndarray):
        if a.shape != ():
            raise ConfigError(f"action: has shape {a.shape}, one action is a single integer; fix: {_fix(n, names)}"
                              " (a vector env takes one per sub-environment)")
        if not np.issubdtype(a.dtype, np.integer):
            raise ConfigError(f"action: {plain(a)} is an array of {a.dtype}, not an integer; fix: {_fix(n, names)}")
        a = a.item()
    if isinstance(a, (float, np.floating)):
        what = "not an integer" if not float(a).is_integer() else "a float"
        raise ConfigError(f"action: {plain(a)} is {what}; fix: {_fix(n, names)}, e.g. int(action) when it is whole")
    if not isinstance(a, (int, np.integer)):
        raise ConfigError(f"action: {plain(a)} ({type(a).__name__}) is not an integer; fix: {_fix(n, names)}")
    v = int(a)
    if not 0 <= v < n:
        raise ConfigError(f"action: {v} is out of range; fix: {_fix(n, names)}")
    return v


def actions(a: Any, num_envs: int, n: int) -> np.ndarray:
    """One action per sub-environment of a vector env, as a contiguous ``int64`` array. The
    range is checked on the Rust side (one pass, the same message: ``actions[i]: ...``)."""
    arr = a if type(a) is np.ndarray else np.asarray(a)
    if arr.dtype.kind not in "iu":
        if arr.dtype == np.bool_:
            raise ConfigError(f"actions: are booleans, not actions; fix: give {num_envs} integers in 0..{n - 1}")
        if arr.dtype.kind == "f":
            raise ConfigError(f"actions: are floats ({arr.dtype}); fix: give integers in 0..{n - 1}, e.g. "
                              "actions.astype(np.int64) when they are whole")
        raise ConfigError(f"actions: of type {arr.dtype} are not integers; fix: give {num_envs} integers in 0..{n - 1}")
    if arr.shape != (num_envs,):
        raise ConfigError(f"actions: have shape {arr.shape}; fix: give one action per sub-environment, "
                          f"shape ({num_envs},)")
    return arr if arr.dtype == np.int64 and arr.flags.c_contiguous else np.ascontiguousarray(arr, dtype=np.int64)


def goal(g: Any, name: str, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """A goal of ``len(low)`` finite values within ``[low, high]`` (the goal space's bounds)."""
    try:
        v = np.asarray(g, dtype=np.float64)
    except (TypeError, ValueError):
        raise ConfigError(f"{name}: {plain(g)} is not a list of numbers; fix: give {len(low)} numbers") from None
    d = len(low)
    if v.shape != (d,):
        raise ConfigError(f"{name}: has shape {v.shape}; fix: give {d} values, one per attribute")
    bad = np.flatnonzero(~np.isfinite(v))
    if len(bad):
        raise ConfigError(f"{name}: value {int(bad[0])} is {plain(v[bad[0]])}; fix: give finite numbers")
    out = np.flatnonzero((v < low - 1e-9) | (v > high + 1e-9))
    if len(out):
        i = int(out[0])
        raise ConfigError(f"{name}: value {i} is {plain(v[i])}, outside the goal space's [{plain(low[i])}, "
                          f"{plain(high[i])}]; fix: give a goal within the bounds (env.observation_space)")
    return v


def goals(g: Any, name: str, rows: int, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """``rows`` goals, ``(rows, d)``: an array of that shape, or one goal ``(d,)`` for all rows."""
    v = np.asarray(g, dtype=np.float64)
    d = len(low)
    if v.ndim == 1:
        goal(v, name, low, high)
        return np.ascontiguousarray(np.broadcast_to(v, (rows, d)))
    if v.shape != (rows, d):
        raise ConfigError(f"{name}: has shape {v.shape} but achieved_goal has {rows} rows; fix: give ({rows}, {d}), "
                          f"or ({d},) for one goal for all")
    finite_rows(v, name)
    out = np.argwhere((v < low - 1e-9) | (v > high + 1e-9))
    if len(out):
        r, c = (int(x) for x in out[0])
        raise ConfigError(f"{name}[{r}]: value {c} is {plain(v[r, c])}, outside the goal space's "
                          f"[{plain(low[c])}, {plain(high[c])}]; fix: give goals within the bounds")
    return np.ascontiguousarray(v)


def finite_rows(a: np.ndarray, name: str) -> None:
    """Every value of the ``(B, d)`` array ``a`` is finite; else the first that is not, by row and
    column."""
    bad = np.argwhere(~np.isfinite(a))
    if len(bad):
        r, c = (int(x) for x in bad[0])
        raise ConfigError(f"{name}[{r}]: value {c} is {plain(a[r, c])}; fix: give finite numbers")


def batch(x: Any, name: str, dim: int) -> np.ndarray:
    """A batch of vectors, ``(B, dim)`` (one vector ``(dim,)`` is a batch of one), finite."""
    try:
        a = np.ascontiguousarray(x, dtype=np.float64)
    except (TypeError, ValueError):
        raise ConfigError(f"{name}: {plain(x)} is not an array of numbers; fix: give an array of shape (B, {dim})") from None
    if a.ndim == 1:
        a = a.reshape(1, -1)
    if a.ndim != 2 or a.shape[1] != dim:
        raise ConfigError(f"{name}: has shape {a.shape}; fix: give an array of shape (B, {dim})")
    return a


def same_rows(**arrays: np.ndarray) -> None:
    """Every array has as many rows as the first."""
    names = list(arrays)
    rows = [arrays[k].shape[0] for k in names]
    if len(set(rows)) > 1:
        listed = ", ".join(f"{k} {r}" for k, r in zip(names, rows))
        joined = ", ".join(names[:-1]) + " and " + names[-1]
        raise ConfigError(f"{joined}: have different numbers of rows ({listed}); fix: give one row per transition "
                          "in each")
