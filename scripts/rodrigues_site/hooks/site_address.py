r"""MkDocs hook: what the site says about where it lives, taken from the build's settings.

One job. The site's public address (``site_url``) and its repository's
(``extra.repository``) are each one setting of ``mkdocs.yml`` (read there from
``RODRIGUES_SITE_URL`` and ``RODRIGUES_REPO_URL``); a versioned deploy is a build by mike (``MIKE_DOCS_VERSION`` names
its folder). A plain build has none of them, and then what depends on them is left out:

* ``on_page_markdown``: a block ``<div markdown data-needs="NAME">`` of a page is kept only
  when the build has ``NAME`` (``site-url``, ``repository``, ``versions``), and inside a kept
  block ``%SITE_URL%``, ``%REPO_URL%`` and ``%VERSION%`` (the version's folder) become their
  values; a BibTeX ``@misc`` entry in a ``bibtex`` fence gets a ``url`` field with the
  address. An unknown ``NAME`` is a warning, so ``mkdocs build --strict`` fails on it.
* ``on_files``: the repository's ``CITATION.cff`` is published at the site's root, with
  ``url`` and ``repository-code`` added when the build has them, and the licences as
  ``LICENSE.txt`` and ``LICENSE-CONTENT.txt``, so that the cite page can link all three; the
  theme's JavaScript source maps are left out (debugging aids whose comments name local
  host names, while no built file may name a local address).
"""

from __future__ import annotations

import logging
import os
import re
from typing import Any

from mkdocs.structure.files import File, Files
from mkdocs.structure.pages import Page

from rodrigues_site.paths import ROOT

log = logging.getLogger("mkdocs.plugins.rodrigues.site_address")

#: Repository files published at the site's root, under the names the site serves them by.
PUBLISHED = {"CITATION.cff": "CITATION.cff", "LICENSE": "LICENSE.txt",
             "LICENSE-CONTENT": "LICENSE-CONTENT.txt"}  # fmt: skip
NEEDS_RE = re.compile(
    r'^<div markdown(?:="1")? data-needs="(?P<name>[^"]*)">[ \t]*\n(?P<body>.*?)^</div>[ \t]*$\n?',
    re.DOTALL | re.MULTILINE,
)
BIBTEX_RE = re.compile(r"^(?P<fence>```bibtex[ \t]*\n)(?P<body>.*?)^```", re.DOTALL | re.MULTILINE)
#: Where an entry's url goes: after its version field, else after its first line.
FIELD_AT_RE = re.compile(r"^(\s*version\s*=.*\n|@misc\{[^,\n]+,\n)", re.MULTILINE)


def settings(config: Any) -> dict[str, str]:
    """The build's settings that pages may depend on, by name; a missing one is absent."""
    found = {}
    if config.get("site_url"):
        found["site-url"] = str(config["site_url"])
    if config["extra"].get("repository"):
        found["repository"] = str(config["extra"]["repository"]).rstrip("/")
    version = os.environ.get("MIKE_DOCS_VERSION")
    if version:
        found["versions"] = version
    return found


def with_settings(markdown: str, have: dict[str, str], where: str) -> str:
    """``markdown`` with the blocks the build cannot fill removed and the others filled."""

    def block(m: re.Match[str]) -> str:
        name = m["name"]
        if name not in ("site-url", "repository", "versions"):
            log.warning("%s: data-needs=%r names no setting of the build", where, name)
            return ""
        if name not in have:
            return ""
        body = m["body"]
        for token, key in (("%SITE_URL%", "site-url"), ("%REPO_URL%", "repository"),
                           ("%VERSION%", "versions")):  # fmt: skip
            if token in body:
                if key not in have:
                    log.warning("%s: %s in a block that needs only %r", where, token, name)
                body = body.replace(token, have.get(key, ""))
        return f'<div markdown="1" data-needs="{name}">\n\n{body}\n</div>\n'

    markdown = NEEDS_RE.sub(block, markdown)
    if "site-url" in have:

        def bibtex(m: re.Match[str]) -> str:
            url = f"  url     = {{{have['site-url']}}},\n"
            body = m["body"]
            if "@misc{" in body:
                places = list(FIELD_AT_RE.finditer(body))
                at = places[1 if len(places) > 1 else 0].end()
                body = body[:at] + url + body[at:]
            return m["fence"] + body + "```"

        markdown = BIBTEX_RE.sub(bibtex, markdown)
    return markdown


def on_page_markdown(markdown: str, page: Page, config: Any, files: Files) -> str:
    if "data-needs=" not in markdown and "```bibtex" not in markdown:
        return markdown
    return with_settings(markdown, settings(config), page.file.src_uri)


def citation_file(text: str, have: dict[str, str]) -> str:
    """``CITATION.cff`` with the addresses the build has (Citation File Format 1.2.0 keys)."""
    for key, name in (("url", "site-url"), ("repository-code", "repository")):
        if name in have and not re.search(rf"^{key}:", text, re.MULTILINE):
            text = text.rstrip("\n") + f'\n{key}: "{have[name]}"\n'
    return text


def on_files(files: Files, config: Any) -> Files:
    for file in list(files):
        if file.src_uri.startswith("assets/") and file.src_uri.endswith(".map"):
            files.remove(file)
    have = settings(config)
    for source, name in PUBLISHED.items():
        text = (ROOT / source).read_text(encoding="utf-8")
        if source == "CITATION.cff":
            text = citation_file(text, have)
        files.append(File.generated(config, name, content=text))
    return files
