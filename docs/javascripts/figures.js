// Each figure is drawn twice, once per palette: text and axes in a dark grey for the white
// page, in a light grey for the dark one (no grey reads well on both). The HTML shows the
// light drawing; its twin is named in data-src-dark. Show the drawing of the palette in use,
// when the page loads, after each instant navigation and whenever the palette is switched.
// Without JavaScript there is no palette switch either, and the light drawing stays.
(function () {
  "use strict";

  function showPaletteDrawings() {
    const dark = document.body.getAttribute("data-md-color-scheme") === "slate";
    for (const img of document.querySelectorAll("img[data-src-dark]")) {
      const want = img.getAttribute(dark ? "data-src-dark" : "data-src-light");
      // Compared as absolute URLs: instant navigation rewrites src to one.
      if (want && img.src !== new URL(want, location.href).href) {
        img.setAttribute("src", want);
      }
    }
  }

  new MutationObserver(showPaletteDrawings).observe(document.body, {
    attributes: true,
    attributeFilter: ["data-md-color-scheme"],
  });
  // Now (the palette is set before this script runs, and document$ may have fired already),
  // and after every page that instant navigation brings in.
  showPaletteDrawings();
  if (typeof document$ !== "undefined") {
    document$.subscribe(showPaletteDrawings);
  }
})();
