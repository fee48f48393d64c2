"""SART, the clustering behind goal generation (the paper's Section 4.4; the core's
``goalrl::goals::sart``).

``SART(vigilance=0.85).fit(X)`` presents the rows of ``X`` in order; afterwards
``centres`` (``(k, d)``), ``counts`` (``(k,)``) and ``assignments`` (each row's cluster,
``(n,)``) are numpy arrays. Inputs are normalised by ``ranges`` (one ``(min, max)`` per column;
default: the columns' own ranges in ``X``) unless ``normalisation="none"``.
"""

from __future__ import annotations

from typing import Any, Optional, Sequence, Tuple

import numpy as np

from . import _goalrl
from ._config import plain
from .errors import ConfigError

__all__ = ["SART"]


class SART:
    """An online SART clustering.

    Parameters
    ----------
    vigilance:
        Similarity threshold in ``[0, 1]``: an input joins the most similar cluster when the
        similarity reaches it, else starts a new one (higher: more clusters).
    similarity:
        ``euclidean`` (``1 - ||x - w|| / sqrt(d)``, the default), ``manhattan`` or ``gaussian``
        (with ``width``).
    update:
        ``running-mean`` (a centre is the mean of its members) or a learning rate in ``(0, 1]``.
    normalisation:
        ``range`` (by ``ranges``) or ``none``.
    ranges:
        One ``(min, max)`` per attribute; default: from the data of the first ``fit``.
    max_clusters:
        ``fit`` stops with :class:`goalrl.ConfigError` past this many clusters.
    """

    def __init__(self, vigilance: float = 0.85, *, similarity: str = "euclidean", width: Optional[float] = None,
                 update: Any = "running-mean", normalisation: str = "range",
                 ranges: Optional[Sequence[Tuple[float, float]]] = None, max_clusters: int = 2000) -> None:
        sim: dict = {"kind": similarity}
        if similarity == "gaussian":
            if width is None:
                raise ConfigError("width: the gaussian similarity needs a width > 0")
            sim["width"] = float(width)
        elif similarity not in ("euclidean", "manhattan"):
            raise ConfigError(f"similarity: {plain(similarity)}; fix: use 'euclidean', 'manhattan' or 'gaussian'")
        if update == "running-mean":
            upd: dict = {"kind": "running-mean"}
        elif isinstance(update, (int, float)) and not isinstance(update, bool):
            upd = {"kind": "fixed-rate", "rate": float(update)}
        else:
            raise ConfigError(f"update: {plain(update)}; fix: use 'running-mean' or a rate in (0, 1]")
        if normalisation not in ("range", "none"):
            raise ConfigError(f"normalisation: {plain(normalisation)}; fix: use 'range' or 'none'")
        self._params = {"vigilance": float(vigilance), "similarity": sim, "update": upd,
                        "normalisation": {"kind": normalisation}}
        self.vigilance = float(vigilance)
        self.max_clusters = int(max_clusters)
        self._ranges = None if ranges is None else [(float(a), float(b)) for a, b in ranges]
        self._core: Any = None
        self._labels: list = []
        if self._ranges is not None:
            self._core = _goalrl.SartCore(self._params, self._ranges)

    def _ensure(self, x: np.ndarray) -> None:
        if self._core is None:
            lo, hi = x.min(axis=0), x.max(axis=0)
            # A constant column gets a unit range around its value.
            same = hi <= lo
            ranges = [(float(a - 0.5), float(b + 0.5)) if s else (float(a), float(b)) for a, b, s in zip(lo, hi, same)]
            self._ranges = ranges
            self._core = _goalrl.SartCore(self._params, ranges)

    def fit(self, X: Any) -> "SART":
        """Presents every row of ``X`` (``(n, d)``) in order; returns ``self``."""
        x = np.ascontiguousarray(X, dtype=np.float64)
        if x.ndim != 2 or x.shape[0] == 0:
            raise ConfigError(f"X: has shape {x.shape}; fix: give an array of shape (n, d) with n >= 1")
        if not np.isfinite(x).all():
            raise ConfigError("X: holds NaN or infinite values; fix: give finite numbers")
        self._ensure(x)
        self._labels.append(self._core.fit(x, self.max_clusters))
        return self

    def fit_predict(self, X: Any) -> np.ndarray:
        """``fit(X)``, then the rows' clusters."""
        self.fit(X)
        return self._labels[-1]

    def _fitted(self) -> Any:
        if self._core is None:
            raise ConfigError("SART: not fitted; fix: call fit(X) first")
        return self._core

    @property
    def centres(self) -> np.ndarray:
        """The cluster centres, ``(k, d)``, in the inputs' units."""
        return self._fitted().centres()

    @property
    def counts(self) -> np.ndarray:
        """Inputs per cluster, ``(k,)``."""
        return self._fitted().counts()

    @property
    def assignments(self) -> np.ndarray:
        """Each input's cluster, over every ``fit`` so far, ``(n,)``."""
        self._fitted()
        return np.concatenate(self._labels) if self._labels else np.zeros(0, dtype=np.int64)

    @property
    def ranges(self) -> Optional[list]:
        """The ``(min, max)`` of each attribute used to normalise."""
        return self._ranges
