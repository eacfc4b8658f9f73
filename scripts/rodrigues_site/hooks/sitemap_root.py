"""MkDocs hook: list the site's root in sitemap.xml, so that Material's version selector
keeps the reader on the same page when switching versions.

With use_directory_urls: false the home page's sitemap entry is .../index.html; Material
maps a page across versions only when the common prefix of the sitemap's URLs (the
version's root, .../0.1.0/) is itself listed, and otherwise falls back to the root of the
chosen version.
"""

from __future__ import annotations

import gzip
import re
from pathlib import Path
from typing import Any


def on_post_build(config: Any, **kwargs: Any) -> None:
    site_url = config.get("site_url")
    if not site_url:
        return
    root = site_url if site_url.endswith("/") else site_url + "/"
    path = Path(config["site_dir"]) / "sitemap.xml"
    text = path.read_text(encoding="utf-8")
    if f"<loc>{root}</loc>" in text:
        return
    text, count = re.subn(
        r"(<urlset\b[^>]*>)",
        rf"\1\n    <url>\n         <loc>{root}</loc>\n    </url>",
        text,
        count=1,
    )
    if count != 1:
        raise ValueError(f"{path}: no <urlset> element")
    path.write_text(text, encoding="utf-8")
    with gzip.GzipFile(path.with_suffix(".xml.gz"), "wb", mtime=0) as gz:
        gz.write(text.encode("utf-8"))
