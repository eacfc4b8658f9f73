"""Tests of the compiled-template cache hook (scripts/hooks/jinja_cache.py), in-process.

A template loaded from the cache renders what the same template compiled from source
renders; a second environment loads it without compiling; an edit of the template compiles it
again; environments that compile differently get different folders.
"""

from __future__ import annotations

from pathlib import Path
from types import ModuleType
from typing import Any

import jinja2
import pytest

from helpers import load_script

ROOT = Path(__file__).resolve().parents[1]
HOOK = ROOT / "scripts" / "hooks" / "jinja_cache.py"

TEMPLATE = """{% macro row(x) %}<td>{{ x | upper }}</td>{% endmacro %}
<table>{% for x in items %}<tr>{{ row(x) }}</tr>{% endfor %}</table>
{%- if note %} {{ note }}{% endif %}"""


@pytest.fixture(scope="module")
def hook() -> ModuleType:
    return load_script(HOOK, "jinja_cache_under_test")


def environment(templates: Path, **options: Any) -> jinja2.Environment:
    return jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(templates)), auto_reload=False, **options
    )


def refuse_to_compile(env: jinja2.Environment, monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """Record the templates ``env`` compiles from source."""
    compiled: list[str] = []
    original = env.compile

    def compile_and_record(source: Any, name: Any = None, *args: Any, **kwargs: Any) -> Any:
        compiled.append(str(name))
        return original(source, name, *args, **kwargs)

    monkeypatch.setattr(env, "compile", compile_and_record)
    return compiled


def test_cached_template_renders_the_same_and_is_not_compiled(
    tmp_path: Path, hook: ModuleType, monkeypatch: pytest.MonkeyPatch
) -> None:
    templates = tmp_path / "templates"
    templates.mkdir()
    (templates / "page.html").write_text(TEMPLATE, encoding="utf-8")
    context = {"items": ["a", "<b>"], "note": "n & m"}
    cache = tmp_path / "cache"

    plain = environment(templates, autoescape=True).get_template("page.html").render(context)
    assert plain == "\n<table><tr><td>A</td></tr><tr><td>&lt;B&gt;</td></tr></table> n &amp; m"

    first = hook.with_cache(environment(templates, autoescape=True), cache)
    compiled = refuse_to_compile(first, monkeypatch)
    assert first.get_template("page.html").render(context) == plain
    assert compiled == ["page.html"]
    assert len(list(cache.rglob("*.cache"))) == 1

    second = hook.with_cache(environment(templates, autoescape=True), cache)
    compiled = refuse_to_compile(second, monkeypatch)
    assert second.get_template("page.html").render(context) == plain
    assert compiled == [], "the second environment should have loaded the compiled template"

    # An edited template is compiled again, and renders the edit.
    (templates / "page.html").write_text(TEMPLATE.replace("upper", "lower"), encoding="utf-8")
    third = hook.with_cache(environment(templates, autoescape=True), cache)
    compiled = refuse_to_compile(third, monkeypatch)
    assert "<td>a</td>" in third.get_template("page.html").render(context)
    assert compiled == ["page.html"]


def test_environments_that_compile_differently_do_not_share(
    tmp_path: Path, hook: ModuleType
) -> None:
    templates = tmp_path / "templates"
    templates.mkdir()
    (templates / "page.html").write_text(TEMPLATE, encoding="utf-8")
    context = {"items": ["<b>"], "note": ""}
    cache = tmp_path / "cache"
    escaped = hook.with_cache(environment(templates, autoescape=True), cache)
    assert "&lt;B&gt;" in escaped.get_template("page.html").render(context)
    # Without autoescape the same source compiles to code that does not escape: it must not
    # be handed the code compiled with autoescape.
    raw = hook.with_cache(environment(templates, autoescape=False), cache)
    assert "<B>" in raw.get_template("page.html").render(context)
    with_ext = environment(templates, extensions=["jinja2.ext.loopcontrols"])
    fingerprints = {
        hook.fingerprint(escaped),
        hook.fingerprint(raw),
        hook.fingerprint(with_ext),
        hook.fingerprint(environment(templates, trim_blocks=True)),
    }
    assert len(fingerprints) == 4
    assert hook.fingerprint(environment(templates, autoescape=True)) == hook.fingerprint(escaped)


def test_an_environment_with_its_own_cache_keeps_it(tmp_path: Path, hook: ModuleType) -> None:
    own = jinja2.FileSystemBytecodeCache(str(tmp_path / "own"))
    env = environment(tmp_path)
    env.bytecode_cache = own
    assert hook.with_cache(env, tmp_path / "cache").bytecode_cache is own
