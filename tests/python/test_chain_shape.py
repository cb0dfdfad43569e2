"""softgrip.finger.chain_shape: the spread of the parameters over the sensor-chain shapes a log
cannot tell apart, on linear problems whose answer is known in closed form."""

import numpy as np

from softgrip.finger.chain_shape import ShapeAlternative, shape_variance, vuong_statistic


def kept_fit(rng, k=4000, n=2, p=3):
    J = rng.normal(size=(k, n, p))
    r = rng.normal(scale=0.1, size=(k, n))
    J2 = J.reshape(-1, p)
    r = (r.reshape(-1) - J2 @ np.linalg.lstsq(J2, r.reshape(-1), rcond=None)[0]).reshape(k, n)
    return J, r, np.array([1.0, 2.0, 3.0])  # J^T r = 0: r is the optimum's residual


def test_a_shape_the_parameters_absorb_exactly_counts_with_its_parameter_change():
    """An alternative whose residual differs from the kept one by J d refits (linearly) to
    x + d with the kept residual: not worse (its loss differences are round-off, V of no
    sign), so the variance added is the mean of d^2 over it and the kept shape, d^2 / 2."""
    rng = np.random.default_rng(1)
    J, r, x = kept_fit(rng)
    d = np.array([0.01, -0.02, 0.005])
    alt = ShapeAlternative("absorbed", x.copy(), r - J @ d)
    var, report = shape_variance(J, r, x, [alt])
    np.testing.assert_allclose(report[0][3], x + d, rtol=1e-10)
    assert report[0][2]
    np.testing.assert_allclose(var, d ** 2 / 2, rtol=1e-8)


def test_a_shape_that_fits_clearly_worse_does_not_count():
    """An alternative with a residual component no parameter explains (orthogonal to J, as
    large as the noise) is significantly worse: V far above the limit, no variance added."""
    rng = np.random.default_rng(2)
    J, r, x = kept_fit(rng)
    extra = rng.normal(scale=0.1, size=r.shape)
    J2 = J.reshape(-1, 3)
    extra = (extra.reshape(-1) - J2 @ np.linalg.lstsq(J2, extra.reshape(-1), rcond=None)[0]).reshape(r.shape)
    var, report = shape_variance(J, r, x, [ShapeAlternative("worse", x + 0.1, r + extra)])
    assert report[0][1] > 10 and not report[0][2]
    np.testing.assert_array_equal(var, 0.0)


def test_vuong_statistic_of_independent_rows_is_the_textbook_one():
    """For independent rows the batch-means V equals sum d / (sqrt(k) sd(d)) within the
    sampling error of a 20-block variance (~16 %)."""
    rng = np.random.default_rng(3)
    k = 20000
    r = rng.normal(size=(k, 1))
    r_alt = r + rng.normal(scale=0.3, size=(k, 1)) + 0.01
    d = (r_alt ** 2 - r ** 2)[:, 0]
    textbook = d.sum() / (np.sqrt(k) * d.std(ddof=1))
    v = vuong_statistic(r_alt, r)
    assert abs(v / textbook - 1) < 0.4, (v, textbook)
    assert np.sign(v) == np.sign(textbook)
