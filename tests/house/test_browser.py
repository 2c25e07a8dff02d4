"""The explorer page in a real browser (Debian's chromium, driven by Playwright): every
picture drawn, every asset local, each change answered with the library's numbers."""

import io

import pytest

from explore_driver import browser_page, change, row_cells, served, set_input, settled, started, table_json

pytestmark = pytest.mark.slow


def _blank(png):
    import matplotlib.image

    pixels = matplotlib.image.imread(io.BytesIO(png))[..., :3]
    return float(pixels.std()) < 0.02


def test_the_page_in_chromium(tmp_path):
    """Loads the page in headless Chromium (Debian's), checks that every picture is drawn
    and the table shown, changes sampler and spp and reads the RMSE against the
    library's, feeds a bad scene file, an unknown sampler and an spp the sampler cannot
    take, and sees one-line messages while the server keeps serving."""
    with served("--samplers", "uniform,jittered", "--spp", "16", "--width", "64") as (url, process):
        with browser_page(url) as (page, requests):
            settled(page, 0)
            cells = row_cells(page, "jittered", 16)
            figures = page.locator(".bk-Figure")
            assert figures.count() == 8
            for i in range(8):
                assert not _blank(figures.nth(i).screenshot()), f"picture {i} is blank"
            page.screenshot(path=str(tmp_path / "explore.png"))
            assert not _blank((tmp_path / "explore.png").read_bytes())
            # every asset from this server: no CDN
            assert {u.split("/")[2] for u in requests if u.startswith("http")} == {url.split("/")[2]}
            expected = table_json("checker-tilted", 64, "jittered", 16, 8, 0)
            assert cells[3] == f"{expected['rmse']:.5f}" and cells[4] == f"{expected['rmse_se']:.5f}"

            assert change(page, "right", "multijitter") is None
            cells = row_cells(page, "multijitter", 16)
            assert cells[3] == f"{table_json('checker-tilted', 64, 'multijitter', 16, 8, 0)['rmse']:.5f}"
            assert change(page, "spp", 64) is None
            cells = row_cells(page, "multijitter", 64)
            assert cells[3] == f"{table_json('checker-tilted', 64, 'multijitter', 64, 8, 0)['rmse']:.5f}"
            changed = page.locator(".samplab-changed").inner_text()
            assert "wins" in changed and "64 spp" in changed
            # a newer request replaces an older one still running (64 trials take seconds):
            # the page ends on the newer one's rows
            change(page, "trials", 64)
            first = started(page, set_input(page, "spp", 4))
            set_input(page, "spp", 9)
            settled(page, first)
            assert row_cells(page, "multijitter", 9) is not None
            assert row_cells(page, "multijitter", 4) is None
            assert change(page, "trials", 8) is None
            assert change(page, "spp", 64) is None
            # an absurd request (100000 spp: minutes for its trials) says so, and a newer one
            # replaces it: the page ends on the newer one's rows, the absurd one's never
            # shown (without the cancel, `change` times out waiting behind it)
            started(page, set_input(page, "spp", 100000))
            assert "takes a while" in page.locator(".samplab-status").inner_text()
            assert change(page, "spp", 64) is None and row_cells(page, "multijitter", 64)
            assert row_cells(page, "multijitter", 100000) is None

            bad = tmp_path / "bad.toml"
            bad.write_text("[camera\nresolution = ")
            for which, value, words, row in [
                    ("scene", str(bad), "bad.toml", None),
                    ("scene", "checker-tilted", None, ("uniform", 64)),
                    ("right", "bogus", "unknown sampler 'bogus'", None),
                    ("right", "oa", None, ("oa", 64)),
                    ("spp", 8, "sampler 'oa' cannot make 8 samples per pixel", None),
                    ("spp", 25, None, ("oa", 25)),
                    ("spp", "abc", "spp must be an integer >= 1, got 'abc'", None),
                    ("spp", 0, "spp must be an integer >= 1, got 0", None),
                    ("spp", 25, None, ("oa", 25)),
                    ("trials", 1, "trials must be an integer >= 2, got 1", None),
                    ("trials", 100000, "trials must be at most 64 on the page", None),
                    ("trials", 8, None, ("oa", 25)),
                    ("seed", -1, "seed must be an integer >= 0, got -1", None),
                    ("seed", 0, None, ("oa", 25))]:          # and the server still serves
                message = change(page, which, value)
                if row is not None:
                    assert message is None and row_cells(page, *row) is not None, message
                    continue
                assert message is not None and words in message, message
                assert "\n" not in message.strip(), message
                assert page.locator(".samplab-done").count() == 0      # old results not done
            assert process.poll() is None
    assert "Traceback" not in process.stderr_text and "Error" not in process.stderr_text, \
        process.stderr_text
