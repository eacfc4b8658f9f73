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
        ["ix-k-n", "n, the axis"],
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
        ix.setText(out.n, show(r.n));
        ix.setText(out.phi, `${state.angle}\u00b0 = ${ix.format(r.phi)} rad`);
        ix.setText(out.v, show(r.v));
        ix.setText(out.rv, show(r.rv));
        ix.setText(out.along, show(r.along));
        ix.setText(out.lengths, `${norm(r.v).toFixed(4)}, ${norm(r.rv).toFixed(4)}`);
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
      // a drag turns the view: it starts no text selection, here or anywhere it passes
      event.preventDefault();
      drag = { x: event.clientX, y: event.clientY, az: state.viewAz, el: state.viewEl };
      drawing.svg.setPointerCapture(event.pointerId);
      document.documentElement.classList.add("ix-dragging");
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
      document.documentElement.classList.remove("ix-dragging");
    };
    drawing.svg.addEventListener("pointerup", stop);
    drawing.svg.addEventListener("pointercancel", stop);
    drawing.svg.addEventListener("lostpointercapture", stop);
  }

  // Where the labels go. Each label is tried at points around its arrow's tip (then further
  // down the shaft, then further out) and takes the cheapest spot that stays inside the panel
  // and clear of the labels placed before it and of every arrow it does not name; the
  // projected arrows change with every view, so this runs on every frame.
  const PAD = 2.5; // half an arrow's stroke and a little air, in user units
  const RINGS = [3, 9, 17, 28, 42];
  const DIRECTIONS = 16;

  // Liang-Barsky: clip the segment to the box; it hits if anything is left. No arrays: this
  // runs for every spot tried of every label, each frame, and its arrays were garbage to collect.
  function boxHitsSegment(box, [[x1, y1], [x2, y2]]) {
    const dx = x2 - x1;
    const dy = y2 - y1;
    const clip = { t0: 0, t1: 1 };
    return (
      clipSide(clip, -dx, x1 - box.x0) &&
      clipSide(clip, dx, box.x1 - x1) &&
      clipSide(clip, -dy, y1 - box.y0) &&
      clipSide(clip, dy, box.y1 - y1)
    );
  }

  // one side of the box: narrows [t0, t1] to the part of the segment inside it
  function clipSide(clip, p, q) {
    if (p === 0) {
      return q >= 0;
    }
    const t = q / p;
    if (p < 0) {
      clip.t0 = Math.max(clip.t0, t);
    } else {
      clip.t1 = Math.min(clip.t1, t);
    }
    return clip.t0 <= clip.t1;
  }

  // the distance from a point to a segment
  function reachOf([px, py], [[x1, y1], [x2, y2]]) {
    const dx = x2 - x1;
    const dy = y2 - y1;
    const l2 = dx * dx + dy * dy;
    const t = l2 > 0 ? Math.max(0, Math.min(1, ((px - x1) * dx + (py - y1) * dy) / l2)) : 0;
    const ex = px - x1 - t * dx;
    const ey = py - y1 - t * dy;
    return Math.sqrt(ex * ex + ey * ey);
  }

  // A label's box as drawn, relative to its (x, y): measured once, as its text never changes
  // and its font size is set in user units. A getBBox per label per frame would force a layout
  // of the page on every move, after the writes of the frame (measured with
  // interactive_timing.py). Measured again once fonts finish loading; an unrendered label
  // (a hidden figure measures 0) is not kept.
  let measured = new WeakMap();
  if (document.fonts && document.fonts.addEventListener) {
    document.fonts.addEventListener("loadingdone", () => {
      measured = new WeakMap();
    });
  }

  function sizeOf(node) {
    let size = measured.get(node);
    if (!size) {
      const box = node.getBBox();
      const x = Number(node.getAttribute("x")) || 0;
      const y = Number(node.getAttribute("y")) || 0;
      size = { dx: box.x - x, dy: box.y - y, w: box.width, h: box.height };
      if (box.width > 0) {
        measured.set(node, size);
      }
    }
    return size;
  }

  const boxesMeet = (a, b) => a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
  const grow = (b, d) => ({ x0: b.x0 - d, y0: b.y0 - d, x1: b.x1 + d, y1: b.y1 + d });

  // The candidate spots in the order of their base cost: the anchor's, then 3 a ring further
  // out; the direction adds at most 2 and an overlap of the label's own arrow 6, so once a
  // spot clear of everything is found, spots whose base cost exceeds it are not tried.
  const DIRS = Array.from({ length: DIRECTIONS }, (_, k) => {
    const t = (2 * Math.PI * k) / DIRECTIONS;
    return [Math.cos(t), Math.sin(t)];
  });

  // labels: [{node, names, anchors: [[x, y, cost]], dir: [ux, uy], own: segments or null}]
  // in the order they are placed; arrows: {name: segments}; lines: segments best kept clear
  // (axes). A spot nearer another arrow than the label's own (`own`) costs more: the reader
  // would take the label for that arrow's.
  function placeLabels(labels, arrows, lines) {
    const sizes = labels.map((label) => sizeOf(label.node));
    // each segment with its bounding box, which rules most spots out before clipping
    const boxed = (name, [[x1, y1], [x2, y2]]) => ({
      name,
      segment: [
        [x1, y1],
        [x2, y2],
      ],
      x0: Math.min(x1, x2),
      x1: Math.max(x1, x2),
      y0: Math.min(y1, y2),
      y1: Math.max(y1, y2),
    });
    const obstacles = [];
    for (const [name, segments] of Object.entries(arrows)) {
      for (const segment of segments) {
        obstacles.push(boxed(name, segment));
      }
    }
    const guides = lines.map((segment) => boxed(null, segment));
    const placed = [];
    const spots = [];
    labels.forEach((label, i) => {
      const { w, h } = sizes[i];
      const tries = [];
      for (const [ax, ay, anchorCost] of label.anchors) {
        RINGS.forEach((gap, ring) => tries.push([anchorCost + ring * 3, ax, ay, gap]));
      }
      tries.sort((a, b) => a[0] - b[0]);
      let best = null;
      for (const [base, ax, ay, gap] of tries) {
        if (best && best.hard === 0 && base >= best.cost) {
          break;
        }
        for (const [c, s] of DIRS) {
          const reach = gap + PAD + (Math.abs(c) * w) / 2 + (Math.abs(s) * h) / 2;
          const cx = ax + c * reach;
          const cy = ay + s * reach;
          const box = { x0: cx - w / 2, y0: cy - h / 2, x1: cx + w / 2, y1: cy + h / 2 };
          let hard = box.x0 < 1 || box.y0 < 1 || box.x1 > W - 1 || box.y1 > H - 1 ? 1 : 0;
          const padded = grow(box, PAD);
          for (const other of placed) {
            if (boxesMeet(padded, other)) {
              hard += 1;
            }
          }
          let cost = base + (1 - (c * label.dir[0] + s * label.dir[1]));
          if (best && hard > best.hard) {
            continue;
          }
          for (const o of obstacles) {
            if (boxesMeet(padded, o) && boxHitsSegment(padded, o.segment)) {
              if (o.name === label.names) {
                cost += 6;
              } else {
                hard += 1;
              }
            }
          }
          if (best && hard > best.hard) {
            continue; // worse than the best whatever it costs
          }
          for (const l of guides) {
            if (boxesMeet(box, l) && boxHitsSegment(box, l.segment)) {
              cost += 0.5;
            }
          }
          if (label.own && (!best || hard < best.hard || cost < best.cost)) {
            const centre = [cx, cy];
            let mine = Infinity;
            for (const seg of label.own) {
              mine = Math.min(mine, reachOf(centre, seg));
            }
            let other = Infinity;
            for (const o of obstacles) {
              if (o.name !== label.names) {
                other = Math.min(other, reachOf(centre, o.segment));
              }
            }
            if (other < mine) {
              cost += 3 + (mine - other) / 8;
            }
          }
          if (!best || hard < best.hard || (hard === best.hard && cost < best.cost)) {
            best = { hard, cost, box };
          }
        }
      }
      placed.push(best.box);
      spots.push(best.box);
    });
    labels.forEach((label, i) => {
      const x = (spots[i].x0 - sizes[i].dx).toFixed(1);
      const y = (spots[i].y0 - sizes[i].dy).toFixed(1);
      if (label.node.getAttribute("x") !== x || label.node.getAttribute("y") !== y) {
        label.node.setAttribute("x", x);
        label.node.setAttribute("y", y);
      }
    });
  }

  // A label shown or hidden, its style written only when that changes.
  function display(node, on) {
    const want = on ? "" : "none";
    if (node.style.display !== want) {
      node.style.display = want;
    }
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
    const orbit = item("orbit", "path", "ix-orbit");
    const arc = item("orbit", "path", "ix-arc");
    const ARROWS = [
      ["along", "parts"],
      ["across", "parts"],
      ["nxv", "parts"],
      ["termCos", "terms"],
      ["termSin", "terms"],
      ["termAxis", "terms"],
      ["n", "vectors"],
      ["v", "vectors"],
      ["rv", "vectors"],
    ];
    const arrows = {};
    for (const [name, layer] of ARROWS) {
      arrows[name] = item(layer, "path", `ix-arrow ix-a-${name}`);
      arrows[name].setAttribute("data-arrow", name);
    }
    // Every label names what it stands beside (data-names): an arrow, an axis, the angle.
    const labels = {};
    for (const [name, text, cls] of [
      ["v", "v", "ix-label"],
      ["rv", "R v", "ix-label"],
      ["n", "n", "ix-label"],
      ["nxv", "n\u00d7v", "ix-label"],
      ["across", "v\u22a5", "ix-label"],
      ["along", "v\u2225", "ix-label"],
      ["termCos", "v cos \u03c6", "ix-label ix-label-term"],
      ["termSin", "n\u00d7v sin \u03c6", "ix-label ix-label-term"],
      ["termAxis", "v\u2225(1\u2212cos \u03c6)", "ix-label ix-label-term"],
      ["phi", "\u03c6", "ix-label"],
      ["x", "x", "ix-tick"],
      ["y", "y", "ix-tick"],
      ["z", "z", "ix-tick"],
    ]) {
      labels[name] = item("labels", "text", `ix-text ${cls}`);
      labels[name].textContent = text;
      labels[name].setAttribute("data-names", name);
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
        const f = (n) => n.toFixed(1);
        const line = (p, q) => {
          const [x1, y1] = P(p);
          const [x2, y2] = P(q);
          return `M${f(x1)},${f(y1)}L${f(x2)},${f(y2)}`;
        };
        // an arrow from p to q: the shaft and a head of up to 10 px in the plane of the
        // screen, as path data and as the segments the labels keep clear of
        const segments = {};
        const tips = {};
        const arrow = (name, p, q) => {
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
          const left = [bx - uy * h * 0.45, by + ux * h * 0.45];
          const right = [bx + uy * h * 0.45, by - ux * h * 0.45];
          segments[name] = [
            [
              [x1, y1],
              [bx, by],
            ],
            [[x2, y2], left],
            [left, right],
            [right, [x2, y2]],
          ];
          tips[name] = { from: [x1, y1], to: [x2, y2], dir: [ux, uy], len };
          return (
            `M${f(x1)},${f(y1)}L${f(bx)},${f(by)}` +
            `M${f(x2)},${f(y2)}L${f(left[0])},${f(left[1])}L${f(right[0])},${f(right[1])}Z`
          );
        };
        const O = [0, 0, 0];
        const axes = [
          [1.15, 0, 0],
          [0, 1.15, 0],
          [0, 0, 1.15],
        ];
        const lines = [];
        const segment = (p, q) => lines.push([P(p), P(q)]);
        frame.setAttribute("d", axes.map((p) => line(O, p)).join(""));
        axes.forEach((p) => segment(O, p));
        axisLine.setAttribute("d", line(scale(-1.3, r.n), scale(1.3, r.n)));
        segment(scale(-1.3, r.n), scale(1.3, r.n));
        // the circle that the tip of v runs on, about v_parallel in the plane across n
        const rho = norm(r.across);
        let d = "";
        let da = "";
        let phiAt = null;
        if (rho > 1e-9) {
          const e1 = scale(1 / rho, r.across);
          const e2 = num.cross(r.n, e1);
          const at = (t, s) => add(r.along, add(scale(s * Math.cos(t), e1), scale(s * Math.sin(t), e2)));
          for (let i = 0; i <= 72; i++) {
            const [x, y] = P(at((i / 72) * 2 * Math.PI, rho));
            d += `${i ? "L" : "M"}${f(x)},${f(y)}`;
          }
          const steps = Math.max(2, Math.ceil(Math.abs(state.angle) / 5));
          for (let i = 0; i <= steps; i++) {
            const [x, y] = P(at((i / steps) * r.phi, 0.35 * rho));
            da += `${i ? "L" : "M"}${f(x)},${f(y)}`;
          }
          phiAt = P(at(r.phi / 2, 0.35 * rho));
        }
        orbit.setAttribute("d", d);
        arc.setAttribute("d", da);
        const a1 = r.termCos;
        const a2 = add(a1, r.termSin);
        const a3 = add(a2, r.termAxis);
        const drawn = {
          n: [O, r.n],
          v: [O, r.v],
          rv: [O, r.rv],
          along: [O, r.along],
          across: [r.along, r.v],
          nxv: [r.along, add(r.along, r.nxv)],
          termCos: state.terms ? [O, a1] : null,
          termSin: state.terms ? [a1, a2] : null,
          termAxis: state.terms ? [a2, a3] : null,
        };
        for (const [name, ends] of Object.entries(drawn)) {
          arrows[name].setAttribute("d", ends ? arrow(name, ...ends) : "");
        }

        // Each drawn arrow's label is tried at its tip first, then at points down its shaft.
        const order = [];
        for (const name of ["v", "rv", "n", "nxv", "across", "along", "termCos", "termSin", "termAxis"]) {
          const tip = tips[name];
          display(labels[name], Boolean(tip));
          if (!tip) {
            continue;
          }
          const anchors = [[...tip.to, 0]];
          for (const [t, c] of [
            [0.75, 1.5],
            [0.5, 3],
            [0.25, 4.5],
          ]) {
            if (tip.len * (1 - t) > 12) {
              anchors.push([
                tip.from[0] + t * (tip.to[0] - tip.from[0]),
                tip.from[1] + t * (tip.to[1] - tip.from[1]),
                c,
              ]);
            }
          }
          order.push({ node: labels[name], names: name, anchors, dir: tip.dir, own: segments[name] });
        }
        const showPhi = phiAt !== null && r.phi !== 0;
        display(labels.phi, showPhi);
        if (showPhi) {
          order.push({ node: labels.phi, names: "phi", anchors: [[...phiAt, 0]], dir: [0, 0], own: null });
        }
        ["x", "y", "z"].forEach((name, i) => {
          const [x0, y0] = P(O);
          const [x1, y1] = P(axes[i]);
          const len = Math.hypot(x1 - x0, y1 - y0);
          const dir = len > 1e-6 ? [(x1 - x0) / len, (y1 - y0) / len] : [0, 0];
          const own = [
            [
              [x0, y0],
              [x1, y1],
            ],
          ];
          order.push({ node: labels[name], names: name, anchors: [[x1, y1, 0]], dir, own });
        });
        placeLabels(order, segments, lines);
      },
    };
  }

  ix.register("geometry", setup);
})();
