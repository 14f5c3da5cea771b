"""What a notebook shows of an AllanCurve: a log-log figure (matplotlib), a table (pandas)
and an HTML summary. Loaded by the extension module (src/notebook.rs); the numbers come
from the curve's own arrays, nothing is computed here but what is drawn."""

import html
import math

TERM_NAMES = {
    "Q": "quantization Q",
    "N": "white noise N",
    "B": "bias instability B",
    "K": "rate random walk K",
    "R": "rate ramp R",
}


def _unit(curve):
    return curve.unit or "u/s"


def table(curve):
    import pandas as pd

    return pd.DataFrame(
        {
            "tau_s": curve.tau,
            "m": curve.m,
            "avar": curve.avar,
            "adev": curve.adev,
            "ci_low": curve.ci_low,
            "ci_high": curve.ci_high,
            "edf": curve.edf,
            "rel_error": curve.rel_error,
            "alpha": curve.alpha,
            "terms": curve.terms_count,
        }
    )


def plot(curve, ax, fit, deviation, terms):
    import numpy as np

    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots()
    tau = np.asarray(curve.tau)
    avar = np.asarray(curve.avar)
    low, high = np.asarray(curve.ci_low), np.asarray(curve.ci_high)
    if deviation:
        value, low, high = np.sqrt(avar), np.sqrt(low), np.sqrt(high)
        label = f"sigma(tau) ({_unit(curve)})"
    else:
        value = avar
        label = f"sigma^2(tau) (({_unit(curve)})^2)"
    has_ci = np.isfinite(low) & np.isfinite(high)
    yerr = np.vstack([np.where(has_ci, value - low, 0.0), np.where(has_ci, high - value, 0.0)])
    level = curve.confidence
    name = f"{curve.estimator.upper()}" + (f", {100 * level:.3g} % interval" if level and has_ci.any() else "")
    ax.errorbar(tau, value, yerr=yerr if has_ci.any() else None, fmt="o", ms=3, capsize=2,
                color="C0", label=name)
    used = fit.get("fit_used") if isinstance(fit, dict) else None
    if used is not None and len(used) == len(tau) and not all(used):
        out = ~np.asarray(used, dtype=bool)
        ax.plot(tau[out], value[out], "o", ms=5, mfc="white", color="C0", label="left out of the fit")
    if fit is not None:
        fine = np.geomspace(tau.min(), tau.max(), 200)
        total = curve.model(fit, fine, terms=False)
        shown = np.sqrt(total) if deviation else total
        method = str(fit.get("method", "fit")).upper() if isinstance(fit, dict) else "fit"
        ax.plot(fine, shown, "-", color="C3", label=f"{method} fit")
        if terms:
            parts = curve.model(fit, fine, terms=True)
            for k, (letter, part) in enumerate(parts.items()):
                if not np.any(part > 0):
                    continue
                shown = np.sqrt(part) if deviation else part
                ax.plot(fine, shown, "--", lw=0.8, color=f"C{4 + k}", label=TERM_NAMES[letter])
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("tau (s)")
    ax.set_ylabel(label)
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize="small")
    return ax


def _number(v):
    return "" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.4g}"


def summary_html(curve):
    rows = [
        ("estimator", curve.estimator),
        ("input", curve.input),
        ("dt", f"{curve.dt:.6g} s"),
        ("samples", f"{curve.samples}"),
        ("points", f"{len(curve)} ({curve.taus} grid)"),
        ("rate unit", _unit(curve)),
        ("intervals", "none" if curve.confidence is None else f"{curve.confidence:.4g} (chi-squared)"),
    ]
    head = "".join(f"<tr><th style='text-align:left'>{html.escape(k)}</th><td>{html.escape(v)}</td></tr>"
                   for k, v in rows)
    unit = html.escape(_unit(curve))
    cols = ["tau (s)", "m", f"sigma^2 (({unit})^2)", f"sigma ({unit})", "sigma^2 low", "sigma^2 high",
            "rel. error of sigma"]
    points = "".join(
        "<tr>" + "".join(f"<td style='text-align:right'>{c}</td>" for c in (
            _number(t), f"{m}", _number(a), _number(d), _number(lo), _number(hi), _number(r)))
        + "</tr>"
        for t, m, a, d, lo, hi, r in zip(curve.tau, curve.m, curve.avar, curve.adev, curve.ci_low,
                                          curve.ci_high, curve.rel_error)
    )
    header = "".join(f"<th>{c}</th>" for c in cols)
    return (
        "<div><b>AllanCurve</b><table>" + head + "</table>"
        + "<details><summary>points</summary><table><tr>" + header + "</tr>" + points
        + "</table></details></div>"
    )
