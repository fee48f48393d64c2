"""Goal catalogs and goal generation (the paper's Section 4.4).

A catalog is a dict of the catalog format (``name``, ``kind`` = ``state`` or ``event``,
``space``, ``goal``: the list of goals (the TOML files' ``[[goal]]``), each with ``id``, ``values``, ``meaning``, ``valid``, ``free``, …), as the
TOML files in ``catalog/`` hold it.
"""

from __future__ import annotations

import os
from typing import Any, Dict, Mapping, Optional, Tuple, Union

import numpy as np

from . import _goalrl
from ._config import actions_arg, motor_arg, space_arg

__all__ = ["load_catalog", "goal_vector", "generate"]


def load_catalog(name_or_path: Union[str, "os.PathLike[str]"]) -> Dict[str, Any]:
    """A built-in catalog (``paper-table1``, ``paper-table4``, ``section5-goals``,
    ``section5-events``) or a catalog file, as a dict; ``catalog["space"]`` is the resolved state
    space (a dict with ``name`` and ``attributes``)."""
    out, space = _goalrl.load_catalog(os.fspath(name_or_path))
    out["space"] = space
    return out


def goal_vector(catalog: Mapping[str, Any], goal_id: str) -> Tuple[np.ndarray, Optional[list]]:
    """The values of goal ``goal_id`` and its free mask (``None`` when it constrains every
    attribute)."""
    from .errors import ConfigError

    for g in catalog["goal"]:
        if g["id"] == goal_id:
            names = [a["name"] for a in catalog["space"]["attributes"]]
            free = g.get("free") or []
            mask = [n in free for n in names] if free else None
            return np.asarray(g["values"], dtype=np.float64), mask
    ids = ", ".join(g["id"] for g in catalog["goal"])
    raise ConfigError(f"goal: `{goal_id}` is not in catalog `{catalog['name']}`; fix: use one of {ids}")


def generate(arena: str = "open-5m", *, space: Any = "section4", actions: Any = "section4", steps: int = 100_000,
             vigilance: float = 0.85, event_vigilance: Optional[float] = None, seed: int = 1, min_cluster: int = 0,
             geometry_samples: int = 8, motor: Any = None) -> Tuple[Dict[str, Any], Dict[str, Any]]:
    """Random-policy experience clustered with SART into a catalog of state goals (maintenance)
    and one of event goals (achievement), screened and described: what ``goalrl goals
    generate`` writes, as two dicts."""
    params: Dict[str, Any] = {
        "steps": int(steps), "seed": int(seed),
        "sart": {"vigilance": float(vigilance)},
        "min_cluster": int(min_cluster), "geometry_samples": int(geometry_samples),
    }
    if event_vigilance is not None:
        params["event_vigilance"] = float(event_vigilance)
    return _goalrl.generate_goals(os.fspath(arena), space_arg(space), actions_arg(actions), params, motor_arg(motor))
