// The partial-sum explorer: move the angle phi and the number of terms N, and see the
// partial sums of e^{i phi} close in on the unit circle, the exact error of the N-term matrix
// series beside the Lagrange bound, N* for float64, and the series summed in float64.
// Every number comes from numerics.js (the library's formulas); the figure element carries
// the state and the numbers shown as data- attributes, which the site tests read.
(function () {
  "use strict";

  const ix = window.RodriguesInteractive;
  const num = window.RodriguesNumerics;
  if (!ix || !num) {
    return;
  }
  const PHI_MAX = 40;
  const N_MAX = 150;
  const DEFAULTS = { phi: 2, N: 5, float64: false, zoom: false };
  // The error panel's vertical range, in decades.
  const LOG_MIN = -20;
  const LOG_MAX = 20;
  const W = 360;
  const H = 340;

  function parseState(params) {
    const state = { ...DEFAULTS };
    const phi = ix.queryNumbers(params, "phi", 1);
    if (phi) {
      state.phi = ix.clamp(phi[0], 0, PHI_MAX);
    }
    const n = ix.queryNumbers(params, "N", 1);
    if (n && Number.isInteger(n[0])) {
      state.N = ix.clamp(n[0], 0, N_MAX);
    }
    state.float64 = params.get("float64") === "1";
    state.zoom = params.get("zoom") === "1";
    return state;
  }

  function query(state) {
    return {
      phi: String(state.phi),
      N: String(state.N),
      float64: state.float64 ? "1" : "0",
      zoom: state.zoom ? "1" : "0",
    };
  }

  // What depends on phi alone, kept while only N or the switches move.
  let cache = { phi: NaN };

  // The numbers of one state, all from the library's formulas.
  function compute(state) {
    if (cache.phi !== state.phi) {
      cache = perAngle(state.phi);
    }
    return {
      ...cache,
      error: num.truncationError(state.phi, state.N, false),
      bound: cache.bounds[state.N],
      sum: cache.sums[state.N],
      float64Error: cache.float64Errors[state.N],
    };
  }

  function perAngle(phi) {
    const errors = num.truncationError(phi, N_MAX, true);
    const bounds = num.lagrangeBounds(phi, N_MAX);
    const sums = num.eulerPartialSums(phi, N_MAX);
    const c = Math.cos(phi);
    const s = Math.sin(phi);
    const float64Errors = sums.map(([re, im]) => Math.hypot(re - c, im - s));
    const nstar = num.termsNeeded(phi, num.EPS);
    return { phi, errors, bounds, sums, float64Errors, nstar, target: [c, s] };
  }

  function setup(figure) {
    const state = parseState(ix.readQuery());
    const view = ix.frame(figure);
    const base = figure.id || "ix-explorer";
    const changed = (key) => view.changed((value) => (state[key] = value));

    ix.numberControl(view.controls, {
      id: `${base}-phi`,
      label: "Angle \u03c6",
      unit: "rad",
      min: 0,
      max: PHI_MAX,
      step: 0.1,
      value: state.phi,
      onChange: changed("phi"),
    });
    ix.numberControl(view.controls, {
      id: `${base}-terms`,
      label: "Terms N",
      min: 0,
      max: N_MAX,
      step: 1,
      integer: true,
      value: state.N,
      onChange: changed("N"),
    });
    const checks = ix.element("div", { class: "ix-checks" }, view.controls);
    ix.checkbox(checks, {
      id: `${base}-float64`,
      label: "Show the series summed in float64",
      value: state.float64,
      onChange: changed("float64"),
    });
    ix.checkbox(checks, {
      id: `${base}-zoom`,
      label: "Zoom to the unit circle",
      value: state.zoom,
      onChange: changed("zoom"),
    });

    const plane = planePanel(view.panels);
    const errors = errorPanel(view.panels);
    view.finish({
      key: [
        ["ix-k-exact", "exact error"],
        ["ix-k-bound", "bound \u03c6<sup>N</sup>/N!"],
        ["ix-k-float", "error of the float64 sum"],
        ["ix-k-gap", "gap from E<sub>N</sub> to e<sup>i\u03c6</sup>"],
        ["ix-k-nstar", "N* for float64"],
      ],
      readout: [
        ["error", "Exact error \u2016e<sup>\u03c6K</sup> \u2212 S<sub>N</sub>\u2016<sub>2</sub>"],
        ["bound", "Lagrange bound \u03c6<sup>N</sup>/N!"],
        ["nstar", "Terms needed for float64, N*(\u03c6, 2<sup>\u221252</sup>)"],
        ["sum", "Partial sum E<sub>N</sub> in float64"],
        ["float64Error", "Its error |e<sup>i\u03c6</sup> \u2212 E<sub>N</sub>|"],
      ],
      query: () => query(state),
      draw(out) {
        const r = compute(state);
        out.error.textContent = ix.format(r.error);
        out.bound.textContent = ix.format(r.bound);
        out.nstar.textContent = String(r.nstar);
        const im = r.sum[1];
        out.sum.textContent = `${ix.format(r.sum[0])} ${im < 0 ? "\u2212" : "+"} ${ix.format(Math.abs(im))}i`;
        out.float64Error.textContent = ix.format(r.float64Error);
        figure.classList.toggle("ix-float64-on", state.float64);
        plane.draw(state, r);
        errors.draw(state, r);
        let text = `\u03c6 = ${state.phi}, N = ${state.N}: error ${ix.format(r.error)}, bound ${ix.format(r.bound)}, N* = ${r.nstar}`;
        if (state.float64) {
          text += `, float64 error ${ix.format(r.float64Error)}`;
        }
        return {
          data: {
            "data-phi": String(state.phi),
            "data-terms": String(state.N),
            "data-error": String(r.error),
            "data-bound": String(r.bound),
            "data-nstar": String(r.nstar),
            "data-tolerance": String(num.EPS),
            "data-float64": state.float64 ? "on" : "off",
            "data-float64-re": String(r.sum[0]),
            "data-float64-im": String(r.sum[1]),
            "data-float64-error": String(r.float64Error),
            "data-zoom": state.zoom ? "on" : "off",
          },
          announce: `${text}.`,
        };
      },
    });
  }

  // The complex plane: the polygon of the partial sums, the unit circle, the gap.
  function planePanel(parent) {
    const svg = ix.svgPanel(
      parent,
      W,
      H,
      "ix-plane",
      "The partial sums of the series of e to the i phi as a path in the complex plane, " +
        "with the unit circle and the gap from the last partial sum to e to the i phi"
    );
    const size = 300;
    const cx = W / 2;
    const cy = 10 + size / 2;
    const clip = ix.framedBox(svg, cx - size / 2, cy - size / 2, size, size);
    const g = ix.svgElement("g", { "clip-path": clip }, svg);
    const axes = ix.svgElement("path", { class: "ix-axis" }, g);
    const circle = ix.svgElement("circle", { class: "ix-circle" }, g);
    const path = ix.svgElement("path", { class: "ix-path" }, g);
    const dots = ix.svgElement("path", { class: "ix-dots" }, g);
    const gap = ix.svgElement("path", { class: "ix-gap" }, g);
    const target = ix.svgElement("circle", { class: "ix-target", r: 4 }, g);
    const end = ix.svgElement("circle", { class: "ix-end", r: 4 }, g);
    const note = ix.svgElement("text", { class: "ix-text", x: cx, y: H - 13, "text-anchor": "middle" }, svg);
    const part = (text, cls) => ix.svgElement("tspan", { class: cls || "", text }, note);
    part("\u25cb E");
    const noteN = part("", "ix-sub");
    part("\u2003\u25cf e");
    part("i\u03c6", "ix-sup");
    const noteFrame = part("");
    // pixel coordinates are clamped far outside the frame: every step of the path is
    // horizontal or vertical, so clamping each coordinate keeps the visible part exact
    const LIMIT = 1e5;
    const clamp = (p) => Math.max(-LIMIT, Math.min(LIMIT, p));

    return {
      draw(state, r) {
        const pts = r.sums.slice(0, state.N + 1);
        let x0 = 0;
        let y0 = 0;
        let half = 1.6;
        if (!state.zoom) {
          let lo = [-1, -1];
          let hi = [1, 1];
          for (const [x, y] of pts) {
            lo = [Math.min(lo[0], x), Math.min(lo[1], y)];
            hi = [Math.max(hi[0], x), Math.max(hi[1], y)];
          }
          x0 = (lo[0] + hi[0]) / 2;
          y0 = (lo[1] + hi[1]) / 2;
          half = 1.1 * Math.max(hi[0] - lo[0], hi[1] - lo[1]) / 2;
        }
        const k = size / 2 / half;
        const px = (x) => clamp(cx + (x - x0) * k);
        const py = (y) => clamp(cy - (y - y0) * k);
        axes.setAttribute(
          "d",
          `M${cx - size / 2},${py(0)}H${cx + size / 2}M${px(0)},${cy - size / 2}V${cy + size / 2}`
        );
        circle.setAttribute("cx", px(0));
        circle.setAttribute("cy", py(0));
        circle.setAttribute("r", k);
        let d = "";
        let dd = "";
        for (const [x, y] of pts) {
          const X = px(x).toFixed(2);
          const Y = py(y).toFixed(2);
          d += `${d ? "L" : "M"}${X},${Y}`;
          dd += `M${X},${Y}h0`;
        }
        path.setAttribute("d", d);
        dots.setAttribute("d", dd);
        const [ex, ey] = pts[pts.length - 1];
        const [tx, ty] = r.target;
        gap.setAttribute("d", `M${px(ex)},${py(ey)}L${px(tx)},${py(ty)}`);
        target.setAttribute("cx", px(tx));
        target.setAttribute("cy", py(ty));
        end.setAttribute("cx", px(ex));
        end.setAttribute("cy", py(ey));
        noteN.textContent = String(state.N);
        noteFrame.textContent = `\u2003frame \u00b1${ix.format(half)}`;
        ix.fitText(note, W - 8);
      },
    };
  }

  // The error against N on a log axis: exact, bound, float64 sum, N and N* marked.
  function errorPanel(parent) {
    const svg = ix.svgPanel(
      parent,
      W,
      H,
      "ix-errors",
      "The exact truncation error and the Lagrange bound against the number of terms, on a " +
        "logarithmic axis, with the current number of terms and the number needed for float64 marked"
    );
    const left = 58;
    const right = W - 20;
    const top = 10;
    const bottom = H - 42;
    const X = (n) => left + ((right - left) * n) / N_MAX;
    const Y = (v) => {
      const l = v > 0 ? Math.log10(v) : -Infinity;
      const c = Math.max(LOG_MIN - 1, Math.min(LOG_MAX + 1, l));
      return bottom - ((bottom - top) * (c - LOG_MIN)) / (LOG_MAX - LOG_MIN);
    };
    const clip = ix.framedBox(svg, left, top, right - left, bottom - top);
    const tick = { class: "ix-text ix-tick" };
    let grid = "";
    for (let e = LOG_MIN; e <= LOG_MAX; e += 5) {
      grid += `M${left},${Y(10 ** e)}H${right}`;
      const y = Y(10 ** e) + 4;
      ix.svgElement("text", { ...tick, x: left - 4, y, "text-anchor": "end", text: `10${ix.superscript(e)}` }, svg);
    }
    for (let n = 0; n <= N_MAX; n += 25) {
      grid += `M${X(n)},${top}V${bottom}`;
      ix.svgElement("text", { ...tick, x: X(n), y: bottom + 16, "text-anchor": "middle", text: String(n) }, svg);
    }
    ix.svgElement("path", { class: "ix-grid", d: grid }, svg);
    const xlabel = { class: "ix-text", x: (left + right) / 2, y: H - 8, "text-anchor": "middle" };
    ix.svgElement("text", { ...xlabel, text: "number of terms N" }, svg);
    const g = ix.svgElement("g", { "clip-path": clip }, svg);
    ix.svgElement("path", { class: "ix-eps", d: `M${left},${Y(num.EPS)}H${right}` }, g);
    const epsLabel = { class: "ix-text", x: right - 4, y: Y(num.EPS) - 4, "text-anchor": "end" };
    ix.svgElement("text", { ...epsLabel, text: "\u03b5 = 2\u207b\u2075\u00b2" }, g);
    const nstar = ix.svgElement("path", { class: "ix-nstar" }, g);
    const nstarLabel = ix.svgElement("text", { class: "ix-text", y: top + 14 }, g);
    const floats = ix.svgElement("path", { class: "ix-floats" }, g);
    const bound = ix.svgElement("path", { class: "ix-bound" }, g);
    const exact = ix.svgElement("path", { class: "ix-exact" }, g);
    const current = ix.svgElement("path", { class: "ix-current" }, g);
    const mark = ix.svgElement("circle", { class: "ix-mark", r: 4.5 }, g);

    return {
      draw(state, r) {
        let de = "";
        let db = "";
        let df = "";
        for (let n = 0; n <= N_MAX; n++) {
          const x = X(n).toFixed(2);
          de += `${n ? "L" : "M"}${x},${Y(r.errors[n]).toFixed(2)}`;
          db += `${n ? "L" : "M"}${x},${Y(r.bounds[n]).toFixed(2)}`;
          if (state.float64) {
            df += `M${x},${Y(r.float64Errors[n]).toFixed(2)}h0`;
          }
        }
        exact.setAttribute("d", de);
        bound.setAttribute("d", db);
        floats.setAttribute("d", df);
        current.setAttribute("d", `M${X(state.N)},${top}V${bottom}`);
        mark.setAttribute("cx", X(state.N));
        mark.setAttribute("cy", Y(r.error));
        nstar.setAttribute("d", `M${X(r.nstar)},${top}V${bottom}`);
        const atRight = r.nstar > N_MAX * 0.8;
        nstarLabel.setAttribute("x", X(r.nstar) + (atRight ? -4 : 4));
        nstarLabel.setAttribute("text-anchor", atRight ? "end" : "start");
        nstarLabel.textContent = `N* = ${r.nstar}`;
      },
    };
  }

  ix.register("partial-sums", setup);
})();
