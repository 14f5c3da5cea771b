"""Bad arguments raise ValueError, bad files DataError (an OSError) with the engine's
message naming the file and line; the interpreter survives hard files."""

import errno
import gzip
import pathlib
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import allan_studio
from allan_studio import DataError
from conftest import BAGS, ROOT, SAMPLES

X = np.random.default_rng(3).normal(size=4096)
FOG = SAMPLES / "fog_x.csv"


def test_data_error_is_an_os_error():
    assert issubclass(DataError, OSError)


@pytest.mark.parametrize("kwargs,words", [
    (dict(estimator="nope"), "estimator"),
    (dict(input="speed"), "input"),
    (dict(taus="weekly"), "tau grid"),
    (dict(taus=[0.5]), "taus"),
    (dict(unit="furlong/s"), "unit"),
    (dict(confidence=1.5), "confidence"),
])
def test_bad_curve_arguments(kwargs, words):
    with pytest.raises(ValueError, match=words):
        allan_studio.allan_variance(X, 0.01, **kwargs)


def test_bad_samples_name_the_index():
    y = X.copy()
    y[1234] = np.nan
    with pytest.raises(ValueError, match="1234"):
        allan_studio.allan_variance(y, 0.01, input="rate")
    with pytest.raises(ValueError, match="dt|interval"):
        allan_studio.allan_variance(X, -1.0, input="rate")
    with pytest.raises(ValueError, match="single sample"):
        allan_studio.allan_variance(X[:1], 0.01, input="rate")
    with pytest.raises(ValueError, match="one-dimensional"):
        allan_studio.allan_variance(np.ones((3, 3)), 0.01, input="rate")
    with pytest.raises(ValueError, match="dtype"):
        allan_studio.allan_variance(["a", "b", "c"], 0.01, input="rate")


def test_bad_fit_arguments():
    c = allan_studio.allan_variance(X, 0.01, input="rate")
    for kwargs, words in ((dict(method="cubic"), "method"), (dict(terms="XYZ"), "terms"),
                          (dict(max_error=0.0), "max_error"), (dict(tau_min=5.0, tau_max=1.0), "tau range")):
        with pytest.raises(ValueError, match=words):
            allan_studio.fit(c, **kwargs)


def test_complex_and_text_samples_are_refused():
    for x, words in ((X + 1j, "complex"), (np.array(["1", "2", "3"]), "dtype"), (np.array([1, None, 2]), "object")):
        with pytest.raises(ValueError, match=words):
            allan_studio.allan_variance(x, 0.01, input="rate")


@pytest.mark.parametrize("kwargs,words", [
    (dict(dt=0.004, nonsense=1), "nonsense"),
    (dict(dt=-1.0), "dt"),
    (dict(dt=0.004, estimator="nope"), "nope"),
    (dict(dt=0.004, format="csv"), "format"),
    (dict(dt=0.004, follow=True), "follow"),
    (dict(dt=0.004, columns=[{}]), "columns"),
])
def test_bad_analyze_options(kwargs, words):
    with pytest.raises(ValueError, match=words):
        allan_studio.analyze(FOG, **kwargs)


@pytest.mark.parametrize("kwargs,words", [
    (dict(dt=0.004, tau_min=float("nan")), "tau range"),
    (dict(dt=0.004, tau_min=5.0, tau_max=1.0), "tau range"),
    (dict(dt=0.004, max_error=0.0), "bound"),
    (dict(dt=0.004, scale=0.0), "scale"),
    (dict(dt=0.004, topic="/imu"), "topic"),
    (dict(dt=0.004, taus=[0]), "taus"),
    (dict(dt=0.004, taus=True), "tau"),
])
def test_argument_errors_are_found_before_reading(kwargs, words):
    # A file that does not exist: the argument is refused before it is looked for.
    with pytest.raises(ValueError, match=words):
        allan_studio.analyze(SAMPLES / "no_such_file.csv", **kwargs)


def test_an_empty_list_is_an_option_left_out():
    assert allan_studio.analyze(FOG, dt=0.004, columns=[]) == allan_studio.analyze(FOG, dt=0.004)


@pytest.mark.parametrize("kwargs,words", [
    (dict(dt=-1.0, n=1e-3, samples=100_000), "interval"),
    (dict(dt=0.01, n=-1e-3, samples=100_000), "level of N"),
    (dict(dt=0.01, n=float("nan"), samples=100_000), "level of N"),
    (dict(dt=0.01, n=1e-3, samples=-1), "samples"),
    (dict(dt=0.01, n=1e-3, samples=1000, max_error=-1.0), "bound"),
    (dict(dt=0.01, n=1e-3), "targets"),
    (dict(dt=0.01, n=1e-3, targets={"B": 0.1}), "no level"),
    (dict(dt=0.01, n=1e-3, b=1e-4, targets="B=2"), "between 0 and 1|target"),
])
def test_bad_plans(kwargs, words):
    with pytest.raises(ValueError, match=words):
        allan_studio.plan(**kwargs)


def test_read_takes_reading_options_only():
    with pytest.raises(ValueError, match="estimator"):
        allan_studio.read(FOG, dt=0.004, estimator="mvar")
    with pytest.raises(ValueError, match="one file"):
        allan_studio.read([FOG, FOG], dt=0.004)


def test_a_bad_line_names_file_and_line(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("t,a\n0,1\n0.01,2\n0.02,x3\n0.03,4\n")
    before = bad.read_bytes()
    for call in (allan_studio.read, allan_studio.analyze):
        with pytest.raises(DataError, match=r"bad\.csv.*line 4") as e:
            call(bad)
        assert e.value.path == str(bad) and e.value.errno is None
    assert bad.read_bytes() == before, "an input is never modified"


def test_missing_and_unreadable_files(tmp_path):
    with pytest.raises(DataError, match="nowhere.csv") as e:
        allan_studio.analyze(tmp_path / "nowhere.csv", dt=0.01)
    assert e.value.errno == errno.ENOENT and e.value.path == str(tmp_path / "nowhere.csv")
    assert str(e.value).count("No such file") == 1, str(e.value)
    assert str(e.value) == f"[Errno 2] {tmp_path / 'nowhere.csv'}: No such file or directory (os error 2)"
    with pytest.raises(DataError, match="directory"):
        allan_studio.read(tmp_path)
    with pytest.raises(DataError, match="topic"):
        allan_studio.read(BAGS / "imu.bag", topic="/nope")
    short = tmp_path / "short.csv"
    short.write_text("a\n1\n2\n")
    with pytest.raises(DataError, match="short.csv"):
        allan_studio.analyze(short, dt=0.01)


HARD = textwrap.dedent("""
    import pathlib, sys
    import allan_studio
    ok = failed = 0
    for p in sys.argv[1:]:
        for call, kw in ((allan_studio.read, {"dt": 0.01}), (allan_studio.analyze, {"dt": 0.01})):
            try:
                call(p, **kw)
                ok += 1
            except (allan_studio.DataError, ValueError) as e:
                assert str(e), p
                failed += 1
    print(ok, failed)
""")


def test_the_interpreter_survives_hard_files(tmp_path):
    """The damaged bags, the fuzzers' seeds and hand-made garbage, in a child interpreter:
    a crash there is a failure here, not a dead test run."""
    (tmp_path / "nul.csv").write_bytes(b"a,b\n" + b"\0" * 5000)
    (tmp_path / "long.csv").write_bytes(b"1" * (2 << 20))
    (tmp_path / "cut.csv.gz").write_bytes(gzip.compress(b"a\n" + b"1\n" * 100000)[:300])
    (tmp_path / "junk.bag").write_bytes(b"#ROSBAG V2.0\n" + bytes(range(256)) * 40)
    (tmp_path / "junk.mcap").write_bytes(b"\x89MCAP0\r\n" + bytes(range(256)) * 40)
    (tmp_path / "utf16.csv").write_bytes("a,b\n1,2\n".encode("utf-16"))
    files = sorted(BAGS.glob("damaged*")) + [BAGS / "empty_db3"] + sorted(
        p for p in (ROOT / "fuzz" / "corpus").rglob("*") if p.is_file()) + sorted(tmp_path.iterdir())
    out = subprocess.run([sys.executable, "-c", HARD, *map(str, files)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr[-3000:]
    ok, failed = map(int, out.stdout.split())
    assert ok + failed == 2 * len(files) and failed >= 2 * 11


def test_typos_are_refused_whatever_their_value():
    for value in (None, False, True, 1):
        with pytest.raises(ValueError, match="takes no 'tau_mn'"):
            allan_studio.analyze(FOG, dt=0.004, tau_mn=value)


def test_doubts_are_warnings_and_notes_are_logged(caplog):
    with pytest.warns(allan_studio.AnalysisWarning, match="no input given"):
        allan_studio.analyze(FOG, dt=0.004)
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        allan_studio.analyze(SAMPLES / "imu_rate.csv.gz", input="rate", columns=["gx"])  # nothing to doubt
    short = allan_studio.allan_variance(X[:64], 0.01, input="rate")
    with pytest.warns(allan_studio.AnalysisWarning, match=r"uses \d+ points for 5 terms"):
        allan_studio.fit(short)
    with caplog.at_level("INFO", logger="allan_studio"):
        allan_studio.analyze(SAMPLES / "imu_rate.csv.gz", input="rate", columns=["gx"], trim_start="60s")
    assert any("trim" in r.getMessage() for r in caplog.records), caplog.records


def test_a_two_dimensional_array_names_its_shape():
    with pytest.raises(ValueError, match=r"shape \(1000, 3\).*x\[:, k\]"):
        allan_studio.allan_variance(np.zeros((1000, 3)), 0.01, input="rate")
