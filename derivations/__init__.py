"""servo-z derivations: exact symbolic results for sampled-data control.

The public API, all importable from ``derivations``:

* :func:`zoh_discretize` -- ZOH pulse transfer function of a proper G(s);
* :func:`closed_loop`, :func:`characteristic_polynomial`,
  :func:`difference_equation` -- unity negative feedback in z;
* :func:`jury_conditions`, :func:`jury_table` -- the Jury test;
* :func:`bilinear` -- w-plane polynomial (standard and the report's map);
* :func:`routh_array`, :func:`hurwitz_matrix`, :func:`hurwitz_minors`,
  :func:`routh_conditions` -- Routh--Hurwitz in w;
* :func:`stable_interval`, :func:`is_schur_stable` -- exact stable set;
* :func:`inverse_z`, :func:`step_response` -- exact sequences in real form;
* :func:`step_metrics` -- rise/settling time, overshoot of sampled data;
* :mod:`derivations.delay` -- the report's loop with d samples of delay.
"""

from .bilinear import bilinear
from .closed_loop import characteristic_polynomial, closed_loop, difference_equation
from .inverse_z import inverse_z
from .jury import jury_conditions, jury_table
from .metrics import DID_NOT_RISE, DID_NOT_SETTLE, StepMetrics, step_metrics
from .routh import hurwitz_matrix, hurwitz_minors, routh_array, routh_conditions
from .stability import is_schur_stable, stable_interval
from .step import step_response
from .zoh import zoh_discretize

__all__ = [
    "DID_NOT_RISE",
    "DID_NOT_SETTLE",
    "StepMetrics",
    "bilinear",
    "characteristic_polynomial",
    "closed_loop",
    "difference_equation",
    "hurwitz_matrix",
    "hurwitz_minors",
    "inverse_z",
    "is_schur_stable",
    "jury_conditions",
    "jury_table",
    "routh_array",
    "routh_conditions",
    "stable_interval",
    "step_metrics",
    "step_response",
    "zoh_discretize",
]
