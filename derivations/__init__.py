"""servo-z derivations: exact symbolic results for sampled-data control.

The package has three layers, each a folder:

* **the symbolic core** (this folder's public modules): :func:`zoh_discretize`
  (ZOH pulse transfer function of a proper G(s)); :func:`closed_loop`,
  :func:`characteristic_polynomial`, :func:`difference_equation` (unity
  feedback in z); :func:`jury_conditions`, :func:`jury_table` (the Jury
  test); :func:`bilinear` (w-plane polynomial); :func:`routh_array`,
  :func:`hurwitz_matrix`, :func:`hurwitz_minors`, :func:`hurwitz_conditions`
  (Routh--Hurwitz in w); :func:`stable_interval`, :func:`is_schur_stable`
  (the exact stable set); :func:`final_value`, :func:`system_type`,
  :func:`error_constants`, :func:`steady_state_error`,
  :func:`disturbance_offset`, :func:`response` (steady state and responses
  to other inputs); :func:`intersample_response`,
  :func:`modified_pulse_transfer` (the output between samples);
  :func:`inverse_z`, :func:`step_response` (exact
  sequences in real form, or as sums over roots), :func:`evaluate_sequence`
  (their numbers at any precision); :func:`to_control`, :func:`from_control`
  (python-control in both directions: ``from_control`` gives the exact
  ``(expr, dt)``; every function taking a transfer function also takes a
  python-control or ``sympy.physics.control`` one, or ``(num, den)``); :func:`step_metrics` (rise and settling time,
  overshoot of sampled data); :mod:`derivations.servo_loop.delay` (the report's loop
  with d samples of delay), :mod:`derivations.servo_loop.ideal_loop` (numerics of
  that ideal loop against gT), :mod:`derivations.servo_loop.unified_step` (one step
  formula for that loop in every regime) and :mod:`derivations.servo_loop.pole_behaviour`
  (poles to settling, damping ratio and natural frequency);
  :mod:`derivations.fractional_delay` (the report's loop with a delay of a
  fraction of a sample, ``zoh_discretize`` with ``exp(-L s)`` for any L),
  :mod:`derivations.controllers` (PI/PID forms, ``c2d`` maps, deadbeat,
  pole placement), :mod:`derivations.statespace` (exact Phi, Gamma,
  Gamma0, Gamma1), :mod:`derivations.regions` (the stable region of two
  parameters, D-decomposition curves), :mod:`derivations.sampling_choice`
  (rules of thumb for T, alias frequency, quantisation), :mod:`derivations.sampling_period`
  (the stable range of T itself, with T inside exponentials, certified).  Modules whose names start with ``_`` are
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
from .controllers import (
    DeadbeatDesign,
    c2d,
    deadbeat,
    discrete_pi,
    discrete_pid,
    lead_lag,
    place_gains,
    poles_from_damping,
)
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
    PrecisionError,
    QualityWarning,
    RunFormatError,
    ServoZError,
    UnitCircleRootError,
)
from .fractional_delay import (
    derived_fractional_gain_bound,
    fractional_gain_bound,
    fractional_report_plant,
    fractional_report_polynomial,
    fractional_stable_gain_interval,
)
from .intersample import intersample_response, modified_pulse_transfer
from .inverse_z import inverse_z
from .jury import jury_conditions, jury_table
from .numeric import evaluate_coefficients, evaluate_expression, evaluate_sequence
from .regions import StableRegion, report_pi_polynomial, stable_region
from .routh import hurwitz_conditions, hurwitz_matrix, hurwitz_minors, routh_array
from .sampling_choice import (
    QuantisationLimits,
    alias_frequency,
    period_from_crossover,
    period_from_rise_time,
    quantisation_limits,
)
from .sampling_period import CertifiedEndpoint, StablePeriods, stable_sampling_periods
from .stability import is_schur_stable, stable_interval
from .statespace import (
    SampledStateSpace,
    controllable_canonical_form,
    matrix_exponential,
    pulse_transfer_from_state_space,
    zoh_state_space,
)
from .steady_state import (
    ErrorConstants,
    disturbance_offset,
    error_constants,
    final_value,
    response,
    steady_state_error,
    system_type,
)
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
    "CertifiedEndpoint",
    "DeadbeatDesign",
    "DecodeError",
    "ErrorConstants",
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
    "PrecisionError",
    "QualityWarning",
    "QuantisationLimits",
    "Run",
    "RunFormatError",
    "SampledStateSpace",
    "StablePeriods",
    "ServoModel",
    "ServoZError",
    "SimulatedRun",
    "StableRegion",
    "StepMetrics",
    "UnitCircleRootError",
    "alias_frequency",
    "bilinear",
    "bundled_runs",
    "c2d",
    "characteristic_polynomial",
    "closed_loop",
    "controllable_canonical_form",
    "deadbeat",
    "derived_fractional_gain_bound",
    "difference_equation",
    "discrete_pi",
    "discrete_pid",
    "disturbance_offset",
    "error_constants",
    "evaluate_coefficients",
    "evaluate_expression",
    "evaluate_sequence",
    "final_value",
    "fractional_gain_bound",
    "fractional_report_plant",
    "fractional_report_polynomial",
    "fractional_stable_gain_interval",
    "frequency_response",
    "from_control",
    "hurwitz_conditions",
    "hurwitz_matrix",
    "hurwitz_minors",
    "identify",
    "intersample_response",
    "inverse_z",
    "is_schur_stable",
    "jury_conditions",
    "jury_table",
    "lead_lag",
    "load_run",
    "margins",
    "matrix_exponential",
    "modified_pulse_transfer",
    "period_from_crossover",
    "period_from_rise_time",
    "stable_sampling_periods",
    "place_gains",
    "poles_from_damping",
    "predicted_limit_cycle",
    "pulse_transfer_from_state_space",
    "quantisation_limits",
    "recompute_table8",
    "report_pi_polynomial",
    "response",
    "root_locus_features",
    "routh_array",
    "simulate",
    "simulate_run",
    "stable_interval",
    "stable_region",
    "steady_state_error",
    "step_metrics",
    "step_response",
    "system_type",
    "to_control",
    "zoh_discretize",
    "zoh_state_space",
]
