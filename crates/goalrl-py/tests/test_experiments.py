"""Experiments from Python give the command line's results, byte for byte."""

import json
import subprocess

import pytest

import goalrl

TINY = {
    "id": "tiny",
    "title": "Two approach goals, briefly",
    "arena": "small-25cm",
    "goals": "paper-table1",
    "reward": "approach",
    "only": ["G1", "G2"],
    "trials": 2,
    "steps": 800,
    "seed": 7,
    "metrics": ["M2", "M5"],
}

TOML = """id = "tiny"
title = "Two approach goals, briefly"
arena = "small-25cm"
goals = "paper-table1"
reward = "approach"
only = ["G1", "G2"]
trials = 2
steps = 800
seed = 7
metrics = ["M2", "M5"]
"""


def test_a_short_dyna_q_run_equals_the_command_lines(tmp_path, cli):
    f = tmp_path / "tiny.toml"
    f.write_text(TOML)
    out = tmp_path / "out"
    subprocess.run([str(cli), "run", str(f), "--out", str(out), "--threads", "2"], check=True,
                   capture_output=True)
    expected = (out / "results.json").read_text()
    got = goalrl.run(f, threads=1)
    assert got.to_json() == expected
    assert got.to_dict() == json.loads(expected)
    # The same experiment as a dict.
    assert goalrl.run(TINY).to_dict() == json.loads(expected)


def test_results_have_the_schema_and_a_table_form():
    r = goalrl.run(TINY, steps=400)
    assert r["version"] == 1 and r["config"]["steps"] == 400
    (e,) = r["experiments"]
    assert [g["goal"] for g in e["goals"]] == ["G1", "G2"]
    rows = r.rows()
    assert {x["metric"] for x in rows} >= {"M2", "M5"}
    df = r.to_pandas()
    assert len(df) == len(rows) and set(df["goal"]) == {"G1", "G2"}
    m2 = df[(df.goal == "G1") & (df.metric == "M2")]["mean"].item()
    assert m2 == e["goals"][0]["metrics"]["M2"]["mean"]


def test_bad_experiments_are_refused_before_any_trial():
    with pytest.raises(goalrl.ConfigError, match="reward"):
        goalrl.run({**TINY, "reward": "approachh"})
    with pytest.raises(goalrl.ConfigError, match="trials"):
        goalrl.run({**TINY, "trials": 10**9})
    with pytest.raises(goalrl.FileError, match="table1-maintenance"):
        goalrl.run("no-such-experiment")
    with pytest.raises(goalrl.ConfigError):
        goalrl.run([])
    with pytest.raises(goalrl.ConfigError, match="threads"):
        goalrl.run(TINY, threads=10**6)
    assert "table1-maintenance" in goalrl.builtin_experiments()


def test_the_trials_run_without_the_gil():
    import threading
    import time

    def spin(seconds):
        n, end = 0, time.perf_counter() + seconds
        while time.perf_counter() < end:
            n += 1
        return n

    solo = spin(0.1) / 0.1  # Python loop iterations per second with the GIL to itself
    done = threading.Event()
    took = []

    def work():
        t0 = time.perf_counter()
        goalrl.run({**TINY, "steps": 6000}, threads=1)
        took.append(time.perf_counter() - t0)
        done.set()

    t = threading.Thread(target=work)
    t.start()
    ticks = 0
    while not done.is_set():
        ticks += 1
        if ticks % 1000 == 0:
            time.perf_counter()
    t.join()
    # Measured: a native call holding the GIL (sorted() of 2 M floats) lets this loop reach about
    # 0.03 of its solo rate, goalrl.run about 0.45, even on a loaded machine.
    assert ticks > 0.1 * solo * took[0], (ticks, solo, took)


# The report's lines that describe the run itself (when, how long, on what, which call) differ
# between any two runs; everything else in a report is a function of the results.
_RUN_DETAIL = tuple(f for k in ("command", "date", "wall time", "machine", "threads")
                    for f in (f"- **{k}**:", f'<th class="text">{k}</th>'))


def _report_lines(path):
    return [line for line in path.read_text().splitlines() if not any(d in line for d in _RUN_DETAIL)]


def test_run_with_out_writes_the_command_lines_folder(tmp_path, cli):
    f = tmp_path / "tiny.toml"
    f.write_text(TOML + '\n[[figure]]\nid = "path"\nkind = "trajectory"\nrow = "G1"\n')
    by_cli, by_py = tmp_path / "cli", tmp_path / "py"
    subprocess.run([str(cli), "run", str(f), "--out", str(by_cli)], check=True, capture_output=True)
    r = goalrl.run(f, out=by_py)
    files = sorted(p.relative_to(by_cli).as_posix() for p in by_cli.rglob("*") if p.is_file())
    assert sorted(p.relative_to(by_py).as_posix() for p in by_py.rglob("*") if p.is_file()) == files
    assert {"results.json", "report.md", "report.html", "timing.json", "journal.jsonl",
            "tables/tiny.csv", "figures/tiny/path.svg", "figures/tiny/path.png"} <= set(files)
    for name in files:
        if name in ("report.md", "report.html"):
            assert _report_lines(by_py / name) == _report_lines(by_cli / name), name
        elif name not in ("timing.json", ".lock", "journal.jsonl"):
            assert (by_py / name).read_bytes() == (by_cli / name).read_bytes(), name
    assert r.to_json() == (by_cli / "results.json").read_text()
    # The run details name the call that made the report.
    assert "goalrl.run(" in (by_py / "report.md").read_text()


def test_run_with_out_resumes_refuses_another_configuration_and_a_held_folder(tmp_path):
    out = tmp_path / "out"
    first = goalrl.run(TINY, out=out)
    # Again: every trial from the journal, the same results.
    assert goalrl.run(TINY, out=out).to_json() == first.to_json()
    # Another budget in the same folder: refused before any work, named as Python's out=.
    with pytest.raises(goalrl.ConfigError, match=r"^out=.*holds the results of another run.*`force`"):
        goalrl.run(TINY, steps=400, out=out)
    assert goalrl.run(TINY, steps=400, out=out, force=True)["config"]["steps"] == 400
    # A folder locked by another run (the command line's lock, the library's): refused.
    from goalrl import _goalrl
    held = _goalrl.lock_file(str(out / ".lock"))
    assert held is not None
    try:
        with pytest.raises(goalrl.ConfigError, match=r"^out=.*is in use by another goalrl run"):
            goalrl.run(TINY, steps=400, out=out)
    finally:
        held.release()
    with pytest.raises(goalrl.ConfigError, match="force=1"):
        goalrl.run(TINY, out=out, force=1)
