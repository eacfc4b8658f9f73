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
