"""The notebooks as a person uses them: JupyterLab in a real (headless) Chromium, Run All on 00 and 05 without
hardware, then a calibration and a rollout clicked through in the rehearsal panels. Screenshots go to
test-artefacts/browser/ (GIFT_TEST_ARTEFACTS to move them)."""

import os
import shutil

import pytest

from browser import ARTEFACTS, ROOT, JupyterLab, chromium_path, errors_in, open_notebook, run_all, save_and_read
from whole_notebooks import IN_BROWSER, notebook

pw = pytest.importorskip("playwright.sync_api")

NOTEBOOKS = IN_BROWSER  # run whole here only: nbdev-test leaves them to this test


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    root = tmp_path_factory.mktemp("lab")
    for n in NOTEBOOKS:
        shutil.copy(notebook(n), root / n)
    (ARTEFACTS / "browser").mkdir(parents=True, exist_ok=True)
    # one log a process: the realtime test's server runs in a pytest process of its own (scripts/test)
    server = JupyterLab(root, ARTEFACTS / "browser" / f"jupyterlab-{os.getpid()}.log")
    yield server
    server.close()


@pytest.fixture(autouse=True)
def kernels_shut_down(lab):
    "Each test's notebook kernel is shut down after it, as a person closes a notebook they are done with."
    yield
    lab.shutdown_kernels()


@pytest.fixture(scope="module")
def browser():
    exe = chromium_path()
    with pw.sync_playwright() as p:
        b = p.chromium.launch(executable_path=exe, args=["--no-sandbox", "--disable-dev-shm-usage"])
        yield b
        b.close()


@pytest.fixture
def page(browser):
    pg = browser.new_page(viewport={"width": 1400, "height": 1000})
    pg.console_errors = []
    pg.on("pageerror", lambda e: pg.console_errors.append(str(e)))
    yield pg
    pg.close()


def shot(page, locator, name: str):
    locator.scroll_into_view_if_needed()
    locator.screenshot(path=str(ARTEFACTS / "browser" / name))


def panel_of(page, button_text: str):
    "The innermost widget box of the panel that holds the button `button_text` (the panel's outer VBox)."
    return (
        page.locator(".widget-vbox", has=page.locator(f"button:text-is('{button_text}')"))
        .filter(has=page.locator(".widget-html"))
        .last
    )


def click(page, text: str, within=None):
    (within or page).locator(f"button:text-is('{text}')").first.click()


def status_says(page, panel, text: str, timeout_s: float = 30):
    "Wait for a status line of the panel that says `text`; if none comes, fail with what the panel says instead."
    from playwright.sync_api import TimeoutError as PlaywrightTimeout
    try:
        panel.locator(f".widget-html:has-text('{text}')").first.wait_for(timeout=timeout_s * 1000)
    except PlaywrightTimeout:
        said = [t.strip()[:200] for t in panel.locator(".widget-html").all_inner_texts() if t.strip()]
        raise AssertionError(f"no status saying {text!r} within {timeout_s:g} s; the panel says: {said}") from None


def fill(panel, label: str, value):
    box = panel.locator(f".widget-inline-hbox:has(label:text-is('{label}'))").first
    inp = box.locator("input").first
    inp.fill(str(value))
    inp.press("Enter")


def test_calibration_in_the_browser(lab, page):
    name = NOTEBOOKS[0]
    open_notebook(page, lab, name)
    run_all(page, 300)
    assert errors_in(save_and_read(page, lab, name)) == []
    assert page.locator("text=skipped: this cell needs the lab's hardware").count() >= 1
    cal = page.locator(".widget-vbox:has(button:text-is('capture open')):has(button:text-is('save'))").last
    wearer = page.locator(".widget-vbox:has(button:text-is('press')):has(button:text-is('lift finger'))").last
    for b in ("live readout", "capture open", "capture fist", "capture point", "undo point", "zero IMU", "save"):
        assert cal.locator(f"button:text-is('{b}')").count() == 1, b
    cal.locator(".widget-html:has-text('flex thumb')").first.wait_for(timeout=20_000)  # the live readout runs
    click(page, "capture point", cal)
    status_says(page, cal, "capture the open and fist poses first")
    click(page, "open", wearer)
    click(page, "capture open", cal)
    status_says(page, cal, "open pose captured")
    click(page, "fist", wearer)
    click(page, "capture fist", cal)
    status_says(page, cal, "fist pose captured")
    click(page, "neutral", wearer)
    for finger in ("thumb", "index", "middle", "ring", "pinky"):
        cal.locator(".widget-dropdown:has(label:text-is('finger')) select").select_option(finger)
        k = 0
        for branch, levels in (("loading", (0.5, 1, 2, 3, 5, 8)), ("unloading", (4, 1))):
            click(page, branch, cal)
            for n in levels:
                fill(wearer, "press (N)", n)
                click(page, "press", wearer)
                wearer.locator(f".widget-html:has-text('scale reads')").first.wait_for(timeout=10_000)
                click(page, "capture point", cal)
                k += 1
                status_says(page, cal, f"{finger}: point {k} ")
        click(page, "lift finger", wearer)
    img = cal.locator(".widget-output img")
    img.first.wait_for(timeout=20_000)
    assert img.first.bounding_box()["width"] > 200  # the fit drawn as an image
    assert cal.locator("text=<Figure size").count() == 0
    click(page, "zero IMU", cal)
    status_says(page, cal, "IMU zeroed")
    click(page, "save", cal)
    status_says(page, cal, "saved")
    shot(page, cal, "calibration_panel.png")
    shot(page, wearer, "calibration_wearer.png")
    assert page.console_errors == []


def test_capture_in_the_browser(lab, page):
    name = NOTEBOOKS[1]
    open_notebook(page, lab, name)
    run_all(page, 300)
    assert errors_in(save_and_read(page, lab, name)) == []
    panel = page.locator(
        ".widget-vbox:has(button:text-is('check calibration')):has(button:text-is('next session'))"
    ).last
    click(page, "check calibration", panel)
    status_says(page, panel, "matches the connected glove")
    click(page, "preview", panel)
    img = panel.locator("img").first
    img.wait_for(timeout=20_000)
    box, whole = img.bounding_box(), panel.bounding_box()
    assert box["width"] <= 330 and box["x"] + box["width"] <= whole["x"] + whole["width"]  # the preview fits
    for b in ("start (cue)", "record", "stop", "next session"):  # ... and the buttons stay on screen
        bb = panel.locator(f"button:text-is('{b}')").bounding_box()
        assert bb["x"] + bb["width"] <= page.viewport_size["width"], b
    click(page, "start (cue)", panel)
    fill(panel, "record (s)", 2)
    click(page, "record", panel)
    click(page, "stop", panel)
    status_says(page, panel, "session-000: ok", timeout_s=60)
    qa = panel.locator(".widget-html:has(table)").last
    assert qa.evaluate("e => getComputedStyle(e).overflowX") == "auto"  # a wide QA table scrolls, not cut off
    shot(page, panel, "capture_panel.png")
    assert page.console_errors == []


# its Run All teleoperates the emulated lab on the wall clock (a 50 Hz loop behind the hand SDK's reply timeout)
@pytest.mark.realtime
def test_retarget_in_the_browser(lab, page):
    name = NOTEBOOKS[2]
    open_notebook(page, lab, name)
    run_all(page, 300)
    assert errors_in(save_and_read(page, lab, name)) == []
    panel = page.locator(".widget-vbox:has(button:text-is('capture anchor')):has(button:text-is('pin hold'))").last
    labels = panel.locator(".widget-slider label")
    assert labels.count() == 8
    for i in range(labels.count()):  # every slider's label is whole
        cut = labels.nth(i).evaluate("e => e.scrollWidth > e.clientWidth + 1")
        assert not cut, labels.nth(i).inner_text()
    shot(page, panel, "retarget_panel.png")
    teleop = page.locator(".widget-vbox:has(button:text-is('start')):has(button:text-is('stop'))").last
    assert teleop.locator("button:text-is('start')").count() == 1
    assert page.console_errors == []


def test_rollout_in_the_browser(lab, page):
    name = NOTEBOOKS[3]
    open_notebook(page, lab, name)
    run_all(page, 540)
    assert errors_in(save_and_read(page, lab, name)) == []
    panel = page.locator(".widget-vbox:has(button:text-is('run next rollout')):has(button:text-is('save label'))").last
    for b in ("run next rollout", "E-STOP", "probe now", "resume", "save label"):
        assert panel.locator(f"button:text-is('{b}')").count() == 1, b
    assert panel.locator(".widget-output img").count() == 1  # the (empty) force trace
    for k in (1, 2):
        click(page, "run next rollout", panel)
        status_says(page, panel, "label it", timeout_s=120)
        status_says(page, panel, f"rollout {k} awaits its label")
        click(page, "no_grasp", panel)
        click(page, "save label", panel)
        status_says(page, panel, f"labelled no_grasp")
    img = panel.locator(".widget-output img").first
    assert img.bounding_box()["width"] > 300
    shot(page, panel, "rollout_panel.png")
    assert page.console_errors == []
