"""The lab side of servo-z: the measured runs, the hardware model, Table 8.

* :mod:`~derivations.lab.runs` -- the run file format and its loader, the
  bundled runs of the seed report (package data in ``data/``);
* :mod:`~derivations.lab.servo_model` -- the hardware loop (scaling,
  saturation, quantisation) and its recursion;
* :mod:`~derivations.lab.identification` -- that model identified from runs;
* :mod:`~derivations.lab.quality` -- the checks that each identified number
  is one the runs vouch for (units, fit residuals, the bundled runs' model);
* :mod:`~derivations.lab.limit_cycle` -- the saturated oscillation above the
  stability bound;
* :mod:`~derivations.lab.table8` -- the report's Table 8 against its data;
* :mod:`~derivations.lab.report_equations` -- the report's equations as
  printed (data for the errata);
* :mod:`~derivations.lab.analyse` -- the ``servo-z-analyse`` command.

The main names are re-exported by :mod:`derivations`.
"""
