"""The interactive report (harness/report_viewer.js) in a real browser:
Debian's Chromium, headless, driven by Playwright. No mock DOM: the page is
the one `harness compare --report` writes, and every value read off it is
checked against the arrays the package returns for the same comparison."""
import os
import pathlib

import numpy as np
import pytest
from playwright.sync_api import sync_playwright

import vkvr
from conftest import SIZE, SPX

CHROMIUM = os.environ.get("VKVR_CHROMIUM", "/usr/bin/chromium")
# What the probe of this machine kind found Chromium needs offline.
FLAGS = ["--disable-gpu", "--no-first-run", "--disable-background-networking", "--disable-component-update",
         "--disable-sync"]


@pytest.fixture(scope="module")
def viewer(tmp_path_factory, spx_files):
    test, benchmark = spx_files
    comparison = vkvr.compare(test, benchmark, spec=SPX)
    page_file = comparison.report(tmp_path_factory.mktemp("report") / "report")
    errors = []
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        page = browser.new_page(viewport={"width": 1280, "height": 1400})
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(page_file.as_uri())
        page.wait_for_selector("#vkvr-viewer[data-ready], #vkvr-viewer[data-error]", timeout=30000)
        assert page.get_attribute("#vkvr-viewer", "data-error") is None
        yield page, comparison, vkvr.read_exr(test), vkvr.read_exr(benchmark), errors
        browser.close()


def pixel_point(page, view, x, y):
    """The viewport coordinates of pixel (x, y)'s centre on a view's panel (scrolled into view)."""
    panel = page.locator(f'.vv-panel[data-view="{view}"] .vv-ui')
    panel.scroll_into_view_if_needed()
    box = panel.bounding_box()
    return box["x"] + (x + 0.5) * box["width"] / SIZE, box["y"] + (y + 0.5) * box["height"] / SIZE


def canvas_rgb(page, view, x, y):
    return page.evaluate(
        """([view, x, y]) => Array.from(document.querySelector(`.vv-panel[data-view="${view}"] .vv-image`)
             .getContext('2d').getImageData(x, y, 1, 1).data.slice(0, 3))""", [view, x, y])


def readout(page, plane):
    return np.float32(float(page.locator(f'[data-plane="{plane}"]').text_content()))


def test_readout_under_the_pointer_is_the_exr_pixel(viewer):
    page, c, a, b, errors = viewer
    # The pixel where the unsorted render differs most: values far from 0 and 1.
    y, x = np.unravel_index(np.argmax(np.abs(c.D[..., 3])), c.D.shape[:2])
    page.mouse.move(*pixel_point(page, "A", x, y))
    assert page.locator('[data-readout="pixel"]').text_content() == f"{x}, {y}"
    assert page.locator('[data-readout="mask"]').text_content().startswith("volume")
    for k, channel in enumerate("RGB"):
        assert readout(page, f"A.{channel}") == a[y, x, k]
        assert readout(page, f"B.{channel}") == b[y, x, k]
    for k, channel in enumerate(vkvr.CHANNELS):
        for name in ("D", "NF", "X", "SD"):
            assert readout(page, f"{name}.{channel}") == getattr(c, name)[y, x, k], (name, channel)
    # The magnifier follows the pointer on the other views too: over SD, B's loupe is drawn.
    page.mouse.move(*pixel_point(page, "SD", x, y))
    assert page.locator('[data-readout="pixel"]').text_content() == f"{x}, {y}"
    assert errors == []


def test_an_overlay_toggle_paints_its_lines_on_every_view(viewer):
    page, c, a, b, errors = viewer
    mask = c.mask
    inner = mask.copy()
    inner[1:-1, 1:-1] &= mask[:-2, 1:-1] & mask[2:, 1:-1] & mask[1:-1, :-2] & mask[1:-1, 2:]
    y, x = np.argwhere(mask & ~inner)[0]  # a silhouette pixel
    silhouette = page.locator('input[name="overlay"][value="silhouette"]')
    assert canvas_rgb(page, "D", int(x), int(y)) != [255, 190, 0]
    silhouette.check()
    for view in ("A", "B", "D", "NF", "X", "SD"):
        assert canvas_rgb(page, view, int(x), int(y)) == [255, 190, 0], view
    silhouette.uncheck()
    assert canvas_rgb(page, "A", int(x), int(y)) != [255, 190, 0]
    # The overlays are the report's list: the spec gave mesh edges and breakpoint contours.
    names = page.locator('input[name="overlay"]').evaluate_all("boxes => boxes.map(b => b.value)")
    assert names == ["silhouette", "mesh edges", "breakpoint contours"]


def test_exposure_scales_a_and_b_only(viewer):
    page, c, a, b, errors = viewer
    y, x = np.argwhere(c.mask)[len(np.argwhere(c.mask)) // 2]
    before = canvas_rgb(page, "D", int(x), int(y))
    page.locator('input[name="exposure"]').fill("2")
    expected = [int(min(255, round(float(a[y, x, k]) * 4 * 255))) for k in range(3)]
    assert all(abs(got - want) <= 1 for got, want in zip(canvas_rgb(page, "A", int(x), int(y)), expected))
    assert canvas_rgb(page, "D", int(x), int(y)) == before
    page.locator('input[name="exposure"]').fill("0")


def test_histograms_follow_a_drawn_rectangle(viewer):
    page, c, a, b, errors = viewer
    x0, y0, x1, y1 = 10, 12, 40, 30
    page.mouse.move(*pixel_point(page, "D", x0, y0))
    page.mouse.down()
    page.mouse.move(*pixel_point(page, "D", x1, y1), steps=5)
    page.mouse.up()
    inside = int(c.mask[y0:y1 + 1, x0:x1 + 1].sum())
    for view in ("D", "NF", "X", "SD"):
        assert page.get_attribute(f'[data-hist="{view}"]', "data-count") == str(inside)
    assert f"n = {inside}," in page.locator('[data-hist="D"] .vv-stats').text_content()
    page.locator('button[name="reset"]').click()
    assert page.get_attribute('[data-hist="D"]', "data-count") == str(c.nonbackground_pixels)


def test_blobs_are_listed_and_highlighted_on_hover(viewer):
    page, c, a, b, errors = viewer
    levels = c.channels.combined.structured.blobs
    listed = sum(len(level.regions) for level in levels)
    assert listed > 0
    rows = page.locator("tr.vv-blob")
    assert rows.count() == listed
    first = next(l for l, level in enumerate(levels) if level.regions)
    rows.first.hover()
    assert page.get_attribute("#vkvr-viewer", "data-highlight") == f"{first}:0"
    bx, by, bw, bh = levels[first].regions[0].bbox
    edge = page.evaluate(
        """([x, y]) => Array.from(document.querySelector('.vv-panel[data-view="SD"] .vv-ui')
             .getContext('2d').getImageData(x, y, 1, 1).data)""",
        [int(bx * page.locator('.vv-panel[data-view="SD"] .vv-ui').evaluate("c => c.width") / SIZE) - 1,
         int((by + bh / 2) * page.locator('.vv-panel[data-view="SD"] .vv-ui').evaluate("c => c.height") / SIZE)])
    assert edge == [0, 255, 255, 255]  # the cyan box on the structured difference
    page.mouse.move(0, 0)
    assert page.get_attribute("#vkvr-viewer", "data-highlight") is None


def test_flip_and_a_screenshot(viewer, tmp_path):
    page, c, a, b, errors = viewer
    page.select_option('select[name="layout"]', "flip")
    assert page.locator('.vv-panel[data-view="flip"]').is_visible()
    assert not page.locator('.vv-panel[data-view="A"]').is_visible()
    assert page.get_attribute("#vkvr-viewer", "data-flip-shows") == "A"
    page.keyboard.press("f")
    assert page.get_attribute("#vkvr-viewer", "data-flip-shows") == "B"
    y, x = np.argwhere(c.mask)[0]
    page.mouse.move(*pixel_point(page, "flip", x, y))
    assert page.locator('[data-readout="pixel"]').text_content() == f"{x}, {y}"
    assert readout(page, "B.R") == b[y, x, 0]
    page.select_option('select[name="layout"]', "side")
    page.locator('input[name="overlay"][value="silhouette"]').check()
    page.locator("#vkvr-viewer").scroll_into_view_if_needed()
    page.mouse.move(*pixel_point(page, "A", SIZE // 2, SIZE // 2))
    shot = pathlib.Path(os.environ.get("VKVR_SCREENSHOT_DIR", tmp_path)) / "report_viewer.png"
    page.screenshot(path=str(shot), clip=page.locator("#vkvr-viewer").bounding_box())
    import matplotlib.image
    picture = matplotlib.image.imread(shot)
    assert picture.shape[0] > 300 and picture.shape[1] > 600
    assert picture[..., :3].std() > 0.05
    assert errors == []
