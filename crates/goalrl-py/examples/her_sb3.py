"""Hindsight experience replay on the goal-conditioned e-puck with Stable-Baselines3.

Not run by the tests (it needs torch): ``pip install stable-baselines3`` first, then

    python crates/goalrl-py/examples/her_sb3.py

DQN with HER's "future" relabelling learns approach goals of Table 1's catalog: each episode draws
a goal, ``compute_reward`` re-scores stored transitions against goals achieved later, reading
the previous achieved goal from the stored ``info`` (approach judges a transition, Eq. 5).
Afterwards the learned policy is compared with a random one on the same seeded episodes.
"""

import gymnasium as gym
import numpy as np
from stable_baselines3 import DQN, HerReplayBuffer

import goalrl

# gym.make adds Gymnasium's TimeLimit: episodes of 200 steps.
env = gym.make("goalrl/EpuckGoal-v0", goal_type="approach", arena="open-5m", max_episode_steps=200)
model = DQN(
    "MultiInputPolicy",
    env,
    replay_buffer_class=HerReplayBuffer,
    replay_buffer_kwargs=dict(n_sampled_goal=4, goal_selection_strategy="future"),
    learning_starts=1_000,
    verbose=1,
)
model.learn(total_timesteps=50_000)


def success_rate(policy, episodes=20):
    rates = []
    for ep in range(episodes):
        obs, _ = env.reset(seed=10_000 + ep)
        wins = 0
        for _ in range(200):
            obs, r, term, trunc, info = env.step(policy(obs))
            wins += info["success"]
            if term or trunc:
                break
        rates.append(wins / 200)
    return float(np.mean(rates))


rng = np.random.default_rng(0)
learned = success_rate(lambda o: int(model.predict(o, deterministic=True)[0]))
random = success_rate(lambda o: int(rng.integers(env.action_space.n)))
print(f"share of steps approaching the goal: learned {learned:.3f}, random {random:.3f}")
