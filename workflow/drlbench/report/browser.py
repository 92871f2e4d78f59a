"""Headless Chromium from Python: a page's screenshot, its PDF, its DOM after its scripts ran, the
seconds until it is ready, a script's value in it.

Each call starts one Chromium with a fresh temporary profile (`--user-data-dir`), under a
timeout; `--virtual-time-budget` lets the page's own script run (the report's marks the page
ready and its broken images) before Chromium takes the screenshot, prints or dumps. Chromium
exits 0 even when it could not load the page or write its file, so every output is checked here,
and a failure raises BrowserError naming the binary, the exit status and Chromium's stderr.
`ready_seconds` and `evaluate` drive Chromium through its DevTools protocol instead, in real
time, and wait for the page's `data-ready`.

The binary: $CHROMIUM if set (a name on PATH or a path), else the first of `chromium` (Debian's
package), `chromium-browser`, `google-chrome` on PATH."""

from __future__ import annotations

import contextlib
import functools
import json
import logging
import os
import re
import select
import shutil
import signal
import subprocess
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

CANDIDATES = ("chromium", "chromium-browser", "google-chrome")
INSTALL = "apt-get install chromium (Debian/Ubuntu), or set CHROMIUM=<binary>"
#: Seconds one Chromium may take for one page; the report (1 MB of embedded PNGs) takes 1-3.
TIMEOUT = 120
#: Seconds it may take to print one: the thesis-size report's 405 pages took 120-170 s on two busy cores.
PRINT_TIMEOUT = 900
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


def print_pdf(html: Path, pdf: Path, timeout: float = PRINT_TIMEOUT) -> int:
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


def ready_seconds(html: Path, timeout: float = TIMEOUT, width: int = 1280, height: int = 900) -> float:
    """Wall-clock seconds from asking a started Chromium to open the page until its script has
    marked it ready (`data-ready`) and the next frame is drawn. In real time: this runs without
    --virtual-time-budget, under which the page's clocks are virtual; and Chromium's start-up is
    not counted (it waits on about:blank first)."""
    with _devtools(width, height, timeout) as devtools:
        return devtools.open(html)


def evaluate(html: Path, expression: str, width: int = 1280, height: int = 900, media: str | None = None, timeout: float = TIMEOUT):
    """The value (JSON-like) of a JavaScript expression in the page once its script marked it
    ready, in a `width` x `height` window; `media="print"`: with the print stylesheet applied,
    laid out as on screen (the window's width, not the paper's)."""
    with _devtools(width, height, timeout) as devtools:
        if media:
            devtools.call("Emulation.setEmulatedMedia", media=media)
        devtools.open(html)
        return devtools.evaluate(expression)


@contextlib.contextmanager
def _devtools(width: int, height: int, timeout: float) -> Iterator[_DevTools]:
    with _profile() as tmp, _DevTools(_command(tmp, [f"--window-size={width},{height}"]), tmp, timeout) as devtools:
        # The viewport itself `width` x `height`: a headless window's is shorter than its size.
        devtools.call("Emulation.setDeviceMetricsOverride", width=width, height=height, deviceScaleFactor=1, mobile=False)
        yield devtools


#: Seconds between two looks at a loading page.
POLL = 0.02


class _Refused(BrowserError):
    """Chromium answered a DevTools call with an error."""


def _as_fds_3_and_4(read_end: int, write_end: int) -> None:
    """In Chromium's process before it starts: the pipe's ends as its fds 3 and 4, inherited. Each
    is dup'ed first (an end's own number may be 3 or 4); a dup may itself be 3 or 4 (where those
    were free, e.g. after matplotlib closed its font files), and dup2 onto itself leaves it
    close-on-exec: Chromium would start without its pipe and close it at once."""
    read, write = os.dup(read_end), os.dup(write_end)
    os.dup2(read, 3)
    os.dup2(write, 4)
    os.set_inheritable(3, True)
    os.set_inheritable(4, True)


class _DevTools:
    """One Chromium on about:blank, driven through the DevTools protocol on a pipe
    (--remote-debugging-pipe: it reads from its fd 3 and writes to its fd 4, one JSON message per
    NUL byte), attached to its page. Every call waits at most until `timeout` from the start."""

    def __init__(self, command: list[str], tmp: Path, timeout: float):
        self.command, self.tmp, self.deadline, self.timeout = command, tmp, time.monotonic() + timeout, timeout
        self.ids, self.buffer, self.session = 0, b"", None

    def __enter__(self) -> _DevTools:
        theirs_in, self.ours_out = os.pipe()
        self.ours_in, theirs_out = os.pipe()

        self.stderr = (self.tmp / "stderr").open("w+")
        command = [*self.command, "--remote-debugging-pipe", "about:blank"]
        self.process = subprocess.Popen(
            command,
            stdout=subprocess.DEVNULL,
            stderr=self.stderr,
            preexec_fn=functools.partial(_as_fds_3_and_4, theirs_in, theirs_out),
            close_fds=False,
            start_new_session=True,
        )
        os.close(theirs_in)
        os.close(theirs_out)
        try:
            pages = [t for t in self.call("Target.getTargets")["targetInfos"] if t["type"] == "page"]
            self.session = self.call("Target.attachToTarget", targetId=pages[0]["targetId"], flatten=True)["sessionId"]
        except BaseException:
            self.__exit__()
            raise
        return self

    def __exit__(self, *_) -> None:
        _kill(self.process)
        self.process.wait()
        os.close(self.ours_out)
        os.close(self.ours_in)
        self.stderr.close()

    def open(self, html: Path) -> float:
        """Open the page and wait for its `data-ready` and the frame after it; the seconds taken."""
        uri = _page(html).resolve().as_uri()
        start = time.monotonic()
        self.call("Page.navigate", url=uri)
        while not self.ready():
            time.sleep(POLL)
        self.evaluate("new Promise(done => requestAnimationFrame(() => setTimeout(done)))")
        return time.monotonic() - start

    def ready(self) -> bool:
        try:
            return self.evaluate("document.body?.dataset.ready === 'true'")
        except _Refused:  # asked between two documents
            return False

    def evaluate(self, expression: str):
        """The value of a JavaScript expression in the page (a promise's once it settles)."""
        result = self.call("Runtime.evaluate", expression=expression, returnByValue=True, awaitPromise=True)
        if "exceptionDetails" in result:
            raise BrowserError(f"{self.command[0]}: {expression} threw: {result['exceptionDetails']}")
        return result["result"].get("value")

    def call(self, method: str, **params) -> dict:
        self.ids += 1
        message = {"id": self.ids, "method": method, "params": params} | ({"sessionId": self.session} if self.session else {})
        try:
            os.write(self.ours_out, json.dumps(message).encode() + b"\0")
        except BrokenPipeError:
            raise self._error("closed its DevTools pipe") from None
        while True:
            while b"\0" in self.buffer:
                raw, self.buffer = self.buffer.split(b"\0", 1)
                reply = json.loads(raw)
                if reply.get("id") == self.ids:
                    if "error" in reply:
                        raise _Refused(f"{self.command[0]} answered {method} with {reply['error']}")
                    return reply["result"]
            left = self.deadline - time.monotonic()
            if left <= 0 or not select.select([self.ours_in], [], [], left)[0]:
                raise self._error(f"took over {self.timeout:g} s and was killed")
            chunk = os.read(self.ours_in, 1 << 16)
            if not chunk:
                raise self._error("closed its DevTools pipe")
            self.buffer += chunk

    def _error(self, what: str) -> BrowserError:
        self.stderr.seek(0)
        return BrowserError(f"{self.command[0]} {what}{_tail(self.stderr.read())}")


def pdf_pages(data: bytes) -> int:
    """Pages of a PDF as Chromium writes it (one uncompressed `/Type /Page` dictionary each)."""
    return len(re.findall(rb"/Type\s*/Page(?![A-Za-z])", data))


@contextlib.contextmanager
def _profile() -> Iterator[Path]:
    """A temporary directory for Chromium's profile and the file it writes."""
    with tempfile.TemporaryDirectory(prefix="drlbench-chromium-") as tmp:
        yield Path(tmp)


def _command(tmp: Path, args: list[str]) -> list[str]:
    command = [
        require_chromium(),
        "--headless",
        "--disable-gpu",
        # Chromium's own shared memory is /dev/shm, which containers often make 64 MB: too little.
        "--disable-dev-shm-usage",
        "--no-first-run",
        "--no-default-browser-check",
        f"--user-data-dir={tmp / 'profile'}",
        *args,
    ]
    if os.geteuid() == 0:
        # Chromium refuses to start as root with its sandbox on; the page is our own file.
        command.insert(1, "--no-sandbox")
    return command


def _page(html: Path) -> Path:
    html = Path(html)
    if not html.is_file():
        raise BrowserError(f"no page to open: {html} is not a file")
    return html


def _run(html: Path, tmp: Path, args: list[str], timeout: float) -> tuple[str, str]:
    html = _page(html)
    command = _command(tmp, [f"--virtual-time-budget={VIRTUAL_TIME_BUDGET}", *args, html.resolve().as_uri()])
    binary = command[0]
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
