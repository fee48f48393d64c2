"""Rewards, metrics and SART from Python."""

import numpy as np
import pytest

import goalrl
from goalrl import metrics
from goalrl.rewards import Achievement, Approach, Avoidance, Compound, Maintenance
from goalrl.sart import SART


def test_the_four_equations_on_vectors_of_ones_own():
    g = [0.0, 0.0]
    far, near, at = [3.0, 0.0], [2.0, 0.0], [0.5, 0.0]
    assert Maintenance(g).reward(far, at) == 1.0  # d = 0.5 < 0.9 (Eq. 4)
    assert Maintenance(g).reward(at, far) == -1.0
    assert Approach(g).reward(far, near) == 1.0  # closer and still beyond rho (Eq. 5)
    assert Approach(g).reward(near, at) == -1.0  # closer but within rho
    assert Avoidance(g).reward(near, far) == 1.0  # farther, from beyond rho (Eq. 6)
    assert Avoidance(g).reward(at, near) == -1.0  # farther, but started within rho
    assert Achievement([1.0, 0.0]).reward(near, far) == 1.0  # E = (1, 0) (Eq. 7)
    assert Achievement([1.0, 0.0]).reward(far, near) == -1.0
    m = Maintenance(g, rho=0.3, sigma=5.0, phi=0.0)
    assert m.outcome(far, at) == (0.0, False, False)
    assert m.outcome(far, [0.1, 0.1]) == (5.0, True, True)


def test_bins_make_the_reward_read_the_learning_state():
    # 10 bins over [0, 1]: 0.46 and 0.41 both read as 0.45, the goal's bin centre.
    r = Maintenance([0.45], bins=[(0.0, 1.0, 10)], rho=0.01)
    assert r.params["on"] == "learning-state"
    assert r.reward([0.0], [0.41]) == 1.0
    assert Maintenance([0.45], rho=0.01).reward([0.0], [0.41]) == -1.0


@pytest.mark.parametrize("cls", [Maintenance, Approach, Avoidance, Achievement])
def test_batches_equal_single_calls(cls):
    rng = np.random.default_rng(3)
    r = cls(rng.normal(size=4), rho=3.0)
    prev, cur = rng.normal(size=(400, 4)), rng.normal(size=(400, 4))
    one = np.array([r.reward(p, c) for p, c in zip(prev, cur)])
    assert np.array_equal(r.batch(prev, cur), one)
    assert 0 < (one == 1.0).sum() < 400


def test_compound_rules_of_ones_own_and_the_papers():
    near_zero = Maintenance([0.0, 0.0], rho=0.5)
    near_one = Maintenance([1.0, 1.0], rho=0.5)
    c = Compound([("x0 < 0.5", near_zero), ("x0 >= 0.5", near_one)], phi=-1.0)
    assert c.reward([0, 0], [0.1, 0.1]) == 1.0
    assert c.reward([0, 0], [0.9, 0.9]) == 1.0
    assert c.reward([0, 0], [0.4, 0.9]) == -1.0
    wall = Compound("wall-following")
    assert wall.dim == 11 and wall.goal_type == "compound"
    with pytest.raises(goalrl.ConfigError, match="x9"):
        Compound([("x9 > 0", near_zero)])
    # Rules of one's own get the rule checker too: the second rule is always shadowed.
    with pytest.raises(goalrl.ConfigError, match=r"rule\[1\]"):
        Compound([("x0 >= 0", near_zero), ("x0 >= 0.5", near_one)])


def test_bad_rewards_raise_config_errors_that_are_value_errors():
    with pytest.raises(goalrl.ConfigError, match="phi"):
        Maintenance([0.0], sigma=1.0, phi=1.0)
    with pytest.raises(ValueError, match="rho"):
        Maintenance([0.0], rho=0.0)
    with pytest.raises(goalrl.ConfigError, match="goal"):
        goalrl.rewards.make("maintain-ish", [0.0])
    with pytest.raises(goalrl.ConfigError, match="shape"):
        Maintenance([0.0, 1.0]).batch(np.zeros((3, 2)), np.zeros((3, 3)))
    with pytest.raises(goalrl.ConfigError, match="9 attributes"):
        Maintenance([0.0, 1.0], space="section4")
    with pytest.raises(goalrl.ConfigError):
        Maintenance([np.nan])
    assert issubclass(goalrl.ConfigError, goalrl.GoalrlError)
    assert issubclass(goalrl.FileError, OSError)


def test_metrics_of_a_known_sequence():
    #            periods: [1 1] 0 [1] 0 [1 1 1]
    m = metrics.metrics([1, 1, 0, 1, 0, 1, 1, 1], within=[0, 1, 1, 0, 0, 0, 0, 1])
    assert (m["M1"], m["M2"], m["M3"], m["M4"]) == (2, 6, 2, 3)
    assert m["M5"] == 75.0 and m["M6"] == 25.0 and m["M7"] == 3
    assert m["consecutive_steps"] == 3 and m["periods"] == 3
    assert metrics.from_rewards([1, 1, -1, 1, -1, 1, 1, 1])["M2"] == 6
    acc = metrics.Accumulator()
    for s in [1, 1, 0, 1, 0, 1, 1, 1]:
        acc.push(bool(s))
    assert acc.result()["M4"] == 3
    s = metrics.summary([1.0, 2.0, 3.0])
    assert s["mean"] == 2.0 and s["sd"] == 1.0 and s["ci95"] == pytest.approx(4.303 / np.sqrt(3))


def test_sart_separates_two_blobs():
    rng = np.random.default_rng(0)
    a = rng.normal([0.0, 0.0], 0.02, size=(200, 2))
    b = rng.normal([1.0, 1.0], 0.02, size=(100, 2))
    x = np.vstack([a, b])
    s = SART(vigilance=0.8, ranges=[(-0.2, 1.2), (-0.2, 1.2)]).fit(x)
    assert s.centres.shape == (2, 2)
    assert sorted(s.counts.tolist()) == [100, 200]
    labels = s.assignments
    assert labels.shape == (300,) and len(set(labels[:200])) == 1 and len(set(labels[200:])) == 1
    big = int(np.argmax(s.counts))
    assert np.allclose(s.centres[big], [0.0, 0.0], atol=0.01)
    # A higher vigilance splits them further; a bad one is refused.
    assert len(SART(vigilance=0.99).fit(x).counts) > 2
    with pytest.raises(goalrl.ConfigError, match="vigilance"):
        SART(vigilance=1.5).fit(x)


def test_goal_generation_gives_two_catalogs():
    states, events = goalrl.goals.generate("small-25cm", steps=3000, vigilance=0.85, seed=3)
    assert states["kind"] == "state" and events["kind"] == "event"
    assert len(states["goal"]) >= 2
    assert all(len(g["values"]) == 9 for g in states["goal"])
    again, _ = goalrl.goals.generate("small-25cm", steps=3000, vigilance=0.85, seed=3)
    assert again == states
