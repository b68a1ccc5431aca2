"""Richardson extrapolation and the GCI (sphsim/post/convergence.py) on sequences whose limit
and order are known."""

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sphsim.post.convergence import richardson


@settings(max_examples=60, deadline=None)
@given(f0=st.floats(-2.0, 2.0), c=st.floats(0.05, 3.0).map(lambda v: v * (1 if v > 1 else -1)),
       p=st.floats(0.6, 3.5), dx=st.floats(0.005, 0.05), r=st.sampled_from([1.5, 2.0, 3.0]))
def test_exact_power_law_gives_its_order_and_limit(f0, c, p, dx, r):
    f = [f0 + c * (dx / r**k) ** p for k in range(3)]
    res = richardson(*f, ratio=r)
    assert res.status == "monotone"
    assert res.order == pytest.approx(p, rel=1e-6)
    assert res.extrapolated == pytest.approx(f0, abs=1e-9 * (1 + abs(c)))
    assert res.gci == pytest.approx(1.25 * abs(f[2] - f0), rel=1e-6)


def test_first_order_sequence_by_hand():
    # f = 1 - dx at dx = 0.04, 0.02, 0.01: p = 1, limit 1, GCI = 1.25 * 0.01
    res = richardson(0.96, 0.98, 0.99)
    assert res.order == pytest.approx(1.0)
    assert res.extrapolated == pytest.approx(1.0)
    assert res.gci == pytest.approx(0.0125)
    assert res.usable


def test_oscillatory_and_diverging_sequences_give_no_limit():
    osc = richardson(1.0, 0.9, 0.95)
    assert osc.status == "oscillatory" and math.isnan(osc.extrapolated) and not osc.usable
    div = richardson(1.0, 0.99, 0.95)
    assert div.status == "diverging" and math.isnan(div.extrapolated) and not div.usable


def test_order_outside_the_plausible_range_is_flagged():
    res = richardson(2.0, 1.0, 0.999)
    assert res.status.startswith("outside") and not res.usable
    assert res.order > 4


def test_no_change_under_refinement_is_converged():
    res = richardson(0.8, 0.7, 0.7)
    assert res.status == "converged" and res.extrapolated == 0.7 and res.gci == 0.0


def test_refinement_ratio_must_exceed_one():
    with pytest.raises(ValueError, match="ratio"):
        richardson(1.0, 2.0, 3.0, ratio=1.0)
