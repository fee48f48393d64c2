"""`goalrl replay`'s outputs in a real headless Chromium (Debian's, driven by Playwright for Python
through `executable_path`; Playwright's own browser download is never used). Run by
.ci/browser-test, which finds the browser ($CHROMIUM) and the binary ($GOALRL_CLI).

The HTML page: it loads with no console error and no request but its own file (self-contained),
Play advances the time slider and the step shown, Pause holds it, the slider seeks, and the
drawing differs between two times. The animated SVG: its SMIL clock at two times draws two
different pictures.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest
from playwright.sync_api import Browser, Page, sync_playwright

ROW = ["table5-compound", "--row", "obstacle-avoidance", "--quick"]


def chromium() -> str:
    path = os.environ.get("CHROMIUM") or shutil.which("chromium") or shutil.which("chromium-browser")
    if not path:
        pytest.skip("no Chromium found (install: apt-get install chromium)")
    return path


@pytest.fixture(scope="module")
def outputs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    cli = os.environ.get("GOALRL_CLI", "target/release/goalrl")
    d = tmp_path_factory.mktemp("replay")
    out = {ext: d / f"replay.{ext}" for ext in ("html", "svg")}
    for path in out.values():
        subprocess.run([cli, "replay", *ROW, "--out", str(path)], check=True)
    return out


@pytest.fixture(scope="module")
def browser() -> Browser:
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=chromium())
        yield b
        b.close()


def open_page(browser: Browser, path: Path) -> tuple[Page, list[str]]:
    """The file in a new page; what went wrong (console errors, uncaught exceptions, any request
    for something other than the file itself) is appended to the list returned."""
    page = browser.new_page(viewport={"width": 720, "height": 900})
    problems: list[str] = []
    page.on("console", lambda m: problems.append(f"console: {m.text}") if m.type == "error" else None)
    page.on("pageerror", lambda e: problems.append(f"exception: {e}"))

    def only_itself(route):
        if route.request.url == path.as_uri():
            route.continue_()
        else:
            problems.append(f"request: {route.request.url}")
            route.abort()

    page.route("**/*", only_itself)
    page.goto(path.as_uri())
    return page, problems


def test_the_replay_page_loads_plays_pauses_and_seeks(browser: Browser, outputs: dict[str, Path]) -> None:
    page, problems = open_page(browser, outputs["html"])
    slider = page.locator("#replay-slider")
    drawing = page.locator("#replay-svg")
    assert slider.input_value() == "0"
    start_time = page.inner_text("#replay-time")
    assert start_time.startswith("step 1 of 2,000"), start_time
    before = drawing.screenshot()

    page.click("#replay-play")
    page.wait_for_function("+document.getElementById('replay-slider').value >= 15", timeout=10_000)
    assert page.inner_text("#replay-play") == "Pause"
    page.click("#replay-play")
    assert page.inner_text("#replay-play") == "Play"
    held = slider.input_value()
    page.wait_for_timeout(300)
    assert slider.input_value() == held, "paused, the replay holds its frame"
    assert int(held) >= 15
    assert page.inner_text("#replay-time") != start_time
    after = drawing.screenshot()
    assert after != before, "the robot moved between the two times"

    slider.fill("1500")
    assert page.inner_text("#replay-time").startswith("step 1,501 of 2,000")
    assert drawing.screenshot() not in (before, after)
    assert problems == []


def test_the_animated_svg_draws_another_picture_later(browser: Browser, outputs: dict[str, Path]) -> None:
    page, problems = open_page(browser, outputs["svg"])
    assert page.locator("animateTransform").count() >= 3
    shots = []
    for t in (0.0, 30.0):
        page.evaluate(f"s => {{ s.pauseAnimations(); s.setCurrentTime({t}); }}", page.locator("svg").element_handle())
        page.wait_for_timeout(100)
        shots.append(page.screenshot())
    assert shots[0] != shots[1]
    assert problems == []


def test_the_reports_replays_play_one_at_a_time_on_one_page(browser: Browser, tmp_path: Path) -> None:
    # Table 5's quick run draws three rows (fig7, fig8a, fig8b): three replays in one report.
    cli = os.environ.get("GOALRL_CLI", "target/release/goalrl")
    out = tmp_path / "t5"
    subprocess.run([cli, "run", "table5-compound", "--quick", "--out", str(out)], check=True, capture_output=True)
    page, problems = open_page(browser, out / "report.html")
    sliders = page.locator("input[type=range][id$='-slider']")
    assert sliders.count() >= 2, "one replay per figure-bearing row"
    ids = [sliders.nth(i).get_attribute("id") for i in range(sliders.count())]
    assert len(set(ids)) == len(ids), f"ids are unique on the page: {ids}"
    first, second = ids[0][: -len("-slider")], ids[1][: -len("-slider")]
    page.click(f"#{first}-play")
    page.wait_for_function(f"+document.getElementById('{first}-slider').value >= 10", timeout=10_000)
    page.click(f"#{first}-play")
    assert page.locator(f"#{second}-slider").input_value() == "0", "playing one replay leaves the others"
    assert problems == []
