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
  does; the decoded size is printed too.

One line is printed per page, then ``browser check: N pages, M figures, K interactive views,
F failures``; the exit status is 1 when F > 0. A full-page screenshot of one chapter is written
to ``_build/browser/`` for humans.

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


def check_page(browser, base_url: str, rel: str, screenshot: Path | None) -> PageResult:
    res = PageResult(rel)
    context = browser.new_context(viewport={"width": 1280, "height": 900},
                                  service_workers="block")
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
        page.wait_for_load_state("networkidle", timeout=NAV_TIMEOUT_MS)
        if screenshot is not None:
            screenshot.parent.mkdir(parents=True, exist_ok=True)
            # a viewport as tall as the page (full_page=True smears the sticky header)
            height = page.evaluate("() => document.documentElement.scrollHeight")
            page.set_viewport_size({"width": 1280, "height": min(int(height), 12000)})
            page.wait_for_timeout(300)
            page.screenshot(path=str(screenshot))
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
    root = Path(argv[1] if len(argv) > 1 else "_build/html").resolve()
    if not (root / "index.html").exists():
        print(f"browser check: no built book in {root} (run scripts/build-book)")
        return 1
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if not chromium:
        print("browser check: no chromium on PATH (apt-get install chromium)")
        return 1

    pages = book_pages(root)
    problems: list[str] = []
    for rel in toc_pages():
        if rel not in pages:
            problems.append(f"toc entry without a page: {rel}")

    from playwright.sync_api import sync_playwright

    server = serve(root)
    base_url = f"http://127.0.0.1:{server.server_address[1]}"
    shots = Path("_build/browser")
    results: list[PageResult] = []
    t0 = time.monotonic()
    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS,
                                        headless=True)
            try:
                for rel in pages:
                    shot = shots / (Path(rel).stem + ".png") if rel == SCREENSHOT_PAGE else None
                    r = check_page(browser, base_url, rel, shot)
                    results.append(r)
                    status = "ok  " if not r.failures else "FAIL"
                    print(f"{status} {rel:40s} math={r.math:<4d} figures={r.figures:<3d} "
                          f"interactive={r.interactive:<2d} requests={r.requests:<3d} "
                          f"transferred={r.transferred / 1024:7.0f} KiB "
                          f"(decoded {r.decoded / 1024:6.0f} KiB) {r.seconds:5.1f}s",
                          flush=True)
                    for f in r.failures:
                        print(f"       - {f}", flush=True)
            finally:
                browser.close()
    finally:
        server.shutdown()
    for msg in problems:
        print(f"FAIL {msg}")
    n_fail = sum(len(r.failures) for r in results) + len(problems)
    if (shots / (Path(SCREENSHOT_PAGE).stem + ".png")).exists():
        print(f"screenshot: {shots / (Path(SCREENSHOT_PAGE).stem + '.png')}")
    print(f"browser check: {len(results)} pages, {sum(r.figures for r in results)} figures, "
          f"{sum(r.interactive for r in results)} interactive views, {n_fail} failures "
          f"({time.monotonic() - t0:.0f} s)")
    if not results:
        print("browser check: no pages found")
        return 1
    return 1 if n_fail else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
