"""Every refusal of servo-z as a type.

Code that calls the library tells one failure from another by its class, never
by its message: the messages are for people and may be reworded.

All errors derive from :class:`ServoZError`. The refusals of an argument are
also :class:`ValueError` or :class:`TypeError`, so code written against the
built-in classes keeps working.

======================================  =======================================
class                                   raised when
======================================  =======================================
:class:`InvalidArgumentError`           an argument's value is refused (it
                                        names the argument)
:class:`InvalidTypeError`               an argument's type is refused
:class:`UnitCircleRootError`            a polynomial has a root on the unit
                                        circle where the w-plane needs none
:class:`IllPosedLoopError`              1 + C G vanishes identically
:class:`NotExactError`                  an exact result is out of reach for
                                        this input; the message names the
                                        documented alternative
:class:`PrecisionError`                 a number cannot be vouched for to the
                                        digits asked (it names what to raise)
:class:`MissingDependencyError`         an optional package is not installed
                                        (the message names the extra)
:class:`RunFormatError`                 a run file breaks the file format
:class:`DecodeError`                    a text file is in no known encoding
:class:`IdentificationError`            the hardware model cannot be
                                        identified from the runs given
:class:`MissingTranslation`             a text has no usable translation
:class:`QualityWarning`                 a warning: a run is usable but doubtful
:class:`InternalStabilityWarning`       a warning: an unstable or marginal mode
                                        cancels between controller and plant
======================================  =======================================

Examples
--------
>>> import sympy as sp
>>> from derivations import zoh_discretize
>>> from derivations.errors import InvalidArgumentError
>>> s, z = sp.symbols("s z")
>>> try:
...     zoh_discretize(1 / s, s, z, -1)
... except InvalidArgumentError as exc:
...     print(type(exc).__name__, isinstance(exc, ValueError))
InvalidArgumentError True
"""

from __future__ import annotations

__all__ = [
    "DecodeError",
    "IdentificationError",
    "IllPosedLoopError",
    "InternalStabilityWarning",
    "InvalidArgumentError",
    "InvalidTypeError",
    "MissingDependencyError",
    "MissingTranslation",
    "NotExactError",
    "PrecisionError",
    "QualityWarning",
    "RunFormatError",
    "ServoZError",
    "UnitCircleRootError",
]


class ServoZError(Exception):
    """The base class of every error servo-z raises on purpose."""


class InvalidArgumentError(ServoZError, ValueError):
    """An argument's value is refused; the message names the argument."""


class InvalidTypeError(ServoZError, TypeError):
    """An argument's type is refused; the message names the argument."""


class UnitCircleRootError(InvalidArgumentError):
    """The polynomial has a root on the unit circle (z = -1 maps to w = infinity)."""


class IllPosedLoopError(InvalidArgumentError):
    """The loop is ill-posed: 1 + C(z) G(z) is identically zero."""


class NotExactError(ServoZError, ValueError):
    """An exact result is out of reach for this input.

    The message says why and names the documented alternative (a numeric or
    certified path, or a form of the input that can be done exactly).
    """


class PrecisionError(ServoZError, ArithmeticError):
    """A number cannot be vouched for to the digits asked.

    Raised when two evaluations at different working precisions disagree (the
    exact form cancels more digits than the guard digits cover), or when roots
    cannot be found to the precision asked.  The message names the ``dps`` to
    try.
    """


class MissingDependencyError(ServoZError, ImportError):
    """An optional dependency is missing; the message names the extra to install."""


class RunFormatError(ServoZError, ValueError):
    """A run file (CSV + metadata) does not follow the documented format."""


class DecodeError(RunFormatError):
    """A text file is in none of the encodings the lab reads (UTF-8, cp932)."""


class IdentificationError(ServoZError, ValueError):
    """The runs given do not determine the hardware model."""


class QualityWarning(UserWarning):
    """A run is usable but doubtful (saturation, too few samples, clipping)."""


class InternalStabilityWarning(UserWarning):
    """An unstable or marginal mode cancels between the controller and the plant."""


class MissingTranslation(ServoZError, KeyError):
    """No usable translation of a text: the message names the text."""

    def __init__(self, text: str, reason: str = "no translation"):
        super().__init__(text)
        self.text, self.reason = text, reason

    def __str__(self) -> str:
        shown = self.text if len(self.text) <= 120 else self.text[:117] + "..."
        return f"{self.reason} for {shown!r}"
