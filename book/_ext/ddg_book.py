"""Sphinx tweaks of the book (loaded through _config.yml ``sphinx.local_extensions``).

Jupyter Book always loads sphinx-thebe, which writes an inline script naming a CDN URL for
thebe into every page (twice) and adds its JS/CSS, even with ``launch_buttons.thebe: false``.
Thebe is never activated in this book (no live kernels in the static pages), so these assets
are removed from every page: the pages then refer to no other host for anything they load.

pydata-sphinx-theme also loads ``fontawesome.js`` on every page (1.4 MB, 0.5 MB compressed),
which it needs only for custom icons; the icons this book uses are drawn by Font Awesome's
web fonts, which the theme's CSS loads anyway. The script tag is removed from the written
pages after the build, keeping every page well inside the book's 2 MB budget.
"""

from __future__ import annotations

import re
from pathlib import Path

_FONTAWESOME_JS = re.compile(
    r'[ \t]*(?:<!--[^>]*custom icons[^>]*-->\s*)?'
    r'<script defer src="[^"]*_static/scripts/fontawesome\.js(?:\?[^"]*)?"></script>\n?')

_THEBE_FILES = ("sphinx-thebe.js", "sphinx-thebe.css")


def _is_thebe(asset) -> bool:
    name = getattr(asset, "filename", None) or str(asset)
    if name and name.split("?")[0].endswith(_THEBE_FILES):
        return True
    body = (getattr(asset, "attributes", None) or {}).get("body", "")
    return "THEBE_JS_URL" in body


def _drop_thebe(app, pagename, templatename, context, doctree):
    for key in ("script_files", "css_files"):
        if key in context:
            context[key] = [a for a in context[key] if not _is_thebe(a)]


def _drop_fontawesome_js(app, exception):
    if exception is not None or app.builder.format != "html":
        return
    for page in Path(app.outdir).rglob("*.html"):
        if "_vendor" in page.parts:
            continue
        text = page.read_text(encoding="utf-8")
        new = _FONTAWESOME_JS.sub("", text)
        if new != text:
            page.write_text(new, encoding="utf-8")


def setup(app):
    app.connect("html-page-context", _drop_thebe, priority=900)
    app.connect("build-finished", _drop_fontawesome_js)
    return {"parallel_read_safe": True, "parallel_write_safe": True, "version": "1.0"}
