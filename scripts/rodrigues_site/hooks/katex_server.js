// A persistent KaTeX renderer for the site build.
//
// Protocol: one JSON request per line on stdin, one JSON answer per line on stdout.
//   request:  {"items": [{"tex": "...", "display": true}, ...]}
//   answer:   {"results": [{"html": "..."} | {"error": "..."}, ...]}
// The MkDocs hook scripts/rodrigues_site/hooks/katex.py starts this once per build process and sends each
// page's math in one request, so node starts once however many pages there are.
"use strict";

const katex = require("katex");
const readline = require("readline");

// Shared macros: the site's notation, defined once for every page and docstring.
const MACROS = {
  "\\cross": "\\left[#1\\right]_{\\times}",
  "\\vect": "\\boldsymbol{#1}",
};

function render(item) {
  try {
    const html = katex.renderToString(item.tex, {
      displayMode: Boolean(item.display),
      throwOnError: true,
      strict: "error",
      trust: false,
      output: "htmlAndMathml",
      // A fresh copy: KaTeX's \gdef would otherwise leak definitions between pages.
      macros: Object.assign({}, MACROS),
    });
    return { html };
  } catch (err) {
    return { error: String(err && err.message ? err.message : err) };
  }
}

const rl = readline.createInterface({ input: process.stdin, terminal: false });
rl.on("line", (line) => {
  let answer;
  try {
    const request = JSON.parse(line);
    answer = { results: request.items.map(render) };
  } catch (err) {
    answer = { fatal: String(err) };
  }
  process.stdout.write(JSON.stringify(answer) + "\n");
});
