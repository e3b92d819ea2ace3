"""``geomgen serve``'s page in Debian's Chromium (Playwright), on the planter: edits redraw the
paths, bad values show at their field, Check fills the interference table, two registered
combinations are listed and overlaid, and Save writes a file geomgen's loader accepts; with no
console error and no request leaving the machine.  Skipped without chromium."""

from __future__ import annotations

import time
import tomllib

import pytest

from conftest import TEMPLATES, Server
from geomgen import api

RESOURCE_422 = "Failed to load resource: the server responded with a status of 422"


class Watch:
    """A page's console errors, uncaught exceptions and every URL it requested."""

    def __init__(self, page) -> None:
        self.errors: list[str] = []
        self.urls: list[str] = []
        page.on("console", lambda m: self.errors.append(m.text) if m.type == "error" else None)
        page.on("pageerror", lambda e: self.errors.append(f"uncaught: {e}"))
        page.on("request", lambda r: self.urls.append(r.url))

    def assert_clean(self, base: str, *, allow_422: bool = False) -> None:
        errors = [e for e in self.errors if not (allow_422 and e.startswith(RESOURCE_422))]
        assert errors == []
        assert self.urls and all(u.startswith(base + "/") or u.startswith(("data:", "blob:")) for u in self.urls), \
            [u for u in self.urls if not u.startswith(base)]


@pytest.fixture
def page(browser, planter_server):
    page = browser.new_page(viewport={"width": 1300, "height": 900})
    watch = Watch(page)
    page.goto(planter_server.url)
    page.wait_for_selector("#paths path.current", state="attached", timeout=30_000)
    page.wait_for_selector("#viewer[data-ready=true]", state="attached", timeout=60_000)
    yield page, watch
    page.close()


def _until(page, check, timeout_ms: int, what: str) -> None:
    """Poll ``check()`` from Python until it is true (the page's CSP allows no eval, which
    ``wait_for_function`` needs), failing after ``timeout_ms``."""
    deadline = time.monotonic() + timeout_ms / 1000.0
    while not check():
        if time.monotonic() > deadline:
            raise AssertionError(f"not within {timeout_ms} ms: {what}")
        page.wait_for_timeout(25)


def _changed(page, name: str, before: str):
    return lambda: _d(page, name) != before


def _d(page, name: str) -> str:
    return page.get_attribute(f'#paths path.current[data-name="{name}"]', "d")


def _edit(page, key: str, value: str) -> None:
    page.fill(f'input[name="{key}"]', value)


def test_the_form_has_every_key_and_the_metrics_a_row_each(page):
    page, watch = page
    for key in ("arm.L4", "arm.L3", "arm.beta", "gear_train.Rd", "cam.stroke", "operation.spacings"):
        assert page.locator(f'input[name="{key}"]').count() == 1
    assert page.locator('select[name="cam.law"]').count() == 1
    assert "(published)" in page.text_content('.field[data-key="arm.L4"] .note')
    assert page.text_content('.field[data-key="arm.L4"] .unit') == "mm"
    keys = page.eval_on_selector_all("#metrics tr[data-key]", "rows => rows.map(r => r.dataset.key)")
    assert "spacings.0.loop_height_mm" in keys and "spacings.0.goals.4_small_hole.met" in keys
    assert page.locator("#paths path.outline").count() >= 6          # the ridge and the plug at each spacing


def test_setting_L4_to_150_changes_the_paths(page, planter_server):
    """What the page shows follows the edit (its speed is measured by benchmarks/serve.py, not here:
    a loaded CI machine must not fail a timed assertion)."""
    page, watch = page
    before = _d(page, "Q 280")
    loop = page.text_content('#metrics tr[data-key="spacings.0.loop_height_mm"] td:nth-child(2)')
    _edit(page, "arm.L4", "150")
    _until(page, _changed(page, "Q 280", before), 10_000, "#paths redrawn")
    assert page.text_content('#metrics tr[data-key="spacings.0.loop_height_mm"] td:nth-child(2)') != loop
    watch.assert_clean(planter_server.base)


def test_a_bad_value_shows_the_clis_message_at_the_field_and_the_page_goes_on(page, planter_server):
    page, watch = page
    before = _d(page, "Q 280")
    _edit(page, "arm.L4", "-5")
    at = '[data-error-for="arm.L4"]'
    _until(page, lambda: page.text_content(at) != "", 10_000, "the error at the field")
    message = page.text_content(at)
    assert "key 'arm.L4'" in message and "greater than 0" in message and "allowed" in message
    assert _d(page, "Q 280") == before                               # the last good paths stay
    _edit(page, "arm.L4", "150")
    _until(page, lambda: page.text_content(at) == "", 10_000, "the error cleared")
    _until(page, _changed(page, "Q 280", before), 10_000, "#paths redrawn")
    watch.assert_clean(planter_server.base, allow_422=True)


def test_check_fills_the_interference_table(page, planter_server):
    page, watch = page
    _edit(page, "output.sweep_step", "10")
    page.wait_for_timeout(400)
    page.click("button#check")
    page.wait_for_selector("#check-progress:not([hidden])", state="attached", timeout=10_000)
    page.wait_for_selector("#interference tbody tr[data-a][data-b]", state="attached", timeout=180_000)
    rows = page.locator("#interference tbody tr[data-a][data-b]").count()
    assert rows > 100
    status = page.text_content("#check-status")          # the planter's strength rows fail (README)
    assert "checked: clear of interference" in status and "failed check" in status, status
    goal = page.text_content('#metrics tr[data-key="spacings.0.goals.6_duckbills_longer_than_plug.met"] '
                             'td:nth-child(2)')
    assert goal == "true"                                            # completed by the sweep
    watch.assert_clean(planter_server.base)


def test_two_registered_combinations_are_listed_and_overlaid(page, planter_server):
    page, watch = page
    page.fill("#register-name", "published")
    page.click("button#register")
    before = _d(page, "Q 280")
    _edit(page, "arm.L4", "150")
    _until(page, _changed(page, "Q 280", before), 10_000, "#paths redrawn")
    page.fill("#register-name", "longer back jaw")
    page.click("button#register")
    names = page.eval_on_selector_all("table#register tbody tr", "rows => rows.map(r => r.dataset.name)")
    assert names == ["published", "longer back jaw"]
    for name in names:
        assert page.locator(f'#paths path.kept[data-combo="{name}"]').count() == 6
    kept = page.get_attribute('#paths path.kept[data-combo="published"][data-name="Q 280"]', "d")
    assert kept == before
    heads = page.eval_on_selector_all("#metrics thead th", "cells => cells.map(c => c.textContent)")
    assert heads == ["figure", "current", "published", "longer back jaw"]
    row = page.eval_on_selector_all('#metrics tr[data-key="spacings.0.loop_height_mm"] td',
                                    "cells => cells.map(c => c.textContent)")
    assert row[1] == row[3] != row[2]
    watch.assert_clean(planter_server.base)


def test_save_writes_a_file_geomgen_loads_with_the_one_value_changed(page, planter_server):
    page, watch = page
    _edit(page, "arm.L3", "39")
    page.wait_for_timeout(400)
    page.fill("#save-name", "from-page.toml")
    page.click("button#save")
    _until(page, lambda: page.text_content("#save-status").startswith("saved"), 10_000, "saved")
    saved = planter_server.folder / "from-page.toml"
    assert tomllib.loads(saved.read_text())["arm"]["L3"] == 39.0
    # geomgen's loader (what ``geomgen check`` runs first) accepts it, and it differs from the
    # served file in arm.L3 alone; test_serve.py runs ``geomgen check`` on a file saved the same way
    ours, served = api.load(saved), api.load(planter_server.folder / "planter.toml")
    assert ours.arm.L3 == 39.0 and ours.model_copy(update={"arm": served.arm}) == served
    watch.assert_clean(planter_server.base)


def test_an_edit_cancels_a_running_check(page, planter_server):
    page, watch = page
    page.click("button#check")
    page.wait_for_selector("#check-progress:not([hidden])", state="attached", timeout=10_000)
    _edit(page, "arm.L4", "146")
    _until(page, lambda: page.text_content("#check-status").startswith("cancelled"), 10_000, "cancelled")
    assert page.locator("#interference tbody tr").count() == 0
    page.wait_for_timeout(1_000)                  # no answer of the cancelled job fills the table
    assert page.locator("#interference tbody tr").count() == 0
    watch.assert_clean(planter_server.base)


@pytest.mark.parametrize("name", ["pickup", "seedmeter"])
def test_the_other_mechanisms_pages_draw_their_paths(browser, tmp_path, name):
    params = tmp_path / f"{name}.toml"
    params.write_text((TEMPLATES / f"{name}.toml").read_text())
    server = Server(params)
    try:
        page = browser.new_page(viewport={"width": 1300, "height": 900})
        watch = Watch(page)
        page.goto(server.url)
        page.wait_for_selector("#paths path.current", state="attached", timeout=30_000)
        assert page.locator("#paths path.outline").count() >= 2          # the tray or the hopper
        assert page.locator("#metrics tr[data-key]").count() > 10
        assert page.text_content("#errors") == ""
        if name == "pickup":                  # linkage.branch is one of 0, 1, -1: sent back as a number
            assert page.locator('select[name="linkage.branch"]').count() == 1
        watch.assert_clean(server.base)
        page.close()
    finally:
        assert server.stop() == 0
