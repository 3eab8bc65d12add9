"""The docs stand alone: nothing points outside the repository, and every local link resolves.

Every Markdown page (README.md, docs/) and every source file is read as text: none may cite a
file the repository does not hold (a ``spec/`` page, a design note, a folder beside the
checkout), and every relative link of a page must name a file of the repository.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PAGES = sorted([REPO / "README.md", *(REPO / "docs").rglob("*.md")])
SOURCES = sorted(
    p
    for d in ("src", "tests", "examples", "benchmarks")
    for p in (REPO / d).rglob("*.py")
    if p != Path(__file__).resolve()  # this file spells out what it looks for
)
#: What only a reader beside this repository could open.
OUTSIDE = re.compile(r"spec/[A-Z]+\.md|\bDESIGN\.md|\.\./shared\b|\bshared/(spec|paper)\b")
LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")


def _rel(p: Path) -> str:
    return p.relative_to(REPO).as_posix()


def outside_citations(text: str) -> list[str]:
    """The lines of ``text`` that cite something outside the repository."""
    return [
        f"{n}: {line.strip()[:80]}"
        for n, line in enumerate(text.splitlines(), 1)
        if OUTSIDE.search(line)
    ]


@pytest.mark.parametrize("path", PAGES + SOURCES, ids=_rel)
def test_nothing_cites_a_file_outside_the_repository(path):
    assert outside_citations(path.read_text(encoding="utf-8")) == []


@pytest.mark.parametrize("page", PAGES, ids=_rel)
def test_every_local_link_of_a_page_resolves(page):
    text = page.read_text(encoding="utf-8")
    bad = []
    for target in LINK.findall(text):
        if re.match(r"[a-z]+:", target) or target.startswith("#"):
            continue  # a web address or an anchor on the same page
        file = target.split("#", 1)[0]
        if not (page.parent / file).exists():
            bad.append(target)
    assert bad == []


def test_the_checks_catch_what_they_look_for():
    assert outside_citations("see spec/WELDS.md for the frames") != []
    assert outside_citations("the contracts in DESIGN.md") != []
    assert outside_citations("copied from ../shared/reference") != []
    assert outside_citations("see docs/welds.md and docs/default-design.md") == []
