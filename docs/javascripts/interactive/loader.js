// The interactive figures' scripts are fetched only by a page that has an interactive figure:
// this small script is on every page (deferred, mkdocs.yml) and, when the page it is on, or one
// that Material's instant navigation brings in, holds a figure[data-interactive], adds the
// shared scripts and that figure's own once each. Instant navigation runs no script outside
// the page's content again, hence document$ rather than a tag per page.
(function () {
  "use strict";

  // The figure's name (its data-interactive) and its script; the shared ones come first.
  const SHARED = ["numerics.js", "controls.js"];
  const FIGURES = { "partial-sums": "explorer.js", geometry: "geometry-explorer.js" };
  const here = document.currentScript ? document.currentScript.src : window.location.href;
  const added = new Set();

  function add(file) {
    if (added.has(file)) {
      return;
    }
    added.add(file);
    const script = document.createElement("script");
    script.src = new URL(file, here).href;
    // run in the order added, as they depend on one another (added scripts run unordered)
    script.async = false;
    // at the end of the body, which instant navigation keeps (it prunes the head)
    document.body.appendChild(script);
  }

  function loadFigures() {
    for (const figure of document.querySelectorAll("figure[data-interactive]")) {
      const own = FIGURES[figure.getAttribute("data-interactive")];
      if (own) {
        SHARED.forEach(add);
        add(own);
      }
    }
  }

  // Now (this runs once the page is parsed), and after every page instant navigation brings.
  loadFigures();
  if (typeof window.document$ !== "undefined" && window.document$.subscribe) {
    window.document$.subscribe(loadFigures);
  }
})();
