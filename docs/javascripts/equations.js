// Copy the LaTeX source of a numbered equation. Event delegation on the document, so it
// keeps working across Material's instant navigation, over http and over file://.
(function () {
  "use strict";

  function fallbackCopy(text) {
    const area = document.createElement("textarea");
    area.value = text;
    area.setAttribute("readonly", "");
    area.style.position = "fixed";
    area.style.opacity = "0";
    document.body.appendChild(area);
    area.select();
    let ok = false;
    try {
      ok = document.execCommand("copy");
    } catch (err) {
      ok = false;
    }
    document.body.removeChild(area);
    return ok ? Promise.resolve() : Promise.reject(new Error("copy refused"));
  }

  function copy(text) {
    if (navigator.clipboard && window.isSecureContext) {
      return navigator.clipboard.writeText(text).catch(function () {
        return fallbackCopy(text);
      });
    }
    return fallbackCopy(text);
  }

  document.addEventListener("click", function (event) {
    const button = event.target.closest ? event.target.closest(".equation-copy") : null;
    if (!button) {
      return;
    }
    event.preventDefault();
    copy(button.getAttribute("data-tex") || "").then(
      function () {
        button.setAttribute("data-copied", "");
        window.setTimeout(function () {
          button.removeAttribute("data-copied");
        }, 1500);
      },
      function () {
        button.setAttribute("title", "Copy failed: select the equation's text instead");
      }
    );
  });
})();

// Bring a linked equation or figure into view once the page has settled. Material's
// instant navigation scrolls to the #fragment as soon as the new content is in place, but
// KaTeX's fonts and the figures load after that and push the target down; so scroll again
// when fonts and images are ready. Works for full loads and file:// too.
(function () {
  "use strict";

  function settle() {
    const id = decodeURIComponent(window.location.hash.slice(1));
    if (!/^(eq|fig)-/.test(id)) {
      return;
    }
    const images = Array.from(document.images).filter(function (img) {
      return !img.complete;
    });
    const loaded = images.map(function (img) {
      return new Promise(function (resolve) {
        img.addEventListener("load", resolve, { once: true });
        img.addEventListener("error", resolve, { once: true });
      });
    });
    const fonts = document.fonts ? document.fonts.ready : Promise.resolve();
    Promise.all([fonts].concat(loaded)).then(function () {
      const target = document.getElementById(id);
      if (target) {
        target.scrollIntoView({ block: "start" });
      }
    });
  }

  if (typeof window.document$ !== "undefined" && window.document$.subscribe) {
    window.document$.subscribe(settle);
  } else {
    window.addEventListener("load", settle);
  }
})();
