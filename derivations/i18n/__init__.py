"""Translation: gettext catalogs and their lookup, shared by the lab and presentation.

* :mod:`derivations.i18n.catalog` -- reading PO catalogs, templates of texts
  whose numbers and math become placeholders, and the lookup that refuses a
  translation stating a number of its own;
* :mod:`derivations.i18n.figure_text` -- the words of matplotlib figures
  swapped for their translation while a figure is drawn.
"""
