"""Tests of scripts/rodrigues_site/page_forms.py on formulas KaTeX itself renders.

Each form must change exactly what it names: ``mathml`` removes KaTeX's HTML layer and keeps
every MathML element as it was; ``nomath`` removes every formula and nothing else; ``blocked``
changes nothing but the hold on rendering. The formulas come from the KaTeX package of
node_modules through Node, not from this project's math hook.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from rodrigues_site import page_forms

ROOT = Path(__file__).resolve().parents[2]
KATEX = ROOT / "node_modules" / "katex"

pytestmark = pytest.mark.skipif(
    not KATEX.is_dir() or shutil.which("node") is None, reason="no KaTeX (make env)"
)

#: Inline and displayed, with the nested spans KaTeX writes for fractions, roots, matrices
#: and stretchy delimiters (drawn as SVG inside spans).
FORMULAS = [
    (r"x^2", False),
    (r"\frac{\sin\phi}{\phi}", False),
    (r"e^{\phi K} = I + \sin\phi\,K + (1 - \cos\phi)\,K^2 \tag{6.1}", True),
    (r"\left(\begin{smallmatrix}0 & -\omega_3\\ \omega_3 & 0\end{smallmatrix}\right)", True),
    (r"\sqrt{\frac{a}{b}} \overrightarrow{AB}", False),
]


@pytest.fixture(scope="module")
def rendered() -> list[str]:
    script = (
        f"const katex = require({json.dumps(str(KATEX))});"
        "const items = JSON.parse(require('fs').readFileSync(0, 'utf8'));"
        "console.log(JSON.stringify(items.map(([tex, display]) =>"
        " katex.renderToString(tex, {displayMode: display, output: 'htmlAndMathml'}))));"
    )
    out = subprocess.run(
        ["node", "-e", script], input=json.dumps(FORMULAS), capture_output=True, text=True,
        check=True, timeout=60,
    )  # fmt: skip
    return list(json.loads(out.stdout))


@pytest.fixture(scope="module")
def page(rendered: list[str]) -> str:
    body = "".join(f"<p>Before {i}: {html} after {i}.</p>\n" for i, html in enumerate(rendered))
    return (
        "<!doctype html><html><head><title>t</title></head>"
        f"<body><article>{body}</article><script>0</script></body></html>"
    )


def mathml_of(html: str) -> list[str]:
    return re.findall(r"<math\b.*?</math>", html, flags=re.DOTALL)


def test_mathml_form_keeps_the_mathml_and_drops_the_html_layer(page: str) -> None:
    form = page_forms.mathml(page)
    assert 'class="katex-html"' in page
    assert 'class="katex-html"' not in form
    assert mathml_of(form) == mathml_of(page)
    assert len(mathml_of(page)) == len(FORMULAS)
    assert "<svg" not in form, "KaTeX's SVG is part of its HTML layer"
    assert page_forms.SHOW_MATHML + "</head>" in form
    for i in range(len(FORMULAS)):
        assert f'Before {i}: <span class="katex' in form
        assert f" after {i}.</p>" in form


def test_nomath_form_removes_each_formula_and_nothing_else(page: str) -> None:
    form = page_forms.nomath(page)
    expected = re.sub(r"(Before \d+: ).*?( after \d+\.</p>)", r"\1\2", page, flags=re.DOTALL)
    assert form == expected


def test_blocked_form_holds_rendering_until_the_end_of_the_body(page: str) -> None:
    form = page_forms.blocked(page)
    end = f'<span id="{page_forms.END_ID}" hidden></span>'
    assert form.count(end) == 1
    assert form.endswith(end + "</body></html>")
    head = form[: form.index("</head>")]
    assert f'<link rel="expect" href="#{page_forms.END_ID}" blocking="render">' in head
    assert form.replace(end, "").replace(head, page[: page.index("</head>")]) == page


def test_an_unclosed_formula_or_a_page_without_a_head_is_refused(page: str) -> None:
    with pytest.raises(ValueError, match="never closed"):
        page_forms.nomath(page[: page.index('class="katex-html"')])
    with pytest.raises(ValueError, match="no </head>"):
        page_forms.mathml("<p>no head</p>")


def test_form_names_sit_beside_the_page() -> None:
    assert page_forms.form_name("api/series.html", "nomath") == "api/series--nomath.html"
