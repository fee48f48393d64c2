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
