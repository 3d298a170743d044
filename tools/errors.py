"""The tools' refusals as types (beside the library's, :mod:`derivations.errors`).

Every class derives from :class:`derivations.errors.ServoZError`; callers tell
failures apart by class, never by message.  The command lines map them to exit
codes: 1 for a notebook that failed when executed (:class:`NotebookError`),
2 for everything else.
"""

from __future__ import annotations

from derivations.errors import ServoZError

__all__ = ["BadNotebook", "BuildError", "CatalogError", "NotebookError", "TranslationError"]


class NotebookError(ServoZError, RuntimeError):
    """A notebook failed to execute; the message names the notebook and cell."""


class BadNotebook(ServoZError, ValueError):
    """A file is not a usable notebook; the message names the file and says why."""


class BuildError(ServoZError, RuntimeError):
    """The build cannot go on; the message names the notebook or option."""


class CatalogError(ServoZError, ValueError):
    """A catalog or notebook that cannot be read; the message names the file."""


class TranslationError(ServoZError, RuntimeError):
    """A text without a usable translation; the message names notebook, cell and text."""
