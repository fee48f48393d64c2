"""What the Ray backend costs per trial and per task, against local rayon, on the same machine
in the same run; and what a trial costs per core at the paper's budget (for the scaling model of
docs/SWEEPS.md).

    .ci/with-ray-cluster target/venv target/venv/bin/python crates/goalrl-py/benches/sweep_overhead.py

Prints one JSON object. Needs RAY_ADDRESS (the wrapper sets it). Every figure is the best of
``--repeat`` runs; compare figures of one run only (the machine's load changes between runs).
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time

import goalrl
from goalrl import _goalrl
from step_speed import cpu as cpu_model  # this folder's other bench (run as a script: on sys.path)

# Trials of 10 steps, so that what is measured is the backend, not the learning: 50 points x
# 4 rows x (learner, baseline) = 400 jobs of one trial each.
SHORT = {
    "id": "overhead",
    "base": "table2-approach",
    "set": {"trials": 1, "steps": 10, "only": ["G1", "G2", "G3", "G4"]},
    "grid": {"seed": list(range(1, 51))},
}

# The paper's budget: 25,000 steps per trial (Table 2's setting), 2 rows x 10 trials, with
# baselines: 40 trials.
PAPER = {
    "id": "paper-budget",
    "base": "table2-approach",
    "set": {"only": ["G1", "G2"]},
}


# The paper's budget, learner only (no random baseline, whose trials do not plan and are
# cheaper).
LEARNER = {**PAPER, "id": "learner-only", "set": {**PAPER["set"], "baseline": False}}

# Many points, for the cost of compiling a sweep (every worker process compiles it once).
MANY = {
    "id": "many",
    "base": "table2-approach",
    "set": {"trials": 1, "steps": 100},
    "grid": {"seed": list(range(1, 201))},
}


def trials_of(spec) -> int:
    r = goalrl.sweep(spec, threads=1)
    return sum(len(g["metrics"]["M1"]["values"]) + len(g["baseline"]["M1"]["values"])
               for e in r["experiments"] for g in e["goals"])


def best(f, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def ray_run(spec, address, batch):
    with tempfile.TemporaryDirectory() as d:
        goalrl.sweep(spec, backend="ray", address=address, batch=batch, journal=os.path.join(d, "j.jsonl"))


def accept_cost(spec, repeat: int) -> float:
    """Seconds the driver spends taking one trial back into the journal (serial, on the driver)."""
    plan = _goalrl.SweepPlan(spec, os.getcwd(), None, None, False, None)
    args = plan.worker_args()
    lines = _goalrl.run_sweep_batch(*args, list(range(plan.jobs)))
    n = len(lines.splitlines())
    out = []
    for _ in range(repeat):
        with tempfile.TemporaryDirectory() as d:
            p = _goalrl.SweepPlan(spec, os.getcwd(), None, None, False, os.path.join(d, "j.jsonl"))
            t0 = time.perf_counter()
            p.accept(lines)
            out.append((time.perf_counter() - t0) / n)
    return min(out)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    address = os.environ.get("RAY_ADDRESS")
    if not address:
        raise SystemExit("needs RAY_ADDRESS: run under .ci/with-ray-cluster")
    import ray

    ray.init(address=address, log_to_driver=False, logging_level="error")
    cpus = int(ray.cluster_resources().get("CPU", 1))
    n_short = trials_of(SHORT)
    jobs_short = _goalrl.SweepPlan(SHORT, os.getcwd()).jobs
    local2 = best(lambda: goalrl.sweep(SHORT, threads=2), a.repeat)
    ray_times = {}
    for batch in (1, 10, 100):
        ray_times[batch] = best(lambda: ray_run(SHORT, address, batch), a.repeat)
    # One core, the paper's budget: what a trial costs.
    n_paper = trials_of(PAPER)
    local1_paper = best(lambda: goalrl.sweep(PAPER, threads=1), a.repeat)
    local2_paper = best(lambda: goalrl.sweep(PAPER, threads=2), a.repeat)
    ray_paper = best(lambda: ray_run(PAPER, address, 1), a.repeat)
    n_learner = trials_of(LEARNER)
    local1_learner = best(lambda: goalrl.sweep(LEARNER, threads=1), a.repeat)
    accept = accept_cost(SHORT, a.repeat)
    compile_many = best(lambda: _goalrl.SweepPlan(MANY, os.getcwd()), a.repeat)
    ray.shutdown()
    out = {
        "cpu": cpu_model(),
        "cluster_cpus": cpus,
        "short_sweep": {
            "trials": n_short,
            "jobs": jobs_short,
            "local_rayon_2_threads_s": round(local2, 4),
            "ray_s_by_batch": {str(b): round(t, 4) for b, t in ray_times.items()},
            "ray_overhead_ms_per_trial_by_batch": {
                str(b): round(1000 * (t - local2) / n_short, 3) for b, t in ray_times.items()},
            "tasks_by_batch": {str(b): -(-jobs_short // b) for b in ray_times},
            # The cost of a task: the difference between 1 and 100 jobs per task, per task saved.
            "ray_ms_per_task": round(1000 * (ray_times[1] - ray_times[100]) / (jobs_short - -(-jobs_short // 100)), 3),
        },
        "paper_budget": {
            "trials": n_paper,
            "steps_per_trial": 25000,
            "local_1_thread_s": round(local1_paper, 3),
            "seconds_per_trial_per_core": round(local1_paper / n_paper, 4),
            "trials_per_second_per_core": round(n_paper / local1_paper, 2),
            "local_rayon_2_threads_s": round(local2_paper, 3),
            "ray_batch_1_s": round(ray_paper, 3),
            "learner_only_seconds_per_trial_per_core": round(local1_learner / n_learner, 4),
        },
        "compile_ms_per_point": round(1000 * compile_many / len(MANY["grid"]["seed"]), 3),
        "driver_accept_ms_per_trial": round(1000 * accept, 4),
    }
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
