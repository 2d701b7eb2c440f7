"""Fail if a built page loads anything (script, style, font, image, frame) from another host.

Usage: python scripts/lib/check_offline_html.py _build/html

Links (<a href>) to other sites are fine: they load nothing until clicked.  This is the static
half of the check; tests/browser/check_book.py watches the requests a real browser makes.
"""

from __future__ import annotations

import re
import sys
from html.parser import HTMLParser
from pathlib import Path

REMOTE = re.compile(r"^\s*(?:[a-z][a-z0-9+.-]*:)?//", re.I)
CSS_URL = re.compile(r"""(?:url\(\s*['"]?|@import\s+['"])([^'")\s]+)""", re.I)
LOADING_LINK_RELS = {"stylesheet", "preload", "modulepreload", "icon", "shortcut",
                     "apple-touch-icon", "manifest", "prefetch", "dns-prefetch", "preconnect"}


class Loads(HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.found: list[tuple[str, str]] = []
        self._in_style = False

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "link":
            rels = set((a.get("rel") or "").lower().split())
            if rels & LOADING_LINK_RELS and a.get("href"):
                self.found.append(("link " + " ".join(sorted(rels)), a["href"]))
        elif tag in {"script", "img", "iframe", "source", "video", "audio", "embed", "track"}:
            for key in ("src", "data-src", "srcset", "poster"):
                if a.get(key):
                    for part in a[key].split(","):
                        self.found.append((f"{tag} {key}", part.strip().split(" ")[0]))
        elif tag == "object" and a.get("data"):
            self.found.append(("object data", a["data"]))
        if a.get("style"):
            for url in CSS_URL.findall(a["style"]):
                self.found.append((f"{tag} style", url))
        self._in_style = tag == "style"

    def handle_endtag(self, tag):
        if tag == "style":
            self._in_style = False

    def handle_data(self, data):
        if self._in_style:
            for url in CSS_URL.findall(data):
                self.found.append(("style", url))


def main(root: str) -> int:
    base = Path(root)
    if not base.is_dir():
        print(f"no such directory: {root}", file=sys.stderr)
        return 2
    problems = []
    pages = [p for p in base.rglob("*.html") if "_vendor" not in p.parts]
    for page in pages:
        parser = Loads()
        parser.feed(page.read_text(encoding="utf-8", errors="replace"))
        for what, url in parser.found:
            if REMOTE.match(url):
                problems.append(f"{page.relative_to(base)}: {what} -> {url}")
    for css in base.rglob("*.css"):
        if "_vendor" in css.parts:
            continue
        for url in CSS_URL.findall(css.read_text(encoding="utf-8", errors="replace")):
            if REMOTE.match(url):
                problems.append(f"{css.relative_to(base)}: url -> {url}")
    for line in problems:
        print("remote resource:", line, file=sys.stderr)
    print(f"offline check: {len(pages)} pages, {len(problems)} remote resources")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "_build/html"))
