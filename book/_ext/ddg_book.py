"""Sphinx tweaks of the book (loaded through _config.yml ``sphinx.local_extensions``).

Jupyter Book always loads sphinx-thebe, which writes an inline script naming a CDN URL for
thebe into every page (twice) and adds its JS/CSS, even with ``launch_buttons.thebe: false``.
Thebe is never activated in this book (no live kernels in the static pages), so these assets
are removed from every page: the pages then refer to no other host for anything they load.

pydata-sphinx-theme also loads ``fontawesome.js`` on every page (1.4 MB, 0.5 MB compressed),
which it needs only for custom icons; the icons this book uses are drawn by Font Awesome's
web fonts, which the theme's CSS loads anyway. The script tag is removed from the written
pages after the build, keeping every page well inside the book's 2 MB budget.

MathJax is put on every page as well (myst-nb asks for every asset everywhere); it is removed
from the pages that have no math.
"""

from __future__ import annotations

import posixpath
import re
from pathlib import Path

_FONTAWESOME_JS = re.compile(
    r'[ \t]*(?:<!--[^>]*custom icons[^>]*-->\s*)?'
    r'<script (?:defer )?src="[^"]*_static/scripts/fontawesome\.js(?:\?[^"]*)?"></script>\n?')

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


# What Sphinx writes for math in a page body: <span class="math ...">, <div class="math ...">
# (also for text/latex outputs of notebook cells).
_HAS_MATH = re.compile(r'class="[^"]*\bmath\b')


def _is_mathjax(app, asset) -> bool:
    name = (getattr(asset, "filename", None) or str(asset)).split("?")[0]
    # Sphinx writes the path as given or prefixed with "_static/"
    if name and posixpath.normpath(name).endswith(
            posixpath.normpath(app.config.mathjax_path).lstrip("./")):
        return True
    body = (getattr(asset, "attributes", None) or {}).get("body", "")
    return "window.MathJax" in body


def _mathjax_only_with_math(app, pagename, templatename, context, doctree):
    """Drop MathJax (script and configuration) from pages without any math.

    myst-nb asks Sphinx to put every asset on every page (a notebook output might need it),
    so MathJax (1 MB) would be loaded by pages such as the references.
    """
    if _HAS_MATH.search(context.get("body", "") or ""):
        return
    if "script_files" in context:
        context["script_files"] = [a for a in context["script_files"]
                                   if not _is_mathjax(app, a)]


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


def _register_author_year_style() -> None:
    """A pybtex style ``author_year`` whose list labels read "Meyer et al., 2003".

    The text cites author–year (``bibtex_reference_style: author_year``); pybtex's own styles
    label the list with numbers ("plain") or letter codes ("alpha"). The entries are sorted
    by author, year and title, as in the "plain" style.
    """
    from pybtex.plugin import register_plugin
    from pybtex.style.formatting.plain import Style as PlainStyle
    from pybtex.style.labels import BaseLabelStyle

    def surname(person) -> str:
        return " ".join(person.prelast_names + person.last_names) or str(person)

    class AuthorYearLabels(BaseLabelStyle):
        def format_labels(self, sorted_entries):
            labels = []
            for entry in sorted_entries:
                people = entry.persons.get("author") or entry.persons.get("editor") or []
                if not people:
                    who = entry.fields.get("key") or entry.key
                elif len(people) == 1:
                    who = surname(people[0])
                elif len(people) == 2:
                    who = f"{surname(people[0])} and {surname(people[1])}"
                else:
                    who = f"{surname(people[0])} et al."
                labels.append(f"{who}, {entry.fields.get('year', 'n.d.')}")
            # the same label twice: 2003a, 2003b
            for label in set(labels):
                same = [k for k, x in enumerate(labels) if x == label]
                if len(same) > 1:
                    for n, k in enumerate(same):
                        labels[k] = label + "abcdefghijklmnopqrstuvwxyz"[n]
            yield from labels

    class AuthorYearStyle(PlainStyle):
        default_label_style = AuthorYearLabels

    try:
        register_plugin("pybtex.style.formatting", "author_year", AuthorYearStyle)
    except Exception:  # already registered (a second build in the same process)
        pass


def _repository_substitution(app, config):
    """``{{ repository_url }}`` in the book's Markdown is _config.yml's ``repository.url``
    (Jupyter Book passes it on as the theme option ``repository_url``): the one place where
    the repository's address is set, also for the launch buttons."""
    url = (config.html_theme_options or {}).get("repository_url", "")
    subs = dict(getattr(config, "myst_substitutions", None) or {})
    subs.setdefault("repository_url", url)
    config.myst_substitutions = subs


def setup(app):
    _register_author_year_style()
    app.connect("config-inited", _repository_substitution)
    app.connect("html-page-context", _drop_thebe, priority=900)
    app.connect("html-page-context", _mathjax_only_with_math, priority=900)
    app.connect("build-finished", _drop_fontawesome_js)
    return {"parallel_read_safe": True, "parallel_write_safe": True, "version": "1.0"}
