"""The report at thesis size opens at its summary: a long table shows its first rows and folds
the rest (all still in the page, sorted together, printed), a task's figures are folded, the
contents list only the chapters until unfolded, and figures are embedded as their files are. Checked
on a page of a thesis-size report's shape (four studies of twelve tasks, thousand-row tables),
built from the report's own blocks; the browser tests render it in headless Chromium."""

from __future__ import annotations

import base64
import io
import re

import pandas as pd
import pytest
from browser_checks import chromium_or_skip
from PIL import Image, ImageDraw

from drlbench.report import blocks, browser, document

TASKS, STUDIES, FIGURES_PER_TASK, LONGEST = 12, 4, 5, 1000


def frame(rows: int) -> pd.DataFrame:
    """Rows whose `value` falls from rows - 1 to 0, so that a sort by it reverses them."""
    return pd.DataFrame({"environment": [f"library {i % 3}/task {i % TASKS}" for i in range(rows)], "value": range(rows - 1, -1, -1)})


@pytest.fixture(scope="module")
def png(tmp_path_factory):
    """A figure as matplotlib draws one: RGBA, a white ground, anti-aliased coloured lines."""
    image = Image.new("RGBA", (600, 200), "white")
    draw = ImageDraw.Draw(image)
    for k, colour in enumerate(("#1f77b4", "#ff7f0e", "#2ca02c")):
        draw.line([(x, 100 + (40 - 20 * k) * ((x // 25) % 2)) for x in range(0, 600, 25)], fill=colour, width=3)
    path = tmp_path_factory.mktemp("figure") / "figure.png"
    image.save(path)
    return path


def thesis_size_chapters(png) -> list[dict]:
    summary = blocks.chapter(
        "summary",
        "Summary: what was found",
        [blocks.text("189 comparative claims of the thesis's Chapter 4 were tested on these results.")],
        [blocks.section("The thesis's claims", blocks.table(frame(10), "Claims per verdict."), blocks.table(frame(25), "The claims decided."))]
        + [blocks.section(f"Study {s}", blocks.table(frame(TASKS), "The best arm per environment.")) for s in range(STUDIES)],
    )
    titled = [f"Study {s}: a title as long as the port study's (beyond the thesis)" for s in range(STUDIES)]
    studies = [
        blocks.chapter(
            f"study-{s}",
            titled[s],
            [blocks.text("What ran.")],
            [
                blocks.section(
                    f"Task {t}",
                    blocks.fold(f"Task {t}: {FIGURES_PER_TASK} figures", *[blocks.figure(png, f"figure {f}") for f in range(FIGURES_PER_TASK)]),
                )
                for t in range(TASKS)
            ]
            + [blocks.section("Comparisons", blocks.table(frame(LONGEST), "Every pair of algorithms."))],
        )
        for s in range(STUDIES)
    ]
    # The other chapters, with the thesis-size report's sections (their titles as long).
    others = [
        ("claims", ["Evaluated here", "Not run here"]),
        ("comparisons", titled),
        ("across", titled),
        ("discussed", [f"{what}: {title}" for what in ("Value-estimate bias", "Cost") for title in titled] + ["Published numbers"]),
        (
            "method",
            ["Software", "Environments", "Protocol (Section 3.1)", "Scale", "Table 3.1 in this code base: the mapping", "Where they differ", "Hyperparameters"],
        ),
    ]
    rest = [blocks.chapter(key, key.capitalize(), [], [blocks.section(title, blocks.text("Text.")) for title in sections]) for key, sections in others]
    return blocks.numbered([summary, *studies, *rest])


@pytest.fixture(scope="module")
def page(png):
    return document.render(thesis_size_chapters(png), built="now", partial=True, miniature=None, runs={"asked": 6000, "distinct": 4800, "finished": 4800})


@pytest.fixture
def page_file(page, tmp_path):
    path = tmp_path / "report.html"
    path.write_text(page)
    return path


def bodies(html: str) -> list[tuple[str, list[str]]]:
    """Each <tbody> of the first table in `html`: its opening tag and its rows' `value` cells."""
    table = re.search(r"<table.*?</table>", html, re.S).group(0)
    return [(tag, re.findall(r"<tr><td>[^<]*</td><td>(\d+)</td></tr>", rows)) for tag, rows in re.findall(r"(<tbody[^>]*>)(.*?)</tbody>", table, re.S)]


def test_a_long_table_shows_its_first_rows_and_folds_the_rest():
    block = blocks.table(frame(LONGEST), "Every pair.")
    (shown_tag, shown), (more_tag, more) = bodies(block["html"])
    assert shown_tag == "<tbody>" and more_tag == '<tbody class="more" hidden>'
    assert len(shown) == blocks.SHOWN_ROWS and block["shown"] == blocks.SHOWN_ROWS
    assert shown + more == [str(v) for v in range(LONGEST - 1, -1, -1)]  # every row, in order


def test_a_short_or_collapsed_table_is_not_cut():
    for block in (blocks.table(frame(blocks.LONG_TABLE), "Short."), blocks.table(frame(LONGEST), "Few need it.", collapsed=True)):
        ((tag, rows),) = bodies(block["html"])
        assert tag == "<tbody>" and len(rows) == block["rows"] and block["shown"] is None


def test_a_figure_is_embedded_as_its_file_of_its_size(png):
    block = blocks.figure(png, "A figure.")
    assert block["src"] == "data:image/png;base64," + base64.b64encode(png.read_bytes()).decode()
    assert (block["width"], block["height"]) == Image.open(png).size


def test_above_the_summary_only_the_title_notes_and_contents(page):
    summary = page.index('<h2 id="summary">')
    assert page.index("<table") > summary and page.index("<img") > summary
    nav = re.search(r'<nav id="contents">.*?</nav>', page, re.S).group(0)
    chapters, folded = nav.split("<details>", 1)
    assert chapters.count("<li>") == 1 + STUDIES + 5  # the chapters in one line ...
    assert folded.count('<li><a href="#study-0-') == TASKS + 1  # ... their sections folded
    folds = re.findall(r'<details class="fold">.*?</details>', page, re.S)
    assert len(folds) == STUDIES * TASKS and all(fold.count("<img") == FIGURES_PER_TASK for fold in folds)
    assert page.count("<img") == STUDIES * TASKS * FIGURES_PER_TASK and f"{STUDIES * TASKS * FIGURES_PER_TASK} figures." in page
    assert f"<b>Figure {STUDIES * TASKS * FIGURES_PER_TASK}.</b>" in page  # figures in folds are numbered too


#: The layout of the first screen, once the page's script ran.
FIRST_SCREEN = """JSON.stringify({
  summary: document.getElementById("summary").getBoundingClientRect().bottom,
  findings: document.querySelector("#summary ~ p").getBoundingClientRect().bottom,
  table: document.querySelector("#summary ~ p.caption").getBoundingClientRect().top,
  width: window.innerWidth, height: window.innerHeight,
})"""


@pytest.mark.browser
@pytest.mark.slow
def test_the_first_screen_of_a_thesis_size_report_is_its_summary(page_file):
    chromium_or_skip()
    measured = pd.read_json(io.StringIO(browser.evaluate(page_file, FIRST_SCREEN, width=1280, height=900)), typ="series")
    assert measured["width"] == 1280 and measured["height"] == 900
    assert measured["summary"] < measured["findings"] < measured["table"] < 900, measured.to_dict()


#: Unfold the first long table's rows; then sort it by its `value` column, smallest first.
UNFOLD_AND_SORT = """(async () => {
  const table = document.querySelector("tbody.more").closest("table"), fold = table.closest(".scroll").nextElementSibling;
  const values = body => [...body.rows].map(row => Number(row.cells[1].textContent));
  const before = table.tBodies[1].hidden;
  fold.querySelector("summary").click();
  await new Promise(done => setTimeout(done, 50));  // the toggle event comes as a task of its own
  const unfolded = !table.tBodies[1].hidden;
  table.tHead.rows[0].cells[1].click();
  return JSON.stringify({before, unfolded, shown: values(table.tBodies[0]), more: values(table.tBodies[1])});
})()"""


@pytest.mark.browser
@pytest.mark.slow
def test_folded_rows_unfold_and_sort_with_the_shown_ones(page_file):
    chromium_or_skip()
    result = pd.read_json(io.StringIO(browser.evaluate(page_file, UNFOLD_AND_SORT)), typ="series")
    assert result["before"] and result["unfolded"]
    rows = 25  # the first long table: the summary's claims decided
    assert list(result["shown"]) == list(range(blocks.SHOWN_ROWS))
    assert list(result["more"]) == list(range(blocks.SHOWN_ROWS, rows))


#: The rows and images not shown, and the fold lines shown (checkVisibility: not in a display:none
#: or closed <details> subtree).
NOT_SHOWN = """JSON.stringify({
  rows: [...document.querySelectorAll("tr")].filter(row => !row.checkVisibility()).length,
  images: [...document.images].filter(image => !image.checkVisibility()).length,
  summaries: [...document.querySelectorAll("summary")].filter(summary => summary.checkVisibility()).length,
})"""


@pytest.mark.browser
@pytest.mark.slow
def test_printed_everything_folded_is_laid_out(page_file):
    chromium_or_skip()
    on_screen = pd.read_json(io.StringIO(browser.evaluate(page_file, NOT_SHOWN)), typ="series")
    assert on_screen["rows"] > 0 and on_screen["images"] > 0  # folded on screen ...
    printed = pd.read_json(io.StringIO(browser.evaluate(page_file, NOT_SHOWN, media="print")), typ="series")
    assert printed.to_dict() == {"rows": 0, "images": 0, "summaries": 0}  # ... laid out in print, without the fold lines


@pytest.mark.browser
@pytest.mark.slow
def test_the_pdf_prints_what_is_folded(page, tmp_path):
    """As many pages as the same page with every fold open, and more than without what is folded."""
    chromium_or_skip()
    unfolded = page.replace("<details", "<details open").replace('<tbody class="more" hidden>', "<tbody>")
    without = re.sub(r'<tbody class="more" hidden>.*?</tbody>', "", re.sub(r'<details class="fold">.*?</details>', "", page, flags=re.S), flags=re.S)
    pages = {}
    for name, html in (("folded", page), ("unfolded", unfolded), ("without", without)):
        (tmp_path / f"{name}.html").write_text(html)
        pages[name] = browser.print_pdf(tmp_path / f"{name}.html", tmp_path / f"{name}.pdf")
    assert pages["folded"] == pages["unfolded"] > pages["without"], pages
