"""Sweeps from Python, here or on a Ray cluster: ``goalrl.sweep(spec, backend=...)``.

A sweep file (docs/SWEEPS.md) is a base experiment and a grid or list of changes; every point
is one experiment. ``backend="local"`` runs it here on rayon's threads, as ``goalrl sweep``
does. ``backend="ray"`` runs its jobs (a row's chain of trials, or a long run) as Ray tasks,
many jobs per task and one Rust thread per task, so that Ray's scheduler owns the cores:

1. the driver (this process) compiles and validates the sweep, opens its journal and lists the
   jobs that still lack trials;
2. it sends batches of them as tasks (``num_cpus=1``, ``max_retries``: a task whose worker dies
   is run again), with the sweep's text in Ray's object store;
3. each worker compiles the same sweep (once per process), refuses to run if its fingerprint
   differs from the driver's, runs its jobs and returns the trials as checksummed journal lines;
4. the driver takes each finished batch into the journal as it arrives (a trial already there
   is not written twice), so a driver that is stopped resumes where it was;
5. when no job is pending, the results are assembled from the journal exactly as a local run
   assembles them: ``results.json`` is the same bytes.

``python -m goalrl ray-sweep --journal FILE SWEEP.toml [...]`` is steps 1-4 alone: what
``goalrl sweep SWEEP.toml --backend ray`` runs before it writes its outputs (the command line
then assembles them from the journal).
"""

from __future__ import annotations

import argparse
import math
import os
import stat
import sys
import tempfile
import time
from typing import Any, Dict, Mapping, Optional, Sequence, Tuple, Union

from . import _goalrl
from ._config import plain
from .errors import ConfigError, FileError, GoalrlError
from .experiments import Results

__all__ = ["sweep", "BACKENDS"]

BACKENDS = ("local", "ray")

Spec = Union[str, "os.PathLike[str]", Mapping[str, Any]]


def _plan(spec: Spec, journal: Optional[str], trials: Optional[int], steps: Optional[int], quick: bool,
          base: Union[None, str, "os.PathLike[str]"]) -> Any:
    value: Union[str, Dict[str, Any]]
    if isinstance(spec, Mapping):
        value = dict(spec)
    elif isinstance(spec, (str, os.PathLike)):
        value = os.fspath(spec)
    else:
        raise ConfigError(f"spec: {plain(spec)}; fix: give a sweep file's path or a dict")
    b = os.fspath(base) if base is not None else os.getcwd()
    return _goalrl.SweepPlan(value, b, trials, steps, bool(quick), journal)


def _check_journal(journal: str) -> None:
    """Refuses a journal that exists and is not a regular file (``/dev/zero``, a FIFO, a folder)
    before anything is created beside it; the Rust side checks the opened file again and bounds
    what it reads (docs/LIMITS.md)."""
    try:
        st = os.stat(journal)
    except FileNotFoundError:
        return
    except OSError as e:
        raise FileError(f"journal {journal}: cannot read it: {e}; fix: give a journal file that may be read") from None
    if not stat.S_ISREG(st.st_mode):
        kind = "a folder" if stat.S_ISDIR(st.st_mode) else "not a regular file (a device, FIFO or socket)"
        raise FileError(f"journal {journal}: is {kind}; fix: give the path of a journal file (it is created when "
                        "missing), e.g. journal='sweep/journal.jsonl'")


class _JournalLock:
    """One process per journal: an exclusive advisory lock on ``JOURNAL.lock``, refused at once
    when another process holds it and released by the system if the process dies. It is the
    output library's lock (``flock`` on Unix, ``LockFileEx`` on Windows), the one ``goalrl sweep``
    takes on its ``journal.jsonl``. The file stays (removing a lock file that others may have
    opened would let two processes hold "the" lock)."""

    def __init__(self, journal: str) -> None:
        self._lock: Optional[Any] = None
        _check_journal(journal)
        try:
            lock = _goalrl.lock_file(journal + ".lock")
        except OSError as e:
            raise FileError(f"journal {journal}: cannot create its lock file: {e}; fix: give a journal in a folder "
                            "that exists and may be written") from None
        if lock is None:
            raise GoalrlError(f"journal {journal}: another sweep is using it (its .lock is held); fix: wait for it, "
                              "or give another journal") from None
        self._lock = lock

    def release(self) -> None:
        if self._lock is not None:
            self._lock.release()
            self._lock = None


def _run_batch(args: Tuple[Any, ...], jobs: Sequence[int]) -> bytes:
    """A Ray task: jobs ``jobs`` of the sweep ``args`` (``SweepPlan.worker_args()``)."""
    from goalrl import _goalrl as native  # imported in the worker process

    return native.run_sweep_batch(*args, list(jobs))


def _log(quiet: bool, msg: str) -> None:
    if not quiet:
        print(msg, file=sys.stderr, flush=True)


def _check_ray_args(batch: Optional[int], max_retries: int) -> None:
    if max_retries < 0:
        raise ConfigError(f"max_retries: {max_retries}; fix: give 0 or more")
    if batch is not None and batch < 1:
        raise ConfigError(f"batch: {batch}; fix: give at least 1 job per task")


def run_on_ray(plan: Any, *, address: Optional[str] = None, batch: Optional[int] = None,
               max_retries: int = 3, quiet: bool = False) -> dict:
    """Runs every pending job of ``plan`` (a ``_goalrl.SweepPlan`` with a journal) as Ray tasks
    and takes their trials into its journal; returns counts (jobs, batches, tasks, trials new and
    repeated, seconds). Connects to ``address`` (default: ``RAY_ADDRESS``, else a local cluster)
    unless Ray is already initialised in this process."""
    try:
        import ray
    except ImportError:
        raise GoalrlError("backend='ray' needs Ray: pip install ray") from None
    _check_ray_args(batch, max_retries)
    started = time.perf_counter()
    pending = list(plan.pending())
    stats = {"jobs": plan.jobs, "pending": len(pending), "batches": 0, "new": 0, "repeated": 0, "seconds": 0.0}
    if not pending:
        return stats
    ours = not ray.is_initialized()
    if ours:
        ray.init(address=address, log_to_driver=False, logging_level="warning", include_dashboard=False)
    try:
        cpus = max(1, int(ray.cluster_resources().get("CPU", 1)))
        size = batch or max(1, math.ceil(len(pending) / (4 * cpus)))
        batches = [pending[i:i + size] for i in range(0, len(pending), size)]
        stats["batches"] = len(batches)
        _log(quiet, f"ray: {len(pending)} of {plan.jobs} jobs in {len(batches)} tasks of up to {size} on {cpus} CPUs")
        task = ray.remote(num_cpus=1, max_retries=max_retries)(_run_batch)
        args = ray.put(plan.worker_args())
        refs = {task.remote(args, b): b for b in batches}
        try:
            _gather(ray, plan, refs, stats, len(batches), max_retries, quiet)
        except BaseException:
            # Keep what already finished, then stop what is still queued or running (best effort).
            _drain(ray, plan, refs)
            for r in refs:
                try:
                    ray.cancel(r)
                except Exception:  # pragma: no cover - depends on the task's state
                    pass
            raise
    finally:
        if ours:
            ray.shutdown()
    stats["seconds"] = time.perf_counter() - started
    return stats


def _drain(ray: Any, plan: Any, refs: dict) -> None:
    """Takes the trials of every task that has finished into the journal (after another task
    failed), so that a second run does not redo them; tasks that failed are left out."""
    try:
        ready, _ = ray.wait(list(refs), num_returns=len(refs), timeout=0)
    except Exception:  # pragma: no cover - the cluster may be gone
        return
    for r in ready:
        refs.pop(r, None)
        try:
            plan.accept(ray.get(r))
        except Exception:
            pass


def _gather(ray: Any, plan: Any, refs: dict, stats: dict, total: int, max_retries: int, quiet: bool) -> None:
    """Takes each task's trials into the journal as it finishes (``refs``: task -> its jobs)."""
    done_batches = 0
    while refs:
        ready, _ = ray.wait(list(refs), num_returns=1)
        for r in ready:
            jobs = refs.pop(r)
            try:
                lines = ray.get(r)
            except ray.exceptions.RayTaskError as e:
                cause = getattr(e, "cause", None)
                if isinstance(cause, GoalrlError):
                    raise type(cause)(str(cause)) from None
                hint = ""
                if "No module named 'goalrl'" in str(e):
                    hint = ("; fix: install the goalrl wheel (and Ray) into the Python that runs the cluster's "
                            "workers, on every node")
                raise GoalrlError(f"a Ray task (jobs {jobs[0]}..{jobs[-1]}) failed: {e}{hint}; the trials of the "
                                  "other tasks are in the journal: run again to resume") from None
            except ray.exceptions.RayError as e:
                raise GoalrlError(f"a Ray task (jobs {jobs[0]}..{jobs[-1]}) was lost after {max_retries} retries: "
                                  f"{type(e).__name__}; the trials of the other tasks are in the journal: run again "
                                  "to resume") from None
            new, repeated = plan.accept(lines)
            stats["new"] += new
            stats["repeated"] += repeated
            done_batches += 1
            _log(quiet, f"ray: {done_batches}/{total} tasks done")


def sweep(spec: Spec, *, backend: str = "local", journal: Union[None, str, "os.PathLike[str]"] = None,
          trials: Optional[int] = None, steps: Optional[int] = None, quick: bool = False,
          threads: Optional[int] = None, address: Optional[str] = None, batch: Optional[int] = None,
          max_retries: int = 3, base: Union[None, str, "os.PathLike[str]"] = None,
          quiet: bool = True) -> Results:
    """Runs a sweep and returns its :class:`goalrl.Results` (``results["sweep"]`` holds the axes,
    the points and the summary per swept value).

    ``spec`` is a sweep file or a dict of its fields (relative paths from ``base``, default the
    current folder). ``backend`` is ``"local"`` (rayon, ``threads`` threads) or ``"ray"``
    (``address``: the cluster, default ``RAY_ADDRESS`` or a local one; ``batch``: jobs per task,
    default about four tasks per CPU; ``max_retries``: runs of a task whose worker died). With
    ``journal`` (a file), finished trials are kept there and a second call resumes from them;
    without, the Ray backend keeps them in a temporary file. ``trials``/``steps``/``quick``
    override the budget as the command line's flags do. Results are the same bytes
    (:meth:`Results.to_json`) whatever the backend, batch or thread count, and equal to
    ``goalrl sweep``'s ``results.json``. Invalid input raises :class:`goalrl.ConfigError` before
    any work.
    """
    if backend not in BACKENDS:
        raise ConfigError(f"backend: {plain(backend)}; fix: give one of {', '.join(BACKENDS)}")
    if backend == "local" and (address is not None or batch is not None):
        raise ConfigError("address and batch are for backend='ray'; fix: add backend='ray', or leave them out")
    _check_ray_args(batch, max_retries)
    tmp = None
    path = os.fspath(journal) if journal is not None else None
    if backend == "ray" and path is None:
        tmp = tempfile.TemporaryDirectory(prefix="goalrl-sweep-")
        path = os.path.join(tmp.name, "journal.jsonl")
    lock = None
    try:
        if path is not None:
            lock = _JournalLock(path)
        # A journal named through a link: the file it points to (Rust opens journals O_NOFOLLOW).
        plan = _plan(spec, os.path.realpath(path) if path is not None else None, trials, steps, quick, base)
        if backend == "ray":
            run_on_ray(plan, address=address, batch=batch, max_retries=max_retries, quiet=quiet)
            data, text = plan.finish(threads, False)
        else:
            data, text = plan.finish(threads, True)
    finally:
        if lock is not None:
            lock.release()
        if tmp is not None:
            tmp.cleanup()
    return Results(data, text)


def main(argv: Optional[Sequence[str]] = None) -> int:
    """``python -m goalrl ray-sweep``: fill a sweep's journal on a Ray cluster (what
    ``goalrl sweep --backend ray`` runs)."""
    p = argparse.ArgumentParser(prog="python -m goalrl ray-sweep",
                                description="Run a sweep's pending jobs on Ray into its journal.")
    p.add_argument("spec", help="the sweep file")
    p.add_argument("--journal", required=True, help="the journal file (created when missing)")
    p.add_argument("--trials", type=int)
    p.add_argument("--steps", type=int)
    p.add_argument("--quick", action="store_true")
    p.add_argument("--address", help="the Ray cluster (default: RAY_ADDRESS, else a local one)")
    p.add_argument("--batch", type=int, help="jobs per task")
    p.add_argument("--max-retries", type=int, default=3)
    p.add_argument("--expect-fingerprint", help="refuse to run unless the sweep's fingerprint is this (the "
                   "command line's, so that both compile the same trials)")
    p.add_argument("--expect-build", help="refuse to run unless this Python's goalrl is this build (the command "
                   "line's)")
    a = p.parse_args(argv)
    lock = None
    try:
        lock = _JournalLock(a.journal)
        _check_ray_args(a.batch, a.max_retries)
        if a.expect_build and _goalrl.build_id() != a.expect_build:
            raise ConfigError(f"this Python's goalrl is build {_goalrl.build_id()}, the command line build "
                              f"{a.expect_build}: they may compute other trials; fix: install the wheel built with the "
                              "command line (pip install ./crates/goalrl-py), or set GOALRL_PYTHON to a Python that "
                              "has it")
        plan = _plan(a.spec, os.path.realpath(a.journal), a.trials, a.steps, a.quick, None)
        if a.expect_fingerprint and plan.fingerprint != a.expect_fingerprint:
            raise ConfigError(f"this Python's goalrl compiles the sweep to fingerprint {plan.fingerprint}, the "
                              f"command line to {a.expect_fingerprint}: it read other files; fix: run both from the "
                              "same folder, on the same files")
        s = run_on_ray(plan, address=a.address, batch=a.batch, max_retries=a.max_retries)
    except GoalrlError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    finally:
        if lock is not None:
            lock.release()
    print(f"ray: {s['pending']} jobs run in {s['batches']} tasks, {s['new']} trials journaled "
          f"({s['repeated']} repeated) in {s['seconds']:.1f} s", file=sys.stderr)
    return 0

