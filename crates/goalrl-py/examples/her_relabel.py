"""Hindsight relabelling with ``compute_reward`` on a batch: no learning library, no torch.

    python crates/goalrl-py/examples/her_relabel.py

A random policy drives the goal-conditioned e-puck for a few episodes; every transition is kept
with its achieved goal, the episode's desired goal and the step's ``info``. HER's "future"
strategy then replaces each desired goal by a goal achieved later in the same episode, and one
vectorised ``compute_reward`` call re-scores the whole batch. Achievement goals (Eq. 7: cause an
event) are rarely met by chance, so the stored rewards are almost all -1; relabelled with goals
that were achieved, many become +1. The tests run this file (tests/test_examples.py).
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

import goalrl  # noqa: F401  (registers the environments)


def main(episodes: int = 8, steps: int = 100, seed: int = 0) -> tuple[float, float]:
    env = gym.make("goalrl/EpuckGoal-v0", goal_type="achievement", max_episode_steps=steps)
    rng = np.random.default_rng(seed)
    achieved, desired, infos, episode_of = [], [], [], []
    for ep in range(episodes):
        obs, info = env.reset(seed=seed + ep)
        done = False
        while not done:
            obs, reward, terminated, truncated, info = env.step(int(rng.integers(env.action_space.n)))
            achieved.append(obs["achieved_goal"])
            desired.append(obs["desired_goal"])
            infos.append(info)
            episode_of.append(ep)
            done = terminated or truncated
    achieved, desired, episode_of = np.array(achieved), np.array(desired), np.array(episode_of)
    compute_reward = env.unwrapped.compute_reward

    stored = compute_reward(achieved, desired, infos)
    # "future": each transition's goal becomes the goal achieved at a later step of its episode
    # (the episode's last step keeps its own).
    future = np.empty(len(achieved), dtype=np.int64)
    for i in range(len(achieved)):
        last = np.flatnonzero(episode_of == episode_of[i])[-1]
        future[i] = rng.integers(i + 1, last + 1) if i < last else i
    relabelled = compute_reward(achieved, achieved[future], infos)

    before, after = float((stored == 1.0).mean()), float((relabelled == 1.0).mean())
    print(f"{len(achieved)} transitions: +1 rewards {before:.1%} as stored, {after:.1%} relabelled")
    return before, after


if __name__ == "__main__":
    main()
