"""The report as data: chapters of sections of blocks (a figure, a table, a fold, a text, a
macro of the template), which template.html.j2 renders, and their numbering."""

from __future__ import annotations

import base64
import re
from collections.abc import Iterator, Mapping, Sequence
from typing import Any

import pandas as pd
from PIL import Image

from drlbench.plan.thesis_claims import VERDICTS
from drlbench.report.scale import scaled_verdict

#: A table of more rows than this shows its first SHOWN_ROWS; the rest are folded (still in the
#: page, sorted with the others, printed): the thesis-size comparison tables have a thousand rows.
LONG_TABLE = 20
SHOWN_ROWS = 10


def html_table(frame: pd.DataFrame, shown: int | None = None) -> str:
    """The table's HTML without pandas' indentation (a quarter of its bytes); with `shown`, its rows
    after the first `shown` in a second <tbody class="more" hidden>, which the template's script
    unfolds."""
    html = re.sub(r">[ \n]+<", "><", frame.to_html(index=False, escape=True, na_rep="–", border=0, classes="sortable"))
    for verdict in VERDICTS:  # a verdict reads at a glance, at this scale or not
        for label in (verdict, scaled_verdict(verdict, thesis_scale=False)):
            html = html.replace(f"<td>{label}</td>", f'<td class="verdict {verdict.replace(" ", "-")}">{label}</td>')
    if shown is not None and len(frame) > shown:
        head, body = html.split("<tbody>", 1)
        rows, tail = body.split("</tbody>", 1)
        cut = [m.start() for m in re.finditer(r"<tr[ >]", rows)][shown]
        html = f'{head}<tbody>{rows[:cut]}</tbody><tbody class="more" hidden>{rows[cut:]}</tbody>{tail}'
    return html


def embedded_png(path: str) -> tuple[str, tuple[int, int]]:
    """A figure as a data URI of its PNG (figures.png.save wrote it as a palette PNG), and its
    size in pixels."""
    with Image.open(path) as image:
        size = image.size
    with open(path, "rb") as handle:
        data = handle.read()
    return "data:image/png;base64," + base64.b64encode(data).decode(), size


def figure(path: str, caption: str) -> dict[str, Any]:
    src, (width, height) = embedded_png(path)
    return {"kind": "figure", "src": src, "width": width, "height": height, "caption": caption}


def table(frame: pd.DataFrame, caption: str, collapsed: bool = False) -> dict[str, Any]:
    """A table; `collapsed`: all of it folded (what few readers need), else a long one's rows
    beyond SHOWN_ROWS."""
    shown = None if collapsed or len(frame) <= LONG_TABLE else SHOWN_ROWS
    return {"kind": "table", "html": html_table(frame, shown), "caption": caption, "collapsed": collapsed, "rows": len(frame), "shown": shown}


def fold(summary: str, *blocks: dict[str, Any]) -> dict[str, Any] | None:
    """Blocks folded under one line (a task's figures), so that the report's first screens stay
    its findings; printed, they are open."""
    return {"kind": "fold", "summary": summary, "blocks": list(blocks)} if blocks else None


def text(words: str, note: bool = False) -> dict[str, Any]:
    return {"kind": "note" if note else "text", "text": words}


def macro(name: str, **names: Any) -> dict[str, Any]:
    """Fixed text of the template (its macro `name`), with the names it reads."""
    return {"kind": "macro", "name": name, "names": names}


def section(title: str, *blocks: dict[str, Any] | None) -> dict[str, Any]:
    return {"title": title, "blocks": [block for block in blocks if block]}


def chapter(key: str, title: str, intro: Sequence[dict[str, Any]], sections: Sequence[dict[str, Any]]) -> dict[str, Any]:
    return {"id": key, "title": title, "intro": list(intro), "sections": [s for s in sections if s["blocks"]]}


def blocks_of(chapter: Mapping[str, Any]) -> Iterator[dict[str, Any]]:
    """Every block of a chapter in reading order, those inside a fold included."""

    def walk(blocks):
        for block in blocks:
            yield block
            yield from walk(block.get("blocks", ()))

    yield from walk(chapter["intro"] + [b for sec in chapter["sections"] for b in sec["blocks"]])


def numbered(chapters: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Chapter numbers 1.., section numbers c.s, and Figure / Table numbers in reading order."""
    counts = {"figure": 0, "table": 0}
    for c, chap in enumerate(chapters, start=1):
        chap["number"] = str(c)
        for s, sec in enumerate(chap["sections"], start=1):
            sec["number"], sec["id"] = f"{c}.{s}", f"{chap['id']}-{s}"
        for block in blocks_of(chap):
            if block["kind"] in counts:
                counts[block["kind"]] += 1
                block["label"] = f"{block['kind'].capitalize()} {counts[block['kind']]}"
    return chapters
