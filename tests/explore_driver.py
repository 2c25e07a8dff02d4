"""Drives `samplab explore` in Debian's Chromium through Playwright (tests and benchmarks),
and `samplab table --format json` for the numbers the page must show.

`playwright install` cannot download a browser on these machines, so the browser is
the system's `chromium` (installed by `make test` / `make explore`).
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from contextlib import contextmanager
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
INPUTS = ("scene", "left", "right", "spp", "seed", "trials")      # the page's text inputs, in order


def chromium_path():
    path = shutil.which("chromium") or shutil.which("chromium-browser")
    if path is None:
        raise RuntimeError("Debian's chromium is missing: `make test` installs it "
                           "(apt-get install chromium)")
    return path


@contextmanager
def served(*args):
    """`samplab explore --no-browser ARGS` in a subprocess: yields (url, process); once
    stopped, ``process.stderr_text`` holds what it wrote on stderr."""
    process = subprocess.Popen([sys.executable, "-m", "analysis.cli", "explore", "--no-browser", *args],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)
    try:
        url = process.stdout.readline().strip()
        if not url.startswith("http://"):
            raise RuntimeError(f"samplab explore did not start: {url!r} {process.stderr.read()}")
        yield url, process
    finally:
        process.terminate()
        try:
            process.wait(10)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
        process.stderr_text = process.stderr.read()
        process.stdout.close()
        process.stderr.close()


@contextmanager
def browser_page(url, width=1280, height=720):
    """A headless Chromium page on ``url``, its first table shown; yields (page, requests)."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=chromium_path(),
                                             args=["--no-sandbox", "--headless=new"])
        try:
            page = browser.new_page(viewport={"width": width, "height": height})
            requests = []
            page.on("request", lambda request: requests.append(request.url))
            page.goto(url)
            page.locator("table.samplab-table").wait_for(timeout=60000)
            yield page, requests
        finally:
            browser.close()


def request_number(page):
    """The number of the page's latest request (its status line's data-request)."""
    status = page.locator(".samplab-status, .samplab-error").first
    return int(status.get_attribute("data-request") or 0)


def set_input(page, which, value):
    """Type ``value`` into one of the page's text inputs (`INPUTS`) and commit it (Enter);
    returns the request number before it, for `settled`."""
    before = request_number(page)
    box = page.locator("input").nth(INPUTS.index(which))
    box.fill(str(value))
    box.press("Enter")
    return before


POLL_MS = 5          # the page is polled through Playwright's own waits, no clock here


def settled(page, after, timeout=30.0):
    """Whether the first request later than ``after`` to finish (done or error) failed;
    TimeoutError after about ``timeout`` seconds of polling."""
    for _ in range(int(timeout * 1000 / POLL_MS)):
        done = page.locator(".samplab-done, .samplab-error")
        if done.count() and int(done.first.get_attribute("data-request") or 0) > after:
            return done.first.get_attribute("class") == "samplab-error"
        page.wait_for_timeout(POLL_MS)
    raise TimeoutError(f"no request after #{after} finished within {timeout} s")


def started(page, after, timeout=30.0):
    """The number of the first request later than ``after`` once the page shows it."""
    for _ in range(int(timeout * 1000 / POLL_MS)):
        number = request_number(page)
        if number > after:
            return number
        page.wait_for_timeout(POLL_MS)
    raise TimeoutError(f"no request after #{after} started within {timeout} s")


def row_cells(page, sampler, spp):
    """The cells of the table's row of ``sampler`` at ``spp`` (None if absent)."""
    rows = page.locator("table.samplab-table tbody tr")
    for i in range(rows.count()):
        cells = rows.nth(i).locator("td").all_inner_texts()
        if cells[0] == sampler and cells[1] == str(spp):
            return cells
    return None


def change(page, which, value, timeout=30.0):
    """Set an input and wait for its request: its error message, or None."""
    before = set_input(page, which, value)
    failed = settled(page, before, timeout)
    return page.locator(".samplab-error").inner_text() if failed else None


def table_json(scene, width, sampler, spp, trials, seed, strategy="shuffled"):
    """`samplab table --format json` for the case, at the explorer's resolution."""
    from analysis.explore import scene_at

    columns, rows = scene_at(scene, width).camera.resolution
    out = subprocess.run([sys.executable, "-m", "analysis.cli", "table", "--scene", scene,
                          "--resolution", f"{columns}x{rows}", "--samplers", sampler, "--spp",
                          str(spp), "--trials", str(trials), "--seed", str(seed), "--strategy",
                          strategy, "--format", "json", "--workers", "1", "--no-progress"],
                         capture_output=True, text=True, cwd=ROOT)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)["rows"][0]
