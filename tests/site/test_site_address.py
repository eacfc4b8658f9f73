"""What leaves the site carries no local address, and a plain build invents no public one.

Every built file (pages, notebooks, the archive's members, the sitemap, data files, scripts)
is read byte for byte for the loopback names a development server uses. A build without a
public address (``site_url`` unset, as ``make build`` makes it) has no canonical link and a
sitemap that lists nothing, instead of a placeholder address.
"""

from __future__ import annotations

import io
import re
import zipfile
from pathlib import Path
from typing import Any

#: What a development server's address looks like, in any case.
LOCAL_RE = re.compile(rb"127\.0\.0\.1|localhost|\[::1\]", re.IGNORECASE)


def local_addresses(name: str, data: bytes) -> list[str]:
    found = []
    for match in LOCAL_RE.finditer(data):
        context = data[max(0, match.start() - 40) : match.end() + 40]
        found.append(f"{name}: ...{context.decode('utf-8', 'replace')}...")
    if name.endswith((".zip", ".whl")):
        with zipfile.ZipFile(io.BytesIO(data)) as zf:
            for member in zf.namelist():
                found += local_addresses(f"{name}!{member}", zf.read(member))
    return found


def test_no_built_file_names_a_local_address(site_dir: Path) -> None:
    files = [p for p in sorted(site_dir.rglob("*")) if p.is_file()]
    assert any(p.suffix == ".ipynb" for p in files), "no notebook in the site: wrong folder?"
    found = []
    for path in files:
        found += local_addresses(str(path), path.read_bytes())
    found = [f.replace(str(site_dir) + "/", "") for f in found]
    assert not found, "local addresses in the built site:\n" + "\n".join(found[:20])


def test_pages_give_an_address_only_when_the_build_has_one(site: Any) -> None:
    """With an address, every page's canonical link is under the sitemap's root; without
    one (a plain build), no page has a canonical link and the sitemap lists nothing."""
    sitemap = (site.path / "sitemap.xml").read_text(encoding="utf-8")
    locs = re.findall(r"<loc>([^<]+)</loc>", sitemap)
    canonical = {}
    for name in site.names():
        links = [
            e.attrs["href"]
            for e in site.page(name).root.iter()
            if e.tag == "link" and e.attrs.get("rel") == "canonical"
        ]
        canonical[name] = links[0] if links else None
    if locs:
        root = locs[0]
        wrong = {n: c for n, c in canonical.items() if c != root + n and n != "404.html"}
    else:
        wrong = {n: c for n, c in canonical.items() if c is not None}
    assert not wrong, f"canonical links (sitemap root {locs[:1]}): {wrong}"
    leftovers = [n for n in site.names() if "%SITE_URL%" in site.page(n).path.read_text("utf-8")]
    assert not leftovers, f"a setting's token left on {leftovers}"
