"""The references page links each entry back to the pages that cite it
(``rodrigues_site.hooks.citations``).

The hook's two functions are run on a synthetic references page and pages, and on the site's
own: every page of ``nav`` that links ``references.md#ref-KEY`` is named in the entry
``KEY``, found here by a search of the page sources that shares nothing with the hook.
"""

from __future__ import annotations

import re
from pathlib import Path

from rodrigues_site.hooks.citations import cited_by, with_backlinks

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"

REFERENCES = """# References

- A. Author, *A book*. · `author2001`
  {#ref-author2001}
- B. Other, *Another*. · `other2002`
  {#ref-other2002}
"""


def test_an_entry_names_each_page_that_cites_it_once_in_nav_order() -> None:
    pages = [
        (
            "b.md",
            "# Bee\n\nSee [A](references.md#ref-author2001) and again [A](references.md#ref-author2001).\n",
        ),
        ("a.md", "# Ay {#top}\n\nAs [A](references.md#ref-author2001) shows.\n"),
        ("references.md", REFERENCES + "\nSelf: [B](references.md#ref-other2002)\n"),
    ]
    out = with_backlinks(REFERENCES, pages)
    assert "  Cited in [Bee](b.md), [Ay](a.md).\n  {#ref-author2001}" in out
    # Cited only by the references page itself: no line.
    assert "`other2002`\n  {#ref-other2002}" in out
    assert out.count("Cited in") == 1


def nav_pages() -> list[str]:
    nav = (ROOT / "mkdocs.yml").read_text(encoding="utf-8").split("\nnav:\n", 1)[1]
    return re.findall(
        r"^\s*-\s+(?:[^:\n]+:\s+)?(\S+\.md)\s*$", nav.split("\n\n", 1)[0], re.MULTILINE
    )


def test_the_site_s_entries_name_every_citing_page() -> None:
    pages = [(p, (DOCS / p).read_text(encoding="utf-8")) for p in nav_pages()]
    out = with_backlinks((DOCS / "references.md").read_text(encoding="utf-8"), pages)
    expected: dict[str, set[str]] = {}
    for path, text in pages:
        if path != "references.md":
            for key in re.findall(r"references\.md#ref-(\w+)\)", text):
                expected.setdefault(key, set()).add(path)
    assert expected, "no page cites the references page"
    for key, paths in expected.items():
        line = re.search(rf"Cited in (.*)\.\n\s*\{{#ref-{key}\}}", out)
        assert line, f"{key} has no 'Cited in' line"
        assert set(re.findall(r"\]\(([^)]+)\)", line.group(1))) == paths, key
    assert set(cited_by(pages)) == set(expected)
