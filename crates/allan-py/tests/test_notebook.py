"""What a notebook shows: the fitted model at any tau, the curve as a table, a figure and HTML.
The references are the polynomial written out here, the curve's own arrays and a simulation's
known truth."""

import math

import matplotlib
import numpy as np
import pytest

import allan_studio

matplotlib.use("Agg")

DT = 0.01
COEFFS = {"Q": 2e-4, "N": 1e-2, "B": 3e-3, "K": 4e-4, "R": 1e-6}


def polynomial(c, tau):
    """sigma^2(tau) = 3 Q^2/tau^2 + N^2/tau + (2 ln2/pi) B^2 + K^2 tau/3 + R^2 tau^2/2."""
    return {
        "Q": 3 * c["Q"] ** 2 / tau**2,
        "N": c["N"] ** 2 / tau,
        "B": 2 * math.log(2) / math.pi * c["B"] ** 2 * np.ones_like(tau),
        "K": c["K"] ** 2 * tau / 3,
        "R": c["R"] ** 2 * tau**2 / 2,
    }


def white(n=200_000, sigma=0.05, seed=3):
    return np.random.default_rng(seed).normal(0.0, sigma, size=n)


def test_model_is_the_polynomial():
    tau = np.geomspace(0.01, 1e4, 37)
    parts = polynomial(COEFFS, tau)
    np.testing.assert_allclose(allan_studio.model(COEFFS, tau), sum(parts.values()), rtol=1e-12)
    got = allan_studio.model(COEFFS, tau, terms=True)
    assert set(got) == set("QNBKR")
    for letter, want in parts.items():
        np.testing.assert_allclose(got[letter], want, rtol=1e-12)
    # A term None or absent is off; a scalar tau is one value.
    only_n = allan_studio.model({"N": 1e-2, "K": None}, 4.0)
    np.testing.assert_allclose(only_n, [1e-4 / 4.0], rtol=1e-15)


def test_model_of_a_fit_is_its_points():
    """The OAVAR response is 1: the curve's model at its taus is the polynomial of its fit,
    and the fit of white noise meets the points it used within their error bound."""
    curve = allan_studio.allan_variance(white(), DT, input="rate")
    fit = allan_studio.fit(curve, terms="N")
    mine = curve.model(fit)
    np.testing.assert_allclose(mine, allan_studio.model(fit, curve.tau), rtol=1e-12)
    used = np.asarray(fit["fit_used"])
    rel = np.abs(mine[used] / curve.avar[used] - 1)
    assert np.all(rel < 3 * 2 * curve.rel_error[used]), rel


def test_model_of_the_modified_variance_has_its_response():
    """MVAR of white rate noise is half the Allan variance at long tau (SP 1065 Table 8:
    Mod sigma^2 / sigma^2 -> 0.5 for white FM): the curve's model says so, the plain
    polynomial does not."""
    sigma = 0.05
    curve = allan_studio.allan_variance(white(sigma=sigma), DT, input="rate", estimator="mvar", taus=[128, 256, 512])
    n = sigma * math.sqrt(DT)
    got = curve.model({"N": n})
    np.testing.assert_allclose(got / allan_studio.model({"N": n}, curve.tau), 0.5, rtol=0.02)
    np.testing.assert_allclose(got, curve.avar, rtol=0.15)


def test_bad_model_arguments():
    with pytest.raises(ValueError, match="no term 'X'"):
        allan_studio.model({"X": 1.0}, 1.0)
    with pytest.raises(ValueError, match="positive time"):
        allan_studio.model(COEFFS, [1.0, -2.0])
    with pytest.raises(ValueError, match="dict"):
        allan_studio.model([1, 2], 1.0)


def test_to_pandas_is_the_curve():
    curve = allan_studio.allan_variance(white(), DT, input="rate", unit="deg/s")
    df = curve.to_pandas()
    assert list(df.columns) == ["tau_s", "m", "avar", "adev", "ci_low", "ci_high", "edf", "rel_error", "alpha", "terms"]
    assert len(df) == len(curve)
    for column, values in (("tau_s", curve.tau), ("avar", curve.avar), ("ci_high", curve.ci_high), ("m", curve.m)):
        np.testing.assert_array_equal(df[column].to_numpy(), values)


def test_plot_draws_the_points_the_model_and_its_terms():
    curve = allan_studio.allan_variance(white(), DT, input="rate", unit="deg/s")
    fit = allan_studio.fit(curve, terms="NK")
    ax = curve.plot(fit=fit)
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
    assert "deg/s" in ax.get_ylabel() and ax.get_xlabel() == "tau (s)"
    lines = {line.get_label(): line for line in ax.get_lines()}
    (points,) = ax.containers
    assert points.get_label() == "OAVAR, 68.3 % interval"
    np.testing.assert_array_equal(points.lines[0].get_ydata(), curve.avar)
    model = lines["MPO fit"]
    np.testing.assert_allclose(model.get_ydata(), allan_studio.model(fit, model.get_xdata()), rtol=1e-12)
    assert "white noise N" in lines
    unused = ~np.asarray(fit["fit_used"])
    if unused.any():
        np.testing.assert_array_equal(lines["left out of the fit"].get_xdata(), curve.tau[unused])
    dev = curve.plot(deviation=True)
    np.testing.assert_allclose(dev.get_lines()[0].get_ydata(), curve.adev, rtol=1e-15)
    assert dev.get_ylabel() == "sigma(tau) (deg/s)"


def test_html_names_the_settings_and_points():
    curve = allan_studio.allan_variance(white(), DT, input="rate", unit="deg/s", taus="decade")
    text = curve._repr_html_()
    assert "oavar" in text and "0.01 s" in text and "deg/s" in text
    assert text.count("<tr>") >= len(curve) + 1
    assert f"{curve.tau[-1]:.4g}" in text


def test_input_has_one_default_and_says_so():
    x = np.round(white() * 1e4)
    with pytest.warns(allan_studio.AnalysisWarning, match="read as increments"):
        default = allan_studio.allan_variance(x, DT)
    given = allan_studio.allan_variance(x, DT, input="increments")
    assert default.input == "increments"
    np.testing.assert_array_equal(default.avar, given.avar)
