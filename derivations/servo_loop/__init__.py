"""The report's loop: the plant ``T/(z - 1)`` behind ``d`` samples of delay under gain ``g``.

The general core (``derivations``) works for any proper rational plant; this
subpackage holds what is specific to the seed report's servo loop
``L(z) = g T / (z^d (z - 1))``:

* :mod:`derivations.servo_loop.delay` -- its characteristic polynomial and the
  exact stable-gain bound ``2 sin(pi / (2 (2d + 1)))`` against the delay ``d``;
* :mod:`derivations.servo_loop.margins` -- its gain, phase and delay margins in
  closed form against ``gT``, and the gains whose poles meet an overshoot and a
  settling time;
* :mod:`derivations.servo_loop.ideal_loop` -- fast numerics of that ideal loop
  against ``gT`` (poles, step response, metrics);
* :mod:`derivations.servo_loop.unified_step` -- one step formula for ``d = 1``
  in every pole regime, and its symbolic proof against the core's ``Piecewise``;
* :mod:`derivations.servo_loop.pole_behaviour` -- poles to settling time,
  damping ratio and natural frequency.
"""
