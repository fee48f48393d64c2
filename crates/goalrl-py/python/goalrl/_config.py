"""Turning Python arguments into the JSON the Rust side reads (the core's serde types)."""

from __future__ import annotations

import json
import math
import os
from typing import Any, Mapping, Optional, Sequence, Union

from .errors import ConfigError

SpaceLike = Union[str, Mapping[str, Any]]


def space_json(space: SpaceLike) -> str:
    """A state space: a preset name (``section4``, ``section4-lr``, ``section5``) or a dict of
    the ``StateSpace`` format (``name``, ``attributes``)."""
    if isinstance(space, str):
        return space
    if isinstance(space, Mapping):
        return json.dumps(dict(space))
    raise ConfigError(f"space: {space!r} is neither a preset name nor a dict; fix: give e.g. 'section4'")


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
                raise ConfigError(f"bins[{i}]: {b!r} is not (low, high, n) or 'binary'") from None
            if not (math.isfinite(lo) and math.isfinite(hi) and hi > lo and n >= 1):
                raise ConfigError(f"bins[{i}]: ({lo}, {hi}, {n}); fix: give finite low < high and n >= 1")
            binning = {"kind": "uniform", "min": lo, "max": hi, "bins": n}
        attrs.append({
            "name": names[i] if names is not None else f"x{i}",
            "binning": binning,
            "angle": bool(angles[i]) if angles is not None else False,
        })
    return {"name": "custom", "attributes": attrs}


def distance_json(distance: Union[str, Mapping[str, Any]], weights: Optional[Sequence[float]]) -> dict:
    if isinstance(distance, Mapping):
        return dict(distance)
    kinds = ("euclidean", "manhattan", "angle-aware", "weighted")
    if distance not in kinds:
        raise ConfigError(f"distance: {distance!r} is not a distance; fix: use one of {', '.join(kinds)}")
    if distance == "weighted":
        if weights is None:
            raise ConfigError("distance: 'weighted' needs weights; fix: pass weights=[w0, w1, ...]")
        return {"kind": "weighted", "weights": [float(w) for w in weights]}
    if weights is not None:
        raise ConfigError("weights: given without distance='weighted'")
    return {"kind": distance}


def params_json(rho: float, sigma: float, phi: float, distance: Any, weights: Any, on: str, events: str) -> str:
    if on not in ("state-vector", "learning-state"):
        raise ConfigError(f"on: {on!r}; fix: use 'state-vector' or 'learning-state'")
    if events not in ("every", "on-change"):
        raise ConfigError(f"events: {events!r}; fix: use 'every' or 'on-change'")
    return json.dumps({
        "rho": float(rho),
        "sigma": float(sigma),
        "phi": float(phi),
        "distance": distance_json(distance, weights),
        "on": on,
        "events": events,
    })


def motor_json(motor: Union[None, str, Mapping[str, Any]]) -> Optional[str]:
    """A motor model: ``None`` (the default, first-order lag with tau = 0.1 s),
    ``"instantaneous"``, or a dict such as ``{"kind": "first-order", "tau": 0.05}`` or
    ``{"kind": "accel-limited", "max_accel": 30.0}``."""
    if motor is None:
        return None
    if isinstance(motor, str):
        return json.dumps({"kind": motor})
    if isinstance(motor, Mapping):
        return json.dumps(dict(motor))
    raise ConfigError(f"motor: {motor!r}; fix: give None, 'instantaneous' or a dict with 'kind'")


def actions_json(actions: Union[str, Mapping[str, Any]]) -> str:
    """An action set: ``"section4"`` (wheel increments), ``"section5"`` (steering) or a dict
    such as ``{"kind": "wheel-increments", "delta": 1.0, "limit": 3.0}``."""
    if isinstance(actions, str):
        return actions
    if isinstance(actions, Mapping):
        return json.dumps(dict(actions))
    raise ConfigError(f"actions: {actions!r}; fix: give 'section4', 'section5' or a dict with 'kind'")


def path_or_name(x: Union[str, "os.PathLike[str]"]) -> str:
    return os.fspath(x)
