#!/usr/bin/env bash
# All the tests: the Rust workspace's (cargo test --release over the default members: the
# simulator, the library, the drawings, the command line), then the Python package's: build its
# wheel with maturin on the same release build, install it into a virtual environment under
# target/, and run pytest; then the sweeps' Ray backend against a real Ray cluster started on
# loopback for the purpose and stopped whatever happens (.ci/with-ray-cluster). Needs a Rust
# toolchain and Python 3.9 or newer (python3, or $PYTHON); the Python packages (Ray among them)
# come from PyPI into target/venv. GOALRL_SKIP_RAY=1 leaves the Ray part out.
set -euo pipefail
cd "$(dirname "$0")"
if ! command -v cargo >/dev/null 2>&1 && [ -x "$HOME/.cargo/bin/cargo" ]; then export PATH="$HOME/.cargo/bin:$PATH"; fi

cargo test --release

python=${PYTHON:-python3}
venv=target/venv
if [ ! -x "$venv/bin/python" ]; then
  "$python" -m venv "$venv"
fi
pip_install() { "$venv/bin/python" -m pip install --quiet --disable-pip-version-check "$@"; }
pip_install maturin gymnasium numpy pytest pandas
rm -rf target/wheels
"$venv/bin/maturin" build --release --manifest-path crates/goalrl-py/Cargo.toml --out target/wheels
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check --force-reinstall --no-deps target/wheels/goalrl-*.whl
# The experiment test compares goalrl.run with this binary's results.json (built by cargo test).
export GOALRL_CLI="$PWD/target/release/goalrl"
"$venv/bin/python" -m pytest -q -m "not ray" crates/goalrl-py/tests

if [ "${GOALRL_SKIP_RAY:-0}" != 1 ]; then
  pip_install ray
  # A local head node with 2 CPUs on 127.0.0.1; the tests run sweeps on it through Python and the
  # command line and compare them with local runs, kill a worker and a driver mid-sweep.
  .ci/with-ray-cluster "$venv" "$venv/bin/python" -m pytest -q -m ray crates/goalrl-py/tests
fi
