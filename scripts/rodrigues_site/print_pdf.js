// Makes a built page of the site ready to print as a PDF: a cover, contents with page
// numbers, solutions unfolded, and links that leave the document pointing at the site's
// address instead of a file on the printing machine. scripts/rodrigues_site/print_pdf.py evaluates this
// file in headless Chromium (the page's own scripts off), calls prepare(), prints, reads
// where each heading landed, calls fillPages() with those page numbers and prints again.
window.rodriguesPrint = (() => {
  const squash = (s) => s.replace(/\s+/g, " ").trim();

  // A heading's text as a reader sees it, without its permalink and chapter number.
  function title(heading) {
    const copy = heading.cloneNode(true);
    for (const drop of copy.querySelectorAll(".headerlink, .chapter-number")) drop.remove();
    // KaTeX's MathML copy would repeat every symbol of a formula in a title.
    for (const drop of copy.querySelectorAll(".katex-mathml")) drop.remove();
    return squash(copy.textContent);
  }

  function chapterNumber(heading) {
    const span = heading.querySelector(".chapter-number");
    return span ? squash(span.textContent) : "";
  }

  // The book (rodrigues_site/book.py): parts (nav sections), pages, and each page's sections.
  function bookEntries() {
    const entries = [];
    for (const section of document.querySelectorAll("#print-site-page section.print-page")) {
      const h1 = section.querySelector("h1");
      if (!h1 || section.querySelector("#print-page-toc")) continue;
      let depth = 0;
      for (let up = section.parentElement; up; up = up.parentElement) {
        if (up.matches("section.print-page.md-section")) depth += 1;
      }
      if (section.classList.contains("md-section")) {
        entries.push({ id: section.id, title: title(h1), number: "", depth, kind: "part" });
        continue;
      }
      entries.push({ id: h1.id, title: title(h1), number: chapterNumber(h1), depth, kind: "page" });
      for (const h2 of section.querySelectorAll("h2[id]")) {
        entries.push({ id: h2.id, title: title(h2), number: "", depth: depth + 1, kind: "section" });
      }
    }
    return entries;
  }

  // One chapter's own page: its title and its sections.
  function chapterEntries(article) {
    const h1 = article.querySelector("h1[id]");
    const entries = [
      { id: h1.id, title: title(h1), number: chapterNumber(h1), depth: 0, kind: "page" },
    ];
    for (const h2 of article.querySelectorAll("h2[id]")) {
      entries.push({ id: h2.id, title: title(h2), number: "", depth: 1, kind: "section" });
    }
    return entries;
  }

  // A problem sheet: the exercises page with one chapter's section kept, the page's opening
  // (how the exercises work, the imports) before it, and its title made the sheet's.
  function keepSection(article, id, heading) {
    let keep = true;
    for (const node of [...article.children]) {
      if (node.tagName === "H2") keep = node.id === id;
      if (!keep) node.remove();
    }
    const h1 = article.querySelector("h1[id]");
    for (const child of [...h1.childNodes]) {
      if (!(child.classList && child.classList.contains("headerlink"))) child.remove();
    }
    h1.prepend(heading);
    // The exercises are the sheet's contents.
    return [
      { id: h1.id, title: heading, number: "", depth: 0, kind: "page" },
      ...[...article.querySelectorAll("h3.exercise[id]")].map((h3) => ({
        id: h3.id,
        title: title(h3).replace(/\s*[●○]+.*$/, ""),
        number: "",
        depth: 1,
        kind: "section",
      })),
    ];
  }

  function contents(entries, heading) {
    const nav = document.createElement("nav");
    nav.className = "print-contents";
    nav.setAttribute("aria-labelledby", "print-contents-title");
    const h = document.createElement("h2");
    h.id = "print-contents-title";
    h.textContent = heading;
    nav.append(h);
    const list = document.createElement("ol");
    for (const entry of entries) {
      const item = document.createElement("li");
      item.className = `print-contents__${entry.kind}`;
      const link = document.createElement("a");
      link.href = `#${entry.id}`;
      const number = document.createElement("span");
      number.className = "print-contents__number";
      number.textContent = entry.number;
      const name = document.createElement("span");
      name.className = "print-contents__title";
      name.textContent = entry.title;
      const leader = document.createElement("span");
      leader.className = "print-contents__leader";
      leader.setAttribute("aria-hidden", "true");
      const page = document.createElement("span");
      page.className = "print-contents__pageno";
      page.dataset.pageOf = entry.id;
      link.append(number, name, leader, page);
      item.append(link);
      list.append(item);
    }
    nav.append(list);
    return nav;
  }

  // Links to files of the site (other pages, figure downloads) become links to the same
  // path under the site's address, or plain text when the site has none (a file: link would
  // name the printing machine); links inside the document stay as they are.
  function absoluteLinks(root, siteRoot, address) {
    for (const link of root.querySelectorAll("a[href]")) {
      const raw = link.getAttribute("href");
      if (raw.startsWith("#")) continue;
      const url = new URL(raw, document.baseURI);
      if (url.protocol !== "file:") continue;
      const here = url.href.split("#")[0] === document.baseURI.split("#")[0];
      if (here && url.hash) {
        link.setAttribute("href", url.hash);
      } else if (address && url.href.startsWith(siteRoot)) {
        link.setAttribute("href", address + url.href.slice(siteRoot.length));
      } else {
        link.removeAttribute("href");
      }
    }
  }

  function describe() {
    const meta = (name) => {
      const tag = document.querySelector(`meta[name="${name}"]`);
      return tag ? squash(tag.getAttribute("content")) : "";
    };
    const canonical = document.querySelector('link[rel="canonical"]');
    const copyright = document.querySelector(".md-copyright__highlight");
    const h1 = document.querySelector("article h1");
    const name = document.querySelector(".md-header__topic .md-ellipsis");
    return {
      siteName: name ? squash(name.textContent) : "",
      chapterNumber: h1 ? chapterNumber(h1) : "",
      chapterTitle: h1 ? title(h1) : "",
      description: meta("description"),
      author: meta("author"),
      canonical: canonical ? canonical.href : "",
      copyright: copyright ? squash(copyright.textContent) : "",
    };
  }

  // options: kind ("book", "chapter" or "sheet"), cover (HTML), contentsTitle, siteRoot (the
  // site folder's file: URL), address (the site's address), documentTitle, footer (text);
  // for a sheet, section (the id of the chapter's section) and sheetTitle.
  function prepare(options) {
    document.title = options.documentTitle;
    for (const details of document.querySelectorAll("details:not([open])")) {
      details.open = true;
    }
    let entries;
    let anchor;
    const cover = document.createElement("div");
    cover.className = "print-cover";
    cover.innerHTML = options.cover;
    if (options.kind === "book") {
      const toc = document.getElementById("print-page-toc");
      anchor = toc.closest("section.print-page");
      entries = bookEntries();
      toc.replaceWith(cover, contents(entries, options.contentsTitle));
    } else {
      anchor = document.querySelector("article.md-content__inner");
      entries =
        options.kind === "sheet"
          ? keepSection(anchor, options.section, options.sheetTitle)
          : chapterEntries(anchor);
      const block = document.createElement("div");
      block.className = "print-cover-page";
      block.append(cover, contents(entries.slice(1), options.contentsTitle));
      anchor.querySelector("h1[id]").after(block);
    }
    anchor.classList.add("print-front");
    absoluteLinks(document.body, options.siteRoot, options.address);
    const style = document.createElement("style");
    // Margin boxes take only strings: the footer text is set here, per document (on every
    // page of a handout, its address; on every page but the cover of the book).
    style.textContent =
      `@page { @bottom-left { content: ${JSON.stringify(options.footer)}; } }` +
      (options.kind === "book" ? "@page :first { @bottom-left { content: none; } }" : "");
    document.head.append(style);
    return entries;
  }

  function fillPages(pages) {
    for (const span of document.querySelectorAll(".print-contents__pageno")) {
      span.textContent = String(pages[span.dataset.pageOf] ?? "");
    }
  }

  return { describe, prepare, fillPages, absoluteLinks };
})();
