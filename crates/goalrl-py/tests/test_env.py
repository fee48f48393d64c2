"""The e-puck Gymnasium environments: the checker, seeding, options, rendering."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import goalrl
from goalrl.rewards import Maintenance


def walk(env, seed, steps=300):
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    out = [obs]
    rewards = []
    for _ in range(steps):
        obs, r, term, trunc, _ = env.step(int(rng.integers(env.action_space.n)))
        out.append(obs)
        rewards.append(r)
        if term or trunc:
            obs, _ = env.reset()
    return np.array(out), np.array(rewards)


@pytest.mark.parametrize("kwargs", [
    {},
    {"arena": "small-25cm", "goal_type": "approach", "goal": "G3"},
    {"space": "section5", "actions": "section5", "goal_type": "achievement", "goal": "turn-left"},
    {"arena": "maze", "motor": "instantaneous", "goal_type": "avoidance", "goal": "G2"},
])
def test_the_gymnasium_checker_passes(kwargs):
    check_env(goalrl.EpuckEnv(**kwargs), skip_render_check=True)


def test_the_checker_passes_through_gym_make_with_rendering():
    env = gym.make("goalrl/Epuck-v0", render_mode="rgb_array", max_episode_steps=50)
    check_env(env.unwrapped)
    frame = env.unwrapped.render()
    assert frame.ndim == 3 and frame.shape[2] == 3 and frame.dtype == np.uint8


@pytest.mark.parametrize("goal_type", ["maintenance", "approach", "avoidance", "achievement"])
def test_the_goal_conditioned_env_passes_the_checker(goal_type):
    check_env(goalrl.EpuckGoalEnv(goal_type=goal_type), skip_render_check=True)
    check_env(gym.make("goalrl/EpuckGoal-v0", goal_type=goal_type).unwrapped, skip_render_check=True)


def test_same_seed_same_episode_and_the_robot_moves():
    env = goalrl.EpuckEnv(arena="obstacles")
    a, ra = walk(env, 5)
    b, rb = walk(env, 5)
    assert np.array_equal(a, b) and np.array_equal(ra, rb)
    assert not np.allclose(a[0], a[-1]), "a random walk changes the state"
    # Two separate environments agree too.
    c, rc = walk(goalrl.EpuckEnv(arena="obstacles"), 5)
    assert np.array_equal(a, c) and np.array_equal(ra, rc)


def test_the_reward_is_the_goal_types_and_truncation_comes_at_the_limit():
    # Both wheels at full speed, whatever the heading and sensors: drive both wheels up
    # (actions 0 and 1). Gymnasium's TimeLimit truncates, the env never does.
    full = Maintenance([np.pi, np.pi] + [0.0] * 7, space="section4", free=[False, False] + [True] * 7)
    env = gym.wrappers.TimeLimit(goalrl.EpuckEnv(reward=full), 40)
    env.reset(seed=0)
    rewards = []
    for t in range(40):
        _, r, term, trunc, info = env.step(t % 2)
        assert r == (1.0 if info["success"] else -1.0)
        assert not term
        rewards.append(r)
    assert trunc, "the 40th step truncates"
    assert rewards[0] == -1.0 and rewards[-1] == 1.0, "the robot reaches full speed and holds it"


def test_motor_options_change_the_dynamics():
    lag = goalrl.EpuckEnv(space="section4")
    now = goalrl.EpuckEnv(space="section4", motor="instantaneous")
    for env in (lag, now):
        env.reset(seed=0)
    o_lag = lag.step(1)[0]  # right wheel +pi/2
    o_now = now.step(1)[0]
    assert o_now[0] == pytest.approx(np.pi / 2, abs=0.01)
    assert 0 < o_lag[0] < o_now[0]


def test_a_custom_reward_and_state_space():
    space = {"name": "pose", "attributes": [
        {"name": "x", "binning": {"kind": "uniform", "min": -2.5, "max": 2.5, "bins": 10}},
        {"name": "y", "binning": {"kind": "uniform", "min": -2.5, "max": 2.5, "bins": 10}},
        {"name": "theta", "binning": {"kind": "uniform", "min": -3.2, "max": 3.2, "bins": 8}, "angle": True},
    ]}
    r = Maintenance([0.0, 0.0, 0.0], space=space, rho=10.0)
    env = goalrl.EpuckEnv(space=space, reward=r)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (3,)
    _, rew, *_ = env.step(0)
    assert rew == 1.0, "every pose in the arena is within 10 m of the centre"


def test_render_draws_the_robot_where_it_is():
    env = goalrl.EpuckEnv(arena="small-25cm", render_mode="rgb_array")
    env.reset(seed=0)
    first = env.render()
    for t in range(60):
        env.step(t % 2)
    later = env.render()
    assert first.shape == later.shape
    assert (first != later).any(), "the robot moved, so the picture changed"
    assert first.std() > 10, "not a blank picture"


def test_bad_options_raise_config_errors():
    with pytest.raises(goalrl.ConfigError, match="obstacle"):
        goalrl.EpuckEnv(arena="obstacle")
    with pytest.raises(goalrl.ConfigError, match="section6"):
        goalrl.EpuckEnv(space="section6")
    with pytest.raises(goalrl.ConfigError, match="G99"):
        goalrl.EpuckEnv(goal="G99")
    with pytest.raises(goalrl.ConfigError, match="phi"):
        goalrl.EpuckEnv(phi=2.0)
    with pytest.raises(ValueError):
        goalrl.EpuckEnv(motor={"kind": "warp"})
    with pytest.raises(goalrl.ConfigError, match="action"):
        env = goalrl.EpuckEnv()
        env.reset(seed=0)
        env.step(7)
    with pytest.raises(goalrl.FileError):
        goalrl.goals.load_catalog("no/such/catalog.toml")


def test_an_arena_file_is_an_option_and_its_errors_name_the_field(tmp_path):
    f = tmp_path / "box.toml"
    f.write_text('name = "box"\n[[rectangle]]\nmin = [0.0, 0.0]\nmax = [0.4, 0.3]\n'
                 '[start]\nx = 0.2\ny = 0.15\ntheta_deg = 90.0\n')
    env = goalrl.EpuckEnv(arena=str(f), space={"name": "xy", "attributes": [
        {"name": "x", "binning": {"kind": "uniform", "min": 0.0, "max": 0.4, "bins": 4}},
        {"name": "y", "binning": {"kind": "uniform", "min": 0.0, "max": 0.3, "bins": 3}}]},
        reward=Maintenance([0.2, 0.15], space={"name": "xy", "attributes": [
            {"name": "x", "binning": {"kind": "uniform", "min": 0.0, "max": 0.4, "bins": 4}},
            {"name": "y", "binning": {"kind": "uniform", "min": 0.0, "max": 0.3, "bins": 3}}]}))
    obs, _ = env.reset(seed=0)
    assert obs.tolist() == [0.2, 0.15]
    assert env.observation_space.low.tolist() == [0.0, 0.0]
    assert env.observation_space.high.tolist() == [0.4, 0.3]
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "bad"\n[[rectangle]]\nmin = [0.0, 0.0]\nmax = [-1.0, 0.3]\n')
    with pytest.raises(goalrl.ConfigError, match="bad.toml"):
        goalrl.EpuckEnv(arena=str(bad))


def test_make_vec_uses_the_native_vector_env():
    v = gym.make_vec("goalrl/Epuck-v0", num_envs=4, vectorization_mode="vector_entry_point")
    assert isinstance(v, goalrl.EpuckVectorEnv) and v.num_envs == 4
    obs, _ = v.reset(seed=0)
    assert obs.shape == (4, 9)


def test_a_compound_reward_drives_the_section5_robot():
    from goalrl.rewards import Compound

    env = goalrl.EpuckEnv(arena="maze", space="section5", actions="section5", reward=Compound("wall-following"))
    check_env(env, skip_render_check=True)
    _, rew = walk(env, 2, steps=500)
    assert set(np.unique(rew)) <= {1.0, -1.0} and (rew == 1.0).any()
    with pytest.raises(goalrl.ConfigError, match="space"):
        goalrl.EpuckEnv(space="section4", reward=Compound("wall-following"))
