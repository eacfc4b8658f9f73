// The geometry of Rodrigues' formula in 3-D: an axis n and an angle phi the reader sets, a
// vector v, its parts along and across the axis, the quarter turn n x v, and R v reached by the
// three terms of the vector form, in a view the reader turns by dragging or with the view
// controls. R v comes from numerics.js's port of rodrigues.rotate; the figure element carries
// the state and the vectors drawn as data- attributes, which the site tests read.
(function () {
  "use strict";

  const ix = window.RodriguesInteractive;
  const num = window.RodriguesNumerics;
  if (!ix || !num) {
    return;
  }
  const W = 360;
  const H = 340;
  // The static figure's drawing (scripts/rodrigues_site/figures/geometry_3d.py): a vertical axis, v = (1, 0,
  // 1/2), a turn of 120 degrees, seen from azimuth 50 and elevation 24 degrees.
  const DEFAULTS = { axisAz: 0, axisEl: 90, angle: 120, v: [1, 0, 0.5], viewAz: 50, viewEl: 24 };
  // degrees to radians as numpy's deg2rad and Python's math.radians: x (pi/180)
  const DEG = Math.PI / 180;

  function parseState(params) {
    const state = { ...DEFAULTS, v: [...DEFAULTS.v] };
    const axis = ix.queryNumbers(params, "axis", 2);
    if (axis) {
      state.axisAz = ix.clamp(axis[0], -180, 180);
      state.axisEl = ix.clamp(axis[1], -90, 90);
    }
    const angle = ix.queryNumbers(params, "angle", 1);
    if (angle) {
      state.angle = ix.clamp(angle[0], -360, 360);
    }
    const v = ix.queryNumbers(params, "v", 3);
    if (v) {
      state.v = v.map((c) => ix.clamp(c, -1.5, 1.5));
    }
    const view = ix.queryNumbers(params, "view", 2);
    if (view) {
      state.viewAz = ix.clamp(view[0], -180, 180);
      state.viewEl = ix.clamp(view[1], -90, 90);
    }
    state.terms = params.get("terms") !== "0";
    return state;
  }

  function query(state) {
    return {
      axis: `${state.axisAz},${state.axisEl}`,
      angle: String(state.angle),
      v: state.v.join(","),
      view: `${state.viewAz},${state.viewEl}`,
      terms: state.terms ? "1" : "0",
    };
  }

  const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const scale = (s, a) => [s * a[0], s * a[1], s * a[2]];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const norm = (a) => Math.hypot(a[0], a[1], a[2]);

  function direction(az, el) {
    const a = az * DEG;
    const e = el * DEG;
    return [Math.cos(e) * Math.cos(a), Math.cos(e) * Math.sin(a), Math.sin(e)];
  }

  // The vectors of one state: eq:decompose and the three terms of eq:rodrigues-vector.
  function compute(state) {
    const n = direction(state.axisAz, state.axisEl);
    const phi = state.angle * DEG;
    const omega = scale(phi, n);
    const v = state.v;
    const along = scale(dot(n, v), n);
    const across = sub(v, along);
    const nxv = num.cross(n, v);
    const half = Math.sin(0.5 * phi);
    // 1 - cos(phi) as 2 sin^2(phi/2): no cancellation at small angles (eq:half-angle)
    const oneMinusCos = 2.0 * half * half;
    const termCos = scale(Math.cos(phi), v);
    const termSin = scale(Math.sin(phi), nxv);
    const termAxis = scale(oneMinusCos, along);
    return {
      n,
      phi,
      omega,
      v,
      along,
      across,
      nxv,
      termCos,
      termSin,
      termAxis,
      rv: num.rotate(omega, v),
    };
  }

  function setup(figure) {
    const state = parseState(ix.readQuery());
    const view = ix.frame(figure);
    const base = figure.id || "ix-geometry";
    const set = view.changed;

    function group(legend) {
      const fieldset = ix.element("fieldset", { class: "ix-group" }, view.controls);
      ix.element("legend", { text: legend }, fieldset);
      return fieldset;
    }

    const rotation = group("Rotation");
    ix.numberControl(rotation, {
      id: `${base}-axis-az`,
      label: "Axis azimuth",
      unit: "\u00b0",
      min: -180,
      max: 180,
      step: 1,
      value: state.axisAz,
      onChange: set((x) => (state.axisAz = x)),
    });
    ix.numberControl(rotation, {
      id: `${base}-axis-el`,
      label: "Axis elevation",
      unit: "\u00b0",
      min: -90,
      max: 90,
      step: 1,
      value: state.axisEl,
      onChange: set((x) => (state.axisEl = x)),
    });
    ix.numberControl(rotation, {
      id: `${base}-angle`,
      label: "Angle \u03c6",
      unit: "\u00b0",
      min: -360,
      max: 360,
      step: 1,
      value: state.angle,
      onChange: set((x) => (state.angle = x)),
    });
    const vector = group("Vector v");
    ["x", "y", "z"].forEach((name, i) => {
      ix.numberControl(vector, {
        id: `${base}-v${name}`,
        label: `v, ${name} component`,
        min: -1.5,
        max: 1.5,
        step: 0.05,
        value: state.v[i],
        onChange: set((x) => (state.v[i] = x)),
      });
    });
    const viewGroup = group("View (or drag the drawing)");
    const viewAz = ix.numberControl(viewGroup, {
      id: `${base}-view-az`,
      label: "Turn",
      unit: "\u00b0",
      min: -180,
      max: 180,
      step: 1,
      value: state.viewAz,
      onChange: set((x) => (state.viewAz = x)),
    });
    const viewEl = ix.numberControl(viewGroup, {
      id: `${base}-view-el`,
      label: "Tilt",
      unit: "\u00b0",
      min: -90,
      max: 90,
      step: 1,
      value: state.viewEl,
      onChange: set((x) => (state.viewEl = x)),
    });
    ix.checkbox(ix.element("div", { class: "ix-checks" }, viewGroup), {
      id: `${base}-terms`,
      label: "Show the three terms tip to tail",
      value: state.terms,
      onChange: set((x) => (state.terms = x)),
    });

    const drawing = geometryPanel(view.panels);
    const vec = (a) => a.map(String).join(",");
    const show = (a) => `(${a.map((c) => (Math.abs(c) < 5e-5 ? 0 : c).toFixed(4)).join(", ")})`;
    view.finish({
      key: [
        ["ix-k-v", "v"],
        ["ix-k-along", "v<sub>\u2225</sub> along n"],
        ["ix-k-across", "v<sub>\u22a5</sub> across n"],
        ["ix-k-nxv", "n \u00d7 v"],
        ["ix-k-rv", "R v"],
        ["ix-k-terms", "the three terms"],
      ],
      readout: [
        ["n", "Axis n"],
        ["phi", "Angle \u03c6"],
        ["v", "Vector v"],
        ["rv", "Rotated R v"],
        ["along", "v<sub>\u2225</sub> = n(n\u00b7v)"],
        ["lengths", "|v| and |R v|"],
      ],
      query: () => query(state),
      draw(out) {
        const r = compute(state);
        out.n.textContent = show(r.n);
        out.phi.textContent = `${state.angle}\u00b0 = ${ix.format(r.phi)} rad`;
        out.v.textContent = show(r.v);
        out.rv.textContent = show(r.rv);
        out.along.textContent = show(r.along);
        out.lengths.textContent = `${norm(r.v).toFixed(4)}, ${norm(r.rv).toFixed(4)}`;
        drawing.draw(state, r);
        return {
          data: {
            "data-axis-azimuth": String(state.axisAz),
            "data-axis-elevation": String(state.axisEl),
            "data-angle-degrees": String(state.angle),
            "data-angle": String(r.phi),
            "data-axis": vec(r.n),
            "data-omega": vec(r.omega),
            "data-v": vec(r.v),
            "data-rv": vec(r.rv),
            "data-parallel": vec(r.along),
            "data-perpendicular": vec(r.across),
            "data-cross": vec(r.nxv),
            "data-term-cos": vec(r.termCos),
            "data-term-sin": vec(r.termSin),
            "data-term-axis": vec(r.termAxis),
            "data-view": `${state.viewAz},${state.viewEl}`,
            "data-terms": state.terms ? "on" : "off",
          },
          announce: `Axis ${show(r.n)}, angle ${state.angle} degrees: R v = ${show(r.rv)}.`,
        };
      },
    });

    // Dragging turns the view: horizontal moves the azimuth, vertical the elevation.
    let drag = null;
    const turn = set(({ az, el }) => {
      state.viewAz = Math.round(((((az + 180) % 360) + 360) % 360) - 180);
      state.viewEl = Math.round(ix.clamp(el, -90, 90));
      viewAz.set(state.viewAz);
      viewEl.set(state.viewEl);
    });
    drawing.svg.addEventListener("pointerdown", (event) => {
      drag = { x: event.clientX, y: event.clientY, az: state.viewAz, el: state.viewEl };
      drawing.svg.setPointerCapture(event.pointerId);
    });
    drawing.svg.addEventListener("pointermove", (event) => {
      if (drag) {
        turn({
          az: drag.az - (event.clientX - drag.x) * 0.5,
          el: drag.el + (event.clientY - drag.y) * 0.5,
        });
      }
    });
    const stop = () => {
      drag = null;
    };
    drawing.svg.addEventListener("pointerup", stop);
    drawing.svg.addEventListener("pointercancel", stop);
  }

  function geometryPanel(parent) {
    const svg = ix.svgPanel(
      parent,
      W,
      H,
      "ix-geometry",
      "A three-dimensional drawing of the axis n, the vector v, its parts along and across " +
        "the axis, the quarter turn n cross v, the circle v turns on, and the rotated vector R v"
    );
    const layers = {};
    for (const name of ["frame", "orbit", "parts", "terms", "vectors", "labels"]) {
      layers[name] = ix.svgElement("g", {}, svg);
    }
    const item = (layer, tag, cls) => ix.svgElement(tag, { class: cls }, layers[layer]);
    const frame = item("frame", "path", "ix-grid");
    const axisLine = item("frame", "path", "ix-axisline");
    const frameLabels = ["x", "y", "z"].map((t) => {
      const node = item("frame", "text", "ix-text ix-tick");
      node.textContent = t;
      return node;
    });
    const orbit = item("orbit", "path", "ix-orbit");
    const arc = item("orbit", "path", "ix-arc");
    const arrows = {};
    for (const [name, layer] of [
      ["along", "parts"],
      ["across", "parts"],
      ["nxv", "parts"],
      ["termCos", "terms"],
      ["termSin", "terms"],
      ["termAxis", "terms"],
      ["n", "vectors"],
      ["v", "vectors"],
      ["rv", "vectors"],
    ]) {
      arrows[name] = item(layer, "path", `ix-arrow ix-a-${name}`);
    }
    const labels = {};
    for (const [name, text] of [
      ["n", "n"],
      ["v", "v"],
      ["rv", "R v"],
      ["along", "v\u2225"],
      ["nxv", "n\u00d7v"],
      ["phi", "\u03c6"],
    ]) {
      labels[name] = item("labels", "text", "ix-text ix-label");
      labels[name].textContent = text;
    }

    return {
      svg,
      draw(state, r) {
        const a = state.viewAz * DEG;
        const e = state.viewEl * DEG;
        const right = [-Math.sin(a), Math.cos(a), 0];
        const up = [-Math.sin(e) * Math.cos(a), -Math.sin(e) * Math.sin(a), Math.cos(e)];
        const reach = Math.max(1.25, 1.05 * norm(r.v));
        const k = 145 / reach;
        const cx = W / 2;
        const cy = H / 2 + 10;
        const P = (p) => [cx + k * dot(p, right), cy - k * dot(p, up)];
        const line = (p, q) => {
          const [x1, y1] = P(p);
          const [x2, y2] = P(q);
          return `M${x1.toFixed(1)},${y1.toFixed(1)}L${x2.toFixed(1)},${y2.toFixed(1)}`;
        };
        // an arrow: the shaft and a head of 9 px drawn in the plane of the screen
        const arrow = (p, q) => {
          const [x1, y1] = P(p);
          const [x2, y2] = P(q);
          const len = Math.hypot(x2 - x1, y2 - y1);
          if (len < 0.5) {
            return "";
          }
          const ux = (x2 - x1) / len;
          const uy = (y2 - y1) / len;
          const h = Math.min(10, len * 0.5);
          const bx = x2 - ux * h;
          const by = y2 - uy * h;
          const f = (n) => n.toFixed(1);
          return (
            `M${f(x1)},${f(y1)}L${f(bx)},${f(by)}` +
            `M${f(x2)},${f(y2)}L${f(bx - uy * h * 0.45)},${f(by + ux * h * 0.45)}` +
            `L${f(bx + uy * h * 0.45)},${f(by - ux * h * 0.45)}Z`
          );
        };
        const O = [0, 0, 0];
        const axes = [
          [1.15, 0, 0],
          [0, 1.15, 0],
          [0, 0, 1.15],
        ];
        frame.setAttribute("d", axes.map((p) => line(O, p)).join(""));
        axes.forEach((p, i) => {
          const [x, y] = P(scale(1.1, p));
          frameLabels[i].setAttribute("x", x.toFixed(1));
          frameLabels[i].setAttribute("y", y.toFixed(1));
        });
        axisLine.setAttribute("d", line(scale(-1.3, r.n), scale(1.3, r.n)));
        // the circle that the tip of v runs on, about v_parallel in the plane across n
        const rho = norm(r.across);
        let d = "";
        let da = "";
        if (rho > 1e-9) {
          const e1 = scale(1 / rho, r.across);
          const e2 = num.cross(r.n, e1);
          const at = (t, s) => add(r.along, add(scale(s * Math.cos(t), e1), scale(s * Math.sin(t), e2)));
          for (let i = 0; i <= 72; i++) {
            const [x, y] = P(at((i / 72) * 2 * Math.PI, rho));
            d += `${i ? "L" : "M"}${x.toFixed(1)},${y.toFixed(1)}`;
          }
          const steps = Math.max(2, Math.ceil(Math.abs(state.angle) / 5));
          for (let i = 0; i <= steps; i++) {
            const [x, y] = P(at((i / steps) * r.phi, 0.35 * rho));
            da += `${i ? "L" : "M"}${x.toFixed(1)},${y.toFixed(1)}`;
          }
          const [lx, ly] = P(at(r.phi / 2, 0.5 * rho));
          labels.phi.setAttribute("x", lx.toFixed(1));
          labels.phi.setAttribute("y", ly.toFixed(1));
        }
        labels.phi.style.display = rho > 1e-9 && r.phi !== 0 ? "" : "none";
        orbit.setAttribute("d", d);
        arc.setAttribute("d", da);
        arrows.n.setAttribute("d", arrow(O, r.n));
        arrows.v.setAttribute("d", arrow(O, r.v));
        arrows.rv.setAttribute("d", arrow(O, r.rv));
        arrows.along.setAttribute("d", arrow(O, r.along));
        arrows.across.setAttribute("d", arrow(r.along, r.v));
        arrows.nxv.setAttribute("d", arrow(r.along, add(r.along, r.nxv)));
        const a1 = r.termCos;
        const a2 = add(a1, r.termSin);
        const a3 = add(a2, r.termAxis);
        arrows.termCos.setAttribute("d", state.terms ? arrow(O, a1) : "");
        arrows.termSin.setAttribute("d", state.terms ? arrow(a1, a2) : "");
        arrows.termAxis.setAttribute("d", state.terms ? arrow(a2, a3) : "");
        const place = (name, p, dx, dy) => {
          const [x, y] = P(p);
          labels[name].setAttribute("x", (x + dx).toFixed(1));
          labels[name].setAttribute("y", (y + dy).toFixed(1));
        };
        place("n", scale(1.08, r.n), 6, -4);
        place("v", r.v, 6, -6);
        place("rv", r.rv, 6, -8);
        place("along", scale(0.5, r.along), -28, 4);
        place("nxv", add(r.along, r.nxv), 6, 16);
      },
    };
  }

  ix.register("geometry", setup);
})();
