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

import itertools
import math
import re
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

# A JavaScript function setControls(id, setting) that sets figure id's controls named in
# setting ({suffix: value}) through their fields, as typing or a click would.
SET_CONTROLS = """
const setControls = (id, setting) => {
  for (const [suffix, value] of Object.entries(setting)) {
    const input = document.getElementById(`${id}-${suffix}`);
    if (input.type === "checkbox") {
      if (input.checked !== value) { input.click(); }
    } else {
      input.value = String(value);
      input.dispatchEvent(new Event("change", { bubbles: true }));
    }
  }
};
"""

# Sets a figure's controls through its number fields, as typing would, and returns the
# figure's data- attributes after each setting.
SET_AND_READ = (
    """
([id, settings]) => {
"""
    + SET_CONTROLS
    + """
  const figure = document.getElementById(id);
  const read = () => Object.fromEntries(
    [...figure.attributes].filter((a) => a.name.startsWith("data-")).map((a) => [a.name, a.value]));
  return settings.map((setting) => {
    setControls(id, setting);
    return read();
  });
}
"""
)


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


#: Per figure, its page, then its controls in the order they are tried: (control, key pressed
#: three times, attribute, its value then, in the address). Both are tried in one page load.
KEYBOARD = {
    EXPLORER: (EXPLORER_PAGE, [
        ("phi-range", "ArrowRight", "data-phi", "2.3", "phi=2.3"),
        ("terms-range", "ArrowUp", "data-terms", "8", "N=8"),
    ]),
    GEOMETRY: (GEOMETRY_PAGE, [
        ("angle-range", "ArrowRight", "data-angle-degrees", "123", "angle=123"),
        ("view-az-range", "ArrowLeft", "data-view", "47,24", "view=47%2C24"),
    ]),
}  # fmt: skip


@pytest.mark.parametrize("figure", list(KEYBOARD))
def test_keyboard_changes_the_state_and_the_address(
    context: Any, server: Any, figure: str
) -> None:
    html, controls = KEYBOARD[figure]
    tab, errors = open_figure(context, server.url(html), figure)
    order = tab.evaluate(CONTROLS_JS, figure)
    assert {f"{figure}-{c[0]}" for c in controls} <= set(order), order
    tab.focus("[data-test-before]")
    reached = []
    for _ in order:
        tab.keyboard.press("Tab")
        reached.append(tab.evaluate("() => document.activeElement.getAttribute('data-test-i')"))
    assert reached == order, f"Tab order {reached}, expected every control in turn: {order}"
    history = tab.evaluate("() => history.length")
    status = f"#{figure} .ix-status"
    assert tab.get_attribute(status, "aria-live") == "polite"
    for control, key, attribute, expected, query in controls:
        tab.focus(f"#{figure}-{control}")
        before = tab.evaluate(f"() => document.getElementById('{figure}').dataset")
        # Emptied, so that the wait below is for this control's announcement.
        tab.evaluate("(s) => { document.querySelector(s).textContent = ''; }", status)
        for _ in range(3):
            tab.keyboard.press(key)
        after = tab.evaluate(f"() => document.getElementById('{figure}').dataset")
        assert tab.get_attribute(f"#{figure}", attribute) == expected, (control, after)
        changed = {k for k in after if after[k] != before.get(k)}
        if figure == EXPLORER:
            assert {"error", "bound"} & changed, (
                f"{control}: the numbers did not change: {changed}"
            )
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
        assert tab.evaluate("() => history.length") == history, "a history entry per step"
        tab.wait_for_function("(s) => document.querySelector(s).textContent.trim()", arg=status)
    url = tab.evaluate("() => location.href")
    assert all(c[4] in url for c in controls), url
    tab.close()

    reopened, errors2 = open_figure(context, url, figure)
    again = reopened.evaluate(f"() => document.getElementById('{figure}').dataset")
    for name in ("phi", "terms", "error", "angleDegrees", "axis", "v", "rv", "view"):
        assert again.get(name) == after.get(name), (name, again.get(name), after.get(name))
    for control, *_ in controls:
        value = reopened.input_value(f"#{figure}-{control.replace('-range', '-number')}")
        assert value != ""
        assert float(value) == float(reopened.input_value(f"#{figure}-{control}"))
    reopened.close()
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


def works_everywhere(tab: Any, html: str, via: str, palette: str) -> None:
    """The palette applied, the address following the controls (file:// too), nothing
    outside the window, and axe finding nothing in the figure (http)."""
    figure = FIGURES[html]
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


# --- what a reader meets: labels, clipping, colours, the link, the phone, entries -----------

#: Views the geometry drawing is turned through (azimuth, elevation in degrees): every 30
#: degrees around, from below, level, the static figure's 24 degrees, above and straight down.
VIEWS = [(az, el) for az in range(-180, 180, 30) for el in (-60, -24, 0, 24, 60, 90)]
#: Rotations each view is drawn in: the default (a vertical axis, 120 degrees), a tilted axis
#: with a small turn and the three terms hidden, and a half turn of a long vector.
ROTATIONS = [
    {},
    {"axis-az-number": 30, "axis-el-number": 50, "angle-number": 20, "terms": False},
    {"axis-az-number": -120, "axis-el-number": -20, "angle-number": 180, "vx-number": -0.35,
     "vy-number": 1.2, "vz-number": 0.05, "terms": True},
]  # fmt: skip
#: States of the partial-sum explorer, the corners of its ranges included.
EXPLORER_STATES = [
    {"phi-number": phi, "terms-number": n, "zoom": zoom, "float64": True}
    for phi in (0, 2, 7.5, 30, 40)
    for n in (0, 5, 40, 150)
    for zoom in (False, True)
]

# Sets the controls as SET_AND_READ does, and after each setting reads what is drawn: each
# label's box and the name of what it labels, each arrow's path, and each text's box against
# its SVG's, both as laid out on the screen.
DRAWN = (
    """
([id, settings]) => {
"""
    + SET_CONTROLS
    + """
  const figure = document.getElementById(id);
  const rect = (r) => [r.left, r.top, r.right, r.bottom];
  return settings.map((setting) => {
    setControls(id, setting);
    const labels = [...figure.querySelectorAll("text[data-names]")]
      .filter((t) => getComputedStyle(t).display !== "none")
      .map((t) => { const b = t.getBBox();
                    return { names: t.dataset.names, text: t.textContent,
                             box: [b.x, b.y, b.x + b.width, b.y + b.height] }; });
    const arrows = [...figure.querySelectorAll("path[data-arrow]")].map((p) => ({
      name: p.dataset.arrow, d: p.getAttribute("d") || "",
      width: parseFloat(getComputedStyle(p).strokeWidth) }));
    const texts = [...figure.querySelectorAll("svg text")]
      .filter((t) => getComputedStyle(t).display !== "none" && t.textContent.trim())
      .map((t) => ({ text: t.textContent, box: rect(t.getBoundingClientRect()),
                     svg: rect(t.ownerSVGElement.getBoundingClientRect()) }));
    return { view: figure.dataset.view, labels, arrows, texts };
  });
}
"""
)


def path_segments(d: str) -> list[tuple[float, float, float, float]]:
    """The straight segments of SVG path data made of M, L and Z commands."""
    segments = []
    start = current = None
    for command, x, y in re.findall(r"([MLZ])\s*(?:(-?[\d.]+),(-?[\d.]+))?", d):
        if command == "Z":
            if current and start:
                segments.append((*current, *start))
            current = start
            continue
        point = (float(x), float(y))
        if command == "L" and current:
            segments.append((*current, *point))
        if command == "M":
            start = point
        current = point
    return segments


def segment_meets_box(segment: tuple[float, ...], box: tuple[float, ...]) -> bool:
    """Whether a segment touches the inside of an axis-aligned box: an end inside, or a
    crossing of one of its sides (orientation tests)."""
    x1, y1, x2, y2 = segment
    left, top, right, bottom = box

    def inside(x: float, y: float) -> bool:
        return left < x < right and top < y < bottom

    if inside(x1, y1) or inside(x2, y2):
        return True

    def orient(a: tuple[float, float], b: tuple[float, float], c: tuple[float, float]) -> float:
        return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])

    corners = [(left, top), (right, top), (right, bottom), (left, bottom)]
    for (ax, ay), (bx, by) in zip(corners, corners[1:] + corners[:1], strict=True):
        d1 = orient((x1, y1), (x2, y2), (ax, ay))
        d2 = orient((x1, y1), (x2, y2), (bx, by))
        d3 = orient((ax, ay), (bx, by), (x1, y1))
        d4 = orient((ax, ay), (bx, by), (x2, y2))
        if d1 * d2 < 0 and d3 * d4 < 0:
            return True
    return False


def boxes_meet(a: tuple[float, ...], b: tuple[float, ...]) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def test_segment_and_box_geometry() -> None:
    """The test's own geometry, on cases worked by hand."""
    box = (0.0, 0.0, 10.0, 4.0)
    assert segment_meets_box((-5, 2, 15, 2), box)  # straight through
    assert segment_meets_box((5, 2, 50, 50), box)  # from inside
    assert segment_meets_box((-1, 5, 5, -1), box)  # across a corner
    assert not segment_meets_box((-1, 6, 12, 6), box)  # above it
    assert not segment_meets_box((-4, 0, 0, -4), box)  # by the corner
    assert path_segments("M0,0L3,4M5,5L6,6L7,5Z") == [
        (0, 0, 3, 4), (5, 5, 6, 6), (6, 6, 7, 5), (7, 5, 5, 5)
    ]  # fmt: skip
    assert boxes_meet((0, 0, 2, 2), (1, 1, 3, 3))
    assert not boxes_meet((0, 0, 1, 1), (1, 0, 2, 1))


def drawing_problems(frames: list[dict[str, Any]], where: str) -> list[str]:
    """Labels over each other or over an arrow they do not name, drawn arrows without a
    label, and text outside its SVG, in each frame read by DRAWN."""
    problems = []
    for frame in frames:
        at = f"{where}, view {frame['view']}"
        for text in frame["texts"]:
            (left, top, right, bottom), (sl, st, sr, sb) = text["box"], text["svg"]
            if left < sl - 0.5 or top < st - 0.5 or right > sr + 0.5 or bottom > sb + 0.5:
                problems.append(
                    f"{at}: {text['text']!r} at {text['box']} leaves its SVG {text['svg']}"
                )
        labels = frame["labels"]
        names = {label["names"] for label in labels}
        for arrow in frame["arrows"]:
            if arrow["d"] and arrow["name"] not in names:
                problems.append(f"{at}: the arrow {arrow['name']} has no label")
        for i, label in enumerate(labels):
            for other in labels[i + 1 :]:
                if boxes_meet(label["box"], other["box"]):
                    problems.append(f"{at}: {label['text']!r} overlaps {other['text']!r}")
            for arrow in frame["arrows"]:
                if arrow["name"] == label["names"] or not arrow["d"]:
                    continue
                # the label's box grown by half the arrow's stroke: where the stroke is drawn
                half = arrow["width"] / 2
                left, top, right, bottom = label["box"]
                grown = (left - half, top - half, right + half, bottom + half)
                if any(segment_meets_box(s, grown) for s in path_segments(arrow["d"])):
                    problems.append(f"{at}: {label['text']!r} lies on the arrow {arrow['name']}")
    return problems


def srgb_to_lab(rgb: tuple[float, float, float]) -> tuple[float, float, float]:
    """CIELAB (D65) of an sRGB colour with channels 0-255 (IEC 61966-2-1, CIE 15)."""

    def linear(c: float) -> float:
        c /= 255.0
        return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4

    r, g, b = map(linear, rgb)
    # sRGB to XYZ, each relative to the white point D65 (X_n = 0.95047, Z_n = 1.08883)
    x = (0.4124564 * r + 0.3575761 * g + 0.1804375 * b) / 0.95047
    y = 0.2126729 * r + 0.7151522 * g + 0.0721750 * b
    z = (0.0193339 * r + 0.1191920 * g + 0.9503041 * b) / 1.08883

    def f(t: float) -> float:
        return t ** (1 / 3) if t > (6 / 29) ** 3 else t / (3 * (6 / 29) ** 2) + 4 / 29

    return 116 * f(y) - 16, 500 * (f(x) - f(y)), 200 * (f(y) - f(z))


def luminance(rgb: tuple[float, float, float]) -> float:
    """WCAG 2 relative luminance."""

    def linear(c: float) -> float:
        c /= 255.0
        return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4

    r, g, b = map(linear, rgb)
    return 0.2126 * r + 0.7152 * g + 0.0722 * b


def contrast(a: tuple[float, float, float], b: tuple[float, float, float]) -> float:
    la, lb = sorted((luminance(a), luminance(b)))
    return (lb + 0.05) / (la + 0.05)


def parse_rgb(css: str) -> tuple[float, float, float]:
    parts = [float(p) for p in re.findall(r"[\d.]+", css)[:3]]
    return parts[0], parts[1], parts[2]


#: What interactive.css promises of the series colours: each at least 3:1 against the page
#: (WCAG 2.1, 1.4.11, for parts of graphics) and every two at least 25 apart in CIELAB.
MIN_CONTRAST = 3.0
MIN_DELTA_E = 25.0

#: Each figure's key swatches and the drawn series each one stands for.
SERIES = {
    GEOMETRY: {
        "ix-k-n": ".ix-a-n", "ix-k-v": ".ix-a-v", "ix-k-along": ".ix-a-along",
        "ix-k-across": ".ix-a-across", "ix-k-nxv": ".ix-a-nxv", "ix-k-rv": ".ix-a-rv",
        "ix-k-terms": ".ix-a-termCos",
    },
    EXPLORER: {
        "ix-k-exact": ".ix-exact", "ix-k-bound": ".ix-bound", "ix-k-float": ".ix-floats",
        "ix-k-gap": ".ix-gap", "ix-k-nstar": ".ix-nstar",
    },
}  # fmt: skip

COLOURS = """
([id, series]) => {
  const figure = document.getElementById(id);
  const out = { background: getComputedStyle(document.body).backgroundColor, series: {} };
  for (const [swatch, drawn] of Object.entries(series)) {
    out.series[swatch] = {
      key: getComputedStyle(figure.querySelector(`.ix-swatch.${swatch}`)).borderTopColor,
      drawn: getComputedStyle(figure.querySelector(drawn)).stroke,
    };
  }
  return out;
}
"""


def test_colour_arithmetic() -> None:
    """The conversions against published values: white and sRGB red in CIELAB (D65), and
    WCAG's black-on-white 21:1."""
    assert all(
        abs(g - w) < 0.01 for g, w in zip(srgb_to_lab((255, 255, 255)), (100, 0, 0), strict=True)
    )
    assert all(
        abs(g - w) < 0.05
        for g, w in zip(srgb_to_lab((255, 0, 0)), (53.24, 80.09, 67.20), strict=True)
    )
    assert abs(contrast((0, 0, 0), (255, 255, 255)) - 21.0) < 1e-9


# Where the view, the readout and each control are, the drawing brought under the header
# first (as the link to the figure opens it), then, for each control, the page scrolled only
# as far as a reader must to reach it.
IN_VIEW = """
(id) => {
  const figure = document.getElementById(id);
  const header = document.querySelector(".md-header").getBoundingClientRect().bottom;
  const drawing = figure.querySelector(".ix-svg");
  const readout = figure.querySelector(".ix-readout");
  const scroll = (dy) => window.scrollBy({ top: dy, behavior: "instant" });
  scroll(drawing.getBoundingClientRect().top - header);
  return [...figure.querySelectorAll("input[type=range]")].map((range) => {
    const below = range.getBoundingClientRect().bottom - window.innerHeight;
    if (below > 0) { scroll(below + 4); }
    const r = range.getBoundingClientRect();
    const hit = document.elementFromPoint((r.left + r.right) / 2, (r.top + r.bottom) / 2);
    const d = drawing.getBoundingClientRect();
    const o = readout.getBoundingClientRect();
    return { control: range.id, reachable: hit === range, header, height: window.innerHeight,
             drawing: [d.top, d.bottom], readout: [o.top, o.bottom] };
  });
}
"""

#: Each palette with each width once per figure, and each transport with each palette and
#: each width: every figure is driven in all four, one page load each.
READER_VARIANTS = [
    (html, via, palette, width)
    for html in FIGURES
    for via, palette, width in (
        ("http", "light", 1280),
        ("http", "dark", 390),
        ("file", "dark", 1280),
        ("file", "light", 390),
    )
]


@pytest.mark.parametrize(
    "variant", READER_VARIANTS, ids=["-".join(map(str, v)) for v in READER_VARIANTS]
)
def test_what_a_reader_meets(
    browser: Any, server: Any, variant: tuple[str, str, str, int]
) -> None:
    """One page load per figure, transport, width and palette: no console error, no request
    off the machine, and what ``works_everywhere`` checks; labels clear of each other and of
    the arrows they do not name over a sweep of views, every drawn arrow labelled and every
    text inside its SVG; the series colours apart and on the page; the drawing, not the text
    around it, kept from selection by a drag; an empty or non-number entry put back and
    explained; the link to the view carrying the figure's anchor, and reopening it (over
    http, once at each width) lands on the figure with the view and readout on screen while
    each control is reached."""
    html, via, palette, width = variant
    figure = FIGURES[html]
    ctx = browser.new_context(color_scheme=palette, viewport={"width": width, "height": 844})
    # a ceiling for conditions on a machine whose cores are busy, not a delay
    ctx.set_default_timeout(120_000)
    requests: list[str] = []
    ctx.on("request", lambda r: requests.append(r.url))
    url = server.url(html) if via == "http" else server.file_url(html)
    tab, errors = open_figure(ctx, url, figure)
    where = f"{html} over {via} at {width} px, {palette}"
    works_everywhere(tab, html, via, palette)

    # the drawing over a sweep of states
    if figure == GEOMETRY:
        settings = [
            {**rotation, "view-az-number": az, "view-el-number": el}
            for rotation in ROTATIONS
            for az, el in VIEWS
        ]
    else:
        settings = EXPLORER_STATES
    frames = tab.evaluate(DRAWN, [figure, settings])
    problems = drawing_problems(frames, where)
    assert not problems, f"{len(problems)} problems, the first: " + "\n".join(problems[:12])
    if figure == GEOMETRY:
        labelled = {label["names"] for label in frames[0]["labels"]}
        assert {"v", "across", "along", "nxv", "rv", "n"} <= labelled, labelled

    # the colours of the series
    colours = tab.evaluate(COLOURS, [figure, SERIES[figure]])
    page = parse_rgb(colours["background"])
    series = {name: parse_rgb(c["key"]) for name, c in colours["series"].items()}
    for name, c in colours["series"].items():
        assert parse_rgb(c["drawn"]) == series[name], f"{where}: {name} drawn in another colour"
        assert contrast(series[name], page) >= MIN_CONTRAST, (
            f"{where}: {name} {c['key']} has {contrast(series[name], page):.2f}:1 on the page"
        )
    for (a, ca), (b, cb) in itertools.combinations(series.items(), 2):
        delta = math.dist(srgb_to_lab(ca), srgb_to_lab(cb))
        assert delta >= MIN_DELTA_E, f"{where}: {a} and {b} only {delta:.1f} apart in CIELAB"

    # a drag from the drawing over the readout selects nothing; a drag along the readout does
    tab.evaluate(
        """(id) => { const svg = document.querySelector(`#${id} .ix-svg`);
          const header = document.querySelector(".md-header").getBoundingClientRect().bottom;
          window.scrollBy({ top: svg.getBoundingClientRect().top - header - 8,
                            behavior: "instant" }); }""",
        figure,
    )
    svg = tab.locator(f"#{figure} .ix-svg").first.bounding_box()
    row = tab.locator(f"#{figure} .ix-readout dt").first.bounding_box()
    before = tab.get_attribute(f"#{figure}", "data-view")
    tab.mouse.move(svg["x"] + svg["width"] / 2, svg["y"] + svg["height"] / 2)
    tab.mouse.down()
    tab.mouse.move(row["x"] + 2, row["y"] + row["height"] / 2, steps=8)
    tab.mouse.up()
    assert tab.evaluate("() => getSelection().toString()") == "", f"{where}: a drag selected"
    if figure == GEOMETRY:
        assert tab.get_attribute(f"#{figure}", "data-view") != before, "the drag did not turn"
    tab.mouse.move(row["x"] + 1, row["y"] + row["height"] / 2)
    tab.mouse.down()
    tab.mouse.move(row["x"] + row["width"] - 1, row["y"] + row["height"] / 2, steps=4)
    tab.mouse.up()
    assert tab.evaluate("() => getSelection().toString()").strip(), "the readout is unselectable"
    tab.evaluate("() => getSelection().removeAllRanges()")

    # entries that are not numbers are put back, and the note under the field says why
    field = f"#{figure}-phi-number" if figure == EXPLORER else f"#{figure}-angle-number"
    note = field.replace("-number", "-note")
    state = "data-phi" if figure == EXPLORER else "data-angle-degrees"
    tab.fill(field, "3")
    tab.dispatch_event(field, "change")
    kept = tab.get_attribute(f"#{figure}", state)
    assert kept == "3"
    assert tab.text_content(note) == ""
    for typed, why in (("e", "needs a number"), ("", "was left empty")):
        tab.focus(field)
        tab.keyboard.press("Control+A")
        if typed:
            tab.keyboard.type(typed)
        else:
            tab.keyboard.press("Backspace")
        tab.keyboard.press("Tab")
        assert tab.input_value(field) == "3", f"{where}: {typed!r} left {tab.input_value(field)!r}"
        assert tab.get_attribute(f"#{figure}", state) == kept
        said = tab.text_content(note) or ""
        assert why in said, f"{where}: the note says {said!r}"
        assert "3" in said, f"{where}: the note does not give the value kept: {said!r}"
        assert tab.get_attribute(note, "aria-live") == "polite"
        described = tab.get_attribute(field, "aria-describedby")
        assert described == note[1:], "the field is not described by its note"
    tab.fill(field, "99999")
    tab.dispatch_event(field, "change")
    top = "40" if figure == EXPLORER else "360"
    assert tab.input_value(field) == top
    assert tab.get_attribute(f"#{figure}", state) == top
    assert "set to" in (tab.text_content(note) or "")

    # the link to this view, and reopening it
    href = tab.get_attribute(f"#{figure} .ix-permalink", "href") or ""
    assert href.endswith(f"#{figure}"), f"{where}: the link {href} has no anchor"
    # The address is written once the controls rest (controls.js debounces replaceState).
    tab.wait_for_function("(want) => location.href === want", arg=href)
    shown = tab.evaluate(f"() => document.getElementById('{figure}').dataset")
    tab.close()
    if via != "http":
        # reopened over http at each width once (the palette changes nothing in where
        # things are, the transport nothing in how an address opens)
        ctx.close()
        assert not [u for u in requests if not is_local(u)], requests
        assert not errors, errors
        return
    tab, errors2 = open_figure(ctx, href, figure)
    tab.wait_for_function(
        """(id) => {
          const top = document.getElementById(id).getBoundingClientRect().top;
          const header = document.querySelector(".md-header").getBoundingClientRect().bottom;
          return top >= header - 1 && top < window.innerHeight / 3;
        }""",
        arg=figure,
    )
    again = tab.evaluate(f"() => document.getElementById('{figure}').dataset")
    assert again == shown, f"{where}: reopened as {again}, left as {shown}"
    for spot in tab.evaluate(IN_VIEW, figure):
        at = f"{where}, reaching {spot['control']}"
        assert spot["reachable"], f"{at}: the control is covered"
        for part in ("drawing", "readout"):
            top, bottom = spot[part]
            off = f"{at}: the {part} is off the screen ({top:.0f} to {bottom:.0f} px, header "
            off += f"{spot['header']:.0f}, window {spot['height']})"
            assert top >= spot["header"] - 1, off
            assert bottom <= spot["height"] + 1, off
    tab.close()
    ctx.close()
    assert not [u for u in requests if not is_local(u)], requests
    assert not errors + errors2, errors + errors2
