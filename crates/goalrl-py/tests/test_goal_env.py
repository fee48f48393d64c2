"""The goal-conditioned variant: compute_reward, vectorised, equals the step reward and the
scalar reward of every goal type, and relabelling works from the stored infos."""

import numpy as np
import pytest

import goalrl
from goalrl.rewards import make

TYPES = ["maintenance", "approach", "avoidance", "achievement"]


def random_states(rng, n):
    # Section 4's space: two wheel speeds, heading, six binary sensors.
    w = rng.uniform(-np.pi, np.pi, size=(n, 3))
    s = rng.integers(0, 2, size=(n, 6)).astype(float)
    return np.hstack([w, s])


@pytest.mark.parametrize("goal_type", TYPES)
def test_vectorised_compute_reward_equals_the_scalar_reward_on_random_batches(goal_type):
    env = goalrl.EpuckGoalEnv(goal_type=goal_type)
    env.reset(seed=0)
    rng = np.random.default_rng(42)
    n = 500
    prev, cur = random_states(rng, n), random_states(rng, n)
    # Goals near the current state, near the previous one, or anywhere, so that every outcome
    # occurs.
    if goal_type == "achievement":
        near = np.round(cur - prev, 0)
        anywhere = rng.uniform(-2 * np.pi, 2 * np.pi, size=(n, 9))
        goals = np.where(rng.random((n, 1)) < 0.6, near, anywhere) + rng.normal(0, 0.2, size=(n, 9))
    else:
        pick = rng.integers(3, size=(n, 1))
        goals = np.where(pick == 0, cur, np.where(pick == 1, prev, random_states(rng, n)))
        goals = goals + rng.normal(0, 0.3, size=(n, 9))
    # Within the goal space: compute_reward refuses goals outside it.
    space = env.observation_space["desired_goal"]
    goals = np.clip(goals, space.low, space.high)
    scalar = np.array([make(goal_type, goals[i], space="section4").reward(prev[i], cur[i]) for i in range(n)])
    if goal_type == "achievement":
        achieved = env.reward_function.events(prev, cur)
        info = {}
    else:
        achieved = cur
        info = {"prev_achieved_goal": prev}
    batch = env.compute_reward(achieved, goals, info)
    assert batch.shape == (n,)
    assert np.array_equal(batch, scalar)
    assert 0.05 < (scalar == 1.0).mean() < 0.95, "both rewards occur in the test batch"
    # One row at a time gives the same; so do HER's per-transition info dicts.
    for i in range(0, n, 97):
        one = env.compute_reward(achieved[i], goals[i], {"prev_achieved_goal": prev[i]})
        assert one == scalar[i]
    infos = np.array([{"prev_achieved_goal": p} for p in prev])
    assert np.array_equal(env.compute_reward(achieved, goals, infos), scalar)


@pytest.mark.parametrize("goal_type", TYPES)
def test_compute_reward_reproduces_the_step_reward(goal_type):
    env = goalrl.EpuckGoalEnv(goal_type=goal_type, arena="small-25cm")
    obs, info = env.reset(seed=1)
    rng = np.random.default_rng(1)
    steps = []
    for _ in range(300):
        obs, r, _, _, info = env.step(int(rng.integers(env.action_space.n)))
        steps.append((obs["achieved_goal"], obs["desired_goal"], info, r))
    a = np.array([s[0] for s in steps])
    g = np.array([s[1] for s in steps])
    r = np.array([s[3] for s in steps])
    infos = [s[2] for s in steps]
    assert np.array_equal(env.compute_reward(a, g, infos), r)
    # Relabelled with a goal actually achieved later in the episode (HER's "future").
    later = a[np.minimum(np.arange(len(a)) + 5, len(a) - 1)]
    relabelled = env.compute_reward(a, later, infos)
    assert relabelled.shape == r.shape
    if goal_type in ("maintenance", "achievement"):
        assert (relabelled[-1] == 1.0), "the last step achieved its own goal"


def test_desired_goals_are_drawn_with_np_random_and_options_set_them():
    env = goalrl.EpuckGoalEnv()
    g1 = [env.reset(seed=s)[0]["desired_goal"] for s in range(8)]
    g2 = [env.reset(seed=s)[0]["desired_goal"] for s in range(8)]
    assert all(np.array_equal(a, b) for a, b in zip(g1, g2))
    assert len({tuple(g) for g in g1}) > 1, "different seeds draw different goals"
    want = np.full(9, 0.5)
    obs, _ = env.reset(seed=0, options={"goal": want})
    assert np.array_equal(obs["desired_goal"], want)


def test_approach_without_the_previous_goal_is_refused():
    env = goalrl.EpuckGoalEnv(goal_type="approach")
    env.reset(seed=0)
    with pytest.raises(goalrl.ConfigError, match="prev_achieved_goal"):
        env.compute_reward(np.zeros(9), np.zeros(9), {})


@pytest.mark.parametrize("goal_type", ["maintenance", "achievement"])
def test_the_frame_shows_the_desired_goal(goal_type):
    env = goalrl.EpuckGoalEnv(goal_type=goal_type, render_mode="rgb_array")
    plain = goalrl.EpuckEnv(render_mode="rgb_array")
    env.reset(seed=0, options={"goal": np.zeros(9)})
    plain.reset(seed=0)
    zero = env.render()
    assert zero.shape[1] == plain.render().shape[1] and zero.shape[0] > plain.render().shape[0], \
        "the goal's table is drawn under the arena"
    env.reset(seed=0, options={"goal": np.full(9, 0.5)})
    half = env.render()
    assert half.shape == zero.shape
    # The robot is where it was: only the table differs, and it does.
    top = plain.render().shape[0]
    assert np.array_equal(half[:top - 40], zero[:top - 40])
    assert (half[top:] != zero[top:]).any(), "another desired goal, another frame"
    for t in range(20):
        env.step(t % 3)
    assert env.render().shape == zero.shape, "every frame has the same size"
    with pytest.raises(goalrl.ConfigError, match="no primitive reward"):
        goalrl._goalrl.EpuckCore("open-5m", "section4", "section4", None, None, None, False, None).render(True)
