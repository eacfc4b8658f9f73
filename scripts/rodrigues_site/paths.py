"""Where the repository is: the site's build code lives in ``scripts/rodrigues_site/``."""

from __future__ import annotations

from pathlib import Path

#: The repository's root (mkdocs.yml, docs/, src/, labels.yml).
ROOT = Path(__file__).resolve().parents[2]
