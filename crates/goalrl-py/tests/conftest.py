import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def cli() -> pathlib.Path:
    """The command-line binary, to compare the Python results with. ./test.sh sets GOALRL_CLI
    (after `cargo test --release` built it); a missing binary named there is an error."""
    named = os.environ.get("GOALRL_CLI")
    if named:
        p = pathlib.Path(named)
        assert p.is_file(), f"GOALRL_CLI={named} does not exist: build it with cargo build --release -p goalrl-cli"
        return p
    p = ROOT / "target" / "release" / "goalrl"
    if not p.is_file():
        pytest.skip("no goalrl binary: run cargo build --release -p goalrl-cli, or ./test.sh")
    return p


def pytest_configure(config):
    config.addinivalue_line(
        "markers",
        "ray: needs a running Ray cluster at RAY_ADDRESS (./test.sh starts one: .ci/with-ray-cluster)",
    )


@pytest.fixture(scope="session")
def ray_address() -> str:
    """The Ray cluster the `ray` tests run on (./test.sh starts one on loopback and sets
    RAY_ADDRESS; run `pytest -m "not ray"` without one)."""
    address = os.environ.get("RAY_ADDRESS")
    if not address:
        pytest.skip("no RAY_ADDRESS: ./test.sh starts a local cluster for these tests")
    return address
