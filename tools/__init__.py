"""servo-z's development and build tools (run from the repository, not installed).

* :mod:`tools.handouts` -- the PDF handouts (``python -m tools.handouts``);
* :mod:`tools.run_notebooks` -- re-execute the notebooks (``python -m tools.run_notebooks``);
* :mod:`tools.catalogs` -- the translators' command (``python -m tools.catalogs update|check``);
* :mod:`tools.build_site` -- the HTML site (``python -m tools.build_site``);
* :mod:`tools.errors` -- their refusals, as types.
"""

import sys

# nbformat validates with jsonschema, whose optional IRI format checker
# (rfc3987_syntax) compiles a grammar for about 1 s when imported; no notebook
# schema uses that format, so every tool here starts without it.
sys.modules.setdefault("rfc3987_syntax", None)
