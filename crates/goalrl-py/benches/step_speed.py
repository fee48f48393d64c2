"""Step speed of the Python environments, beside Gymnasium's CartPole-v1 in the same run.

    python crates/goalrl-py/benches/step_speed.py [--steps N]

Prints one JSON object: steps per second of ``EpuckEnv.step`` from Python (the raw environment
and through ``gymnasium.make``'s wrappers), of ``CartPole-v1`` measured the same two ways, and
environment-steps per second of ``EpuckVectorEnv`` with 64 environments on one thread. Each
figure is the best of ``--repeats`` timed runs (the least disturbed by other work on the
machine). Figures and method: docs/PERFORMANCE.md.
"""

from __future__ import annotations

import argparse
import json
import platform
import time

import gymnasium as gym
import numpy as np

import goalrl


def best_rate(fn, work: int, repeats: int) -> float:
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return work / best


def single(env, steps: int, n_actions: int):
    acts = [t % n_actions for t in range(steps)]

    def go():
        env.reset(seed=0)
        step = env.step
        for a in acts:
            _, _, term, trunc, _ = step(a)
            if term or trunc:
                env.reset()
    return go


def cpu() -> str:
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=200_000)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    n, r = args.steps, args.repeats
    out = {"cpu": cpu(), "python": platform.python_version(), "gymnasium": gym.__version__, "steps": n}
    epuck = goalrl.EpuckEnv()
    out["epuck_step_per_s"] = best_rate(single(epuck, n, 5), n, r)
    made = gym.make("goalrl/Epuck-v0", max_episode_steps=10**9)
    out["epuck_make_step_per_s"] = best_rate(single(made, n, 5), n, r)
    cart = gym.make("CartPole-v1").unwrapped
    out["cartpole_step_per_s"] = best_rate(single(cart, n, 2), n, r)
    out["cartpole_make_step_per_s"] = best_rate(single(gym.make("CartPole-v1"), n, 2), n, r)
    for k in (64,):
        v = goalrl.EpuckVectorEnv(k, max_episode_steps=10**9)
        v.reset(seed=0)
        acts = np.arange(k, dtype=np.int64) % 5
        iters = max(1, n // k)

        def go(v=v, acts=acts, iters=iters):
            for _ in range(iters):
                v.step(acts)
        out[f"vector{k}_env_steps_per_s"] = best_rate(go, iters * k, r)
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
