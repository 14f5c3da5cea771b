"""Bad arguments raise ValueError, bad files DataError (an OSError) with the engine's
message naming the file and line; the interpreter survives hard files."""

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
        allan_studio.allan_variance(y, 0.01)
    with pytest.raises(ValueError, match="dt|interval"):
        allan_studio.allan_variance(X, -1.0)
    with pytest.raises(ValueError, match="single sample"):
        allan_studio.allan_variance(X[:1], 0.01)
    with pytest.raises(ValueError, match="one-dimensional"):
        allan_studio.allan_variance(np.ones((3, 3)), 0.01)
    with pytest.raises(ValueError, match="one-dimensional"):
        allan_studio.allan_variance(["a", "b", "c"], 0.01)


def test_bad_fit_arguments():
    c = allan_studio.allan_variance(X, 0.01)
    for kwargs in (dict(method="cubic"), dict(terms="XYZ"), dict(max_error=0.0), dict(tau_min=5.0, tau_max=1.0)):
        with pytest.raises(ValueError):
            allan_studio.fit(c, **kwargs)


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
        with pytest.raises(DataError, match=r"bad\.csv.*line 4"):
            call(bad)
    assert bad.read_bytes() == before, "an input is never modified"


def test_missing_and_unreadable_files(tmp_path):
    with pytest.raises(DataError, match="nowhere.csv"):
        allan_studio.analyze(tmp_path / "nowhere.csv", dt=0.01)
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
