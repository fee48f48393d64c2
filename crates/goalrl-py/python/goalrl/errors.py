"""The exceptions goalrl raises.

Every error of the Rust library arrives as one of these, with the library's message (which names
the file or argument, the field and the fix). Each class also derives from the built-in
exception a Python user would catch for it, so ``except ValueError`` catches a bad argument as
well as ``except goalrl.ConfigError`` does.

- :class:`GoalrlError` — the base of all of them.
- :class:`ConfigError` (also a ``ValueError``) — a bad argument, configuration, file content or
  field: an unknown preset, a goal of the wrong length, ``phi >= sigma``, an array of the wrong
  shape, an experiment file that does not validate.
- :class:`FileError` (also an ``OSError``) — a file that cannot be read.
- :class:`RenderError` (also a ``RuntimeError``) — a picture that cannot be rasterised.
- :class:`ResetNeeded` (also Gymnasium's ``gymnasium.error.ResetNeeded``) — an environment
  stepped before its first ``reset``.
"""

from __future__ import annotations

from gymnasium.error import ResetNeeded as _GymResetNeeded

__all__ = ["GoalrlError", "ConfigError", "FileError", "RenderError", "ResetNeeded"]


class GoalrlError(Exception):
    """Base class of every goalrl exception."""


class ConfigError(GoalrlError, ValueError):
    """A bad argument, configuration or file content; the message names the field and the fix."""


class FileError(GoalrlError, OSError):
    """A file could not be read; the message names it."""


class RenderError(GoalrlError, RuntimeError):
    """A frame could not be drawn."""


class ResetNeeded(GoalrlError, _GymResetNeeded):
    """``step`` before the first ``reset`` (Gymnasium's ``OrderEnforcing`` refuses the same
    under ``gym.make``; this refuses it for environments made directly)."""
