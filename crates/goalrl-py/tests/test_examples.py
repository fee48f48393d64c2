"""The examples that need no extra packages run as the docs show them."""

import runpy
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def test_her_relabelling_raises_the_share_of_positive_rewards(capsys):
    main = runpy.run_path(str(EXAMPLES / "her_relabel.py"))["main"]
    before, after = main()
    assert "relabelled" in capsys.readouterr().out
    assert before < 0.2, "achievement goals are rarely met by a random walk"
    assert after > 3 * before, "goals achieved later are met far more often when relabelled"
