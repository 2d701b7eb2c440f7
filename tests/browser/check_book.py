"""Real-browser check of the built book (run by scripts/test after scripts/build-book).

    python tests/browser/check_book.py [_build/html]

Serves the built site on 127.0.0.1 (a free port), opens every page of the book in the
system's Chromium through Playwright (never ``playwright install``), and fails when a page

- makes a request to any host but this one (such requests are blocked and counted),
- has a failed request or an HTTP error,
- raises a JavaScript error or logs a console error (except the noise listed in
  ``HARMLESS_CONSOLE``),
- has math that MathJax did not typeset (no ``mjx-container``, an ``mjx-merror``, or raw
  ``$$`` / ``\\(`` / ``\\[`` left in the visible text),
- has an image that did not load (``naturalWidth == 0``),
- has an interactive view (``div.ddg-interactive``) that did not render into a WebGL
  ``<canvas>`` with actual pixels, or
- weighs 2 MB or more: the page plus everything it loads, counted in bytes transferred
  (with a cold cache). The test server compresses text responses with gzip as any static host
  does; the decoded size is printed too,
- has a folded box (a solution) whose title link does not unfold it or leaves the page,
- has, at 1280 px or at 390 px (a phone), a display formula that is cut off or scrolls
  (at 390 px a formula may scroll only with the visible cue of _static/ddg.css), an equation
  number over its formula, or an inline formula cut off by its container or the screen edge
  (measured with every folded box and hidden input opened),
- has an ``<img>`` or interactive view outside a ``<figure>`` with a non-empty
  ``<figcaption>``, or an ``<img>`` whose alt text is empty or a file name,
- shows a Markdown pipe table as text ("| --- |") instead of an HTML table, or
- at 390 px: a tap on ☰ does not open the navigation drawer (or on the "On this page"
  button the page's contents), or Escape does not close it again.

Every offender is printed under its page, with the width, the equation number, the box
(theorem, proof, ...) and the section, and the start of the formula's TeX.

    python tests/browser/check_book.py _build/html --only triangle-meshes   # one page
    python tests/browser/check_book.py _build/html --report FILE            # also to FILE

One line is printed per page, then ``browser check: N pages, M figures, K interactive views,
... F failures``; the exit status is 1 when F > 0. Screenshots of one chapter (full page at
1280 px, first screen at 390 px) are written to ``_build/browser/`` for humans.

This file is not collected by pytest (tests/browser is in ``norecursedirs`` and the name does
not start with ``test_``).
"""

from __future__ import annotations

import gzip
import http.server
import io
import shutil
import sys
import threading
import time
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from urllib.parse import urlsplit

PAGE_BUDGET = 2 * 1024 * 1024  # bytes transferred per page (cold cache)
NAV_TIMEOUT_MS = 60_000
RENDER_TIMEOUT_MS = 30_000
DRAWER_TIMEOUT_MS = 10_000
LOCAL_HOSTS = {"127.0.0.1", "localhost"}
SKIP_PAGES = {"genindex.html", "search.html", "py-modindex.html"}
SCREENSHOT_PAGE = "book/how-to-use.html"

CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    # WebGL for plotly's 3D views: software rendering through ANGLE + SwiftShader (this is
    # what headless Chromium uses with --disable-gpu; stated explicitly so that it keeps
    # working where the automatic fallback to software WebGL is switched off).
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
]

# Console messages that are not errors of the book. Each entry is a substring of the message.
HARMLESS_CONSOLE: list[str] = [
    # Chromium's note when it falls back to software WebGL (SwiftShader) in headless mode
    "Automatic fallback to software WebGL has been deprecated",
    "GPU stall due to ReadPixels",
]

COMPRESSIBLE = (".html", ".js", ".css", ".json", ".svg", ".txt", ".map", ".xml", ".inv")


class _Handler(http.server.SimpleHTTPRequestHandler):
    """Static files; gzip for text types when the client accepts it (like a real host)."""

    _gz_cache: dict[str, bytes] = {}

    def log_message(self, *args):  # quiet
        pass

    def send_head(self):
        path = self.translate_path(self.path)
        accepts_gzip = "gzip" in (self.headers.get("Accept-Encoding") or "")
        if (not accepts_gzip or not path.endswith(COMPRESSIBLE) or not Path(path).is_file()):
            return super().send_head()
        data = self._gz_cache.get(path)
        if data is None:
            data = gzip.compress(Path(path).read_bytes(), compresslevel=6, mtime=0)
            self._gz_cache[path] = data
        self.send_response(200)
        self.send_header("Content-Type", self.guess_type(path))
        self.send_header("Content-Encoding", "gzip")
        self.send_header("Content-Length", str(len(data)))
        self.send_header("Cache-Control", "no-cache")
        self.end_headers()
        return io.BytesIO(data)


def serve(root: Path):
    handler = partial(_Handler, directory=str(root))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    server.daemon_threads = True
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    return server


@dataclass
class PageResult:
    path: str
    failures: list[str] = field(default_factory=list)
    math: int = 0
    figures: int = 0
    images: int = 0
    interactive: int = 0
    display_math: int = 0
    initial: int = 0
    requests: int = 0
    transferred: int = 0
    decoded: int = 0
    seconds: float = 0.0


def book_pages(root: Path) -> list[str]:
    """Every HTML page of the book: the toc's pages plus any other page Sphinx wrote."""
    pages = set()
    for p in root.rglob("*.html"):
        rel = p.relative_to(root).as_posix()
        if rel.split("/")[0] in {"_static", "_vendor", "_sources", "_images"}:
            continue
        if rel in SKIP_PAGES or rel == "index.html":  # index.html: redirect to the root page
            continue
        pages.add(rel)
    return sorted(pages)


def toc_pages() -> list[str]:
    """HTML paths of the entries in _toc.yml (each must exist in the build)."""
    import yaml

    toc_file = Path("_toc.yml")
    if not toc_file.exists():
        return []
    toc = yaml.safe_load(toc_file.read_text())
    files = [toc["root"]]

    def walk(node):
        if isinstance(node, dict):
            if "file" in node:
                files.append(node["file"])
            for v in node.values():
                walk(v)
        elif isinstance(node, list):
            for v in node:
                walk(v)

    walk({k: v for k, v in toc.items() if k != "root"})
    return [str(Path(f).with_suffix("")) + ".html" for f in files]


_VISIBLE_TEXT_JS = """() => {
  const clone = document.querySelector('main, article, body').cloneNode(true);
  clone.querySelectorAll('pre, code, script, style, mjx-container, .highlight, textarea')
       .forEach(e => e.remove());
  return clone.innerText || clone.textContent || '';
}"""

_WAIT_MATHJAX_JS = """async () => {
  if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
    await MathJax.startup.promise;
    return true;
  }
  return false;
}"""

_IMAGES_JS = """async () => {
  const imgs = Array.from(document.images);
  imgs.forEach(i => { if (i.loading === 'lazy') i.loading = 'eager'; });
  await Promise.all(imgs.map(i => i.complete ? null :
      new Promise(r => { i.addEventListener('load', r); i.addEventListener('error', r); })));
  return imgs.map(i => ({src: i.getAttribute('src'), ok: i.complete && i.naturalWidth > 0,
                         figure: !!i.closest('.cell_output, .output, figure')}));
}"""


def _distinct_colors(png: bytes) -> int:
    from PIL import Image

    img = Image.open(io.BytesIO(png)).convert("RGB")
    img.thumbnail((200, 200))
    return len(img.getcolors(maxcolors=1 << 16) or ())


# Everything the reader can open is opened before the layout is measured: folded solutions
# (sphinx-togglebutton), hidden code inputs (<details>), so that what is checked is what a
# reader sees after a click.
_EXPAND_JS = """() => {
  document.querySelectorAll('details').forEach(d => { d.open = true; });
  document.querySelectorAll('.toggle-hidden').forEach(e => e.classList.remove('toggle-hidden'));
  return new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
}"""

# Layout of the page content at the current width. Returns lists of offenders (dicts with a
# "what" and "where"), each a reason to fail:
#   display: a display formula whose content is cut off (clipped) or scrolls inside its box
#            ("scrolls"; allowed only at phone width and only with the visible scroll cue of
#            _static/ddg.css: a shadow at the hidden edge, or a scrollbar that takes space),
#   eqno:    an equation number painted over the visible part of its formula,
#   inline:  an inline formula cut off by its container or by the edge of the screen,
#   figures: an <img> or interactive view outside a <figure> with a non-empty <figcaption>,
#            or an <img> whose alt text is empty or a file name,
#   tables:  Markdown pipe tables shown as text ("| --- |") instead of an HTML <table>.
_LAYOUT_JS = r"""() => {
  const root = document.querySelector('article.bd-article') || document.querySelector('main')
               || document.body;
  const vw = document.documentElement.clientWidth;
  const tex = new Map();
  try {
    for (const item of MathJax.startup.document.math) {
      if (item.typesetRoot) tex.set(item.typesetRoot, item.math);
    }
  } catch (e) { /* no MathJax on this page */ }
  const short = (s, n) => { s = (s || '').replace(/\s+/g, ' ').trim();
                            return s.length > n ? s.slice(0, n - 1) + '…' : s; };
  const section = (el) => {
    let s = el.closest('section[id]');
    while (s && /-content$/.test(s.id)) s = s.parentElement.closest('section[id]');
    const h = s && s.querySelector('h1, h2, h3, h4');
    return s ? '§ ' + short(h ? h.textContent.replace(/#$/, '') : s.id, 40) : '';
  };
  const where = (el) => {
    const d = el.closest('div.math');
    const eq = d && d.querySelector('.eqno');
    const box = el.closest('.proof, .theorem, .definition, .proposition, .lemma, .exercise, '
                           + '.solution, .admonition');
    const t = box && box.querySelector('.admonition-title, .proof-title, p.admonition-title');
    return [eq ? 'eq. ' + eq.textContent.replace(/[#¶]/g, '').trim() : '',
            t ? 'in "' + short(t.textContent, 40) + '"' : '', section(el)]
           .filter(Boolean).join(' ');
  };
  const src = (el) => short(tex.get(el) || el.textContent, 80);
  const shown = (el) => { const r = el.getBoundingClientRect();
                          return r.width > 0 && r.height > 0 &&
                                 getComputedStyle(el).visibility !== 'hidden'; };
  // the part of the screen where el's content can be seen: the viewport cut by every
  // ancestor (and el itself) whose overflow is not visible
  const window_of = (el) => {
    let left = 0, right = vw; const clips = [];
    for (let a = el; a && a !== document.documentElement; a = a.parentElement) {
      const s = getComputedStyle(a);
      if (s.overflowX === 'visible') continue;
      const r = a.getBoundingClientRect();
      const l = r.left + a.clientLeft, rr = l + a.clientWidth;
      clips.push({el: a, left: l, right: rr, scroll: /auto|scroll/.test(s.overflowX)
                  && a.scrollWidth > a.clientWidth + 1});
      left = Math.max(left, l); right = Math.min(right, rr);
    }
    return {left, right, clips};
  };
  const cue = (el) => {
    const s = getComputedStyle(el);
    const shadow = /gradient/.test(s.backgroundImage) && /local/.test(s.backgroundAttachment);
    const bar = el.offsetHeight - el.clientHeight - el.clientTop * 2 >= 2;
    return shadow || bar;
  };
  const out = {display: [], eqno: [], inline: [], figures: [], tables: [], n_display: 0};
  for (const c of root.querySelectorAll('mjx-container[display="true"]')) {
    if (!shown(c)) continue;
    out.n_display += 1;
    const m = c.querySelector('mjx-math') || c;
    const r = m.getBoundingClientRect();
    const w = window_of(c);
    const hidden = Math.max(0, w.left - r.left) + Math.max(0, r.right - w.right);
    if (hidden > 1) {
      // reachable by scrolling when the innermost clip that cuts it is a scroll box and no
      // outer clip cuts that box
      const cutting = w.clips.filter(k => k.left > r.left + 1 || k.right < r.right - 1);
      const inner = cutting[0];
      const outerOk = inner && cutting.slice(1).every(k => k.left <= inner.left + 1
                                                         && k.right >= inner.right - 1);
      const kind = inner && inner.scroll && outerOk ? (cue(inner.el) ? 'scrolls-cued'
                                                                    : 'scrolls') : 'clipped';
      out.display.push({kind, width: Math.round(r.width), box: Math.round(w.right - w.left),
                        where: where(c), tex: src(c)});
    }
    const d = c.closest('div.math');
    const eq = d && d.querySelector('span.eqno');
    if (eq && shown(eq)) {
      const e = eq.getBoundingClientRect();
      const vl = Math.max(r.left, w.left), vr = Math.min(r.right, w.right);
      const dx = Math.min(e.right, vr) - Math.max(e.left, vl);
      const dy = Math.min(e.bottom, r.bottom) - Math.max(e.top, r.top);
      if (dx > 1 && dy > 1) out.eqno.push({where: where(c), tex: src(c)});
      if (e.right > vw + 1 || e.left < -1) out.eqno.push({where: where(c) + ' (off screen)',
                                                           tex: src(c)});
    }
  }
  for (const c of root.querySelectorAll('mjx-container:not([display="true"])')) {
    if (!shown(c) || c.closest('mjx-container[display="true"]')) continue;
    const r = c.getBoundingClientRect();
    const w = window_of(c);
    const hidden = Math.max(0, w.left - r.left) + Math.max(0, r.right - w.right);
    if (hidden <= 1) continue;
    // inside a table (or output) that scrolls as a whole: that box is the one to judge
    const cutting = w.clips.filter(k => k.left > r.left + 1 || k.right < r.right - 1);
    if (cutting.length && cutting[0].scroll && c.closest('table, .cell_output')) continue;
    out.inline.push({width: Math.round(r.width), hidden: Math.round(hidden),
                     where: where(c), tex: src(c)});
  }
  const path_like = /(^|[\/\\])[^\s\/\\]+\.(png|jpe?g|gif|svg|webp)$|^[0-9a-f]{16,}|^_images\//i;
  for (const el of root.querySelectorAll('img, div.ddg-interactive')) {
    if (el.closest('div.ddg-interactive') && el.tagName === 'IMG') continue;  // plotly's own
    const fig = el.closest('figure');
    const cap = fig && fig.querySelector('figcaption');
    const capText = cap ? cap.textContent.replace(/\s+/g, ' ').trim() : '';
    const name = el.tagName === 'IMG' ? 'image ' + short((el.getAttribute('src') || '')
                                                         .split('/').pop(), 28)
                                      : 'interactive view';
    const problems = [];
    if (!fig) problems.push('not in a <figure>');
    else if (!capText.replace(/^(Fig(ure)?\.?\s*[\d.]+[:.]?)\s*/i, '')) problems.push('no caption');
    if (el.tagName === 'IMG') {
      const alt = (el.getAttribute('alt') || '').trim();
      if (!alt) problems.push('empty alt text');
      else if (path_like.test(alt) || alt === el.getAttribute('src')) problems.push(`alt text is a file name ("${short(alt, 30)}")`);
    }
    if (problems.length) out.figures.push({what: name + ': ' + problems.join(', '),
                                           where: section(el)});
  }
  const clone = root.cloneNode(true);
  clone.querySelectorAll('.cell_input, script, style, mjx-container, textarea').forEach(e => e.remove());
  clone.querySelectorAll('div[class*="highlight-"], pre').forEach(e => {
    if (!e.closest('.cell_output')) e.remove(); });
  const text = clone.innerText || clone.textContent || '';
  const rule = /^\s*\|?(\s*:?-{3,}:?\s*\|)+\s*(:?-{3,}:?\s*)?$/;
  const lines = text.split('\n');
  lines.forEach((line, i) => {
    if (rule.test(line)) out.tables.push({what: short((lines[i - 1] || '') + ' / ' + line, 80)});
  });
  return out;
}"""


DESKTOP = {"width": 1280, "height": 900}
PHONE = {"width": 390, "height": 844}  # a common phone, in CSS pixels

# After a tap on the toggle, the drawer is open when links of its navigation are visible,
# inside the screen and on top (not covered by a backdrop or another layer).
_DRAWER_OPEN_JS = """(sel) => {
  const vw = document.documentElement.clientWidth, vh = window.innerHeight;
  const ok = Array.from(document.querySelectorAll(sel)).filter(a => {
    const r = a.getBoundingClientRect();
    if (r.width < 1 || r.height < 1 || r.left < 0 || r.right > vw + 1 || r.top < 0
        || r.top > vh) return false;
    const hit = document.elementFromPoint(r.left + Math.min(r.width / 2, 20), r.top + r.height / 2);
    return hit && (hit === a || a.contains(hit));
  });
  return ok.length;
}"""

DRAWERS = [
    # (what, toggle button, links that must become visible, needed on every page)
    ("navigation drawer (☰)", ".primary-toggle", "nav.bd-links a.reference", True),
    ('"On this page" sidebar', ".secondary-toggle", ".bd-toc-nav a, nav.page-toc a", False),
]


def _visible_toggle(page, selector):
    loc = page.locator(selector)
    for k in range(loc.count()):
        if loc.nth(k).is_visible():
            return loc.nth(k)
    return None


def check_drawers(page) -> list[str]:
    """Tap each toggle at phone width; fail when its drawer does not open (or close)."""
    failures = []
    for what, toggle, links, required in DRAWERS:
        has_links = page.evaluate("(s) => document.querySelectorAll(s).length", links)
        button = _visible_toggle(page, toggle)
        if button is None:
            if required or has_links:
                failures.append(f"{what}: no visible button ({toggle})")
            continue
        if not has_links:
            continue  # e.g. no section headings: nothing to show
        button.tap()
        try:
            page.wait_for_function(f"() => ({_DRAWER_OPEN_JS})({links!r}) > 0",
                                   timeout=DRAWER_TIMEOUT_MS)
        except Exception:
            failures.append(f"{what}: a tap on {toggle} does not open it")
            continue
        page.keyboard.press("Escape")
        try:
            page.wait_for_function(f"() => ({_DRAWER_OPEN_JS})({links!r}) === 0",
                                   timeout=DRAWER_TIMEOUT_MS)
        except Exception:
            failures.append(f"{what}: Escape does not close it")
    return failures


def layout_failures(page, width: int) -> tuple[list[str], int]:
    """Measure math, figures and tables at the current width; return (failures, n_display)."""
    page.evaluate(_EXPAND_JS)
    lay = page.evaluate(_LAYOUT_JS)
    tag = f"[{width} px]"
    out = []
    for d in lay["display"]:
        if d["kind"] == "scrolls-cued" and width < DESKTOP["width"]:
            continue  # a long formula on a phone may scroll when the cue shows it does
        how = {"clipped": "is cut off",
               "scrolls": "scrolls without a visible cue",
               "scrolls-cued": "scrolls (wider than the column)"}[d["kind"]]
        out.append(f"{tag} display math {how}: {d['width']} px in a {d['box']} px box "
                   f"{d['where']}: {d['tex']}")
    for d in lay["eqno"]:
        out.append(f"{tag} equation number over its formula {d['where']}: {d['tex']}")
    for d in lay["inline"]:
        out.append(f"{tag} inline math cut off ({d['hidden']} of {d['width']} px hidden) "
                   f"{d['where']}: {d['tex']}")
    if width == DESKTOP["width"]:  # independent of the width: reported once
        for d in lay["figures"]:
            out.append(f"figure without caption/alt: {d['what']} {d['where']}")
        for d in lay["tables"]:
            out.append(f"table shown as pipe text, not a <table>: {d['what']}")
    return out, lay["n_display"]


def check_phone(browser, base_url: str, rel: str, screenshot: Path | None) -> list[str]:
    """The page at phone width: the drawers open, and no formula is cut off."""
    context = browser.new_context(viewport=PHONE, is_mobile=True, has_touch=True,
                                  device_scale_factor=2, service_workers="block")
    context.route("**/*", lambda r: r.continue_() if urlsplit(r.request.url).hostname
                  in LOCAL_HOSTS else r.abort("blockedbyclient"))
    page = context.new_page()
    failures: list[str] = []
    page.on("pageerror", lambda err: failures.append(f"[390 px] JavaScript error: {err}"))
    try:
        page.goto(f"{base_url}/{rel}", wait_until="load", timeout=NAV_TIMEOUT_MS)
        page.evaluate(_WAIT_MATHJAX_JS)
        failures += [f"[390 px] {f}" for f in check_drawers(page)]
        lay, _ = layout_failures(page, PHONE["width"])
        failures += lay
        if screenshot is not None:
            screenshot.parent.mkdir(parents=True, exist_ok=True)
            page.screenshot(path=str(screenshot))
    except Exception as err:
        failures.append(f"[390 px] {type(err).__name__}: {str(err).splitlines()[0]}")
    context.close()
    return list(dict.fromkeys(failures))


_FOLDED_STATE_JS = """(id) => {
  const box = document.getElementById(id);
  return {hidden: box.classList.contains('toggle-hidden'), url: location.href};
}"""


def check_folded_title(page) -> list[str]:
    """A click on the link inside a folded box's title (sphinx-exercise's "Solution to
    Exercise N") must unfold the box, without leaving the page or a JavaScript error."""
    links = page.locator(".toggle > .admonition-title a")
    if links.count() == 0:
        return []
    link = links.first
    box_id = link.evaluate("(a) => a.closest('.toggle').id")
    before = page.evaluate(_FOLDED_STATE_JS, box_id)
    link.scroll_into_view_if_needed()
    link.click()
    page.wait_for_timeout(300)
    after = page.evaluate(_FOLDED_STATE_JS, box_id)
    out = []
    if after["url"] != before["url"]:
        out.append(f"a click on a folded box's title link leaves the page (to {after['url']})")
    elif after["hidden"] == before["hidden"]:
        out.append("a click on a folded box's title link does not unfold it")
    else:
        link.click()  # and folds it again
    return out


def _transferred(requests) -> int:
    total = 0
    for r in requests:
        try:
            sizes = r.sizes()
            total += sizes["responseBodySize"] + sizes["responseHeadersSize"]
        except Exception:
            pass
    return total


def check_page(browser, base_url: str, rel: str, screenshot: Path | None) -> PageResult:
    res = PageResult(rel)
    context = browser.new_context(viewport=DESKTOP, service_workers="block")
    blocked: list[str] = []
    requests = []

    def route(route_obj):
        host = urlsplit(route_obj.request.url).hostname
        if host in LOCAL_HOSTS:
            route_obj.continue_()
        else:
            blocked.append(route_obj.request.url)
            route_obj.abort("blockedbyclient")

    context.route("**/*", route)
    page = context.new_page()
    js_errors, console_errors, failed, http_errors = [], [], [], []
    page.on("pageerror", lambda err: js_errors.append(str(err)))

    def on_console(msg):
        if msg.type == "error" and not any(h in msg.text for h in HARMLESS_CONSOLE):
            console_errors.append(msg.text)

    page.on("console", on_console)
    page.on("requestfailed", lambda r: failed.append(f"{r.url} ({r.failure})"))
    page.on("requestfinished", lambda r: requests.append(r))

    def on_response(resp):
        if resp.status >= 400:
            http_errors.append(f"{resp.status} {resp.url}")

    page.on("response", on_response)
    t0 = time.monotonic()
    try:
        page.goto(f"{base_url}/{rel}", wait_until="load", timeout=NAV_TIMEOUT_MS)
        has_mathjax = page.evaluate(_WAIT_MATHJAX_JS)
        # math
        n_math_nodes = page.evaluate("() => document.querySelectorAll('.math').length")
        n_mjx = page.evaluate("() => document.querySelectorAll('mjx-container').length")
        n_err = page.evaluate("() => document.querySelectorAll('mjx-merror').length")
        res.math = n_mjx
        text = page.evaluate(_VISIBLE_TEXT_JS)
        if n_math_nodes and not has_mathjax:
            res.failures.append(f"{n_math_nodes} math nodes but MathJax did not load")
        if n_math_nodes and n_mjx == 0:
            res.failures.append("math on the page but no mjx-container (MathJax did not typeset)")
        if n_err:
            res.failures.append(f"{n_err} MathJax errors (mjx-merror)")
        for raw in ("$$", "\\(", "\\["):
            if raw in text:
                i = text.index(raw)
                excerpt = " ".join(text[max(0, i - 40):i + 40].split())
                res.failures.append(f"raw {raw!r} in the visible text: {excerpt!r}")
        # images
        for img in page.evaluate(_IMAGES_JS):
            res.images += 1
            res.figures += img["figure"]
            if not img["ok"]:
                res.failures.append(f"image did not load: {img['src']}")
        # what the page loads before the reader scrolls (plotly waits for its first view)
        page.wait_for_timeout(500)
        res.initial = _transferred(list(requests))
        # interactive views
        views = page.locator("div.ddg-interactive")
        res.interactive = views.count()
        for k in range(res.interactive):
            view = views.nth(k)
            view.scroll_into_view_if_needed()
            try:
                view.locator("canvas").first.wait_for(state="attached",
                                                      timeout=RENDER_TIMEOUT_MS)
                page.wait_for_timeout(300)  # let the first WebGL frame land
            except Exception:
                res.failures.append(f"interactive view {k} has no <canvas>")
                continue
            if "WebGL is not supported" in (view.inner_text() or ""):
                res.failures.append(f"interactive view {k}: WebGL not available")
                continue
            colors = _distinct_colors(view.screenshot())
            if colors < 8:
                res.failures.append(f"interactive view {k} is blank ({colors} colors)")
        res.failures += check_folded_title(page)
        page.wait_for_load_state("networkidle", timeout=NAV_TIMEOUT_MS)
        if screenshot is not None:
            screenshot.parent.mkdir(parents=True, exist_ok=True)
            # a viewport as tall as the page (full_page=True smears the sticky header)
            height = page.evaluate("() => document.documentElement.scrollHeight")
            page.set_viewport_size({"width": 1280, "height": min(int(height), 12000)})
            page.wait_for_timeout(300)
            page.screenshot(path=str(screenshot))
            page.set_viewport_size(DESKTOP)
        layout, res.display_math = layout_failures(page, DESKTOP["width"])
        res.failures += layout
    except Exception as err:  # a timeout or a crash is a failure of this page
        res.failures.append(f"{type(err).__name__}: {str(err).splitlines()[0]}")
    res.seconds = time.monotonic() - t0
    # weight: every request of the page, bytes on the wire (headers + encoded body)
    for r in requests:
        try:
            sizes = r.sizes()
            res.transferred += sizes["responseBodySize"] + sizes["responseHeadersSize"]
            resp = r.response()
            if resp is not None:
                res.decoded += len(resp.body())
        except Exception:
            pass
    res.requests = len(requests)
    context.close()
    if res.transferred >= PAGE_BUDGET:
        res.failures.append(f"page weight {res.transferred / 1e6:.2f} MB transferred "
                            f">= {PAGE_BUDGET / 2**20:.0f} MiB")
    blocked, failed, http_errors, js_errors, console_errors = (
        list(dict.fromkeys(x)) for x in (blocked, failed, http_errors, js_errors, console_errors))
    res.failures += [f"request to another host (blocked): {u}" for u in blocked]
    res.failures += [f"failed request: {f}" for f in failed
                     if not any(b in f for b in blocked)]
    res.failures += [f"HTTP error: {e}" for e in http_errors]
    res.failures += [f"JavaScript error: {e}" for e in js_errors]
    res.failures += [f"console error: {e}" for e in console_errors]
    return res


def main(argv: list[str]) -> int:
    args = argv[1:]
    report_path = None
    if "--report" in args:
        k = args.index("--report")
        if k + 1 >= len(args):
            print("usage: check_book.py [_build/html] [--report FILE] [--only PAGE]")
            return 2
        report_path = Path(args[k + 1])
        del args[k:k + 2]
    only = None
    if "--only" in args:
        k = args.index("--only")
        only = args[k + 1] if k + 1 < len(args) else ""
        del args[k:k + 2]
    root = Path(args[0] if args else "_build/html").resolve()
    if not (root / "index.html").exists():
        print(f"browser check: no built book in {root} (run scripts/build-book)")
        return 1
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if not chromium:
        print("browser check: no chromium on PATH (apt-get install chromium)")
        return 1

    pages = book_pages(root)
    problems: list[str] = []
    if only is not None:  # one page (or those whose path contains the text): for authors
        pages = [p for p in pages if only in p]
    for rel in toc_pages() if only is None else []:
        if rel not in pages:
            problems.append(f"toc entry without a page: {rel}")

    from playwright.sync_api import sync_playwright

    server = serve(root)
    base_url = f"http://127.0.0.1:{server.server_address[1]}"
    shots = Path("_build/browser")
    results: list[PageResult] = []
    lines: list[str] = []

    def say(line: str) -> None:
        print(line, flush=True)
        lines.append(line)

    t0 = time.monotonic()
    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS,
                                        headless=True)
            try:
                for rel in pages:
                    stem = Path(rel).stem
                    shot = shots / (stem + ".png") if rel == SCREENSHOT_PAGE else None
                    r = check_page(browser, base_url, rel, shot)
                    phone_shot = shots / (stem + "-phone.png") if shot else None
                    r.failures += check_phone(browser, base_url, rel, phone_shot)
                    results.append(r)
                    status = "ok  " if not r.failures else "FAIL"
                    say(f"{status} {rel:40s} math={r.math:<4d} figures={r.figures:<3d} "
                        f"interactive={r.interactive:<2d} requests={r.requests:<3d} "
                        f"transferred={r.transferred / 1024:7.0f} KiB "
                        f"(decoded {r.decoded / 1024:6.0f} KiB; before scrolling "
                        f"{r.initial / 1024:5.0f} KiB) {r.seconds:5.1f}s")
                    for f in r.failures:
                        say(f"       - {f}")
            finally:
                browser.close()
    finally:
        server.shutdown()
    for msg in problems:
        say(f"FAIL {msg}")
    n_fail = sum(len(r.failures) for r in results) + len(problems)
    for name in (Path(SCREENSHOT_PAGE).stem + ".png", Path(SCREENSHOT_PAGE).stem + "-phone.png"):
        if (shots / name).exists():
            say(f"screenshot: {shots / name}")
    say("offenders per page: " + (", ".join(f"{r.path} {len(r.failures)}"
                                            for r in results if r.failures) or "none"))
    say(f"browser check: {len(results)} pages, {sum(r.figures for r in results)} figures, "
        f"{sum(r.interactive for r in results)} interactive views, "
        f"{sum(r.display_math for r in results)} display formulas, widths "
        f"{DESKTOP['width']} and {PHONE['width']} px, {n_fail} failures "
        f"({time.monotonic() - t0:.0f} s)")
    if report_path is not None:
        report_path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    if not results:
        print("browser check: no pages found")
        return 1
    return 1 if n_fail else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
