"""Sustained conditions (fold-tie release, deployment): the one rule both tiers judge by."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from seadeploy.physics.inflation.membrane.hold import SustainedCondition, deploy_state


def _first_release(signal, dt, hold):
    c = SustainedCondition(hold)
    for n, on in enumerate(signal):
        if c.update("tie", on, (n + 1) * dt, dt):
            return n
    return None


def test_a_sustained_load_releases_once_it_has_held_for_the_hold_time():
    """Seen at the end of the step 0.01-0.02 s, the load counts from 0.01 s: with a 50 ms hold
    the clip opens at the end of the step ending 0.06 s, not before."""
    sig = [False] + [True] * 10
    assert _first_release(sig, 0.01, 0.05) == 5  # the step ending at 0.06 s
    assert _first_release(sig, 0.01, 0.0) == 1  # no hold: the first step that sees it
    assert _first_release([True] * 3, 0.01, 0.05) is None


def test_a_ringing_load_never_releases_and_a_break_restarts_the_wait():
    """A pressure ringing about the release pressure (above one step, below the next) is a
    spike train, not a sustained load; one step below restarts the wait in full."""
    assert _first_release([True, False] * 50, 1e-6, 5e-6) is None
    sig = [True] * 4 + [False] + [True] * 5
    assert _first_release(sig, 0.01, 0.05) == 9  # 5 steps after the break, not 1
    assert _first_release([True] * 4 + [False] + [True] * 4, 0.01, 0.05) is None


@settings(max_examples=200, deadline=None)
@given(st.lists(st.booleans(), min_size=1, max_size=60),
       st.floats(1e-4, 1e-1), st.integers(0, 8))
def test_release_step_is_where_the_trailing_run_first_spans_the_hold(signal, dt, hold_steps):
    """Against the run-length statement of the rule: the release falls at the first step whose
    unbroken run of loaded steps (ending with it) spans at least the hold."""
    hold = hold_steps * dt
    expected, run = None, 0
    for n, on in enumerate(signal):
        run = run + 1 if on else 0
        if on and run >= max(hold_steps, 1):
            expected = n
            break
    assert _first_release(signal, dt, hold) == expected


def test_keys_are_independent_and_a_negative_hold_is_refused():
    c = SustainedCondition(0.02)
    assert not c.update(0, True, 0.01, 0.01)
    assert not c.update(1, True, 0.02, 0.01)
    assert c.since_s(0) == pytest.approx(0.0) and c.since_s(1) == pytest.approx(0.01)
    assert c.update(0, True, 0.02, 0.01) and not c.update(1, True, 0.02 + 1e-9, 1e-9)
    c.reset(0)
    assert c.since_s(0) is None
    with pytest.raises(ValueError, match="hold_s"):
        SustainedCondition(-1.0)


def test_deploy_state_needs_every_tie_released_every_group_pressed_and_the_volume():
    p = [3e4, 3.1e4]
    assert deploy_state((False, False), p, [1e-6, 2e-6], 3e4, 2.9e-6)
    assert not deploy_state((False, True), p, [1e-6, 2e-6], 3e4, 2.9e-6)  # a tie still holds
    assert not deploy_state((False,), [2.9e4, 3.1e4], [1e-6, 2e-6], 3e4, None)  # one group low
    assert not deploy_state((), p, [1e-6, 2e-6], 3e4, 3.1e-6)  # pressed but still folded
    assert deploy_state((), p, [1e-6, 2e-6], 3e4, None)
