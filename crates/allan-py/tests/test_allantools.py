"""The curve against AllanTools (an independent implementation) on the same samples."""

import allantools
import numpy as np
import pytest

import allan_studio

RATE_HZ = 100.0
DT = 1.0 / RATE_HZ


def run(n: int = 1 << 15) -> np.ndarray:
    """White rate noise, a rate random walk and a bias: a gyro's rate samples (deg/s)."""
    g = np.random.default_rng(20261218)
    return 0.3 + 0.05 * g.normal(size=n) + 1e-4 * np.cumsum(g.normal(size=n))


# (ours, AllanTools' deviation, largest m AllanTools computes for N samples)
PAIRS = [
    ("oavar", allantools.oadev),
    ("mvar", allantools.mdev),
    ("ohvar", allantools.ohdev),
    ("totvar", allantools.totdev),
]


@pytest.mark.parametrize("estimator,peer", PAIRS, ids=[p[0] for p in PAIRS])
def test_variance_equals_allantools_squared(estimator, peer):
    x = run()
    factors = [1, 2, 3, 4, 8, 10, 16, 32, 50, 64, 128, 256, 512, 1024, 2048]
    taus_s, devs, _, _ = peer(x, rate=RATE_HZ, data_type="freq", taus=np.array(factors) * DT)
    theirs = dict(zip(np.rint(np.asarray(taus_s) / DT).astype(int), np.asarray(devs) ** 2))
    ours = allan_studio.allan_variance(x, DT, input="rate", estimator=estimator, taus=factors)
    got = dict(zip(ours.m.astype(int), ours.avar))
    common = sorted(set(theirs) & set(got))
    # AllanTools stops where its estimator does (m <= N/3 for MVAR, N/4 for OHVAR): most
    # of the grid is compared.
    assert len(common) >= 12, (estimator, sorted(theirs), sorted(got))
    for m in common:
        assert got[m] == pytest.approx(theirs[m], rel=1e-12, abs=0), (estimator, m)
    np.testing.assert_array_equal(ours.adev, np.sqrt(ours.avar))


def test_octave_grid_and_increments_agree_with_allantools():
    """The default grid, and increments (u per sample): their rate is x / dt."""
    x = run()
    ours = allan_studio.allan_variance(x * DT, DT, input="increments")
    taus_s, devs, _, _ = allantools.oadev(x, rate=RATE_HZ, data_type="freq", taus="octave")
    theirs = dict(zip(np.rint(np.asarray(taus_s) / DT).astype(int), np.asarray(devs) ** 2))
    assert list(ours.m) == [2**k for k in range(len(ours))]
    for m, v in zip(ours.m.astype(int), ours.avar):
        if m in theirs:
            assert v == pytest.approx(theirs[m], rel=1e-12), m
    assert len(set(theirs) & set(ours.m.astype(int))) >= len(ours) - 1


def test_angle_input_is_phase_data():
    """An angle (cumulative output, u) against AllanTools' phase data."""
    x = run()
    angle = np.concatenate([[0.0], np.cumsum(x) * DT])
    ours = allan_studio.allan_variance(angle, DT, input="angle", taus=[1, 4, 16, 64, 256])
    taus_s, devs, _, _ = allantools.oadev(
        angle, rate=RATE_HZ, data_type="phase", taus=np.array([1, 4, 16, 64, 256]) * DT
    )
    np.testing.assert_allclose(ours.avar, np.asarray(devs) ** 2, rtol=1e-9)


def test_intervals_and_settings_are_kept():
    x = run(1 << 12)
    c = allan_studio.allan_variance(x, DT, taus="decade", confidence=0.95, unit="deg/s", input="rate")
    assert (c.dt, c.input, c.estimator, c.confidence, c.taus, c.unit, c.samples) == (
        DT, "rate", "oavar", 0.95, "decade", "deg/s", 1 << 12,
    )
    assert np.all(c.ci_low < c.avar) and np.all(c.avar < c.ci_high)
    # eq. (1): the Allan family's relative error 1 / sqrt(2 (L/m - 1)).
    np.testing.assert_allclose(c.rel_error, 1 / np.sqrt(2 * ((1 << 12) / c.m - 1)), rtol=1e-12)
    no_ci = allan_studio.allan_variance(x, DT, confidence=None, input="rate")
    assert np.all(np.isnan(no_ci.ci_low))
