"""The `analyze --format json` contract: every document the binary writes on a range of
inputs and options validates against docs/analyze.schema.json (JSON Schema 2020-12), the
schema rejects a renamed or missing field, and OADEV of the NIST SP 1065 §12.4 test set
comes out as SP 1065 Table 31 gives it.

Needs the binary (ALLAN_STUDIO_BIN, see conftest.py) and the `jsonschema` package; not the
Python module."""

import json
import math
import random
import subprocess

import jsonschema
import pytest

from conftest import BAGS, ROOT, SAMPLES, cli_binary

SCHEMA = json.loads((ROOT / "docs" / "analyze.schema.json").read_text())
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA)
TERMS = "QNBKR"
PER_POINT = ["avar", "terms_count", "rel_error", "alpha", "edf", "ci_low", "ci_high", "fit_used",
             "band_limited", "averaged"]
PREPROCESS_FLAGS = ("--trim-start", "--trim-end", "--outliers", "--detrend", "--average", "--gaps",
                    "--temp-comp", "--temperature-column")

FOG = str(SAMPLES / "fog_x.csv")
RUN1 = str(SAMPLES / "bins" / "run1.csv.gz")
IMU = str(SAMPLES / "imu_rate.csv.gz")


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(cli_binary()), *args], capture_output=True, text=True, check=False)


def analyze(*args: str) -> dict:
    out = run("analyze", *args, "--format", "json")
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def schema_errors(doc: dict) -> list:
    return [f"{'/'.join(map(str, e.absolute_path))}: {e.message}" for e in VALIDATOR.iter_errors(doc)]


def check_document(doc: dict, flags: list) -> None:
    """The schema, and what it cannot say: the lists' lengths and how the fields agree."""
    errors = schema_errors(doc)
    assert not errors, "\n".join(errors[:20])
    assert doc["channels"]
    for ch in doc["channels"]:
        n = len(ch["tau"])
        assert n > 0
        for key in PER_POINT:
            assert len(ch[key]) == n, key
        assert len(ch["fit"]["residuals"]) == n
        assert ch["tau"] == sorted(ch["tau"])
        fit = ch["fit"]
        assert set(ch["tangents"]) == set(fit["terms"])
        for t in TERMS:
            fitted = t in fit["terms"] and t not in fit["not_estimable"]
            assert (fit["coefficients"][t] is not None) == fitted, t
        assert fit["misses_points"] == (fit["misfit"] > 3)
        if "--unit" in flags:  # (bags have their units without it)
            assert "report" in fit
            for t in TERMS:
                assert (fit["report"][t]["value"] is None) == (fit["coefficients"][t] is None)
        wants_preprocess = any(f in flags for f in PREPROCESS_FLAGS)
        if wants_preprocess:
            assert "preprocess" in ch
        if "preprocess" in ch:
            p = ch["preprocess"]
            assert ch["input"] == "rate" and ch["samples"] == p["samples_out"]
            if "--average" in flags:
                factor = int(flags[flags.index("--average") + 1])
                assert p["average"]["factor"] == factor
                assert math.isclose(ch["dt"], factor * p["dt_in"], rel_tol=1e-12)


def write_csv(path, header, rows):
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for r in rows:
            f.write(",".join(repr(v) for v in r) + "\n")
    return str(path)


def rate_with_gaps_and_temperature(path):
    """10 Hz rate with a random walk and a temperature ramp, three gaps in its time column."""
    rng = random.Random(7)
    rows, walk, t = [], 0.0, 0
    for i in range(40_000):
        if i in (9_000, 21_000, 30_500):
            t += 1 + i % 7  # samples missing
        walk += 1e-3 * rng.gauss(0, 1)
        temp = 25.0 + 3e-4 * i + 0.05 * rng.gauss(0, 1)
        rate = 1e-3 * rng.gauss(0, 1) + walk + 2e-3 * (temp - 25.0)
        rows.append((round(t * 0.1, 1), rate, temp))
        t += 1
    return write_csv(path, ["time", "gz", "temp_c"], rows)


def angle_file(path):
    """A cumulative angle (deg) of white rate noise plus a flicker-free random walk, 100 Hz."""
    rng = random.Random(11)
    rows, angle, walk = [], 0.0, 0.0
    for _ in range(50_000):
        walk += 1e-4 * rng.gauss(0, 1)
        angle += 0.01 * (0.02 * rng.gauss(0, 1) + walk)
        rows.append((angle,))
    return write_csv(path, ["ax"], rows)


CASES = {
    "fog, increments, MPO, report units": (FOG, ["--dt", "0.004", "--scale", "1e-7", "--unit", "deg/s"]),
    "fog, LS, avar, decade, QNB": (FOG, ["--dt", "0.004", "--scale", "1e-7", "--method", "ls", "--estimator", "avar",
                                         "--taus", "decade", "--terms", "QNB"]),
    "bins run1, two columns, WLS, mvar, 95 %": (RUN1, ["--dt", "0.004", "--columns", "FOG1,MA2", "--scale", "1e-8",
                                                      "--method", "wls", "--estimator", "mvar", "--confidence", "0.95"]),
    "imu rate, ohvar (R not estimable)": (IMU, ["--input", "rate", "--unit", "deg/s", "--columns", "gx",
                                                "--estimator", "ohvar"]),
    "imu rate, hvar, LS, 5 a decade": (IMU, ["--input", "rate", "--columns", "gy", "--estimator", "hvar",
                                             "--method", "ls", "--taus", "5"]),
    "imu rate, totvar": (IMU, ["--input", "rate", "--columns", "gz", "--estimator", "totvar"]),
    "imu rate, theo1": (IMU, ["--input", "rate", "--columns", "gz", "--estimator", "theo1"]),
    "imu rate, theoh, accelerometer": (IMU, ["--input", "rate", "--columns", "az", "--unit", "m/s^2",
                                             "--estimator", "theoh"]),
    "imu rate, all taus, band-limited points fitted": (IMU, ["--input", "rate", "--columns", "ax", "--taus", "all",
                                                             "--include-band-limited", "--tau-max", "100"]),
    "imu rate, trim, outliers, linear drift, average": (IMU, ["--input", "rate", "--unit", "deg/s", "--columns", "gx,gz",
                                                              "--trim-start", "60s", "--trim-end", "1000samples",
                                                              "--outliers", "mad:6", "--detrend", "linear",
                                                              "--average", "2"]),
    "imu rate, outliers split, quadratic drift, LS": (IMU, ["--input", "rate", "--columns", "gy", "--method", "ls",
                                                            "--outliers", "mad:3:500:split", "--detrend", "quadratic"]),
    "ROS 1 bag": (str(BAGS / "imu.bag"), []),
    "MCAP bag, WLS": (str(BAGS / "imu_mcap"), ["--method", "wls"]),
    "imu rate, a Gauss-Markov model at a filter step": (IMU, ["--input", "rate", "--unit", "deg/s", "--columns", "gx,gz",
                                                             "--model", "N+GM+K", "--filter-dt", "0.005"]),
    "fog, a model of the polynomial's terms": (FOG, ["--dt", "0.004", "--model", "Q+N+B"]),
}


@pytest.mark.parametrize("case", CASES)
def test_bundled_data_follow_the_schema(case):
    path, flags = CASES[case]
    check_document(analyze(*flags, path), flags)


def test_the_estimators_and_fits_named_in_the_schema_occur():
    """The cases above reach every fit method and the kinds of null the schema allows."""
    methods, estimators = set(), set()
    for path, flags in CASES.values():
        for ch in analyze(*flags, path)["channels"]:
            methods.add(ch["fit"]["method"])
            estimators.add(ch["estimator"])
    assert methods == {"mpo", "ls", "wls"}
    assert {"oavar", "avar", "mvar", "ohvar", "hvar", "totvar", "theo1", "theoh"} <= estimators


@pytest.mark.parametrize("gaps", ["fill", "split"])
def test_gaps_and_temperature_follow_the_schema(tmp_path, gaps):
    path = rate_with_gaps_and_temperature(tmp_path / "gaps.csv")
    flags = ["--input", "rate", "--unit", "deg/s", "--gaps", gaps, "--temp-comp", "linear", "--detrend", "linear"]
    doc = analyze(*flags, path)
    check_document(doc, flags)
    (ch,) = doc["channels"]
    p = ch["preprocess"]
    assert p["gaps"]["mode"] == gaps and p["gaps"]["count"] == 3
    assert p["temperature"]["column"] == "temp_c" and p["temperature"]["compensated"]
    assert p["temperature"]["slope_unit"] == "deg/s per degC"
    if gaps == "split":
        assert p["gaps"]["segments"] == 4


def test_angle_input_follows_the_schema(tmp_path):
    path = angle_file(tmp_path / "angle.csv")
    for flags in (["--input", "angle", "--dt", "0.01", "--unit", "deg/s"],
                  ["--input", "angle", "--dt", "0.01", "--average", "4", "--method", "ls"]):
        doc = analyze(*flags, path)
        check_document(doc, flags)
        assert doc["channels"][0]["input"] == ("angle" if "--average" not in flags else "rate")


def test_follow_lines_follow_the_schema():
    """`--follow --format jsonl` on a finished file: every line, `targets` and `follow` included."""
    out = run("analyze", "--dt", "0.004", "--scale", "1e-7", "--unit", "deg/s", "--follow", "--idle", "0.5",
              "--every", "0.2", "--format", "jsonl", FOG)
    assert out.returncode == 0, out.stderr
    lines = [json.loads(line) for line in out.stdout.splitlines()]
    assert lines and lines[-1]["follow"]["state"] == "final"
    for doc in lines:
        check_document(doc, [])
        assert "follow" in doc and all("targets" in ch for ch in doc["channels"])


def test_schema_rejects_renamed_missing_and_mistyped_fields():
    doc = analyze("--dt", "0.004", "--scale", "1e-7", "--unit", "deg/s", "--detrend", "linear", FOG)
    assert not schema_errors(doc)

    def broken(change):
        d = json.loads(json.dumps(doc))
        change(d["channels"][0])
        return schema_errors(d)

    assert broken(lambda ch: ch.__setitem__("taus", ch.pop("tau")))  # renamed
    assert broken(lambda ch: ch["fit"].__setitem__("coefficient", ch["fit"].pop("coefficients")))
    assert broken(lambda ch: ch["readouts"].__setitem__("N_at_1", ch["readouts"].pop("N_at_1s")))
    assert broken(lambda ch: ch["preprocess"]["detrend"].pop("kind"))  # missing
    assert broken(lambda ch: ch["fit"]["coefficients"].pop("K"))
    assert broken(lambda ch: ch.__setitem__("samples", str(ch["samples"])))  # mistyped
    assert broken(lambda ch: ch["avar"].__setitem__(0, None))  # a variance is never null
    assert broken(lambda ch: ch["fit"].__setitem__("method", "MPO"))
    assert broken(lambda ch: ch["tangents"].__setitem__("X", 1.0))


# ---- NIST SP 1065 §12.4: the 1000-point test set and Table 31 ----

def sp1065_test_set(n=1000):
    """y_i = x_i / 2147483647 with x_0 = 1234567890, x_{i+1} = 16807 x_i mod 2147483647."""
    x, out = 1234567890, []
    for _ in range(n):
        out.append(x / 2147483647)
        x = 16807 * x % 2147483647
    return out


# SP 1065 Table 31, OADEV at tau = 1, 10, 100 s (tau0 = 1 s).
TABLE31_OADEV = [2.922319e-01, 9.159953e-02, 3.241343e-02]
TABLE31_FILE = ROOT / "crates" / "allan-core" / "tests" / "data" / "allantools" / "nbs14" / \
    "sp1065_table31_1000point_expected.txt"


def table31(stat):
    """A published (P) row of the table as the repository's reference data has it."""
    for line in TABLE31_FILE.read_text().splitlines():
        f = line.split()
        if f and f[0] == stat and f[4] == "P":
            return [float(v) for v in f[1:4]]
    raise KeyError(stat)


def deviations_of_the_test_set(tmp_path, estimator):
    path = tmp_path / "sp1065.csv"
    path.write_text("y\n" + "\n".join(repr(v) for v in sp1065_test_set()) + "\n")
    flags = ["--input", "rate", "--dt", "1", "--taus", "1,10,100", "--max-error", "1", "--estimator", estimator]
    doc = analyze(*flags, str(path))
    check_document(doc, flags)
    (ch,) = doc["channels"]
    assert ch["samples"] == 1000 and ch["dt"] == 1 and ch["estimator"] == estimator
    assert ch["tau"] == [1.0, 10.0, 100.0]
    return [math.sqrt(v) for v in ch["avar"]]


def test_sp1065_table31_oadev(tmp_path):
    assert table31("OADEV") == TABLE31_OADEV  # the repository's transcription agrees
    got = deviations_of_the_test_set(tmp_path, "oavar")
    for tau, g, want in zip((1, 10, 100), got, TABLE31_OADEV):
        assert abs(g / want - 1) < 5e-7, f"OADEV at tau {tau}: {g:.7e} vs SP 1065 {want:.7e}"


@pytest.mark.parametrize("estimator,stat", [("avar", "ADEV"), ("mvar", "MDEV"), ("hvar", "HDEV"),
                                            ("ohvar", "OHDEV"), ("totvar", "TOTDEV")])
def test_sp1065_table31_other_deviations(tmp_path, estimator, stat):
    want = table31(stat)
    got = deviations_of_the_test_set(tmp_path, estimator)
    for tau, g, w in zip((1, 10, 100), got, want):
        assert abs(g / w - 1) < 5e-7, f"{stat} at tau {tau}: {g:.7e} vs SP 1065 {w:.7e}"
