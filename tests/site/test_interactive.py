"""The interactive figures, in Chromium: their numbers are the library's, and they are usable.

The partial-sum explorer (convergence chapter) and the geometry explorer (geometry chapter)
compute in the page with ports of the library's formulas (docs/javascripts/interactive/).
Each figure element carries its state and the numbers it shows as ``data-`` attributes; the
tests set the controls, read those attributes and hold them against ``rodrigues``:

* the exact error and the bound within a relative 1e-12 (the library's own values are
  correctly rounded to about an ulp; the port repeats its double-double arithmetic, whose only
  inexact inputs are ``sin`` and ``cos``, which JavaScript and numpy may round differently);
* ``N*`` exactly;
* the float64 partial sums of Euler's series bit for bit: JavaScript does numpy's complex128
  operations in numpy's order, including its complex division by the real ``k``, which
  multiplies by the rounded ``1/k`` (Smith's algorithm) instead of dividing;
* the error of that float64 sum against a 50-digit ``e^{i phi}``, within the rounding of the
  float64 ``cos`` and ``sin`` the page subtracts (an absolute 4.5e-16);
* the rotated vector within 1e-12 of ``|v|``: the port follows ``rotate`` step by step, but its
  norm is a sum where numpy's ``einsum`` may order or fuse differently, and sin/cos differ.

Then: keyboard alone, the address, announcements, both palettes, 1280 and 390 px, http and
file://, no JavaScript, print, and Material's instant navigation.
"""

from __future__ import annotations

import math
import urllib.parse
from typing import Any

import mpmath
import numpy as np
import pytest

import rodrigues
from helpers import wait_for_instant_navigation
from rodrigues.error import lagrange_bound, terms_needed, truncation_error
from rodrigues.series import euler_partial_sums, euler_series

EXPLORER_PAGE = "convergence.html"
EXPLORER = "fig-partial-sum-explorer"
GEOMETRY_PAGE = "geometry.html"
GEOMETRY = "fig-geometry-explorer"
FIGURES = {EXPLORER_PAGE: EXPLORER, GEOMETRY_PAGE: GEOMETRY}
EPS = 2.0**-52
REL = 1e-12

# Sets a figure's controls through its number fields, as typing would, and returns the
# figure's data- attributes after each setting.
SET_AND_READ = """
([id, settings]) => {
  const figure = document.getElementById(id);
  const read = () => Object.fromEntries(
    [...figure.attributes].filter((a) => a.name.startsWith("data-")).map((a) => [a.name, a.value]));
  return settings.map((setting) => {
    for (const [suffix, value] of Object.entries(setting)) {
      const input = document.getElementById(`${id}-${suffix}`);
      if (input.type === "checkbox") {
        if (input.checked !== value) { input.click(); }
      } else {
        input.value = String(value);
        input.dispatchEvent(new Event("change", { bubbles: true }));
      }
    }
    return read();
  });
}
"""


def is_local(url: str) -> bool:
    """A request that stays on the machine: loopback, file:, data:, blob:."""
    parts = urllib.parse.urlsplit(url)
    if parts.scheme in {"file", "data", "blob", "about"}:
        return True
    return parts.hostname in {"127.0.0.1", "localhost", "::1"}


def close(got: float, want: float, rel: float = REL, absolute: float = 0.0) -> bool:
    return abs(got - want) <= rel * abs(want) + absolute


@pytest.fixture(scope="module")
def context(browser: Any) -> Any:
    ctx = browser.new_context(viewport={"width": 1280, "height": 900})
    yield ctx
    ctx.close()


def open_figure(context: Any, url: str, figure: str) -> tuple[Any, list[str]]:
    tab = context.new_page()
    errors: list[str] = []
    tab.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    tab.on("pageerror", lambda e: errors.append(str(e)))
    tab.goto(url, wait_until="load")
    tab.wait_for_selector(f"#{figure}[data-ready] .ix-body", state="attached")
    return tab, errors


# --- the numbers ---------------------------------------------------------------------------

PHIS = [0.0, 1e-8, 0.1, 1.0, 2.0, math.pi, 7.5, 10.0, 20.0, 30.0, 38.6, 40.0]
TERMS = [0, 1, 2, 3, 5, 8, 13, 21, 40, 60, 80, 110, 150]


def test_explorer_numbers_are_the_library_s(context: Any, server: Any) -> None:
    tab, errors = open_figure(context, server.url(EXPLORER_PAGE), EXPLORER)
    grid = [(phi, n) for phi in PHIS for n in TERMS]
    settings = [{"phi-number": repr(phi), "terms-number": n} for phi, n in grid]
    shown = tab.evaluate(SET_AND_READ, [EXPLORER, settings])
    tab.close()
    mpmath.mp.dps = 50
    # the library's values, one call per N for all the angles at once
    phis = np.array(PHIS)
    errors_of = {n: truncation_error(phis, n) for n in TERMS}
    bounds_of = {n: lagrange_bound(phis, n) for n in TERMS}
    sums_of = {n: euler_series(phis, n) for n in TERMS}
    nstars = terms_needed(phis, EPS)
    problems = []
    for (phi, n), attrs in zip(grid, shown, strict=True):
        i = PHIS.index(phi)
        where = f"phi = {phi!r}, N = {n}"
        if float(attrs["data-phi"]) != phi or int(attrs["data-terms"]) != n:
            problems.append(
                f"{where}: the figure shows {attrs['data-phi']}, {attrs['data-terms']}"
            )
            continue
        error = float(errors_of[n][i])
        if not close(float(attrs["data-error"]), error):
            problems.append(f"{where}: error {attrs['data-error']}, library {error!r}")
        bound = float(bounds_of[n][i])
        if not close(float(attrs["data-bound"]), bound):
            problems.append(f"{where}: bound {attrs['data-bound']}, library {bound!r}")
        nstar = int(nstars[i])
        if int(attrs["data-nstar"]) != nstar:
            problems.append(f"{where}: N* {attrs['data-nstar']}, library {nstar}")
        summed = complex(sums_of[n][i])
        got = complex(float(attrs["data-float64-re"]), float(attrs["data-float64-im"]))
        if got != summed:
            problems.append(
                f"{where}: float64 sum {got!r}, library {summed!r} (not the same bits)"
            )
        exact = mpmath.expj(mpmath.mpf(phi))
        want = float(abs(mpmath.mpc(summed.real, summed.imag) - exact))
        if not close(float(attrs["data-float64-error"]), want, absolute=4.5e-16):
            problems.append(
                f"{where}: float64 error {attrs['data-float64-error']}, exact {want!r}"
            )
    assert not problems, "\n".join(problems[:20])
    assert not errors, errors


def test_numerics_port_on_every_number_of_terms(context: Any, server: Any) -> None:
    """The port's functions called directly, every N at once, more angles and tolerances."""
    tab, errors = open_figure(context, server.url(EXPLORER_PAGE), EXPLORER)
    rng = np.random.default_rng(13)
    phis = [*PHIS, *rng.uniform(0.0, 40.0, 24).tolist(), 2 * math.pi, 1e-300, 5e-324]
    tols = [1e-3, 1e-8, EPS, 1e-30]
    nmax = 150
    got = tab.evaluate(
        """([phis, tols, nmax]) => {
          const num = window.RodriguesNumerics;
          return phis.map((phi) => ({
            errors: num.truncationError(phi, nmax, true),
            bounds: num.lagrangeBounds(phi, nmax),
            sums: num.eulerPartialSums(phi, nmax),
            nstar: tols.map((tol) => num.termsNeeded(phi, tol)),
          }));
        }""",
        [phis, tols, nmax],
    )
    tab.close()
    # the library, vectorised over the angles: rows are angles
    every = truncation_error(np.array(phis), nmax, every=True)
    bounds = np.stack([lagrange_bound(np.array(phis), n) for n in range(nmax + 1)], axis=-1)
    partial = euler_partial_sums(np.array(phis), nmax)
    nstars = np.stack([terms_needed(np.array(phis), tol) for tol in tols], axis=-1)
    problems = []
    for i, (phi, row) in enumerate(zip(phis, got, strict=True)):
        for n in range(nmax + 1):
            if not close(float(row["errors"][n]), float(every[i, n])):
                problems.append(
                    f"phi {phi!r} N {n}: error {row['errors'][n]!r} vs {every[i, n]!r}"
                )
            if not close(float(row["bounds"][n]), float(bounds[i, n])):
                problems.append(
                    f"phi {phi!r} N {n}: bound {row['bounds'][n]!r} vs {bounds[i, n]!r}"
                )
            if complex(*map(float, row["sums"][n])) != complex(partial[i, n]):
                problems.append(f"phi {phi!r} N {n}: sum {row['sums'][n]} vs {partial[i, n]!r}")
        for tol, nstar, want in zip(tols, row["nstar"], nstars[i], strict=True):
            if nstar != int(want):
                problems.append(f"phi {phi!r} tol {tol}: N* {nstar} vs the library's {want}")
    assert not problems, "\n".join(problems[:20])
    assert not errors, errors


def test_frexp_and_ldexp_are_c_s(context: Any, server: Any) -> None:
    """The port's frexp and ldexp round like numpy's, subnormals and both ends included."""
    tab, _ = open_figure(context, server.url(EXPLORER_PAGE), EXPLORER)
    xs = [5e-324, 1e-310, 2.2250738585072014e-308, 0.1, 1.0, 3.0, 1e300, 1.7976931348623157e308]
    shifts = [-1100, -1074, -1000, -60, -1, 0, 1, 60, 1000, 1100]
    got = tab.evaluate(
        """([xs, shifts]) => xs.map((x) => [window.RodriguesNumerics.frexp(x),
             shifts.map((e) => window.RodriguesNumerics.ldexp(0.7 * x, e))])""",
        [xs, shifts],
    )
    tab.close()
    with np.errstate(over="ignore", under="ignore"):
        for x, (fr, ld) in zip(xs, got, strict=True):
            mantissa, exponent = np.frexp(x)
            assert [float(fr[0]), fr[1]] == [float(mantissa), int(exponent)], (x, fr)
            want = [float(np.ldexp(0.7 * x, e)) for e in shifts]
            # (a whole number comes back from the page as an int: compare as floats)
            assert [float(v) for v in ld] == want, (x, ld, want)


AXES = [(0, 90), (30, 50), (-120, -20), (179, 0), (45, -89)]
ANGLES = [0, 1, 45, 120, 180, -90, 359, -360]
VECTORS = [(1, 0, 0.5), (-0.35, 1.2, 0.05), (0, 0, 1.5)]


def test_geometry_numbers_are_the_library_s(context: Any, server: Any) -> None:
    tab, errors = open_figure(context, server.url(GEOMETRY_PAGE), GEOMETRY)
    grid = [(a, angle, v) for a in AXES for angle in ANGLES for v in VECTORS]
    settings = [
        {
            "axis-az-number": az,
            "axis-el-number": el,
            "angle-number": angle,
            "vx-number": v[0],
            "vy-number": v[1],
            "vz-number": v[2],
        }
        for (az, el), angle, v in grid
    ]
    shown = tab.evaluate(SET_AND_READ, [GEOMETRY, settings])
    tab.close()

    def vec(text: str) -> np.ndarray:
        return np.array([float(c) for c in text.split(",")])

    problems = []
    for ((az, el), angle, v), attrs in zip(grid, shown, strict=True):
        where = f"axis ({az}, {el}), angle {angle}, v {v}"
        n = vec(attrs["data-axis"])
        a, e = np.deg2rad(az), np.deg2rad(el)
        want_n = [np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)]
        if not np.allclose(n, want_n, rtol=0, atol=1e-15):
            problems.append(f"{where}: axis {n} vs {want_n}")
        phi = float(attrs["data-angle"])
        if phi != np.deg2rad(angle):
            problems.append(f"{where}: angle {phi!r} rad vs numpy's {np.deg2rad(angle)!r}")
        omega = vec(attrs["data-omega"])
        if not np.array_equal(omega, phi * n):
            problems.append(f"{where}: omega {omega} is not phi n")
        vv = vec(attrs["data-v"])
        if not np.array_equal(vv, v):
            problems.append(f"{where}: v {vv}")
        size = float(np.linalg.norm(vv))
        rv = vec(attrs["data-rv"])
        for name, want in (
            ("rotate", rodrigues.rotate(omega, vv)),
            ("exp(omega) v", rodrigues.exp(omega) @ vv),
        ):
            if np.linalg.norm(rv - want) > REL * size:
                problems.append(f"{where}: R v {rv} vs {name} {want}")
        along = vec(attrs["data-parallel"])
        if np.linalg.norm(along - n * (n @ vv)) > REL * size:
            problems.append(f"{where}: v_parallel {along}")
        if np.linalg.norm(vec(attrs["data-perpendicular"]) + along - vv) > REL * size:
            problems.append(f"{where}: v_parallel + v_perp is not v")
        if np.linalg.norm(vec(attrs["data-cross"]) - rodrigues.hat(n) @ vv) > REL * size:
            problems.append(f"{where}: n x v {attrs['data-cross']}")
        tip = (
            vec(attrs["data-term-cos"])
            + vec(attrs["data-term-sin"])
            + vec(attrs["data-term-axis"])
        )
        if np.linalg.norm(tip - rodrigues.rotate(omega, vv)) > REL * size:
            problems.append(f"{where}: the three terms end at {tip}, not at R v")
    assert not problems, "\n".join(problems[:20])
    assert not errors, errors


# --- keyboard, address, announcements ------------------------------------------------------

FOCUSABLE = "a[href], button, input:not([hidden]), select, textarea, [tabindex]"
CONTROLS_JS = f"""
(id) => {{
  const figure = document.getElementById(id);
  const all = [...document.querySelectorAll({FOCUSABLE!r})].filter(
    (e) => e.offsetParent !== null && e.tabIndex >= 0);
  const inside = all.filter((e) => figure.contains(e));
  const before = all[all.indexOf(inside[0]) - 1];
  before.setAttribute("data-test-before", "");
  inside.forEach((e, i) => e.setAttribute("data-test-i", e.id || `${{e.tagName}} ${{i}}`));
  return inside.map((e) => e.getAttribute("data-test-i"));
}}
"""


#: (page, figure, control, key pressed three times, attribute, its value then, in the address)
KEYBOARD = [
    (EXPLORER_PAGE, EXPLORER, "phi-range", "ArrowRight", "data-phi", "2.3", "phi=2.3"),
    (EXPLORER_PAGE, EXPLORER, "terms-range", "ArrowUp", "data-terms", "8", "N=8"),
    (GEOMETRY_PAGE, GEOMETRY, "angle-range", "ArrowRight", "data-angle-degrees", "123", "angle=123"),
    (GEOMETRY_PAGE, GEOMETRY, "view-az-range", "ArrowLeft", "data-view", "47,24", "view=47%2C24"),
]  # fmt: skip


@pytest.mark.parametrize("case", KEYBOARD, ids=[c[2] for c in KEYBOARD])
def test_keyboard_changes_the_state_and_the_address(
    context: Any, server: Any, case: tuple[str, str, str, str, str, str, str]
) -> None:
    html, figure, control, key, attribute, expected, query = case
    tab, errors = open_figure(context, server.url(html), figure)
    order = tab.evaluate(CONTROLS_JS, figure)
    assert f"{figure}-{control}" in order
    tab.focus("[data-test-before]")
    reached = []
    for _ in order:
        tab.keyboard.press("Tab")
        reached.append(tab.evaluate("() => document.activeElement.getAttribute('data-test-i')"))
    assert reached == order, f"Tab order {reached}, expected every control in turn: {order}"
    tab.focus(f"#{figure}-{control}")
    before = tab.evaluate(f"() => document.getElementById('{figure}').dataset")
    history = tab.evaluate("() => history.length")
    for _ in range(3):
        tab.keyboard.press(key)
    after = tab.evaluate(f"() => document.getElementById('{figure}').dataset")
    assert tab.get_attribute(f"#{figure}", attribute) == expected, after
    changed = {k for k in after if after[k] != before.get(k)}
    if figure == EXPLORER:
        assert {"error", "bound"} & changed, f"the numbers did not change: {changed}"
        phi, n = float(after["phi"]), int(after["terms"])
        assert close(float(after["error"]), float(truncation_error(phi, n)))
    elif control == "view-az-range":
        assert changed == {"view"}, f"turning the view changed {changed}"
    else:
        assert {"angle", "rv"} <= changed, f"the rotation did not change: {changed}"
        omega = np.array([float(c) for c in after["omega"].split(",")])
        v = np.array([float(c) for c in after["v"].split(",")])
        rv = np.array([float(c) for c in after["rv"].split(",")])
        assert np.linalg.norm(rv - rodrigues.rotate(omega, v)) <= REL * np.linalg.norm(v)
    tab.wait_for_function("(q) => location.href.includes(q)", arg=query)
    url = tab.evaluate("() => location.href")
    assert tab.evaluate("() => history.length") == history, "a history entry per step"
    tab.wait_for_function(
        "(id) => document.querySelector(`#${id} .ix-status`).textContent.length > 0", arg=figure
    )
    announced = tab.text_content(f"#{figure} .ix-status") or ""
    assert tab.get_attribute(f"#{figure} .ix-status", "aria-live") == "polite"
    tab.close()

    reopened, errors2 = open_figure(context, url, figure)
    again = reopened.evaluate(f"() => document.getElementById('{figure}').dataset")
    for name in ("phi", "terms", "error", "angleDegrees", "axis", "v", "rv", "view"):
        assert again.get(name) == after.get(name), (name, again.get(name), after.get(name))
    value = reopened.input_value(f"#{figure}-{control.replace('-range', '-number')}")
    assert value != ""
    assert float(value) == float(reopened.input_value(f"#{figure}-{control}"))
    reopened.close()
    assert announced.strip(), "nothing was announced"
    assert not errors + errors2


def test_copy_link_gives_the_address_of_the_view(browser: Any, server: Any) -> None:
    ctx = browser.new_context()
    ctx.grant_permissions(["clipboard-read", "clipboard-write"], origin=server.origin.rstrip("/"))
    tab, errors = open_figure(ctx, server.url(EXPLORER_PAGE) + "?phi=30&N=40&float64=1", EXPLORER)
    assert tab.get_attribute(f"#{EXPLORER}", "data-float64") == "on"
    tab.fill(f"#{EXPLORER}-terms-number", "41")
    tab.dispatch_event(f"#{EXPLORER}-terms-number", "change")
    tab.click(f"#{EXPLORER} .ix-copy")
    tab.wait_for_function("() => document.querySelector('.ix-copy').textContent === 'Copied'")
    copied = tab.evaluate("() => navigator.clipboard.readText()")
    assert copied == tab.evaluate("() => location.href")
    assert "N=41" in copied
    assert "phi=30" in copied
    assert tab.get_attribute(f"#{EXPLORER} .ix-permalink", "href") == copied
    tab.close()
    ctx.close()
    assert not errors, errors


# --- everywhere, for everyone ---------------------------------------------------------------

#: Each transport, palette and width, and each pair of them, once per figure.
VARIANTS = [
    (html, via, palette, width)
    for html in FIGURES
    for via, palette, width in (
        ("http", "light", 1280),
        ("http", "dark", 390),
        ("file", "dark", 1280),
        ("file", "light", 390),
    )
]


@pytest.mark.parametrize("variant", VARIANTS, ids=["-".join(map(str, v)) for v in VARIANTS])
def test_figure_works_everywhere(
    browser: Any, server: Any, variant: tuple[str, str, str, int]
) -> None:
    """No console error, no request off the machine, no horizontal scroll, the address follows
    the controls (file:// too), and axe finds nothing in the figure (http)."""
    html, via, palette, width = variant
    figure = FIGURES[html]
    ctx = browser.new_context(color_scheme=palette, viewport={"width": width, "height": 900})
    requests: list[str] = []
    ctx.on("request", lambda r: requests.append(r.url))
    url = server.url(html) if via == "http" else server.file_url(html)
    tab, errors = open_figure(ctx, url, figure)
    expected = "slate" if palette == "dark" else "default"
    assert tab.get_attribute("body", "data-md-color-scheme") == expected
    control = f"#{figure}-phi-number" if figure == EXPLORER else f"#{figure}-angle-number"
    tab.fill(control, "3.5")
    tab.dispatch_event(control, "change")
    tab.wait_for_function("() => location.search.includes('3.5')")
    layout = tab.evaluate(
        """(id) => {
          const W = document.documentElement.clientWidth;
          const out = [...document.getElementById(id).querySelectorAll("*")]
            .filter((e) => e.getBoundingClientRect().right > W + 1 && !e.closest("svg *"))
            .map((e) => e.tagName + "." + (e.getAttribute("class") || ""));
          return { page: document.documentElement.scrollWidth - W, out };
        }""",
        figure,
    )
    assert layout["page"] <= 1, f"the page scrolls sideways by {layout['page']} px"
    assert not layout["out"], f"outside the window: {layout['out'][:5]}"
    if via == "http":
        from axe_playwright_python.sync_playwright import Axe

        # the figure only (the page is audited by test_pages); rules of every kind
        axe_context = {"include": [[f"#{figure}"]], "exclude": [[".katex-html"]]}
        results = Axe().run(tab, context=axe_context)
        violations = results.response.get("violations", [])
        assert not violations, [
            (v["id"], [n["target"] for n in v["nodes"]][:3]) for v in violations
        ]
    tab.close()
    ctx.close()
    assert not [u for u in requests if not is_local(u)], requests
    assert not errors, errors


@pytest.mark.parametrize("html", list(FIGURES))
def test_without_javascript_and_in_print_the_static_figure_stands(
    browser: Any, server: Any, html: str
) -> None:
    figure = FIGURES[html]
    ctx = browser.new_context(java_script_enabled=False)
    tab = ctx.new_page()
    tab.goto(server.file_url(html), wait_until="load")
    assert tab.is_visible(f"#{figure} .ix-fallback")
    caption = tab.text_content(f"#{figure} figcaption") or ""
    assert caption.startswith("Figure "), caption
    static = tab.locator(f"#{figure} .ix-fallback a.figref").first.get_attribute("href")
    target = (static or "#").split("#")[1]
    assert tab.is_visible(f"#{target} img"), f"the static figure {target} is not shown"
    ctx.close()

    ctx = browser.new_context()
    tab, errors = open_figure(ctx, server.url(html), figure)
    assert tab.is_visible(f"#{figure} .ix-body")
    assert not tab.is_visible(f"#{figure} .ix-fallback")
    tab.emulate_media(media="print")
    assert not tab.is_visible(f"#{figure} .ix-body")
    assert tab.is_visible(f"#{figure} .ix-fallback")
    assert (tab.text_content(f"#{figure} figcaption") or "").startswith(caption.split(":")[0])
    assert tab.is_visible(f"#{target} img")
    ctx.close()
    assert not errors, errors


def test_euler_chapter_link_opens_the_explorer(browser: Any, server: Any) -> None:
    """A click on the link from Euler's chapter lands on a working explorer, by instant
    navigation over http (no reload) and by a full load over file://."""
    ctx = browser.new_context()
    for url in (server.url("euler-formula.html"), server.file_url("euler-formula.html")):
        tab = ctx.new_page()
        errors: list[str] = []
        tab.on("console", lambda m, out=errors: out.append(m.text) if m.type == "error" else None)
        tab.on("pageerror", lambda e, out=errors: out.append(str(e)))
        tab.goto(url, wait_until="load")
        wait_for_instant_navigation(tab)
        tab.evaluate("() => { window.__stay = true; }")
        link = tab.locator(f"a.figref[href$='#{EXPLORER}']").first
        number = link.text_content()
        link.click()
        tab.wait_for_selector(f"#{EXPLORER}[data-ready] .ix-body")
        assert tab.get_attribute(f"#{EXPLORER}", "data-phi") == "2"
        caption = tab.text_content(f"#{EXPLORER} figcaption") or ""
        assert caption.startswith(f"{number}:"), (number, caption[:40])
        if url.startswith("http"):
            assert tab.evaluate("() => window.__stay === true"), "the click reloaded the page"
        assert tab.locator(f"#{EXPLORER} .ix-body").count() == 1, "the figure was set up twice"
        tab.close()
        assert not errors, errors
    ctx.close()


def test_interactive_figures_are_numbered_like_the_others(site: Any) -> None:
    """The figure hook numbers an interactive figure in its place among the static ones and
    captions it the same way, without the download links of a drawing it does not have."""
    for html, figure in FIGURES.items():
        figures = site.page(html).root.find_all("figure")
        numbers = [f.find_all(cls="figure-number")[0].text() for f in figures]
        chapter = numbers[0].split()[1].split(".")[0]
        assert numbers == [f"Figure {chapter}.{i}:" for i in range(1, len(figures) + 1)], numbers
        interactive = next(f for f in figures if f.attrs.get("id") == figure)
        assert not interactive.find_all(cls="figure-downloads")
        assert not interactive.find_all("img")
        assert all(f.find_all(cls="figure-downloads") for f in figures if f is not interactive)
