"""Experiments from Python: ``goalrl.run(config)`` runs what ``goalrl run`` runs and returns the
content of its ``results.json`` (schema documented in the Rust crate's ``results`` module).

``config`` is an experiment file (a path), a built-in id (``table1-maintenance``, …), a dict
with the fields of an experiment file, or a list of these. The same configuration and seed give
the same results as the command line, whatever ``threads``. Nothing is written to disk.
"""

from __future__ import annotations

import copy
import os
from typing import Any, Dict, Iterator, List, Mapping, Optional, Sequence, Union

from . import _goalrl
from ._config import plain
from .errors import ConfigError

__all__ = ["run", "Results", "builtin_experiments"]

Config = Union[str, "os.PathLike[str]", Mapping[str, Any]]


class Results(Mapping[str, Any]):
    """The results of a run: a read-only mapping with the fields of ``results.json``
    (``version``, ``config``, ``agreement``, ``experiments``)."""

    def __init__(self, data: Dict[str, Any], text: str) -> None:
        self._data = data
        self._text = text

    def __getitem__(self, key: str) -> Any:
        return self._data[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._data)

    def __len__(self) -> int:
        return len(self._data)

    def to_dict(self) -> Dict[str, Any]:
        """The results as plain dicts and lists (a fresh copy)."""
        return copy.deepcopy(self._data)

    def to_json(self) -> str:
        """The text of ``results.json``, byte for byte as the command line writes it."""
        return self._text

    def rows(self) -> List[Dict[str, Any]]:
        """One record per experiment, goal row and metric: ``experiment``, ``goal``, ``label``,
        ``reward``, ``metric``, ``mean``, ``sd``, ``ci95``, ``baseline_mean``,
        ``baseline_sd``, ``learned`` (whether the row beat the random baseline)."""
        out = []
        for e in self._data["experiments"]:
            for g in e["goals"]:
                for m, s in g["metrics"].items():
                    b = g.get("baseline", {}).get(m)
                    out.append({
                        "experiment": e["id"], "goal": g["goal"], "label": g["label"],
                        "reward": g["reward"], "metric": m, "mean": s["mean"], "sd": s["sd"],
                        "ci95": s["ci95"],
                        "baseline_mean": None if b is None else b["mean"],
                        "baseline_sd": None if b is None else b["sd"],
                        "learned": g.get("learned", {}).get("learned"),
                    })
        return out

    def to_pandas(self) -> Any:
        """:meth:`rows` as a ``pandas.DataFrame`` (needs pandas)."""
        try:
            import pandas as pd
        except ImportError:  # pragma: no cover - depends on the environment
            raise ImportError("to_pandas() needs pandas: pip install pandas") from None
        return pd.DataFrame(self.rows())

    def __repr__(self) -> str:
        ids = ", ".join(e["id"] for e in self._data["experiments"])
        return f"Results({ids})"


def _source(c: Any) -> Union[str, Dict[str, Any]]:
    if isinstance(c, Mapping):
        return dict(c)
    if isinstance(c, (str, os.PathLike)):
        return os.fspath(c)
    raise ConfigError(f"config: {plain(c)}; fix: give a path, a built-in id or a dict")


def run(config: Union[Config, Sequence[Config]], *, trials: Optional[int] = None, steps: Optional[int] = None,
        quick: bool = False, threads: Optional[int] = None,
        base: Union[None, str, "os.PathLike[str]"] = None,
        out: Union[None, str, "os.PathLike[str]"] = None, force: bool = False) -> Results:
    """Runs experiments and returns their :class:`Results`.

    ``trials`` and ``steps`` override the files' (as ``--trials``/``--steps``), ``quick`` is
    ``--quick`` (2 trials x 2,000 steps), ``threads`` the worker threads (default one per
    core). Relative paths inside a dict start from ``base`` (default: the current folder).

    With ``out``, the run goes into that folder exactly as ``goalrl run --out`` writes it (the
    same library): locked while the run lasts, a journal it resumes from, and ``results.json``,
    ``tables/``, ``figures/``, ``report.md``, ``report.html`` and ``timing.json``. A folder
    holding another configuration's results is refused unless ``force=True`` replaces them.

    Invalid input raises :class:`goalrl.ConfigError` (or :class:`goalrl.FileError`) before any
    trial runs. The GIL is released while the trials run.
    """
    configs = list(config) if isinstance(config, (list, tuple)) else [config]
    sources = [_source(c) for c in configs]
    if not isinstance(force, bool):
        raise ConfigError(f"force={plain(force)}: is not True or False; fix: give force=True to replace another "
                          "run's results in out, or leave it out")
    target = os.fspath(out) if out is not None else None
    if target is not None and not isinstance(target, str):
        raise ConfigError(f"out={plain(out)}: is not a folder path; fix: give a path as a str or os.PathLike")
    data, text = _goalrl.run(sources, trials, steps, bool(quick), threads,
                             os.fspath(base) if base is not None else os.getcwd(),
                             target, force, _call(configs, trials, steps, quick, target))
    return Results(data, text)


def _call(configs: Sequence[Config], trials: Optional[int], steps: Optional[int], quick: bool,
          out: Optional[str]) -> str:
    """The call as the report's run details show it."""
    args = [repr(os.fspath(c)) if isinstance(c, (str, os.PathLike)) else "{...}" for c in configs]
    for name, value in (("trials", trials), ("steps", steps)):
        if value is not None:
            args.append(f"{name}={value}")
    if quick:
        args.append("quick=True")
    if out is not None:
        args.append(f"out={out!r}")
    return f"goalrl.run({', '.join(args)})"


def builtin_experiments() -> List[str]:
    """The ids of the paper's experiments."""
    return list(_goalrl.builtin_experiments())
