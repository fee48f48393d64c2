#!/usr/bin/env bash
# All the tests: the Rust workspace's (cargo test --release over the default members: the
# simulator, the library, the drawings, the command line) and, beside them, the Python package's:
# its wheel built with maturin on the same release build and installed into a virtual environment
# under target/, mypy's stubtest of the native module's stub, pytest, and the replays in headless
# Chromium (.ci/browser-test: skipped, and said so, without one); then the sweeps' Ray backend
# against a real Ray cluster started on loopback for the purpose and stopped whatever happens
# (.ci/with-ray-cluster). Needs a Rust toolchain and Python 3.9 or newer (python3, or $PYTHON);
# the Python packages (Ray among them) come from PyPI into target/venv, at the versions pinned in
# crates/goalrl-py/constraints.txt (how to refresh it: its first lines). GOALRL_SKIP_RAY=1 leaves
# the Ray part out.
#
# One build serves everything: the workspace-hack crate (crates/goalrl-hack) gives the main
# command, the tests and the wheel one feature set, so after `cargo run --release -p goalrl-cli`
# this compiles only the test targets, the examples, the dev-dependencies and the goalrl-py
# cdylib with PyO3 (.ci/check-shared-build checks it).
set -euo pipefail
cd "$(dirname "$0")"
if ! command -v cargo >/dev/null 2>&1 && [ -x "$HOME/.cargo/bin/cargo" ]; then export PATH="$HOME/.cargo/bin:$PATH"; fi

mkdir -p target
python=${PYTHON:-python3}
venv=target/venv
constraints=crates/goalrl-py/constraints.txt
packages=(maturin gymnasium numpy pytest pandas mypy playwright)
if [ "${GOALRL_SKIP_RAY:-0}" != 1 ]; then packages+=(ray); fi
# --no-compile: no .pyc files written ahead for the packages' 6,800 modules (pip took 13 s of CPU
# instead of 29 s, taken from the cargo build beside it); Python compiles what it imports.
pip_install() { "$venv/bin/python" -m pip install --quiet --disable-pip-version-check --no-compile "$@"; }
if [ ! -x "$venv/bin/python" ]; then "$python" -m venv "$venv"; fi
# The Python packages download and install while cargo compiles.
pip_install -c "$constraints" "${packages[@]}" > target/pip-install.log 2>&1 &
pip_pid=$!

# One cargo build compiles the test targets, the examples and goalrl-py's cdylib side by side
# (the cdylib's PyO3 and numpy fill the cores while the big test binaries compile), so that maturin
# below finds the cdylib built. PyO3's build scripts get the interpreter as maturin gives it to
# them (PYO3_PYTHON, PYO3_ENVIRONMENT_SIGNATURE: implementation, version, pointer width);
# .ci/check-shared-build --wheel fails if maturin compiles anything after this.
PYO3_PYTHON="$PWD/$venv/bin/python"
PYO3_ENVIRONMENT_SIGNATURE=$("$PYO3_PYTHON" -c 'import sys; print(f"{sys.implementation.name}-{sys.version_info[0]}.{sys.version_info[1]}-{64 if sys.maxsize > 2**32 else 32}bit")')
export PYO3_PYTHON PYO3_ENVIRONMENT_SIGNATURE
status=0
cargo build --release --workspace --exclude goalrl-bench --lib --bins --tests --examples || status=$?
if ! wait "$pip_pid"; then
  cat target/pip-install.log >&2
  echo "test.sh: installing the Python packages failed (log above)" >&2
  exit 1
fi
[ "$status" = 0 ] || exit "$status"

rm -rf target/wheels
# -i: the venv's Python, so that PyO3's build scripts see the same interpreter every time.
mkdir -p target/shared-build
"$venv/bin/maturin" build --release -i "$venv/bin/python" --manifest-path crates/goalrl-py/Cargo.toml \
  --out target/wheels 2>&1 | tee target/shared-build/maturin.log
pip_install --force-reinstall --no-deps target/wheels/goalrl-*.whl

# The Python checks below run beside the Rust tests, which leave a core idle for much of their
# time (long tests alone at the end of a binary); at `nice 10`, so that they take the idle core
# and not the time of the Rust tests that bound a command's run time (hardening.rs, fuzz.rs).
# Their output is kept in target/python-tests.log and printed after the Rust tests' (a failure
# of either fails this script).
python_checks() {
  # The native module's hand-written stub (_goalrl.pyi) against the module itself: a Rust
  # signature changed without the stub fails here (mypy's stubtest; run outside the source tree
  # so that it imports the installed wheel).
  (cd target && "$PWD/venv/bin/python" -m mypy.stubtest goalrl._goalrl)
  "$venv/bin/python" -m pytest -q -m "not ray" crates/goalrl-py/tests
  # The replays (goalrl replay's page and animated SVG, and a report's replays) in a real headless
  # Chromium, Debian's, when one is installed; says so plainly when not (.ci/run installs it).
  .ci/browser-test
}
# The experiment tests compare goalrl.run with this build's binary's results.json.
export GOALRL_CLI="$PWD/target/release/goalrl"
(renice -n 10 -p "$BASHPID" >/dev/null 2>&1 || true; python_checks) > target/python-tests.log 2>&1 &
python_pid=$!
cargo test --release || status=$?
python_status=0
wait "$python_pid" || python_status=$?
echo "--- Python: stubtest, pytest, browser test (target/python-tests.log)"
cat target/python-tests.log
[ "$status" = 0 ] || exit "$status"
[ "$python_status" = 0 ] || { echo "test.sh: the Python checks failed (above)" >&2; exit "$python_status"; }

if [ "${GOALRL_SKIP_RAY:-0}" != 1 ]; then
  # A local head node with 2 CPUs on 127.0.0.1; the tests run sweeps on it through Python and the
  # command line and compare them with local runs, kill a worker and a driver mid-sweep.
  .ci/with-ray-cluster "$venv" "$venv/bin/python" -m pytest -q -m ray crates/goalrl-py/tests
fi
