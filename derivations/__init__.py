"""servo-z derivations: exact symbolic results for sampled-data control.

The package has three layers, each a folder:

* **the symbolic core** (this folder's public modules): :func:`zoh_discretize`
  (ZOH pulse transfer function of a proper G(s)); :func:`closed_loop`,
  :func:`characteristic_polynomial`, :func:`difference_equation` (unity
  feedback in z); :func:`jury_conditions`, :func:`jury_table` (the Jury
  test); :func:`bilinear` (w-plane polynomial); :func:`routh_array`,
  :func:`hurwitz_matrix`, :func:`hurwitz_minors`, :func:`hurwitz_conditions`
  (Routh--Hurwitz in w); :func:`stable_interval`, :func:`is_schur_stable`
  (the exact stable set); :func:`inverse_z`, :func:`step_response` (exact
  sequences in real form, or as sums over roots), :func:`evaluate_sequence`
  (their numbers at any precision); :func:`to_control`, :func:`from_control`
  (python-control in both directions); :func:`step_metrics` (rise and settling time,
  overshoot of sampled data); :mod:`derivations.delay` (the report's loop
  with d samples of delay), :mod:`derivations.ideal_loop` (numerics of
  that ideal loop against gT), :mod:`derivations.unified_step` (one step
  formula for that loop in every regime) and :mod:`derivations.pole_behaviour`
  (poles to settling, damping ratio and natural frequency).  Modules whose names start with ``_`` are
  internals.
* **the lab** (:mod:`derivations.lab`): the measured runs and their file
  format (:func:`load_run`, :func:`bundled_runs`), the hardware model
  (:class:`ServoModel`, :func:`simulate`, :func:`simulate_run`), its
  identification (:func:`identify`), Table 8 (:func:`recompute_table8`),
  the limit cycle (:func:`predicted_limit_cycle`) and the ``servo-z-analyse``
  command.  These names load on first use, so ``import derivations`` loads
  neither scipy nor matplotlib.
* **presentation** (:mod:`derivations.presentation`): figures and notebook
  helpers (matplotlib, imported on demand).

Every refusal is a type from :mod:`derivations.errors` (exported here too).

Every name in ``__all__`` can be imported from ``derivations`` directly.
"""

from importlib import import_module as _import_module

from .bilinear import bilinear
from .closed_loop import characteristic_polynomial, closed_loop, difference_equation
from .errors import (
    DecodeError,
    IdentificationError,
    IllPosedLoopError,
    InternalStabilityWarning,
    InvalidArgumentError,
    InvalidTypeError,
    MissingDependencyError,
    MissingTranslation,
    NotExactError,
    QualityWarning,
    RunFormatError,
    ServoZError,
    UnitCircleRootError,
)
from .inverse_z import inverse_z
from .jury import jury_conditions, jury_table
from .numeric import evaluate_sequence
from .routh import hurwitz_conditions, hurwitz_matrix, hurwitz_minors, routh_array
from .stability import is_schur_stable, stable_interval
from .step import step_response
from .zoh import zoh_discretize

#: public names that load their module on first use: name -> module
_LAZY = {
    "DID_NOT_RISE": ".metrics",
    "DID_NOT_SETTLE": ".metrics",
    "to_control": ".python_control",
    "Margins": ".frequency",
    "frequency_response": ".frequency",
    "margins": ".frequency",
    "LocusFeatures": ".locus",
    "root_locus_features": ".locus",
    "from_control": ".python_control",
    "StepMetrics": ".metrics",
    "step_metrics": ".metrics",
    "Estimate": ".lab.identification",
    "Identification": ".lab.identification",
    "identify": ".lab.identification",
    "predicted_limit_cycle": ".lab.limit_cycle",
    "Run": ".lab.runs",
    "bundled_runs": ".lab.runs",
    "load_run": ".lab.runs",
    "ServoModel": ".lab.servo_model",
    "SimulatedRun": ".lab.servo_model",
    "simulate": ".lab.servo_model",
    "simulate_run": ".lab.servo_model",
    "recompute_table8": ".lab.table8",
}


def _version() -> str:
    """The installed distribution's version (single source: pyproject.toml)."""
    from importlib.metadata import PackageNotFoundError, version  # noqa: PLC0415

    try:
        return version("servo-z")
    except PackageNotFoundError:  # pragma: no cover  (a source tree that is not installed)
        return "0+unknown"


def __getattr__(name):
    if name == "__version__":
        globals()[name] = value = _version()
        return value
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'derivations' has no attribute {name!r}")
    value = getattr(_import_module(module, __name__), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_LAZY))


__all__ = [
    "DID_NOT_RISE",
    "DID_NOT_SETTLE",
    "DecodeError",
    "Estimate",
    "Identification",
    "IdentificationError",
    "IllPosedLoopError",
    "InternalStabilityWarning",
    "InvalidArgumentError",
    "InvalidTypeError",
    "LocusFeatures",
    "Margins",
    "MissingDependencyError",
    "MissingTranslation",
    "NotExactError",
    "QualityWarning",
    "Run",
    "RunFormatError",
    "ServoModel",
    "ServoZError",
    "SimulatedRun",
    "StepMetrics",
    "UnitCircleRootError",
    "bilinear",
    "bundled_runs",
    "characteristic_polynomial",
    "closed_loop",
    "difference_equation",
    "evaluate_sequence",
    "frequency_response",
    "from_control",
    "hurwitz_conditions",
    "hurwitz_matrix",
    "hurwitz_minors",
    "identify",
    "inverse_z",
    "is_schur_stable",
    "jury_conditions",
    "jury_table",
    "load_run",
    "margins",
    "predicted_limit_cycle",
    "recompute_table8",
    "root_locus_features",
    "routh_array",
    "simulate",
    "simulate_run",
    "stable_interval",
    "step_metrics",
    "step_response",
    "to_control",
    "zoh_discretize",
]
