"""analyze(), spectrum(), fit() and plan() against the CLI on the bundled sample runs:
the same document, every float bit for bit (JSON floats are written shortest round-trip,
so == on the parsed values compares the doubles)."""

import math
import os
import pathlib
import re

import numpy as np
import pytest

import allan_studio
from conftest import BAGS, SAMPLES, cli_json, cli_text

FOG = str(SAMPLES / "fog_x.csv")
RUN1 = str(SAMPLES / "bins" / "run1.csv.gz")
IMU = str(SAMPLES / "imu_rate.csv.gz")

CASES = {
    "fog": (FOG, ["--dt", "0.004", "--scale", "1e-7", "--unit", "deg/s"],
            dict(dt=0.004, scale=1e-7, unit="deg/s")),
    "fog-ls-decade": (FOG, ["--dt", "0.004", "--scale", "1e-7", "--unit", "deg/s", "--method", "ls",
                            "--taus", "decade", "--terms", "QNB", "--tau-min", "0.01"],
                      dict(dt=0.004, scale=1e-7, unit="deg/s", method="ls", taus="decade",
                           terms="QNB", tau_min=0.01)),
    "bins-run1": (RUN1, ["--dt", "0.004", "--columns", "FOG1,MA2", "--scale", "1e-8"],
                  dict(dt=0.004, columns=["FOG1", "MA2"], scale=1e-8)),
    "imu-rate-preprocessed": (IMU, ["--input", "rate", "--unit", "deg/s", "--columns", "gx,gz",
                                    "--trim-start", "60s", "--outliers", "mad:6", "--detrend", "linear"],
                              dict(input="rate", unit="deg/s", columns=("gx", "gz"),
                                   trim_start="60s", outliers="mad:6", detrend="linear")),
    "imu-rate-mvar": (IMU, ["--input", "rate", "--estimator", "mvar", "--confidence", "0.95",
                            "--skip-band-limited"],
                      dict(input="rate", estimator="mvar", confidence=0.95, skip_band_limited=True)),
    "ros1-bag": (str(BAGS / "imu.bag"), [], {}),
    "mcap-bag": (str(BAGS / "imu_mcap"), ["--method", "wls"], dict(method="wls")),
    "imu-rate-gauss-markov": (IMU, ["--input", "rate", "--columns", "gy", "--model", "N+2GM", "--filter-dt", "0.004"],
                              dict(input="rate", columns=["gy"], model="N+2GM", filter_dt=0.004)),
}


@pytest.mark.parametrize("case", CASES)
def test_analyze_is_the_cli_json(case):
    path, flags, options = CASES[case]
    want = cli_json("analyze", *flags, path)["channels"]
    got = allan_studio.analyze(path, **options)
    assert got == want
    if "tau_min" in options:  # the range open above (the CLI once refused it as not finite)
        assert all(not used or tau >= options["tau_min"] for c in got for tau, used in zip(c["tau"], c["fit_used"]))
        assert any(tau < options["tau_min"] for c in got for tau in c["tau"])
    # The document is not trivially equal: it has curves and fitted coefficients.
    assert all(len(c["avar"]) > 5 and any(v is not None for v in c["fit"]["coefficients"].values())
               for c in got)


def test_several_files_in_order():
    want = cli_json("analyze", "--dt", "0.004", FOG, FOG)["channels"]
    assert allan_studio.analyze([FOG, FOG], dt=0.004) == want


def test_spectrum_is_the_cli_json():
    want = cli_json("spectrum", "--input", "rate", "--unit", "deg/s", "--columns", "gx", IMU)["channels"]
    assert allan_studio.spectrum(IMU, input="rate", unit="deg/s", columns=["gx"]) == want


def test_fit_of_a_curve_is_the_fit_analyze_gives():
    """read() + allan_variance() + fit() is analyze(), bit for bit."""
    rec = allan_studio.read(FOG, dt=0.004)
    curve = allan_studio.allan_variance(rec["fog_x"], rec.dt, input="increments", scale=1e-7, unit="deg/s")
    whole = allan_studio.analyze(FOG, dt=0.004, scale=1e-7, unit="deg/s")[0]
    assert list(curve.avar) == whole["avar"] and list(curve.tau) == whole["tau"]
    assert [None if math.isnan(v) else v for v in curve.edf] == whole["edf"]
    for method in ("mpo", "ls"):
        got = allan_studio.fit(curve, method=method)
        want = allan_studio.analyze(FOG, dt=0.004, scale=1e-7, unit="deg/s", method=method)[0]
        expected = dict(want["fit"], fit_used=want["fit_used"], band_limited=want["band_limited"], readouts=want["readouts"],
                        tangents=want["tangents"])
        assert got == expected
        assert set(got["report"]) == set("QNBKR") and got["report"]["N"]["unit"] == "deg/sqrt(h)"


def test_fit_recovers_a_simulated_white_noise():
    """Known truth: white rate noise of density N = sigma sqrt(dt)."""
    dt, sigma = 0.01, 0.02
    x = np.random.default_rng(7).normal(0.0, sigma, size=400_000)
    got = allan_studio.fit(allan_studio.allan_variance(x, dt, input="rate"), terms="N")["coefficients"]["N"]
    assert got == pytest.approx(sigma * np.sqrt(dt), rel=0.01)


def test_plan_is_the_cli_plan():
    text = cli_text("plan", "--dt", "0.01", "--n", "1e-3", "--b", "1e-4", "--k", "4e-6",
                    "--target", "B=0.1", "--target", "K=0.2", "--samples", "1000000")
    got = allan_studio.plan(0.01, n=1e-3, b=1e-4, k=4e-6, targets={"B": 0.1, "K": 0.2}, samples=1_000_000)
    needed = int(re.search(r"record at least (\d+) samples", text).group(1))
    assert got["samples_needed"] == needed
    assert got["seconds_needed"] == needed * 0.01
    # The CLI prints each uncertainty to 0.1 %.
    rows = re.findall(r"^  (.*?) \(.*?\): (.*)$", text, re.M)
    printed = [dict((t, float(v) / 100) for t, v in re.findall(r"([QNBKR]) ([\d.]+) %", cells))
               for _, cells in rows]
    assert len(printed) == 2, text
    for mine, cli in zip([got["uncertainty"], got["uncertainty_at_samples"]], printed):
        assert set(mine) == set(cli)
        for term, value in cli.items():
            assert round(100 * mine[term], 1) == pytest.approx(100 * value, abs=1e-9), term
    assert allan_studio.plan(0.01, n=1e-3, b=1e-4, targets="B=10%")["samples_needed"] == int(
        re.search(r"record at least (\d+)", cli_text("plan", "--dt", "0.01", "--n", "1e-3", "--b", "1e-4",
                                                    "--target", "B=0.1")).group(1))


def test_a_list_of_factors_is_a_list_even_of_one():
    """taus=[64] is m = 64 alone (its text "64" would be 64 points per decade)."""
    x = np.random.default_rng(11).normal(size=10_000)
    one = allan_studio.allan_variance(x, 0.01, taus=[64], input="rate")
    assert list(one.m) == [64] and one.taus == "64"
    assert list(allan_studio.allan_variance(x, 0.01, taus=np.array([4, 64]), input="rate").m) == [4, 64]
    assert [len(c["tau"]) for c in allan_studio.analyze(FOG, dt=0.004, taus=[64])] == [1]
    want = cli_json("analyze", "--dt", "0.004", "--taus", "1,8,64", FOG)["channels"]
    assert allan_studio.analyze(FOG, dt=0.004, taus=(1, 8, 64)) == want


def test_arrays_of_any_layout_and_numeric_type_give_the_same_curve():
    codes = np.random.default_rng(12).integers(-50, 50, size=20_000)
    ref = allan_studio.allan_variance(codes.astype(np.float64), 0.01, input="increments")
    for x in (codes, codes.astype(np.int32), codes.astype(np.float32), list(codes),
              np.repeat(codes.astype(np.float64), 2)[::2]):
        c = allan_studio.allan_variance(x, 0.01, input="increments")
        np.testing.assert_array_equal(c.avar, ref.avar)


def test_numpy_scalars_and_paths_as_keywords(tmp_path):
    want = allan_studio.analyze(FOG, dt=0.004, scale=1e-7, max_error=0.2)
    got = allan_studio.analyze(pathlib.Path(FOG), dt=np.float64(0.004), scale=1e-7,
                               max_error=np.float32(0.2).item(), skip_band_limited=np.False_)
    assert got == want
    # A name that is not UTF-8, given as bytes.
    raw = os.fsencode(str(tmp_path)) + b"/caf\xe9.csv"
    with open(raw, "wb") as f:
        f.write(pathlib.Path(FOG).read_bytes())
    by_bytes = allan_studio.analyze(raw, dt=0.004, scale=1e-7, max_error=0.2)
    assert [c["avar"] for c in by_bytes] == [c["avar"] for c in want]
    assert allan_studio.read(raw, dt=0.004).names == ["fog_x"]


def test_every_keyword_means_its_option(tmp_path):
    """Python's keywords are read into the settings by their own reader, not by the CLI's
    parser: each keyword, on a file in the layout it is for, gives the CLI's document bit
    for bit."""
    rng = np.random.default_rng(11)
    n = 30_000
    rate = rng.normal(0.0, 0.05, size=(n, 2))
    temp = 20 + np.linspace(0.0, 5.0, n)
    rate[:, 0] += 0.01 * (temp - 20)
    # Semicolons, decimal commas, no header, a time column (0.01 s) and a temperature.
    text = tmp_path / "lab.txt"
    lines = [f"{k * 0.01:.2f};{a:.6e};{b:.6e};{t:.4f}".replace(".", ",") for k, ((a, b), t) in enumerate(zip(rate, temp))]
    text.write_text("\n".join(lines) + "\n")
    # Raw little-endian int32 codes, 2 channels, an 8-byte header.
    raw = tmp_path / "codes.bin"
    raw.write_bytes(b"HEADER!!" + np.round(rate * 1e4).astype("<i4").tobytes())
    # A text file with a gap of 7 rows (time column 0.01 s).
    gappy = tmp_path / "gappy.csv"
    keep = np.r_[0:10_000, 10_007:n]
    gappy.write_text("time,gx\n" + "".join(f"{k * 0.01:.2f},{rate[k, 0]:.6e}\n" for k in keep))
    cases = [
        (text, ["--delimiter", "semicolon", "--decimal-comma", "--no-header", "--time-column", "1",
                "--temperature-column", "4", "--temp-comp", "linear", "--input", "rate", "--columns", "column 2,column 3",
                "--max-line-bytes", "4096", "--tau-max", "20", "--max-error", "0.2", "--include-band-limited"],
         dict(delimiter="semicolon", decimal_comma=True, no_header=True, time_column="1",
              temperature_column="4", temp_comp="linear", input="rate", columns=["column 2", "column 3"],
              max_line_bytes=4096, tau_max=20.0, max_error=0.2, include_band_limited=True)),
        (raw, ["--binary", "i32le:2:8", "--dt", "0.01", "--scale", "1e-4", "--unit", "deg/s", "--trim-end", "1000samples",
               "--average", "2", "--taus", "all", "--terms", "NK"],
         dict(binary="i32le:2:8", dt=0.01, scale=1e-4, unit="deg/s", trim_end="1000samples", average=2,
              taus="all", terms="NK")),
        (gappy, ["--input", "rate", "--gaps", "fill"], dict(input="rate", gaps="fill")),
        (gappy, ["--input", "rate", "--ignore-gaps", "--taus", "5"], dict(input="rate", ignore_gaps=True, taus=5)),
        (str(BAGS / "imu.bag"), ["--topic", "/imu0", "--estimator", "totvar"], dict(topic="/imu0", estimator="totvar")),
    ]
    for path, flags, options in cases:
        want = cli_json("analyze", *flags, str(path))["channels"]
        got = allan_studio.analyze(path, **options)
        assert got == want, (path, options)
        assert got and all(len(c["avar"]) > 3 for c in got)
