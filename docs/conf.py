"""Sphinx's configuration of the course website.

``docs/build.py`` lays out the sources and runs Sphinx; ``docs/about.md`` says how and why.
"""

from __future__ import annotations

import inspect

import labkit

project = "labkit"
author = "the labkit course"
copyright = "the labkit course, MIT licence"
release = version = labkit.__version__

extensions = [
    "myst_nb",  # the lectures (already executed by build.py) and the Markdown pages
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "numpydoc",
    "sphinx_design",  # the gallery's and the lectures' cards
]
exclude_patterns = ["_repo", "**.ipynb_checkpoints", "_build_info.json"]
root_doc = "index"
# A code block in a language Pygments does not know (the README's ```csv) is shown as
# plain text; that is no reason to fail the build.
suppress_warnings = ["misc.highlighting_failure"]

# --- the notebooks -----------------------------------------------------------------------
nb_execution_mode = "off"  # build.py executed the student copies
nb_ipywidgets_js: dict = {}  # no widget manager from a CDN (the stills stand in)
nb_merge_streams = True
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3
myst_update_mathjax = False  # MathJax 2 is configured below

# --- the API -----------------------------------------------------------------------------
autodoc_member_order = "bysource"
autodoc_typehints = "signature"
autodoc_preserve_defaults = True
numpydoc_show_class_members = False  # autodoc's :members: lists them, once
numpydoc_class_members_toctree = False
numpydoc_validation_checks: set[str] = set()  # docstring style is the linters' business
numpydoc_xref_param_type = False

# --- math: MathJax 2 served from the site itself -------------------------------------------
mathjax_path = "mathjax/MathJax.js?config=TeX-AMS-MML_HTMLorMML-full"
mathjax2_config = {
    "tex2jax": {
        "inlineMath": [["\\(", "\\)"]],
        "displayMath": [["\\[", "\\]"]],
        "processEscapes": False,
        "processEnvironments": False,
        # only what Sphinx marked as math: a code cell's output with a backslash stays text
        "ignoreClass": "bd-page-width",
        "processClass": "math",
    },
    "HTML-CSS": {
        "availableFonts": ["STIX-Web"], "preferredFont": "STIX-Web", "webFont": "STIX-Web",
        "imageFont": None,
        # MathJax measures its web fonts against a blank one it declares with the URL
        # about:blank, which a page opened from disk may not load (a console error);
        # a local() source is never fetched.
        "styles": {"@font-face": {"font-family": "MathJax_Blank",
                                  "src": "local('MathJax_Blank')"}},
    },
    "MathMenu": {"showLocale": False, "showRenderer": False},  # HTML-CSS only is copied
    "menuSettings": {"zoom": "None"},
    "messageStyle": "none",
}

# --- the page ----------------------------------------------------------------------------
html_theme = "pydata_sphinx_theme"
html_title = "labkit: interactive computer graphics"
html_static_path = ["_static"]
html_css_files = ["labkit.css"]
html_favicon = "_static/labkit.svg"  # else a browser asks the server for /favicon.ico
html_logo = "_static/labkit.svg"
html_copy_source = False
html_show_sourcelink = False
html_last_updated_fmt = None
html_theme_options = {
    "navbar_align": "left",
    "navbar_end": ["theme-switcher"],
    "icon_links": [],
    "show_prev_next": True,
    "secondary_sidebar_items": ["page-toc"],
    "footer_start": ["copyright"],
    "footer_center": [],
    "footer_end": ["sphinx-version"],
    "show_toc_level": 2,
    "navigation_with_keys": False,
}
html_context = {"default_mode": "auto"}  # else the theme logs "invalid theme mode"
# pages with no pages beneath them: no empty "Section Navigation" column
html_sidebars = {page: [] for page in ("index", "gallery", "lectures/index", "feedback",
                                       "instructors", "threat-model", "developers", "about")}


def _drop_type_docstring(app, what, name, obj, options, lines) -> None:
    """Drop the docstring autodoc borrows from a constant's type.

    A constant has no docstring of its own, so autodoc shows its type's (``str``'s,
    ``ndarray``'s): keep a ``#:`` comment, drop the type's text.
    """
    if what not in ("data", "attribute") or not lines:
        return
    # what attribute lookup finds on an instance with no docstring: its type's
    own = getattr(obj, "__doc__", None)
    own = inspect.cleandoc(own) if isinstance(own, str) else ""
    if own and lines[0].strip() == own.splitlines()[0].strip():
        lines.clear()


def setup(app) -> None:
    """Connect the site's docstring hook to Sphinx (before numpydoc, priority 500)."""
    app.connect("autodoc-process-docstring", _drop_type_docstring, priority=100)
