"""Sweeps from Python, locally: the command line's results.json byte for byte, from a file or
a dict, resumed from a journal; bad sweeps refused before any work."""

import json
import subprocess

import pytest

import goalrl

SWEEP = """id = "py-sweep"
base = "table2-approach"
[set]
trials = 2
steps = 1000
only = ["G1", "G2"]
[grid]
learner.alpha = [0.1, 0.5]
seed = [1, 2]
"""

AS_DICT = {
    "id": "py-sweep",
    "base": "table2-approach",
    "set": {"trials": 2, "steps": 1000, "only": ["G1", "G2"]},
    "grid": {"learner": {"alpha": [0.1, 0.5]}, "seed": [1, 2]},
}


@pytest.fixture
def spec(tmp_path):
    p = tmp_path / "sweep.toml"
    p.write_text(SWEEP)
    return p


def cli_results(cli, spec, out, *extra):
    subprocess.run([str(cli), "sweep", str(spec), "--out", str(out), *extra], check=True, capture_output=True)
    return (out / "results.json").read_text()


def test_a_local_sweep_equals_the_command_lines(spec, tmp_path, cli):
    expected = cli_results(cli, spec, tmp_path / "out", "--threads", "2")
    got = goalrl.sweep(spec, threads=1)
    assert got.to_json() == expected
    assert goalrl.sweep(AS_DICT).to_json() == expected
    sw = got["sweep"]
    assert [a["field"] for a in sw["axes"]] == ["learner.alpha", "seed"]
    assert [p["experiment"] for p in sw["points"]] == [f"py-sweep-{i}" for i in range(1, 5)]
    assert sw["points"][2]["coords"] == {"learner.alpha": 0.5, "seed": 1}
    # Summary lines: 2 alpha values + 2 seeds, times 2 rows.
    assert len(sw["summary"]) == 8
    assert {(x["field"], x["row"]) for x in sw["summary"]} == {
        (f, r) for f in ("learner.alpha", "seed") for r in ("G1", "G2")}


def test_a_journal_keeps_the_trials_and_a_second_call_resumes(spec, tmp_path):
    journal = tmp_path / "journal.jsonl"
    first = goalrl.sweep(spec, journal=journal)
    lines = journal.read_text().splitlines()
    assert len(lines) == 4 * 2 * 2 * 2, "points x rows x (learner, baseline) x trials"
    plan = goalrl._goalrl.SweepPlan(str(spec), None, None, None, False, str(journal))
    # 4 points x 2 rows of learner chains, and one shared baseline walk per seed (2).
    assert plan.pending() == [] and plan.jobs == 10
    again = goalrl.sweep(spec, journal=journal)
    assert again.to_json() == first.to_json()
    assert journal.read_text().splitlines() == lines, "nothing run or written twice"


def test_bad_sweeps_are_refused_before_any_work(spec, tmp_path):
    journal = tmp_path / "j.jsonl"
    with pytest.raises(goalrl.ConfigError, match=r"point 1: learner.alpah = 0.1"):
        goalrl.sweep({**AS_DICT, "grid": {"learner": {"alpah": [0.1]}}}, journal=journal)
    assert not journal.exists()
    with pytest.raises(goalrl.ConfigError, match="backend"):
        goalrl.sweep(spec, backend="spark")
    with pytest.raises(goalrl.ConfigError, match="for backend='ray'"):
        goalrl.sweep(spec, address="127.0.0.1:1")
    with pytest.raises(ValueError, match="grid.seed"):
        goalrl.sweep({**AS_DICT, "grid": {"seed": 3}})
    with pytest.raises(goalrl.FileError):
        goalrl.sweep(tmp_path / "missing.toml")


def test_a_worker_refuses_a_sweep_other_than_the_drivers(spec):
    plan = goalrl._goalrl.SweepPlan(str(spec), None, None, None, False, None)
    text, origin, base, trials, steps, quick, fingerprint, build = plan.worker_args()
    assert build == goalrl._goalrl.build_id()
    lines = goalrl._goalrl.run_sweep_batch(text, origin, base, trials, steps, quick, fingerprint, build, [0, 5])
    assert len(lines.splitlines()) == 4, "two jobs of two trials"
    other = text.replace("steps = 1000", "steps = 900")
    with pytest.raises(goalrl.ConfigError, match="fingerprint"):
        goalrl._goalrl.run_sweep_batch(other, origin, base, trials, steps, quick, fingerprint, build, [0])
    with pytest.raises(goalrl.ConfigError, match="build 0000000000000000"):
        goalrl._goalrl.run_sweep_batch(text, origin, base, trials, steps, quick, fingerprint, "0" * 16, [0])
    json.loads(lines.splitlines()[0])  # journal lines are JSON


def test_one_driver_per_journal(spec, tmp_path):
    fcntl = pytest.importorskip("fcntl")
    journal = tmp_path / "journal.jsonl"
    with open(str(journal) + ".lock", "a+") as held:
        fcntl.flock(held, fcntl.LOCK_EX | fcntl.LOCK_NB)
        with pytest.raises(goalrl.GoalrlError, match="another sweep is using it"):
            goalrl.sweep(spec, journal=journal)
    assert goalrl.sweep(spec, journal=journal)["sweep"]["id"] == "py-sweep"


def test_the_ray_driver_refuses_a_sweep_compiled_otherwise_than_by_the_command_line(spec, tmp_path, capsys):
    from goalrl.sweeps import main

    journal = tmp_path / "journal.jsonl"
    code = main(["--journal", str(journal), "--expect-fingerprint", "0" * 16, str(spec)])
    assert code == 2
    assert "it read other files" in capsys.readouterr().err
    assert journal.read_text() == "", "nothing run"
    code = main(["--journal", str(journal), "--expect-build", "0" * 16, str(spec)])
    assert code == 2
    assert "the command line build 0000000000000000" in capsys.readouterr().err


def test_ray_arguments_and_journal_folders_are_checked_before_any_work(spec, tmp_path):
    journal = tmp_path / "jb.jsonl"
    with pytest.raises(goalrl.ConfigError, match="batch: 0"):
        goalrl.sweep(spec, backend="ray", batch=0, journal=journal)
    with pytest.raises(goalrl.ConfigError, match="max_retries: -5"):
        goalrl.sweep(spec, max_retries=-5, journal=journal)
    assert not journal.exists() and not (tmp_path / "jb.jsonl.lock").exists()
    with pytest.raises(goalrl.FileError, match="cannot create its lock file"):
        goalrl.sweep(spec, journal=tmp_path / "missing" / "j.jsonl")


def test_a_journal_that_is_not_a_regular_file_is_refused_before_its_lock(spec, tmp_path):
    # Issue 24, item 3: journal="/dev/zero" read 4 GB and created /dev/zero.lock.
    import os
    with pytest.raises(goalrl.FileError, match="not a regular file"):
        goalrl.sweep(spec, journal="/dev/zero")
    assert not os.path.exists("/dev/zero.lock")
    fifo = tmp_path / "fifo.jsonl"
    os.mkfifo(fifo)
    with pytest.raises(goalrl.FileError, match="FIFO"):
        goalrl.sweep(spec, journal=fifo)
    with pytest.raises(goalrl.FileError, match="a folder"):
        goalrl.sweep(spec, journal=tmp_path)
    assert not (tmp_path / "fifo.jsonl.lock").exists()


def test_the_command_line_and_python_do_not_share_a_journal_at_once(spec, tmp_path, cli):
    fcntl = pytest.importorskip("fcntl")
    out = tmp_path / "out"
    out.mkdir()
    with open(out / "journal.jsonl.lock", "a+") as held:
        fcntl.flock(held, fcntl.LOCK_EX | fcntl.LOCK_NB)
        r = subprocess.run([str(cli), "sweep", str(spec), "--out", str(out)], capture_output=True, text=True)
    assert r.returncode == 2 and "its journal is in use by another process" in r.stderr, r.stderr
