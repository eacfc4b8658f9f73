"""The site address hook (scripts/rodrigues_site/hooks/site_address.py) on a tiny project.

The same two pages are built twice, with no address (a plain build) and with the site's,
the repository's and a version folder set as a release sets them: blocks that need a setting
appear only in the build that has it, with the setting's value, and never with a token or a
placeholder left; the BibTeX entry gets its ``url`` only with an address; ``CITATION.cff`` is
published with the addresses the build has, and the licences beside it.
"""

from __future__ import annotations

import re
from pathlib import Path

import yaml

from helpers import Build, assert_build_fails, build_site

ROOT = Path(__file__).resolve().parents[2]
HOOK = ROOT / "scripts" / "hooks" / "site_address.py"
SITE = "https://teach.example.org/rodrigues/0.1.0/"
REPO = "https://code.example.org/group/rodrigues"

CONFIG = """\
site_name: hook test
use_directory_urls: false
strict: true
theme:
  name: mkdocs
markdown_extensions:
  - md_in_html
hooks:
  - {hook}
"""

PAGES = {
    "index.md": """
        # Home

        Always here.

        <div markdown data-needs="site-url">
        Read at <%SITE_URL%>.
        </div>

        <div markdown data-needs="repository">
        Code at <%REPO_URL%>.
        </div>

        <div markdown data-needs="versions">
        ## Versions

        This is the folder `%VERSION%/`.

        </div>

        ```bibtex
        @misc{work2026,
          title   = {A work},
          version = {1.0},
          note    = {A note},
        }
        ```

        [The citation](CITATION.cff), [the licence](LICENSE.txt).
        """,
}


def build(tmp_path: Path, env: dict[str, str] | None = None) -> Build:
    config = CONFIG.format(hook=HOOK.as_posix())
    return build_site(tmp_path, config, PAGES, env=env)


def text(built: Build) -> str:
    """The page's own text, from its first sentence to its last link (the theme left out)."""
    shown = re.sub(r"<[^>]+>", "", built.page("index.html"))
    return shown[shown.index("Always here.") : shown.index("the licence")]


def test_a_plain_build_leaves_out_what_needs_an_address(tmp_path: Path) -> None:
    built = build(tmp_path, {"MIKE_DOCS_VERSION": ""})
    assert built.returncode == 0, built.log
    shown = text(built)
    assert "Always here." in shown
    for gone in ("Read at", "Code at", "Versions", "folder", "url", "%"):
        assert gone not in shown, f"{gone!r} in a build without its setting:\n{shown}"
    assert '<link rel="canonical"' not in built.page("index.html")
    cff = yaml.safe_load((built.site / "CITATION.cff").read_text(encoding="utf-8"))
    assert cff == yaml.safe_load((ROOT / "CITATION.cff").read_text(encoding="utf-8"))
    assert not {"url", "repository-code"} & set(cff)
    for source, served in (("LICENSE", "LICENSE.txt"), ("LICENSE-CONTENT", "LICENSE-CONTENT.txt")):
        assert (built.site / served).read_bytes() == (ROOT / source).read_bytes()


def test_a_release_build_fills_in_its_settings(tmp_path: Path) -> None:
    env = {"MIKE_DOCS_VERSION": "0.1.0"}
    config = (
        CONFIG.format(hook=HOOK.as_posix()) + f"site_url: {SITE}\nextra:\n  repository: {REPO}\n"
    )
    built = build_site(tmp_path, config, PAGES, env=env)
    assert built.returncode == 0, built.log
    shown = text(built)
    assert f"Read at {SITE}." in shown
    assert f"Code at {REPO}." in shown
    assert "This is the folder 0.1.0/." in shown
    assert "%" not in shown
    entry = shown[shown.index("@misc") :]
    fields = re.findall(r"^\s*(\w+)\s*=\s*\{(.*)\},$", entry, re.MULTILINE)
    assert fields == [
        ("title", "A work"),
        ("version", "1.0"),
        ("url", SITE),
        ("note", "A note"),
    ], entry
    cff = yaml.safe_load((built.site / "CITATION.cff").read_text(encoding="utf-8"))
    assert cff["url"] == SITE
    assert cff["repository-code"] == REPO


def test_a_block_naming_no_setting_fails_the_build(tmp_path: Path) -> None:
    pages = {"index.md": '# Home\n\n<div markdown data-needs="site-adress">\nText.\n</div>\n'}
    built = build_site(tmp_path, CONFIG.format(hook=HOOK.as_posix()), pages)
    assert_build_fails(built, "index.md", "site-adress")
