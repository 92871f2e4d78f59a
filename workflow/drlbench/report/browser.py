"""Headless Chromium from Python: a page's screenshot, its PDF, its DOM after its scripts ran.

Each call starts one Chromium with a fresh temporary profile (`--user-data-dir`), under a
timeout; `--virtual-time-budget` lets the page's own script run (the report's marks the page
ready and its broken images) before Chromium takes the screenshot, prints or dumps. Chromium
exits 0 even when it could not load the page or write its file, so every output is checked here,
and a failure raises BrowserError naming the binary, the exit status and Chromium's stderr.

The binary: $CHROMIUM if set (a name on PATH or a path), else the first of `chromium` (Debian's
package), `chromium-browser`, `google-chrome` on PATH."""

from __future__ import annotations

import contextlib
import logging
import os
import re
import shutil
import signal
import subprocess
import tempfile
from collections.abc import Iterator
from pathlib import Path

CANDIDATES = ("chromium", "chromium-browser", "google-chrome")
INSTALL = "apt-get install chromium (Debian/Ubuntu), or set CHROMIUM=<binary>"
#: Seconds one Chromium may take for one page; the report (1 MB of embedded PNGs) takes 1-3.
TIMEOUT = 120
#: Virtual milliseconds the page gets to load and run its scripts: virtual time runs ahead as soon
#: as nothing is pending, so this costs nothing on a page that loads at once.
VIRTUAL_TIME_BUDGET = 10_000
#: Lines of stderr an error quotes.
STDERR_TAIL = 20
#: Chromium's stderr lines that say nothing about the page: no D-Bus in a container or CI job
#: (dozens of them on every start), and Debian's /usr/bin/chromium wrapper tripping over a
#: /dev/shm mounted twice (`[: N: unexpected operator`). Dropped from errors and logs.
NOISE = re.compile(r"ERROR:dbus/|Failed to connect to the bus|org\.freedesktop|^\S+: \d+: \[: .*unexpected operator")

logger = logging.getLogger("drlbench.browser")


class BrowserError(RuntimeError):
    """Chromium is missing, failed, timed out, or wrote nothing."""


class ChromiumNotFound(BrowserError):
    pass


def find_chromium() -> str | None:
    """The path of the Chromium to run, or None if there is none."""
    override = os.environ.get("CHROMIUM")
    if override:
        return shutil.which(override)
    for name in CANDIDATES:
        found = shutil.which(name)
        if found:
            return found
    return None


def require_chromium() -> str:
    found = find_chromium()
    if found:
        return found
    override = os.environ.get("CHROMIUM")
    if override:
        raise ChromiumNotFound(f"CHROMIUM={override} is not an executable; {INSTALL}")
    raise ChromiumNotFound(f"Chromium not found (tried {', '.join(CANDIDATES)} on PATH): {INSTALL}")


def screenshot(html: Path, png: Path, width: int = 1280, height: int = 900, timeout: float = TIMEOUT) -> Path:
    """A PNG of the page's top `width` x `height` pixels (a taller window takes more of the page;
    what lies below the page's end is its background)."""
    with _profile() as tmp:
        out = tmp / "screenshot.png"
        args = [f"--window-size={width},{height}", "--hide-scrollbars", f"--screenshot={out}"]
        _, stderr = _run(html, tmp, args, timeout)
        _check_written(out, b"\x89PNG\r\n\x1a\n", "screenshot", html, stderr)
        return _move(out, png)


def print_pdf(html: Path, pdf: Path, timeout: float = TIMEOUT) -> int:
    """Print the page as Chromium prints it (its print media rules, no header or footer lines) to
    `pdf`; the number of pages."""
    with _profile() as tmp:
        out = tmp / "page.pdf"
        _, stderr = _run(html, tmp, [f"--print-to-pdf={out}", "--no-pdf-header-footer"], timeout)
        _check_written(out, b"%PDF", "PDF", html, stderr)
        pages = pdf_pages(out.read_bytes())
        _move(out, pdf)
        return pages


def dom(html: Path, timeout: float = TIMEOUT, width: int = 1280, height: int = 900) -> str:
    """The page's DOM, serialized, once its scripts ran in a `width` x `height` window (what a
    script measures of the layout, it measures there)."""
    with _profile() as tmp:
        stdout, stderr = _run(html, tmp, [f"--window-size={width},{height}", "--dump-dom"], timeout)
        if "<html" not in stdout.lower():
            raise BrowserError(f"{find_chromium()} --dump-dom printed no page for {html}{_tail(stderr)}")
        return stdout


def pdf_pages(data: bytes) -> int:
    """Pages of a PDF as Chromium writes it (one uncompressed `/Type /Page` dictionary each)."""
    return len(re.findall(rb"/Type\s*/Page(?![A-Za-z])", data))


@contextlib.contextmanager
def _profile() -> Iterator[Path]:
    """A temporary directory for Chromium's profile and the file it writes."""
    with tempfile.TemporaryDirectory(prefix="drlbench-chromium-") as tmp:
        yield Path(tmp)


def _run(html: Path, tmp: Path, args: list[str], timeout: float) -> tuple[str, str]:
    html = Path(html)
    if not html.is_file():
        raise BrowserError(f"no page to open: {html} is not a file")
    binary = require_chromium()
    command = [
        binary,
        "--headless",
        "--disable-gpu",
        # Chromium's own shared memory is /dev/shm, which containers often make 64 MB: too little.
        "--disable-dev-shm-usage",
        "--no-first-run",
        "--no-default-browser-check",
        f"--user-data-dir={tmp / 'profile'}",
        f"--virtual-time-budget={VIRTUAL_TIME_BUDGET}",
        *args,
        html.resolve().as_uri(),
    ]
    if os.geteuid() == 0:
        # Chromium refuses to start as root with its sandbox on; the page is our own file.
        command.insert(1, "--no-sandbox")
    # Its own session, so that a timeout kills the renderer and helper processes too.
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        stdout, stderr = process.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        _kill(process)
        stdout, stderr = process.communicate()
        raise BrowserError(f"{binary} took over {timeout:g} s on {html} and was killed{_tail(stderr)}") from None
    finally:
        _kill(process)  # helpers Chromium may have left behind
    for line in _meaningful(stderr):
        logger.info("chromium: %s", line)
    if process.returncode != 0:
        raise BrowserError(f"{binary} exited with status {process.returncode} on {html}{_tail(stderr)}")
    failed = [line for line in _meaningful(stderr) if "Page load failed" in line or "Failed to write" in line]
    if failed:
        raise BrowserError(f"{binary} failed on {html} (though it exited 0){_tail(stderr)}")
    return stdout, stderr


def _kill(process: subprocess.Popen) -> None:
    try:
        os.killpg(process.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


def _meaningful(stderr: str) -> list[str]:
    return [line for line in stderr.splitlines() if line.strip() and not NOISE.search(line)]


def _tail(stderr: str) -> str:
    lines = _meaningful(stderr or "")[-STDERR_TAIL:]
    return ":\n" + "\n".join(lines) if lines else " (its stderr says nothing beyond D-Bus noise)"


def _check_written(out: Path, magic: bytes, what: str, html: Path, stderr: str) -> None:
    if not out.is_file() or out.stat().st_size == 0:
        raise BrowserError(f"{find_chromium()} exited 0 but wrote no {what} of {html}{_tail(stderr)}")
    with out.open("rb") as handle:
        if handle.read(len(magic)) != magic:
            raise BrowserError(f"{find_chromium()} wrote a {what} of {html} that is not one{_tail(stderr)}")


def _move(out: Path, dest: Path) -> Path:
    dest = Path(dest)
    dest.parent.mkdir(parents=True, exist_ok=True)
    shutil.move(out, dest)
    return dest
