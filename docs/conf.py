"""Sphinx configuration of the servo-z site (built by ``make docs``).

``tools/build_site.py`` stages this folder and the notebooks into
``build/site-src/`` and builds ``build/site/``.  The notebooks are rendered
from their stored outputs (never executed); MathJax is served from the site
itself (``sphinx-mathjax-offline``), so the site works without a network.
"""

import derivations

project = "servo-z"
author = "The servo-z developers"
copyright = "2026, The servo-z developers. Code: BSD-3-Clause; text: CC BY 4.0"
release = version = derivations.__version__
language = "en"

extensions = [
    "myst_nb",
    "sphinx.ext.autodoc",
    "numpydoc",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",
]
nb_execution_mode = "off"  # the notebooks' stored outputs, as nbval keeps them
nb_output_stderr = "remove"
nb_merge_streams = True
# Markdown outputs (generated prose, tables) read as MyST, so their tables and
# $...$ math render; CommonMark, the default, leaves both as raw text.
nb_render_markdown_format = "myst"
myst_enable_extensions = ["dollarmath", "amsmath"]
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}
exclude_patterns = ["_build", "**.ipynb_checkpoints", "notebooks/README.md"]

autodoc_member_order = "bysource"
autodoc_typehints = "none"
numpydoc_show_class_members = False
numpydoc_xref_param_type = False
numpydoc_class_members_toctree = False
# Every documented docstring is validated while the site builds (a failure is
# a warning, and the build treats warnings as errors). "all" then the checks
# left out: those the present docstrings do not meet yet (parameters without a
# description, unnamed returns, an example or an extended summary on every
# object, a See Also on every object) -- remove one from the list to enforce it.
numpydoc_validation_checks = {
    "all",
    "ES01",  # no extended summary
    "EX01",  # no Examples section
    "GL08",  # no docstring (the command's main(): its page is api/cli)
    "PR01",  # a parameter not documented (dataclass fields, keyword-only options)
    "PR07",  # a parameter without a description
    "RT01",  # no Returns section (a few short helpers)
    "RT03",  # a return value without a description
    "RT04",  # a return description not starting with a capital
    "SA01",  # no See Also section
    "SS05",  # summary not in the infinitive ("Returns" rather than "Return")
    "SS06",  # summary over one line
    "YD01",  # no Yields section (context managers)
}
# Module constants (ALL_CAPS) are described by a ``#:`` comment, not a numpydoc docstring.
numpydoc_validation_exclude = {r"\.[A-Z][A-Z0-9_]*$"}

html_theme = "furo"
html_title = f"servo-z {release}"
html_static_path = []
html_last_updated_fmt = None
html_copy_source = False
html_show_sourcelink = False
