"""``python -m goalrl ray-sweep …``: the Ray driver that ``goalrl sweep --backend ray`` runs
(:func:`goalrl.sweeps.main`)."""

import sys

from .sweeps import main

USAGE = "usage: python -m goalrl ray-sweep --journal FILE SWEEP.toml [--trials N] [--steps N] [--quick] " \
        "[--address ADDR] [--batch N] [--max-retries N] [--expect-fingerprint HEX] [--expect-build HEX]"

if __name__ == "__main__":  # pragma: no cover - run by the command line
    if len(sys.argv) < 2 or sys.argv[1] != "ray-sweep":
        print(USAGE, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[2:]))
