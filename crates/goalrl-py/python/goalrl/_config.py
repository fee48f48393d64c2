"""Checking Python arguments and shaping them as the Rust side reads them: preset names, or dicts
with the fields of the core's serde types (the same fields as the TOML files)."""

from __future__ import annotations

import math
import os
from typing import Any, Mapping, Optional, Sequence, Union

import numpy as np

from .errors import ConfigError

SpaceLike = Union[str, "os.PathLike[str]", Mapping[str, Any]]


def space_arg(space: SpaceLike) -> Union[str, dict]:
    """A state space: a preset name (``section4``, ``section4-lr``, ``section5``), a space file
    (a path), or a dict of the space file's format (``name``, ``attributes``; docs/DEFINITIONS.md,
    "State spaces")."""
    if isinstance(space, str):
        return space
    if isinstance(space, os.PathLike):
        return os.fspath(space)
    if isinstance(space, Mapping):
        return dict(space)
    raise ConfigError(f"space: {plain(space)} is neither a preset name, a space file nor a dict; fix: give e.g. 'section4'")


def generic_space(dim: int, bins: Optional[Sequence[Any]] = None, angles: Optional[Sequence[bool]] = None,
                  names: Optional[Sequence[str]] = None) -> dict:
    """A state space of ``dim`` attributes named ``x0``, ``x1``, … (or ``names``).

    ``bins[i]`` is ``(low, high, n)`` (``n`` equal bins over ``[low, high]``), ``"binary"``
    (two bins, ``value >= 0.5`` is 1) or ``None`` (one bin: the attribute is constant in the
    learning state). Without ``bins`` the binning is never read (rewards on the state vector).
    """
    if dim < 1:
        raise ConfigError("goal: is empty; fix: give at least one value")
    if names is not None and len(names) != dim:
        raise ConfigError(f"names: {len(names)} names for {dim} attributes; fix: one name per attribute")
    if angles is not None and len(angles) != dim:
        raise ConfigError(f"angles: {len(angles)} flags for {dim} attributes; fix: one flag per attribute")
    if bins is not None and len(bins) != dim:
        raise ConfigError(f"bins: {len(bins)} entries for {dim} attributes; fix: one (low, high, n) per attribute")
    attrs = []
    for i in range(dim):
        b = None if bins is None else bins[i]
        if b is None:
            binning: dict = {"kind": "uniform", "min": -1.0, "max": 1.0, "bins": 1}
        elif b == "binary":
            binning = {"kind": "binary"}
        else:
            try:
                lo, hi, n = b
                lo, hi, n = float(lo), float(hi), int(n)
            except (TypeError, ValueError):
                raise ConfigError(f"bins[{i}]: {plain(b)} is not (low, high, n) or 'binary'") from None
            if not (math.isfinite(lo) and math.isfinite(hi) and hi > lo and n >= 1):
                raise ConfigError(f"bins[{i}]: ({lo}, {hi}, {n}); fix: give finite low < high and n >= 1")
            binning = {"kind": "uniform", "min": lo, "max": hi, "bins": n}
        attrs.append({
            "name": names[i] if names is not None else f"x{i}",
            "binning": binning,
            "angle": bool(angles[i]) if angles is not None else False,
        })
    return {"name": "custom", "attributes": attrs}


def distance_arg(distance: Union[str, Mapping[str, Any]], weights: Optional[Sequence[float]]) -> dict:
    if isinstance(distance, Mapping):
        return dict(distance)
    kinds = ("euclidean", "manhattan", "angle-aware", "weighted")
    if distance not in kinds:
        raise ConfigError(f"distance: {plain(distance)} is not a distance; fix: use one of {', '.join(kinds)}")
    if distance == "weighted":
        if weights is None:
            raise ConfigError("distance: 'weighted' needs weights; fix: pass weights=[w0, w1, ...]")
        return {"kind": "weighted", "weights": [float(w) for w in weights]}
    if weights is not None:
        raise ConfigError("weights: given without distance='weighted'")
    return {"kind": distance}


def params_arg(rho: float, sigma: float, phi: float, distance: Any, weights: Any, on: str, events: str) -> dict:
    if on not in ("state-vector", "learning-state"):
        raise ConfigError(f"on: {plain(on)}; fix: use 'state-vector' or 'learning-state'")
    if events not in ("every", "on-change"):
        raise ConfigError(f"events: {plain(events)}; fix: use 'every' or 'on-change'")
    return {
        "rho": number("rho", rho),
        "sigma": number("sigma", sigma),
        "phi": number("phi", phi),
        "distance": distance_arg(distance, weights),
        "on": on,
        "events": events,
    }


def motor_arg(motor: Union[None, str, Mapping[str, Any]]) -> Optional[dict]:
    """A motor model: ``None`` (the default, first-order lag with tau = 0.1 s),
    ``"instantaneous"``, or a dict such as ``{"kind": "first-order", "tau": 0.05}`` or
    ``{"kind": "accel-limited", "max_accel": 30.0}``."""
    if motor is None:
        return None
    if isinstance(motor, str):
        return {"kind": motor}
    if isinstance(motor, Mapping):
        return dict(motor)
    raise ConfigError(f"motor: {plain(motor)}; fix: give None, 'instantaneous' or a dict with 'kind'")


def robot_arg(robot: Optional[Mapping[str, Any]]) -> Optional[dict]:
    """The e-puck's parameters: ``None`` (Webots' e-puck) or a dict with the fields of an
    experiment file's ``[robot]`` table."""
    if robot is None:
        return None
    if isinstance(robot, Mapping):
        return dict(robot)
    raise ConfigError(f"robot: {plain(robot)}; fix: give None or a dict such as {{'motor': {{'speed_noise_sd': 0.05}}}}")


def actions_arg(actions: Union[str, Mapping[str, Any]]) -> Union[str, dict]:
    """An action set: ``"section4"`` (wheel increments), ``"section5"`` (steering) or a dict
    such as ``{"kind": "wheel-increments", "delta": 1.0, "limit": 3.0}``."""
    if isinstance(actions, str):
        return actions
    if isinstance(actions, Mapping):
        return dict(actions)
    raise ConfigError(f"actions: {plain(actions)}; fix: give 'section4', 'section5' or a dict with 'kind'")


def number(name: str, x: Any) -> float:
    """``x`` as a float, or a :class:`ConfigError` naming ``name`` (not numpy's or Python's own
    conversion error)."""
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, (int, float, np.integer, np.floating)):
        raise ConfigError(f"{name}: {plain(x)} is not a number; fix: give a number such as 0.9")
    return float(x)


def plain(x: Any) -> str:
    """``x`` as a message shows it: numpy scalars and arrays as plain numbers and lists (``7``,
    ``[1.5, 2.0]``), not as their reprs (``np.int64(7)``)."""
    if isinstance(x, np.ndarray):
        return plain(x.tolist()) if x.ndim else plain(x.item())
    if isinstance(x, np.generic):
        return plain(x.item())
    if isinstance(x, float) and not math.isfinite(x):
        # As the Rust side writes them.
        return "NaN" if math.isnan(x) else ("inf" if x > 0 else "-inf")
    if isinstance(x, (list, tuple)):
        inner = ", ".join(plain(v) for v in x)
        return f"[{inner}]" if isinstance(x, list) else f"({inner}{',' if len(x) == 1 else ''})"
    if isinstance(x, str):
        return repr(x)
    text = repr(x)
    return text if len(text) <= 80 else text[:77] + "..."


def path_or_name(x: Union[str, "os.PathLike[str]"]) -> str:
    return os.fspath(x)
