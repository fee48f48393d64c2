"""Every input checked at the boundary, with a message as good as the command line's.

One table per kind of input: each case is what a user might hand the package, the exception it
must raise and words its message must hold (the argument, what is wrong, the fix). docs/PYTHON.md
("Checked inputs") lists the same cases.
"""

import json
import warnings

import gymnasium as gym
import numpy as np
import pytest

import goalrl
from goalrl import _goalrl
from goalrl.rewards import Maintenance

NOISY = {"motor": {"speed_noise_sd": 0.2}, "ir": {"noise_rel_sd": 0.05}}


# --- Gymnasium's time limit -------------------------------------------------------------------


def steps_until_truncated(env, limit=20_000):
    env.reset(seed=0)
    for t in range(1, limit + 1):
        _, _, term, trunc, _ = env.step(t % 5)
        assert not term
        if trunc:
            return t
    return None


def test_gym_make_max_episode_steps_is_the_limit():
    assert steps_until_truncated(gym.make("goalrl/Epuck-v0", max_episode_steps=5000)) == 5000
    assert steps_until_truncated(gym.make("goalrl/EpuckGoal-v0", max_episode_steps=1500)) == 1500


def test_the_registered_default_is_1000_steps_and_timelimit_owns_it():
    env = gym.make("goalrl/Epuck-v0")
    assert env.spec.max_episode_steps == 1000
    assert steps_until_truncated(env) == 1000
    assert any(isinstance(w, gym.wrappers.TimeLimit) for w in _wrappers(env))


def test_an_env_made_directly_never_truncates():
    assert steps_until_truncated(goalrl.EpuckEnv(), limit=2500) is None


def test_max_episode_steps_on_the_env_itself_points_at_timelimit():
    with pytest.raises(goalrl.ConfigError, match=r"max_episode_steps: .*TimeLimit.*fix: gym.make"):
        goalrl.EpuckEnv(max_episode_steps=5)


def test_make_vec_passes_the_limit_to_the_vector_env():
    v = gym.make_vec("goalrl/Epuck-v0", num_envs=3, vectorization_mode="vector_entry_point", max_episode_steps=7)
    assert v.max_episode_steps == 7
    assert gym.make_vec("goalrl/Epuck-v0", num_envs=2, vectorization_mode="vector_entry_point").max_episode_steps == 1000


def _wrappers(env):
    while isinstance(env, gym.Wrapper):
        yield env
        env = env.env


# --- Actions ----------------------------------------------------------------------------------

BAD_ACTIONS = [
    (1.5, "action: 1.5 is not an integer; fix: give an integer in 0..4"),
    (1.9, "action: 1.9 is not an integer"),
    (2.0, "action: 2.0 is a float"),
    (np.float64(3.0), "action: 3.0 is a float"),
    (True, "action: True is a bool, not an action"),
    (np.bool_(False), "action: False is a bool"),
    (np.array([1, 2]), "action: has shape (2,), one action is a single integer"),
    (np.array(1.0), "action: 1.0 is an array of float64"),
    ("1", "action: '1' (str) is not an integer"),
    (None, "action: None (NoneType) is not an integer"),
    (5, "action: 5 is out of range; fix: give an integer in 0..4 (0 left+"),
    (-1, "action: -1 is out of range"),
    (np.int64(7), "action: 7 is out of range"),
]


@pytest.mark.parametrize("action,message", BAD_ACTIONS, ids=[repr(a) for a, _ in BAD_ACTIONS])
def test_a_bad_action_is_refused(action, message):
    env = goalrl.EpuckEnv()
    env.reset(seed=0)
    with pytest.raises(goalrl.ConfigError) as e:
        env.step(action)
    assert message in str(e.value)
    assert "np.int64" not in str(e.value) and "np.float64" not in str(e.value)


@pytest.mark.parametrize("action", [0, 4, np.int64(2), np.int32(1), np.uint8(3), np.array(2)])
def test_integer_actions_of_every_kind_are_taken(action):
    env = goalrl.EpuckEnv()
    env.reset(seed=0)
    env.step(action)


def test_stepping_before_reset_is_refused_as_gymnasium_refuses_it():
    for env in (goalrl.EpuckEnv(), goalrl.EpuckGoalEnv()):
        with pytest.raises(goalrl.errors.ResetNeeded, match=r"step: called before reset\(\); fix: call env.reset"):
            env.step(0)
        with pytest.raises(gym.error.ResetNeeded):
            env.step(0)
    v = goalrl.EpuckVectorEnv(3)
    with pytest.raises(goalrl.errors.ResetNeeded, match="called before reset"):
        v.step(np.zeros(3, dtype=np.int64))


BAD_VECTOR_ACTIONS = [
    (np.array([0, 1, 2.5, 0]), "actions: are floats (float64)"),
    (np.array([0, 1, 2, 3], dtype=np.float32), "actions: are floats (float32)"),
    (np.array([True, False, True, False]), "actions: are booleans"),
    (np.array([0, 1, 2]), "actions: have shape (3,); fix: give one action per sub-environment, shape (4,)"),
    (np.zeros((4, 1), dtype=np.int64), "actions: have shape (4, 1)"),
    (np.array([0, 1, 7, 9]), "actions[2]: 7 is out of range (2 of 4 are); fix: give integers in 0..4"),
    (np.array([0, -1, 0, 0]), "actions[1]: -1 is out of range"),
    (["a", "b", "c", "d"], "actions: of type <U1 are not integers"),
]


@pytest.mark.parametrize("actions,message", BAD_VECTOR_ACTIONS, ids=[m[:30] for _, m in BAD_VECTOR_ACTIONS])
def test_a_bad_batch_of_actions_is_refused(actions, message):
    v = goalrl.EpuckVectorEnv(4)
    v.reset(seed=0)
    with pytest.raises(goalrl.ConfigError) as e:
        v.step(actions)
    assert message in str(e.value)


# --- Goals ------------------------------------------------------------------------------------

NAN9 = [float("nan")] * 9


@pytest.mark.parametrize("goal,message", [
    (NAN9, "value 0 is NaN; fix: give finite numbers"),
    ([0.0] * 8 + [float("inf")], "value 8 is inf"),
    ([100.0] + [0.0] * 8, "value 0 is 100.0, outside the goal space's [-6.28, 6.28]"),
    ([0.0] * 8, "has 8 values for the 9 attributes of `section4`; fix:"),
])
def test_a_bad_goal_is_refused_at_construction(goal, message):
    with pytest.raises(goalrl.ConfigError) as e:
        goalrl.EpuckGoalEnv(goal=goal)
    assert message in str(e.value)


def test_a_goal_out_of_range_for_the_plain_env_too():
    with pytest.raises(goalrl.ConfigError, match=r"goal: value 3 is 2.0, outside the goal space's \[0.0, 1.0\]"):
        goalrl.EpuckEnv(goal=[0.0, 0.0, 0.0, 2.0, 0, 0, 0, 0, 0])


@pytest.mark.parametrize("options,message", [
    ({"goal": NAN9}, "options['goal']: value 0 is NaN; fix: give finite numbers"),
    ({"goal": [0.0] * 3}, "options['goal']: has shape (3,); fix: give 9 values"),
    ({"goal": [0.0, 0.0, 9.0] + [0.0] * 6}, "options['goal']: value 2 is 9.0, outside the goal space's"),
    ({"goal": "G1"}, "options['goal']: 'G1' is not a list of numbers"),
    ({"gaol": [0.0] * 9}, "options: 'gaol' is not an option of EpuckGoalEnv.reset (its options: 'goal')"),
])
def test_a_bad_goal_is_refused_at_reset(options, message):
    env = goalrl.EpuckGoalEnv()
    with pytest.raises(goalrl.ConfigError) as e:
        env.reset(seed=0, options=options)
    assert message in str(e.value)


def test_the_plain_env_takes_no_reset_options():
    with pytest.raises(goalrl.ConfigError, match="options: 'goal' is not an option of EpuckEnv.reset"):
        goalrl.EpuckEnv().reset(options={"goal": [0.0] * 9})


def _goal_env(goal_type="approach"):
    env = goalrl.EpuckGoalEnv(goal_type=goal_type)
    env.reset(seed=0)
    return env


@pytest.mark.parametrize("args,message", [
    ((np.zeros((3, 9)), np.zeros((4, 9)), {"prev_achieved_goal": np.zeros((3, 9))}),
     "desired_goal: has shape (4, 9) but achieved_goal has 3 rows; fix: give (3, 9), or (9,) for one goal for all"),
    ((np.zeros((3, 9)), np.full(9, np.nan), {"prev_achieved_goal": np.zeros((3, 9))}),
     "desired_goal: value 0 is NaN"),
    ((np.zeros((2, 9)), np.array([[0.0] * 9, [0.0] * 8 + [np.inf]]), {"prev_achieved_goal": np.zeros((2, 9))}),
     "desired_goal[1]: value 8 is inf"),
    ((np.zeros((2, 9)), np.full((2, 9), 50.0), {"prev_achieved_goal": np.zeros((2, 9))}),
     "desired_goal[0]: value 0 is 50.0, outside the goal space's"),
    ((np.zeros((3, 8)), np.zeros(9), {}), "achieved_goal: has shape (3, 8); fix: give an array of shape (B, 9)"),
    ((np.full((1, 9), np.nan), np.zeros(9), {"prev_achieved_goal": np.zeros(9)}), "achieved_goal[0]: value 0 is NaN"),
    ((np.zeros(9), np.zeros((2, 9)), {"prev_achieved_goal": np.zeros(9)}),
     "desired_goal: has shape (2, 9) for one achieved goal"),
    ((np.zeros((3, 9)), np.zeros(9), [{"prev_achieved_goal": np.zeros(9)}] * 2),
     "info: has 2 dicts for 3 achieved goals; fix: one info per row"),
    ((np.zeros((3, 9)), np.zeros(9), {"prev_achieved_goal": np.zeros((2, 9))}),
     "info['prev_achieved_goal']: has shape (2, 9), the achieved goals (3, 9); fix:"),
    ((np.zeros((3, 9)), np.zeros(9), {}), "info: has no 'prev_achieved_goal'; fix: pass the step's info"),
])
def test_compute_reward_checks_its_batch(args, message):
    with pytest.raises(goalrl.ConfigError) as e:
        _goal_env().compute_reward(*args)
    assert message in str(e.value)
    assert "broadcast" not in str(e.value)


def test_the_reward_functions_check_their_batches():
    r = Maintenance([0.0, 0.0])
    with pytest.raises(goalrl.ConfigError, match=r"prev and cur: have different numbers of rows \(prev 3, cur 4\); fix"):
        r.batch(np.zeros((3, 2)), np.zeros((4, 2)))
    with pytest.raises(goalrl.ConfigError, match=r"prev: has shape \(3,\); fix: give \(2,\)"):
        r.reward([0.0, 0.0, 0.0], [0.0, 0.0])
    with pytest.raises(goalrl.ConfigError, match=r"prev, cur and goals: have different numbers of rows"):
        r.relabelled(np.zeros((3, 2)), np.zeros((3, 2)), np.zeros((2, 2)))
    with pytest.raises(goalrl.ConfigError, match=r"goals\[1\]: value 0 is NaN; fix: give finite numbers"):
        r.relabelled(np.zeros((2, 2)), np.zeros((2, 2)), np.array([[0.0, 0.0], [np.nan, 0.0]]))
    with pytest.raises(goalrl.ConfigError, match=r"cur: 'x' is not an array of numbers"):
        r.batch(np.zeros((1, 2)), "x")


# --- Messages as good as the command line's ---------------------------------------------------

MISSPELT = [
    (lambda: goalrl.run("table1-maintanence", quick=True),
     "unknown experiment `table1-maintanence`: did you mean `table1-maintenance`?"),
    (lambda: goalrl.EpuckEnv(arena="open5m"), "unknown arena `open5m`: did you mean `open-5m`?"),
    (lambda: goalrl.EpuckEnv(space="section44"), "unknown state space `section44`: did you mean `section4`?"),
    (lambda: goalrl.EpuckEnv(actions="section55"), "is not a known action set (did you mean `section5`?)"),
    (lambda: goalrl.goals.load_catalog("paper-tabel1"), "unknown catalog `paper-tabel1`: did you mean `paper-table1`?"),
    (lambda: goalrl.rewards.Compound("wall-folowing"), "unknown rule set `wall-folowing`: did you mean `wall-following`?"),
    (lambda: goalrl.rewards.make("maintenence", [1.0]), "did you mean 'maintenance'?"),
]


@pytest.mark.parametrize("call,message", MISSPELT, ids=[m.split("`")[1] if "`" in m else m for _, m in MISSPELT])
def test_a_misspelt_builtin_gets_the_command_lines_suggestion(call, message):
    with pytest.raises(goalrl.ConfigError) as e:
        call()
    assert message in str(e.value)


UNKNOWN_FIELDS = [
    (lambda: goalrl.run({"trails": 2}), "unknown field `trails`", "did you mean `trials`?", "steps, seed"),
    (lambda: goalrl.EpuckEnv(space={"name": "x", "atributes": []}), "space: unknown field `atributes`",
     "did you mean `attributes`?", "name, attributes"),
    (lambda: goalrl.EpuckEnv(motor={"kind": "first-order", "tua": 0.1}), "motor: unknown field `tua`",
     "did you mean `tau`?", "(the fields here: tau)"),
    (lambda: goalrl.EpuckEnv(actions={"kind": "wheel-increments", "delt": 1.0}), "actions: unknown field `delt`",
     "did you mean `delta`?", "delta, limit"),
    (lambda: goalrl.EpuckEnv(robot={"motr": {}}), "robot: unknown field `motr`", "did you mean `motor`?",
     "body_radius, wheel_radius, axle_length, dt, motor, ir, ground_mounts"),
    (lambda: goalrl.EpuckEnv(motor={"kind": "first-ordr"}), "motor: unknown value `first-ordr`",
     "did you mean `first-order`?", "instantaneous"),
    (lambda: goalrl.goals.generate(steps=10, vigilance=0.9, motor={"kind": "first-order", "tau": 0.1, "x": 1}),
     "motor: unknown field `x`", "fix:", ""),
]


@pytest.mark.parametrize("call,problem,suggestion,listed", UNKNOWN_FIELDS,
                         ids=[p.split("`")[1] for _, p, _, _ in UNKNOWN_FIELDS])
def test_an_unknown_field_names_the_closest_and_lists_them_all(call, problem, suggestion, listed):
    with pytest.raises(goalrl.ConfigError) as e:
        call()
    m = str(e.value)
    assert problem in m and suggestion in m and listed in m and "fix:" in m
    assert "…" not in m, "the list is not cut"


def test_none_in_a_dict_is_named_as_none_and_a_field_called_unit_is_just_unknown():
    with pytest.raises(goalrl.ConfigError, match="motor: has a None value .*fix: leave the key out"):
        goalrl.EpuckEnv(motor={"kind": "first-order", "tau": None})
    with pytest.raises(goalrl.ConfigError, match="<dict>: has a None value, and a TOML file has no null"):
        goalrl.run({"id": "x", "trials": None})
    with pytest.raises(goalrl.ConfigError, match="space: unknown field `unit`; fix: "):
        goalrl.EpuckEnv(space={"name": "x", "unit": 1, "attributes": []})


def test_messages_show_plain_numbers_not_numpy_reprs():
    with pytest.raises(goalrl.ConfigError) as e:
        goalrl.GoalTypeReward(gym.make("CartPole-v1"), "maintenance", goal=[0.0], components=np.array([7]))
    assert "components: [7] outside the observation's 4 values; fix: give indices in 0..3" in str(e.value)
    with pytest.raises(goalrl.ConfigError) as e:
        goalrl.EpuckVectorEnv(np.int64(0))
    assert str(e.value).startswith("num_envs: 0;")
    with pytest.raises(goalrl.ConfigError) as e:
        goalrl.rewards.Maintenance([0.0], rho=np.array([0.5, 0.6]))
    assert "rho: [0.5, 0.6] is not a number" in str(e.value)


# --- Vector env: seeds and threads ------------------------------------------------------------


def walk(env, seed, actions):
    env.reset(seed=seed)
    return np.array([env.step(int(a))[0] for a in actions])


def vector_walk(v, seed, actions):
    v.reset(seed=seed)
    return np.stack([v.step(np.full(v.num_envs, a, dtype=np.int64))[0] for a in actions], axis=1)


def test_a_list_of_seeds_gives_each_sub_env_its_own():
    actions = np.random.default_rng(1).integers(5, size=40)
    seeds = [11, 22, 33, 44]
    v = goalrl.EpuckVectorEnv(4, robot=NOISY, max_episode_steps=10_000)
    got = vector_walk(v, seeds, actions)
    single = goalrl.EpuckEnv(robot=NOISY)
    for i, s in enumerate(seeds):
        assert np.array_equal(got[i], walk(single, s, actions)), f"sub-env {i} is EpuckEnv.reset(seed={s})"
    assert not np.array_equal(got[0], got[1]), "different seeds, different noise"
    # One int seed s is [s, s + 1, ...], as in Gymnasium's SyncVectorEnv.
    got = vector_walk(v, 7, actions)
    for i in range(4):
        assert np.array_equal(got[i], walk(single, 7 + i, actions))
    # None entries are drawn; the others still honoured.
    got = vector_walk(v, [None, 22, None, 44], actions)
    assert np.array_equal(got[1], walk(single, 22, actions)) and np.array_equal(got[3], walk(single, 44, actions))


@pytest.mark.parametrize("seed,message", [
    ([1, 2], "seed: 2 seeds for 4 sub-environments"),
    ([1, 2, -3, 4], "seed[2]: -3; fix: give a non-negative int or None"),
    ([1, 2, 3.5, 4], "seed[2]: 3.5"),
    ("x", "seed: 'x'; fix: give an int"),
])
def test_bad_vector_seeds_are_refused(seed, message):
    with pytest.raises(goalrl.ConfigError) as e:
        goalrl.EpuckVectorEnv(4).reset(seed=seed)
    assert message in str(e.value)


def test_many_envs_step_on_threads_with_the_same_results():
    # 1,100 sub-environments step on threads (PARALLEL_FROM = 1,024), 8 on the calling thread.
    actions = np.random.default_rng(2).integers(5, size=25)
    seeds = list(range(100, 1200))
    big = vector_walk(goalrl.EpuckVectorEnv(1100, robot=NOISY), seeds, actions)
    small = vector_walk(goalrl.EpuckVectorEnv(8, robot=NOISY), seeds[:8], actions)
    assert np.array_equal(big[:8], small)
    last = vector_walk(goalrl.EpuckVectorEnv(1, robot=NOISY), seeds[-1:], actions)
    assert np.array_equal(big[-1:], last)


def test_threads_is_deprecated():
    with pytest.warns(DeprecationWarning, match="threads=.*ignored"):
        goalrl.EpuckVectorEnv(4, threads=True)


# --- The binding takes Python objects, not JSON text ------------------------------------------


def test_the_native_module_takes_dicts_and_refuses_json_text():
    params = {"rho": 0.9, "sigma": 1.0, "phi": -1.0}
    space = {"name": "v", "attributes": [{"name": "x0", "binning": {"kind": "uniform", "min": -1, "max": 1, "bins": 1}}]}
    r = _goalrl.Reward.primitive("maintenance", [0.0], params, space)
    assert r.params["rho"] == 0.9 and r.params["distance"] == {"kind": "euclidean"}
    with pytest.raises(goalrl.ConfigError, match="reward parameters"):
        _goalrl.Reward.primitive("maintenance", [0.0], json.dumps(params), space)
    catalog, cat_space = _goalrl.load_catalog("paper-table1")
    assert isinstance(catalog, dict) and catalog["goal"][0]["id"] == "G1" and isinstance(cat_space, dict)
    assert _goalrl.state_space("section5")["attributes"][0]["name"]


def test_results_are_python_objects_equal_to_the_json_text():
    res = goalrl.run("table1-maintenance", trials=2, steps=300)
    assert res.to_dict() == json.loads(res.to_json())
    assert isinstance(res["experiments"], list)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert res.rows()[0]["experiment"] == "table1-maintenance"


# --- Parameters named as Python passes them ---------------------------------------------------


def test_a_parameter_error_names_the_keyword_not_a_flag():
    # The library names the parameter; the command line says `--steps`, Python `steps=`.
    with pytest.raises(goalrl.ConfigError) as e:
        goalrl.run("table1-maintenance", steps=10**15)
    assert str(e.value).startswith("steps=: is 1000000000000000, more than") and "--" not in str(e.value)
    with pytest.raises(goalrl.ConfigError) as e:
        goalrl.goals.generate(steps=20_000, vigilance=1.0)
    m = str(e.value)
    assert m.startswith("vigilance=1: the maintenance clustering made more than 2000 clusters") and "--" not in m, m


# --- State spaces of one's own, as the experiment files write them (docs/DEFINITIONS.md) -----------

def _space(kind_fields, name="mine"):
    wheels = [{"name": n, "binning": dict(kind_fields)} for n in ("wR", "wL")]
    theta = [{"name": "theta", "angle": True, "binning": dict(kind_fields)}]
    sensors = [{"name": s, "binning": {"kind": "binary"}} for s in ("sL", "sR", "sFL", "sFR", "sRL", "sRR")]
    return {"name": name, "attributes": wheels + theta + sensors}


def test_a_space_of_ones_own_is_read_as_the_files_read_it(tmp_path):
    centred = _space({"kind": "centred", "min": "-pi", "max": "pi", "values": 9})
    s = _goalrl.state_space(centred)
    assert s["attributes"][0]["binning"] == {"kind": "centred", "min": -np.pi, "max": np.pi, "values": 9}
    env = goalrl.EpuckEnv(space=centred, goal=[0.0] * 9)
    obs, _ = env.reset(seed=1)
    assert obs.shape == (9,)
    # The same space from a file, by path or pathlib.Path; the preset's file reads back equal.
    f = tmp_path / "fine.toml"
    lines = ['name = "fine"']
    for a in ("wR", "wL", "theta"):
        lines += ["[[attributes]]", f'name = "{a}"', 'binning = { kind = "uniform", min = "-pi", max = "pi", bins = 17 }']
    for a in ("sL", "sR", "sFL", "sFR", "sRL", "sRR"):
        lines += ["[[attributes]]", f'name = "{a}"', 'binning = { kind = "binary" }']
    f.write_text("\n".join(lines) + "\n")
    for arg in (str(f), f):
        fine = _goalrl.state_space(arg)
        assert fine["name"] == "fine" and fine["attributes"][2]["binning"]["bins"] == 17
    goalrl.EpuckEnv(space=f, goal=[0.0] * 9).reset(seed=2)


@pytest.mark.parametrize("binning,message", [
    ({"kind": "edges", "edges": [0, 0]}, "space: field `attributes[0] (wR).binning.edges[1]` is 0 after 0"),
    ({"kind": "centred", "min": 0, "max": 1, "values": 1}, "space: field `attributes[0] (wR).binning.values` is 1"),
    ({"kind": "uniform", "min": "tau", "max": 1, "bins": 2}, "`tau` is not a number"),
])
def test_a_bad_binning_is_refused_as_the_command_line_refuses_it(binning, message):
    with pytest.raises(goalrl.ConfigError) as e:
        goalrl.EpuckEnv(space=_space(binning), goal=[0.0] * 9)
    assert message in str(e.value) and "fix:" in str(e.value)
