// Run a callback on every page: after each of Material's instant navigations (its document$
// also emits for the first page), or once on load where instant navigation is off (file://).
// A global of this file: the sections below are each their own closure.
function onEveryPage(callback) {
  "use strict";
  if (typeof window.document$ !== "undefined" && window.document$.subscribe) {
    window.document$.subscribe(callback);
  } else {
    window.addEventListener("load", callback);
  }
}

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

  onEveryPage(settle);
})();

// Mark the equation a link points to, on the same page as across pages. :target follows only
// loads and fragment navigations, and Material's instant navigation reaches an anchor of the
// same page by history.pushState, which :target does not see: so the equation of the address,
// or of the link just followed, gets data-targeted, which extra.css highlights as :target was
// (the root's class tells the CSS that this script, not :target, now says which one it is).
(function () {
  "use strict";

  function mark(id) {
    document.querySelectorAll(".equation[data-targeted]").forEach(function (node) {
      if (node.id !== id) {
        node.removeAttribute("data-targeted");
      }
    });
    const target = id ? document.getElementById(id) : null;
    if (target && target.classList.contains("equation")) {
      target.setAttribute("data-targeted", "");
    }
  }

  function fromAddress() {
    document.documentElement.classList.add("equation-marks");
    mark(decodeURIComponent(window.location.hash.slice(1)));
  }

  document.addEventListener("click", function (event) {
    const link = event.target.closest ? event.target.closest("a[href*='#']") : null;
    if (!link || event.button !== 0 || event.metaKey || event.ctrlKey || event.shiftKey) {
      return;
    }
    const url = new URL(link.href, window.location.href);
    if (url.pathname === window.location.pathname && url.origin === window.location.origin) {
      mark(decodeURIComponent(url.hash.slice(1)));
    }
  });
  window.addEventListener("hashchange", fromAddress);
  window.addEventListener("popstate", fromAddress);
  onEveryPage(fromAddress);
})();

// Accessible names and keyboard access for parts of Material's own markup, set again after
// every instant navigation (document$) and, for the table wrappers, on every resize:
// * the search overlay is role=dialog without a name: it gets one;
// * a table too wide for the screen scrolls inside Material's wrapper, which a keyboard
//   cannot reach: while it scrolls it is focusable (tabindex=0), with a role and a name;
// * the copy button of every code block sits in a <nav>, so each code block adds a nameless
//   navigation landmark: it is only a button's container, so it loses the landmark role.
(function () {
  "use strict";

  function labelSearch() {
    const dialog = document.querySelector(".md-search[role=dialog]");
    if (dialog && !dialog.hasAttribute("aria-label") && !dialog.hasAttribute("aria-labelledby")) {
      dialog.setAttribute("aria-label", "Search this site");
    }
  }

  function tableName(wrap) {
    const table = wrap.querySelector("table");
    const caption = table ? table.querySelector("caption") : null;
    if (caption && caption.textContent.trim()) {
      return "Table: " + caption.textContent.trim() + " (scrolls sideways)";
    }
    const before = wrap.previousElementSibling;
    const title = before ? before.querySelector(".doc-section-title") : null;
    if (title && title.textContent.trim()) {
      return title.textContent.trim().replace(/:$/, "") + " table (scrolls sideways)";
    }
    return "Table (scrolls sideways)";
  }

  function focusableWrappers() {
    document.querySelectorAll(".md-typeset__scrollwrap").forEach(function (wrap) {
      const scrolls = wrap.scrollWidth > wrap.clientWidth + 1;
      if (scrolls && !wrap.hasAttribute("tabindex")) {
        wrap.setAttribute("tabindex", "0");
        wrap.setAttribute("role", "group");
        wrap.setAttribute("aria-label", tableName(wrap));
        wrap.setAttribute("data-rodrigues-scroll", "");
      } else if (!scrolls && wrap.hasAttribute("data-rodrigues-scroll")) {
        ["tabindex", "role", "aria-label", "data-rodrigues-scroll"].forEach(function (name) {
          wrap.removeAttribute(name);
        });
      }
    });
  }

  function codeToolbars() {
    document.querySelectorAll("nav.md-code__nav").forEach(function (nav) {
      if (!nav.hasAttribute("role")) {
        nav.setAttribute("role", "none");
      }
    });
  }

  function apply() {
    labelSearch();
    focusableWrappers();
    codeToolbars();
  }

  function applySoon() {
    apply();
    // Material wraps tables and adds the copy buttons in its own document$ subscribers,
    // which may finish after this one: look again once they have.
    window.setTimeout(apply, 0);
  }

  let resizing = 0;
  window.addEventListener("resize", function () {
    window.clearTimeout(resizing);
    resizing = window.setTimeout(focusableWrappers, 150);
  });
  onEveryPage(applySoon);
})();
