"""The native vector environment: the same numbers as single environments, next-step autoreset."""

import numpy as np
import pytest

import goalrl
from gymnasium.vector import AutoresetMode


def test_the_vector_env_steps_like_single_envs_and_autoresets_on_the_next_step():
    n, limit = 5, 7
    venv = goalrl.EpuckVectorEnv(n, arena="obstacles", max_episode_steps=limit)
    assert venv.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    obs, _ = venv.reset(seed=3)
    singles = [goalrl.EpuckEnv(arena="obstacles") for _ in range(n)]
    s_obs = np.array([e.reset(seed=0)[0] for e in singles])
    assert np.array_equal(obs, s_obs), "every episode starts at the start pose"
    rng = np.random.default_rng(0)
    for t in range(3 * limit):
        a = rng.integers(5, size=n)
        obs, r, term, trunc, info = venv.step(a)
        if t % (limit + 1) == limit:
            # The step after truncation: reset, reward 0, not done, action ignored.
            assert np.array_equal(obs, s_obs) and (r == 0).all() and not trunc.any()
            assert not info["_success"].any()
            for e in singles:
                e.reset(seed=0)
            continue
        expect = [e.step(int(ai)) for e, ai in zip(singles, a)]
        assert np.array_equal(obs, np.array([x[0] for x in expect]))
        assert np.array_equal(r, np.array([x[1] for x in expect]))
        assert not any(x[3] for x in expect), "a single env never truncates: TimeLimit does"
        assert (trunc == (t % (limit + 1) == limit - 1)).all()
        assert not term.any()


def test_spaces_are_batched():
    v = goalrl.EpuckVectorEnv(8)
    assert v.observation_space.shape == (8, 9)
    assert v.action_space.shape == (8,)
    obs, _ = v.reset(seed=0)
    assert v.observation_space.contains(obs)


def test_too_many_envs_are_refused_before_any_allocation():
    # Issue 24, item 4: VecCore(10**7, ...) tried to allocate 14 GB and the interpreter died.
    with pytest.raises(goalrl.ConfigError, match="at most 65536"):
        goalrl.EpuckVectorEnv(num_envs=10**7)
