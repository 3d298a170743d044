"""Presentation: figures (:mod:`~derivations.presentation.figures`) and notebook
helpers (:mod:`~derivations.presentation.notebook`).  Nothing here derives a
result; importing these modules changes no global setting.
"""
