"""Checks of a rendered page, through headless Chromium (drlbench.report.browser): that a screenshot of
it is not blank, and that its DOM, once its script ran, says the page is complete.

The page's script (the report's, and tests/report/test_browser.py's pages) runs after load, adds the
class `broken` to every <img> whose naturalWidth is 0, then sets `document.body.dataset.ready =
"true"`; without that script, or when it throws, the body lacks data-ready="true".

Importable from any test module: pytest puts tests/ on sys.path (the rootdir's conftest.py
and the test modules are imported in its "prepend" mode, and tests/ has no __init__.py)."""

from __future__ import annotations

import os
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest

from drlbench.report import browser

READY_SCRIPT = """<script>
window.addEventListener("load", () => {
  for (const img of document.images) if (img.naturalWidth === 0) img.classList.add("broken");
  document.body.dataset.ready = "true";
});
</script>"""

NOT_FOUND = "Chromium not found: apt-get install chromium, or set CHROMIUM=<binary>"
#: Set where Chromium is installed (.ci/run does, after installing it): then a missing Chromium
#: fails the browser tests instead of skipping them.
REQUIRED = "DRLBENCH_BROWSER_TEST"

#: A screenshot is blank when under this fraction of its pixels is darker than near-white ...
MIN_INK = 0.01
#: ... or when its grey levels (0-255) vary less than this: one flat colour, white or not.
MIN_STD = 10.0
#: Near-white: a grey level at or above this is paper.
WHITE = 250


def chromium_or_skip() -> str:
    """In a test: Chromium's path. Without one the test is skipped, or fails where
    DRLBENCH_BROWSER_TEST=1."""
    try:
        return browser.require_chromium()
    except browser.ChromiumNotFound as error:
        missing = str(error)
    if os.environ.get(REQUIRED) == "1":
        pytest.fail(f"{REQUIRED}=1 but {missing}", pytrace=False)
    pytest.skip(NOT_FOUND)


def blank_problems(png: Path, what: str = "screenshot") -> list[str]:
    """[] if the PNG shows something; else one line saying why it counts as blank. White rows
    at the bottom are not counted: a window taller than the page shows white below its end."""
    import matplotlib.image

    pixels = matplotlib.image.imread(png)  # floats in [0, 1], RGB or RGBA
    grey = pixels[..., :3].mean(axis=-1) * 255 if pixels.ndim == 3 else pixels * 255
    inked_rows = np.flatnonzero((grey < WHITE).any(axis=1))
    grey = grey[: inked_rows[-1] + 1] if inked_rows.size else grey
    ink, std = float(np.mean(grey < WHITE)), float(grey.std())
    if ink < MIN_INK or std < MIN_STD:
        return [
            f"{what} {png} is blank: {ink:.2%} of its pixels are not white (at least {MIN_INK:.0%} "
            f"needed), grey-level std {std:.1f} (at least {MIN_STD:g} needed)"
        ]
    return []


class _Page(HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.body: dict | None = None
        self.images: list[dict] = []
        self.contents = False

    def handle_starttag(self, tag, attrs):
        attrs = {name: value or "" for name, value in attrs}
        if tag == "body" and self.body is None:
            self.body = attrs
        elif tag == "img":
            self.images.append(attrs)
        elif tag == "nav" and attrs.get("id") == "contents":
            self.contents = True


def _describe(image: dict) -> str:
    for name in ("alt", "id", "title"):
        if image.get(name):
            return f"{name}={image[name]!r}"
    src = image.get("src", "")
    return f"src={src[:60] + '...' if len(src) > 60 else src!r}"


def page_problems(dom: str, expected_images: int) -> list[str]:
    """What is wrong with a page, from its DOM as Chromium dumps it after the page's script ran;
    [] for a complete page."""
    page = _Page()
    page.feed(dom)
    page.close()
    problems = []
    if page.body is None or page.body.get("data-ready") != "true":
        problems.append('the page\'s script did not finish: <body> lacks data-ready="true"')
    for number, image in enumerate(page.images, 1):
        if "broken" in image.get("class", "").split():
            problems.append(f"image {number} of {len(page.images)} is broken (it did not decode): {_describe(image)}")
    if len(page.images) < expected_images:
        problems.append(f"{len(page.images)} images, fewer than the {expected_images} expected")
    if not page.contents:
        problems.append('no table of contents: no <nav id="contents">')
    return problems


def check_report(report_html: Path, out_dir: Path, expected_images: int) -> list[str]:
    """Render `report_html` in headless Chromium: a tall screenshot (1280 x 9000, the top of a
    long page), one of its first screen (1280 x 900) and its DOM, all kept in `out_dir`
    (screenshot-full.png, screenshot-top.png, dom.html) to look at. [] if neither screenshot
    is blank and page_problems finds nothing; else every problem, one line each. Raises
    browser.BrowserError where Chromium is missing or fails."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    problems = []
    for name, height in (("full", 9000), ("top", 900)):
        png = browser.screenshot(report_html, out_dir / f"screenshot-{name}.png", width=1280, height=height)
        problems += blank_problems(png, f"the {name} screenshot")
    page = browser.dom(report_html)
    (out_dir / "dom.html").write_text(page)
    return problems + page_problems(page, expected_images)
