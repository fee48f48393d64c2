"""The goal-type reward wrapper on Gymnasium's classic-control environments."""

import gymnasium as gym
import numpy as np
import pytest

import goalrl
from goalrl import GoalTypeReward, metrics
from goalrl.rewards import Approach, Compound, Maintenance


def test_approach_the_mountain_car_flag_replaces_the_reward_and_counts_metrics():
    env = GoalTypeReward(gym.make("MountainCar-v0", max_episode_steps=200), "approach", goal=[0.5],
                         components=[0], rho=0.05)
    obs, _ = env.reset(seed=0)
    prev = obs[0]
    rewards, succ, within = [], [], []
    for t in range(200):
        action = 2 if obs[1] >= 0 else 0  # push with the velocity: a known swinging policy
        obs, r, term, trunc, info = env.step(action)
        # Eq. 5 by hand on the position.
        d0, d = abs(prev - 0.5), abs(obs[0] - 0.5)
        assert r == (1.0 if (d < d0 and d > 0.05) else -1.0)
        assert info["env_reward"] == -1.0
        prev = obs[0]
        rewards.append(r)
        succ.append(info["goal_success"])
        within.append(info["goal_within"])
        if term or trunc:
            break
    assert "goal_metrics" in info
    assert info["goal_metrics"] == metrics.metrics(succ, within)
    assert info["goal_metrics"]["M2"] == sum(np.array(rewards) == 1.0) > 0
    assert env.metrics_history == [info["goal_metrics"]]


def test_maintenance_of_an_upright_cartpole_in_bins_adds_to_info_per_period():
    env = GoalTypeReward(gym.make("CartPole-v1"), Maintenance([0.0, 0.0], bins=[(-0.21, 0.21, 7), (-2, 2, 5)],
                                                                 rho=0.1),
                         components=[2, 3], mode="info", period=50)
    env.reset(seed=1)
    closed = 0
    for t in range(300):
        obs, r, term, trunc, info = env.step(t % 2)
        assert r == 1.0, "CartPole's own reward is kept"
        assert info["goal_reward"] in (1.0, -1.0)
        if "goal_metrics" in info:
            closed += 1
            assert info["goal_metrics"]["steps"] == 50
        if term or trunc:
            env.reset()
    assert closed == 6, "300 steps make six periods of 50, across episodes"


def test_a_compound_reward_over_two_components():
    rules = Compound([("x1 >= 0", Approach([0.5, 0.0], rho=0.05)), ("x1 < 0", Approach([-1.2, 0.0], rho=0.05))])
    env = GoalTypeReward(gym.make("MountainCar-v0"), rules, components=[0, 1])
    env.reset(seed=0)
    _, r, *_ = env.step(2)
    assert r in (1.0, -1.0)


def test_bad_wrapper_arguments_raise_config_errors():
    with pytest.raises(goalrl.ConfigError, match="components"):
        GoalTypeReward(gym.make("CartPole-v1"), "maintenance", goal=[0.0], components=[9])
    with pytest.raises(goalrl.ConfigError, match="reads 2"):
        GoalTypeReward(gym.make("CartPole-v1"), "maintenance", goal=[0.0, 0.0], components=[0])
    with pytest.raises(goalrl.ConfigError, match="mode"):
        GoalTypeReward(gym.make("CartPole-v1"), "maintenance", goal=[0.0], components=[0], mode="both")
