"""The Ray backend on a real cluster (./test.sh starts one on loopback: .ci/with-ray-cluster):
the same results.json as a local run, from Python and from the command line; a worker killed
mid-task is retried with nothing lost or duplicated; a driver killed mid-sweep resumes."""

import os
import pathlib
import signal
import subprocess
import sys
import time

import pytest

import goalrl

pytestmark = pytest.mark.ray

SMALL = """id = "ray-small"
base = "table2-approach"
[set]
trials = 2
steps = 1000
only = ["G1", "G2"]
[grid]
learner.alpha = [0.1, 0.5]
seed = [1, 2]
"""

# Tasks of about a second each (2 jobs of 3 trials of 25,000 steps), so that a worker can be
# caught while it runs one.
LONG = """id = "ray-long"
base = "table2-approach"
[set]
trials = 3
steps = 25000
only = ["G1", "G2", "G3"]
[grid]
seed = [1, 2, 3, 4]
"""


def write(tmp_path, text, name="sweep.toml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def local(cli, spec, out):
    subprocess.run([str(cli), "sweep", str(spec), "--out", str(out)], check=True, capture_output=True)
    return (out / "results.json").read_text()


def ray_cli(cli, spec, out, *extra, **kw):
    env = {**os.environ, "GOALRL_PYTHON": sys.executable}
    return subprocess.Popen([str(cli), "sweep", str(spec), "--backend", "ray", "--out", str(out), *extra],
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, **kw)


def journal_lines(out):
    return (out / "journal.jsonl").read_text().splitlines()


@pytest.fixture(scope="module")
def long_local(tmp_path_factory, cli):
    """LONG run locally once for the two tests that interrupt it on Ray: its spec, its
    results.json and the number of its journal lines."""
    d = tmp_path_factory.mktemp("long")
    spec = write(d, LONG)
    return spec, local(cli, spec, d / "local"), len(journal_lines(d / "local"))


def test_ray_gives_the_local_bytes_from_python_and_the_command_line(tmp_path, cli, ray_address):
    spec = write(tmp_path, SMALL)
    expected = local(cli, spec, tmp_path / "local")
    for batch in (1, 3):
        got = goalrl.sweep(spec, backend="ray", address=ray_address, batch=batch)
        assert got.to_json() == expected, f"batch {batch}"
    p = ray_cli(cli, spec, tmp_path / "ray", "--address", ray_address)
    log, _ = p.communicate(timeout=300)
    assert p.returncode == 0, log
    # 4 points x 2 rows of learner chains, and one baseline walk per seed (2) that the rows of
    # both alpha values share.
    assert "ray: 10 of 10 jobs" in log, log
    assert (tmp_path / "ray" / "results.json").read_text() == expected
    for f in ("sweep.csv", "summary.csv"):
        assert (tmp_path / "ray" / f).read_text() == (tmp_path / "local" / f).read_text()


def workers_running_a_batch():
    """PIDs of Ray workers executing a sweep batch now (Ray names the process after the task)."""
    pids = []
    for d in pathlib.Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                cmd = (d / "cmdline").read_bytes()
            except OSError:
                continue
            if cmd.startswith(b"ray::_run_batch"):
                pids.append(int(d.name))
    return pids


@pytest.mark.skipif(not pathlib.Path("/proc").is_dir(), reason="finds worker processes in /proc")
def test_a_killed_worker_is_retried_and_nothing_is_lost_or_duplicated(tmp_path, cli, ray_address, long_local):
    spec, expected, local_lines = long_local
    p = ray_cli(cli, spec, tmp_path / "ray", "--address", ray_address, "--batch", "4")
    killed = None
    deadline = time.monotonic() + 120
    while killed is None and time.monotonic() < deadline and p.poll() is None:
        for pid in workers_running_a_batch():
            os.kill(pid, signal.SIGKILL)
            killed = pid
            break
        time.sleep(0.05)
    log, _ = p.communicate(timeout=300)
    assert killed is not None, f"no worker was seen running a batch:\n{log}"
    assert p.returncode == 0, log
    assert "will be retried" in log, f"Ray did not report the retry:\n{log}"
    assert (tmp_path / "ray" / "results.json").read_text() == expected
    lines = journal_lines(tmp_path / "ray")
    assert len(lines) == len(set(lines)) == local_lines, "each trial once"


def test_a_driver_killed_mid_sweep_resumes_from_its_journal(tmp_path, cli, ray_address, long_local):
    spec, expected, local_lines = long_local
    out = tmp_path / "ray"
    p = ray_cli(cli, spec, out, "--address", ray_address, "--batch", "1", start_new_session=True)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and p.poll() is None:
        j = out / "journal.jsonl"
        if j.exists() and len(j.read_text().splitlines()) >= 6:
            break
        time.sleep(0.05)
    # The command line and its Python driver, at once.
    os.killpg(p.pid, signal.SIGKILL)
    p.communicate(timeout=60)
    done = len(journal_lines(out))
    assert 0 < done < local_lines, done
    again = ray_cli(cli, spec, out, "--address", ray_address)
    log, _ = again.communicate(timeout=300)
    assert again.returncode == 0, log
    total = 3 * 4 + 4  # learner chains (3 rows x 4 points), and one baseline walk per seed
    assert f"of {total} jobs" in log and f"ray: {total} of {total} jobs" not in log, log
    assert (out / "results.json").read_text() == expected
    lines = journal_lines(out)
    assert len(lines) == len(set(lines)) == local_lines, "each trial once"


class OtherFingerprint:
    """A plan whose workers are sent another fingerprint, as if a node had other files."""

    def __init__(self, plan):
        self.plan = plan
        self.jobs = plan.jobs

    def pending(self):
        return self.plan.pending()

    def worker_args(self):
        args = list(self.plan.worker_args())
        args[6] = "0" * 16  # the fingerprint
        return tuple(args)

    def accept(self, lines):
        return self.plan.accept(lines)


def test_a_worker_whose_sweep_differs_refuses_and_the_driver_says_why(tmp_path, ray_address):
    from goalrl.sweeps import run_on_ray

    spec = write(tmp_path, SMALL)
    plan = goalrl._goalrl.SweepPlan(str(spec), None, None, None, False, str(tmp_path / "j.jsonl"))
    with pytest.raises(goalrl.ConfigError, match="fingerprint .* the driver's 0000000000000000"):
        run_on_ray(OtherFingerprint(plan), address=ray_address, batch=4, quiet=True)
    assert plan.pending() == list(range(plan.jobs)), "nothing was journaled"
