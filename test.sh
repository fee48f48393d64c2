#!/usr/bin/env bash
# All the tests: the Rust workspace's (cargo test --release over the default members: the
# simulator, the library, the drawings, the command line), then the Python package's: build its
# wheel with maturin on the same release build, install it into a virtual environment under
# target/, and run pytest. Needs a Rust toolchain and Python 3.9 or newer (python3, or $PYTHON);
# the Python packages come from PyPI into target/venv.
set -euo pipefail
cd "$(dirname "$0")"
if ! command -v cargo >/dev/null 2>&1 && [ -x "$HOME/.cargo/bin/cargo" ]; then export PATH="$HOME/.cargo/bin:$PATH"; fi

cargo test --release

python=${PYTHON:-python3}
venv=target/venv
if [ ! -x "$venv/bin/python" ]; then
  "$python" -m venv "$venv"
fi
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check maturin gymnasium numpy pytest pandas
rm -rf target/wheels
"$venv/bin/maturin" build --release --manifest-path crates/goalrl-py/Cargo.toml --out target/wheels
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check --force-reinstall --no-deps target/wheels/goalrl-*.whl
# The experiment test compares goalrl.run with this binary's results.json (built by cargo test).
GOALRL_CLI="$PWD/target/release/goalrl" "$venv/bin/python" -m pytest -q crates/goalrl-py/tests
