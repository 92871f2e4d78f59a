"""drlbench.report.browser and the page checks of tests/report/browser_checks.py on small hand-written pages:
a screenshot of a page with a heading, a table and an embedded PNG is not blank and a blank
page's is; the DOM names a broken image, a page whose script did not run, missing images and a
missing table of contents; the PDF has pages; the seconds until a page is ready, and a
script's value in it, through the DevTools protocol; Chromium's failures are named.

Skipped without Chromium (apt-get install chromium, or set CHROMIUM=<binary>); with
DRLBENCH_BROWSER_TEST=1 (.ci/run sets it where it installed Chromium) its absence fails them."""

import base64
import fcntl
import io
import os
import stat
import time

import pytest
from browser_checks import (
    NOT_FOUND,
    READY_SCRIPT,
    REQUIRED,
    blank_problems,
    check_report,
    chromium_or_skip,
    page_problems,
)

from drlbench.report import browser

pytestmark = [pytest.mark.browser, pytest.mark.slow]

if browser.find_chromium() is None and os.environ.get(REQUIRED) != "1":
    pytest.skip(NOT_FOUND, allow_module_level=True)


@pytest.fixture(autouse=True)
def chromium():
    return chromium_or_skip()  # fails each test where DRLBENCH_BROWSER_TEST=1 and Chromium is missing


def figure_png() -> str:
    """A data URI of a small matplotlib figure, the way the report embeds its figures."""
    from matplotlib.figure import Figure

    figure = Figure(figsize=(6, 3), dpi=100)
    axes = figure.subplots()
    axes.plot(range(50), [x * x for x in range(50)], linewidth=3)
    axes.fill_between(range(50), 0, [x * x for x in range(50)], alpha=0.3)
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png")
    return "data:image/png;base64," + base64.b64encode(buffer.getvalue()).decode()


def page(tmp_path, name, images, contents=True, script=True):
    """A page with a heading, a table of contents, a table and `images` (data URIs)."""
    nav = '<nav id="contents"><a href="#results">1 Results</a></nav>' if contents else ""
    figures = "".join(f'<figure><img alt="Figure {i}" src="{src}"></figure>' for i, src in enumerate(images, 1))
    path = tmp_path / name
    path.write_text(f"""<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>test</title>{READY_SCRIPT if script else ""}</head>
<body><h1>Benchmark report</h1>{nav}
<h2 id="results">1 Results</h2>
<table border="1"><tr><th>algorithm</th><th>return</th></tr>
<tr><td>PPO</td><td>1234.5</td></tr><tr><td>SAC</td><td>2345.6</td></tr></table>
{figures}</body></html>""")
    return path


BROKEN = "data:image/png;base64,AAAAnotapng"


@pytest.fixture(scope="module")
def png():
    return figure_png()


def test_a_page_screenshot_is_not_blank(tmp_path, png):
    shot = browser.screenshot(page(tmp_path, "good.html", [png]), tmp_path / "good.png")
    from matplotlib.image import imread

    assert imread(shot).shape[:2] == (900, 1280)
    assert blank_problems(shot) == []


def test_a_blank_page_screenshot_is_blank(tmp_path):
    blank = tmp_path / "blank.html"
    blank.write_text("<html><body></body></html>")
    (problem,) = blank_problems(browser.screenshot(blank, tmp_path / "blank.png"))
    assert "is blank: 0.00% of its pixels are not white" in problem


def test_a_complete_page_has_no_problems(tmp_path, png):
    good = page(tmp_path, "good.html", [png, png])
    assert 'data-ready="true"' in browser.dom(good)
    assert page_problems(browser.dom(good), expected_images=2) == []
    assert check_report(good, tmp_path / "check", expected_images=2) == []
    assert {p.name for p in (tmp_path / "check").iterdir()} == {"screenshot-full.png", "screenshot-top.png", "dom.html"}


def test_each_problem_of_a_page_is_named(tmp_path, png):
    bad = page(tmp_path, "bad.html", [png, BROKEN], contents=False)
    assert page_problems(browser.dom(bad), expected_images=3) == [
        "image 2 of 2 is broken (it did not decode): alt='Figure 2'",
        "2 images, fewer than the 3 expected",
        'no table of contents: no <nav id="contents">',
    ]
    unready = page(tmp_path, "unready.html", [png], script=False)
    assert page_problems(browser.dom(unready), expected_images=1) == ['the page\'s script did not finish: <body> lacks data-ready="true"']


def test_check_report_names_a_blank_page(tmp_path):
    blank = tmp_path / "blank.html"
    blank.write_text("<html><body></body></html>")
    problems = check_report(blank, tmp_path / "check", expected_images=1)
    assert [p.split(" /")[0] for p in problems[:2]] == ["the full screenshot", "the top screenshot"]
    assert all(" is blank: 0.00% of its pixels are not white" in p for p in problems[:2])
    assert problems[2:] == [
        'the page\'s script did not finish: <body> lacks data-ready="true"',
        "0 images, fewer than the 1 expected",
        'no table of contents: no <nav id="contents">',
    ]


def test_print_pdf(tmp_path, png):
    pdf = tmp_path / "out" / "page.pdf"
    pages = browser.print_pdf(page(tmp_path, "good.html", [png]), pdf)
    data = pdf.read_bytes()
    assert data.startswith(b"%PDF")
    assert pages >= 1 and browser.pdf_pages(data) == pages


def test_ready_seconds_and_evaluate(tmp_path, png):
    good = page(tmp_path, "good.html", [png])
    assert browser.ready_seconds(good) > 0
    assert browser.evaluate(good, "document.images[0].naturalWidth") == 600
    assert browser.evaluate(good, "[window.innerWidth, window.innerHeight]", width=800, height=600) == [800, 600]  # the viewport, exactly
    assert browser.evaluate(good, "matchMedia('print').matches") is False
    assert browser.evaluate(good, "matchMedia('print').matches", media="print") is True


def test_chromiums_pipe_ends_are_its_inherited_fds_3_and_4_even_where_their_dups_are_3_and_4():
    """Where fds 3 and 4 are free when Chromium's process maps its pipe (the performance benchmark,
    after matplotlib had closed its font files), the ends' dups are 3 and 4 themselves, and a dup2
    onto itself left them close-on-exec: Chromium closed its DevTools pipe at once. Checked in a
    forked process with 3 and 4 closed, the ends of two pipes above them."""
    pipes = os.pipe() + os.pipe()
    ends = [fcntl.fcntl(fd, fcntl.F_DUPFD_CLOEXEC, 100) for fd in (pipes[0], pipes[3])]  # a read end, another pipe's write end
    pid = os.fork()
    if pid == 0:  # the child reports by its exit status alone
        status = 1
        try:
            for fd in (3, 4):
                if _is_open(fd):
                    os.close(fd)
            browser._as_fds_3_and_4(*ends)
            same = all(os.fstat(fd).st_ino == os.fstat(end).st_ino for fd, end in zip((3, 4), ends))
            status = 0 if same and os.get_inheritable(3) and os.get_inheritable(4) else 1
        finally:
            os._exit(status)
    for fd in (*pipes, *ends):
        os.close(fd)
    assert os.waitstatus_to_exitcode(os.waitpid(pid, 0)[1]) == 0


def _is_open(fd: int) -> bool:
    try:
        os.fstat(fd)
    except OSError:
        return False
    return True


def test_a_page_that_never_gets_ready_times_out(tmp_path):
    with pytest.raises(browser.BrowserError, match="took over 2 s and was killed"):
        browser.ready_seconds(page(tmp_path, "unready.html", [], script=False), timeout=2)


def fake_chromium(tmp_path, body):
    script = tmp_path / "fake-chromium"
    script.write_text("#!/bin/sh\n" + body)
    script.chmod(script.stat().st_mode | stat.S_IXUSR)
    return script


def test_a_failing_chromium_is_named_with_its_status_and_stderr(tmp_path, monkeypatch):
    fake = fake_chromium(
        tmp_path,
        """
echo '[1:2:1214/040847.786846:ERROR:dbus/bus.cc:405] Failed to connect to the bus: no socket' >&2
echo 'the real reason' >&2
exit 3
""",
    )
    monkeypatch.setenv("CHROMIUM", str(fake))
    with pytest.raises(browser.BrowserError) as error:
        browser.dom(page(tmp_path, "good.html", []))
    message = str(error.value)
    assert f"{fake} exited with status 3" in message and "the real reason" in message
    assert "dbus" not in message


def test_a_chromium_that_closes_its_devtools_pipe_is_named_with_its_stderr(tmp_path, monkeypatch):
    monkeypatch.setenv("CHROMIUM", str(fake_chromium(tmp_path, "echo 'the real reason' >&2\nexit 3\n")))
    with pytest.raises(browser.BrowserError, match="closed its DevTools pipe:\n.*the real reason"):
        browser.ready_seconds(page(tmp_path, "good.html", []))


def test_a_hanging_chromium_is_killed(tmp_path, monkeypatch):
    monkeypatch.setenv("CHROMIUM", str(fake_chromium(tmp_path, "sleep 60 & sleep 60\n")))
    start = time.monotonic()
    with pytest.raises(browser.BrowserError, match="took over 1 s .* and was killed"):
        browser.screenshot(page(tmp_path, "good.html", []), tmp_path / "x.png", timeout=1)
    assert time.monotonic() - start < 10
    assert not (tmp_path / "x.png").exists()


def test_a_chromium_that_writes_nothing(tmp_path, monkeypatch):
    monkeypatch.setenv("CHROMIUM", str(fake_chromium(tmp_path, "exit 0\n")))
    with pytest.raises(browser.BrowserError, match="exited 0 but wrote no PDF"):
        browser.print_pdf(page(tmp_path, "good.html", []), tmp_path / "x.pdf")


def test_a_missing_page_or_chromium(tmp_path, monkeypatch):
    with pytest.raises(browser.BrowserError, match="is not a file"):
        browser.dom(tmp_path / "nothing.html")
    monkeypatch.setenv("CHROMIUM", str(tmp_path / "no-such-chromium"))
    assert browser.find_chromium() is None
    with pytest.raises(browser.ChromiumNotFound, match="is not an executable; apt-get install chromium"):
        browser.dom(page(tmp_path, "good.html", []))
    monkeypatch.delenv("CHROMIUM")
    monkeypatch.setenv("PATH", str(tmp_path))
    with pytest.raises(
        browser.ChromiumNotFound,
        match=r"Chromium not found \(tried chromium, chromium-browser, "
        r"google-chrome on PATH\): apt-get install chromium",
    ):
        browser.require_chromium()
