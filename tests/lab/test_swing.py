"""The unstable run's swing per window: the numbers notebook 04 quotes (issue 13)."""

import numpy as np
import pytest

from derivations import bundled_runs
from derivations.lab.swing import Window, describe_swing, swing_by_window


def test_the_unstable_run_swing_shrinks():
    run = bundled_runs()[5]
    assert (run.gain, run.period) == (2.1, 0.5)
    windows = swing_by_window(run.time, run.angle, 10)
    extremes = [(round(w.low), round(w.high)) for w in windows]
    assert extremes == [(-150, 262), (-111, 231), (-95, 214)]  # the numbers
    assert "the swing shrinks" in describe_swing(windows)


def test_every_sample_is_in_one_window():
    t = np.arange(0.0, 7.0, 0.5)
    y = np.arange(t.size, dtype=float)
    windows = swing_by_window(t, y, 2)
    assert [w.start for w in windows] == [0, 2, 4, 6]
    assert windows[-1].high == y[-1] and windows[0].low == 0


def test_trend_words():
    grow = [Window(0, 1, -1, 1), Window(1, 2, -2, 2)]
    steady = [Window(0, 1, -1, 1), Window(1, 2, -1, 1)]
    assert "grows" in describe_swing(grow) and "stays" in describe_swing(steady)


@pytest.mark.parametrize(
    "args, message",
    [
        (([0, 1], [0], 1), "1-D arrays of one length"),
        (([], [], 1), "1-D arrays of one length"),
        (([0, 1], [0, 1], 0), "window must be a positive"),
        (([0, 1], [0, 1], float("nan")), "window must be a positive"),
    ],
)
def test_bad_input(args, message):
    with pytest.raises(ValueError, match=message):
        swing_by_window(*args)
