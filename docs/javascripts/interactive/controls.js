// What the interactive figures share: the frame of a figure (controls, panels, key, readout,
// link, status line, and the redraw on every change), labelled range + number controls, the
// state in the page address, the "link to this view" button, polite announcements, and
// starting each figure once its page is in the document (on load, and after each of
// Material's instant navigations; over file:// document$ may have fired before this ran).
(function () {
  "use strict";

  const figures = {};
  const HTML = "http://www.w3.org/1999/xhtml";
  const SVG = "http://www.w3.org/2000/svg";

  // A new element of a namespace, with attributes ("text" sets its text), in `parent`.
  function create(namespace, tag, attrs, parent) {
    const node = document.createElementNS(namespace, tag);
    for (const [name, value] of Object.entries(attrs || {})) {
      if (name === "text") {
        node.textContent = value;
      } else {
        node.setAttribute(name, value);
      }
    }
    if (parent) {
      parent.appendChild(node);
    }
    return node;
  }

  const element = (tag, attrs, parent) => create(HTML, tag, attrs, parent);
  const svgElement = (tag, attrs, parent) => create(SVG, tag, attrs, parent);

  function clamp(x, lo, hi) {
    return Math.min(hi, Math.max(lo, x));
  }

  // A labelled range input with a number field beside it, both setting one value. A number
  // field left empty or holding no number goes back to the last value, and a value out of
  // range is brought into it; either way the note under the field says so (aria-live).
  // spec: {id, label, unit, min, max, step, integer, value, onChange}
  function numberControl(parent, spec) {
    const row = element("div", { class: "ix-control" }, parent);
    const rangeId = `${spec.id}-range`;
    element("label", { for: rangeId, text: spec.label }, row);
    const range = element(
      "input",
      { type: "range", id: rangeId, min: spec.min, max: spec.max, step: spec.step },
      row
    );
    const number = element(
      "input",
      {
        type: "number",
        id: `${spec.id}-number`,
        min: spec.min,
        max: spec.max,
        step: spec.integer ? "1" : "any",
        inputmode: spec.integer ? "numeric" : "decimal",
        "aria-label": `${spec.label}, exact value${spec.unit ? ` in ${spec.unit}` : ""}`,
        "aria-describedby": `${spec.id}-note`,
      },
      row
    );
    if (spec.unit) {
      element("span", { class: "ix-unit", "aria-hidden": "true", text: spec.unit }, row);
    }
    const note = element(
      "p",
      { class: "ix-note", id: `${spec.id}-note`, "aria-live": "polite" },
      row
    );
    const unit = spec.unit ? (spec.unit.length > 1 ? ` ${spec.unit}` : spec.unit) : "";
    const shown = (x) => `${String(x).replace("-", "\u2212")}${unit}`;
    const control = {
      value: spec.value,
      set(value) {
        control.value = value;
        range.value = String(value);
        number.value = String(value);
      },
    };
    function accept(value, source) {
      control.value = value;
      if (source !== range) {
        range.value = String(value);
      }
      if (source !== number) {
        number.value = String(value);
      }
      spec.onChange(value);
    }
    range.addEventListener("input", () => {
      note.textContent = "";
      accept(Number(range.value), range);
    });
    number.addEventListener("input", () => {
      if (number.validity.valid && number.value !== "") {
        note.textContent = "";
        accept(spec.integer ? parseInt(number.value, 10) : Number(number.value), number);
      }
    });
    // The entry is finished (Enter, or the field left): now an unusable one is answered.
    number.addEventListener("change", () => {
      const text = number.value.trim();
      const typed = Number(text);
      if (number.validity.badInput || text === "" || !Number.isFinite(typed)) {
        const why = text === "" && !number.validity.badInput ? "was left empty" : "needs a number";
        number.value = String(control.value);
        note.textContent = `${spec.label} ${why}: it stays at ${shown(control.value)}.`;
        return;
      }
      let value = clamp(typed, Number(spec.min), Number(spec.max));
      if (spec.integer) {
        value = Math.round(value);
      }
      if (value !== typed) {
        const range = `${shown(spec.min)} to ${shown(spec.max)}`;
        const kind = spec.integer ? "whole numbers from" : "values from";
        note.textContent = `${spec.label} takes ${kind} ${range}: set to ${shown(value)}.`;
      } else {
        note.textContent = "";
      }
      accept(value, null);
    });
    control.set(spec.value);
    return control;
  }

  function checkbox(parent, spec) {
    const row = element("div", { class: "ix-check" }, parent);
    const box = element("input", { type: "checkbox", id: spec.id }, row);
    element("label", { for: spec.id, text: spec.label }, row);
    box.checked = spec.value;
    box.addEventListener("change", () => spec.onChange(box.checked));
    return box;
  }

  // The figure's state in the address: read once, written with replaceState (no new history
  // entry per step), keeping the fragment and whatever Material keeps in history.state.
  function readQuery() {
    return new URLSearchParams(window.location.search);
  }

  // The `count` comma-separated finite numbers of a query parameter, or null.
  function queryNumbers(params, name, count) {
    const text = params.get(name);
    if (text === null) {
      return null;
    }
    const parts = text.split(",").map(Number);
    return parts.length === count && parts.every(Number.isFinite) ? parts : null;
  }

  // The address of a view: the page, the state as query values, and the figure's anchor
  // (`hash`), so that the link opens the page at the figure rather than at its top.
  function addressOf(values, hash) {
    const params = readQuery();
    for (const [key, value] of Object.entries(values)) {
      params.set(key, value);
    }
    const anchor = hash === undefined ? window.location.hash : hash;
    const url = `${window.location.pathname}?${params.toString()}${anchor}`;
    return new URL(url, window.location.href).href;
  }

  // Written once the controls rest for a moment: replaceState costs milliseconds, and
  // Chromium ignores it beyond 200 calls in 10 s, which a drag would reach.
  let pending = null;
  let pendingWrite = null;
  function writeQuery(values, hash) {
    const url = addressOf(values, hash);
    const path = window.location.pathname;
    window.clearTimeout(pending);
    pendingWrite = () => {
      pendingWrite = null;
      if (window.location.pathname !== path) {
        return; // instant navigation has left the page meanwhile: its address is not ours
      }
      try {
        window.history.replaceState(window.history.state, "", url);
      } catch (err) {
        // a browser that refuses it keeps the old address; the view itself still works
      }
    };
    pending = window.setTimeout(pendingWrite, 150);
    return url;
  }

  // The address written now, not after the pause (a copied link matches the address bar).
  function flushQuery() {
    window.clearTimeout(pending);
    if (pendingWrite) {
      pendingWrite();
    }
  }

  // Polite announcements, one after the reader pauses (not one per key repeat).
  function announcer(region) {
    let timer = null;
    return function announce(text) {
      window.clearTimeout(timer);
      timer = window.setTimeout(() => {
        region.textContent = text;
      }, 400);
    };
  }

  function copyText(text) {
    if (navigator.clipboard && window.isSecureContext) {
      return navigator.clipboard.writeText(text);
    }
    return Promise.reject(new Error("no clipboard"));
  }

  // "Link to this view": an anchor to the current address and a button that copies it; when
  // the clipboard refuses, the address is shown selected in a field for the reader to copy.
  function linkControls(parent, announce, getUrl) {
    const row = element("div", { class: "ix-link" }, parent);
    const link = element("a", { href: getUrl(), class: "ix-permalink", text: "Link to this view" });
    row.appendChild(link);
    const button = element("button", { type: "button", class: "ix-copy" }, row);
    button.textContent = "Copy link";
    const field = element(
      "input",
      { type: "text", readonly: "", class: "ix-url", "aria-label": "Address of this view" },
      row
    );
    field.hidden = true;
    link.addEventListener("click", (event) => {
      // the page is already in this state: do not reload it, copy the address instead
      event.preventDefault();
      button.click();
    });
    button.addEventListener("click", () => {
      flushQuery();
      const url = getUrl();
      copyText(url).then(
        () => {
          field.hidden = true;
          announce("Link to this view copied.");
          button.textContent = "Copied";
          window.setTimeout(() => {
            button.textContent = "Copy link";
          }, 1500);
        },
        () => {
          field.hidden = false;
          field.value = url;
          field.focus();
          field.select();
          announce("The address of this view is selected: copy it with Ctrl+C or Cmd+C.");
        }
      );
    });
    return {
      update(url) {
        link.setAttribute("href", url);
        if (!field.hidden) {
          field.value = url;
        }
      },
    };
  }

  // An SVG panel of the drawing, described for screen readers by `label`.
  function svgPanel(parent, width, height, cls, label) {
    const svg = svgElement("svg", {
      viewBox: `0 0 ${width} ${height}`,
      class: `ix-svg ${cls}`,
      role: "img",
      "aria-label": label,
    });
    parent.appendChild(svg);
    return svg;
  }

  // A framed box of a panel, and the clip-path value that keeps drawing inside it.
  function framedBox(svg, x, y, width, height) {
    const id = `ix-clip-${Math.random().toString(36).slice(2)}`;
    const clip = svgElement("clipPath", { id }, svgElement("defs", {}, svg));
    svgElement("rect", { x, y, width, height }, clip);
    svgElement("rect", { class: "ix-frame", x, y, width, height }, svg);
    return `url(#${id})`;
  }

  // The frame every figure fills: a body before the caption with the `panels` of the drawing
  // and the readout (the view), then the `controls`, the key, the link and the status line
  // (interactive.css lays them out: side by side when there is room, and on a narrow screen
  // with the view or the controls kept on screen while a control moves).
  // finish() adds the key of the colours, the readout, the link to this view and the status
  // line, and draws. spec: {key: [[class, html]], readout: [[name, html]],
  // query: () => the state as query values, draw: (out) => {data, announce}}, where `out`
  // holds the readout's dd of each name, `data` the figure's data- attributes (which the
  // site tests read) and `announce` what a change by the reader says.
  function frame(figure) {
    const body = element("div", { class: "ix-body" });
    figure.insertBefore(body, figure.querySelector("figcaption"));
    const status = element("p", { class: "ix-status", role: "status", "aria-live": "polite" });
    const announce = announcer(status);
    const view = element("div", { class: "ix-view" }, body);
    const panels = element("div", { class: "ix-panels" }, view);
    const controls = element("div", { class: "ix-controls" }, body);
    let update = null;
    let touched = false; // the address is the reader's only once the reader changed the view
    const anchor = figure.id ? `#${figure.id}` : undefined;

    function finish(spec) {
      const readout = element("dl", { class: "ix-readout" }, view);
      const out = {};
      for (const [name, html] of spec.readout) {
        const row = element("div", {}, readout);
        element("dt", {}, row).innerHTML = html;
        out[name] = element("dd", {}, row);
      }
      const key = element("ul", { class: "ix-key", "aria-hidden": "true" }, body);
      for (const [cls, html] of spec.key) {
        const item = element("li", {}, key);
        element("span", { class: `ix-swatch ${cls}` }, item);
        element("span", {}, item).innerHTML = html;
      }
      const link = linkControls(body, announce, () => addressOf(spec.query(), anchor));
      body.appendChild(status);
      update = (fromControl) => {
        const shown = spec.draw(out);
        for (const [name, value] of Object.entries(shown.data)) {
          // only what changed: a write, even of the same value, makes the styles be matched again
          if (figure.getAttribute(name) !== value) {
            figure.setAttribute(name, value);
          }
        }
        if (fromControl && touched) {
          link.update(writeQuery(spec.query(), anchor));
          announce(shown.announce);
        }
      };
      update(false);
      figure.rodriguesUpdate = update;
    }

    // An onChange handler: apply the reader's value, redraw, write the address, announce.
    function changed(apply) {
      return (value) => {
        apply(value);
        touched = true;
        update(true);
      };
    }

    return { controls, panels, finish, changed };
  }

  // A text of a drawing shrunk, if need be, to `width` user units (measured as drawn), so that
  // a long value cannot run past the edge of its panel.
  function fitText(node, width) {
    node.style.fontSize = "";
    const drawn = node.getBBox().width;
    if (drawn > width) {
      const size = parseFloat(window.getComputedStyle(node).fontSize);
      node.style.fontSize = `${((size * width) / drawn).toFixed(2)}px`;
    }
  }

  // A text set only when it changes: turning the view changes none of the readout's numbers,
  // and an unchanged text then costs no layout of the readout.
  function setText(node, text) {
    if (node.textContent !== text) {
      node.textContent = text;
    }
  }

  // A number in the figures' readouts: four significant digits, exponent when far from 1.
  function format(x) {
    if (!Number.isFinite(x)) {
      return String(x);
    }
    if (x === 0) {
      return "0";
    }
    const a = Math.abs(x);
    if (a >= 1e-3 && a < 1e5) {
      return String(Number(x.toPrecision(4)));
    }
    const [mant, exp] = x.toExponential(3).split("e");
    return `${mant}\u00d710${superscript(Number(exp))}`;
  }

  const SUPERSCRIPTS = { "-": "\u207b", 0: "\u2070", 1: "\u00b9", 2: "\u00b2", 3: "\u00b3" };
  for (let d = 4; d <= 9; d++) {
    SUPERSCRIPTS[d] = String.fromCharCode(0x2070 + d);
  }

  function superscript(n) {
    return [...String(n)].map((c) => SUPERSCRIPTS[c]).join("");
  }

  function start() {
    for (const figure of document.querySelectorAll("figure[data-interactive]")) {
      const setup = figures[figure.getAttribute("data-interactive")];
      if (!setup || figure.hasAttribute("data-ready")) {
        continue;
      }
      figure.setAttribute("data-ready", "");
      setup(figure);
    }
  }

  function register(name, setup) {
    figures[name] = setup;
    start();
  }

  window.RodriguesInteractive = {
    register,
    element,
    svgElement,
    clamp,
    frame,
    svgPanel,
    framedBox,
    fitText,
    setText,
    numberControl,
    checkbox,
    readQuery,
    queryNumbers,
    writeQuery,
    addressOf,
    announcer,
    linkControls,
    format,
    superscript,
  };
  if (typeof document$ !== "undefined") {
    document$.subscribe(start);
  }
})();
