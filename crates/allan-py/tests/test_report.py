"""report() and figure() of a unit: the same files `allan-studio report` writes (they go
through one function, allan_report::unit_report), and clear errors."""

import json
import struct
import subprocess

import pytest

import allan_studio as a
from conftest import SAMPLES, cli_binary

UNIT = SAMPLES / "bins" / "unit.toml"


def cli_bytes(*args: str) -> bytes:
    out = subprocess.run([str(cli_binary()), "report", str(UNIT), *args], capture_output=True, check=False)
    assert out.returncode == 0, out.stderr.decode()
    return out.stdout


@pytest.mark.parametrize(
    "fmt, layout",
    [("md", "paper"), ("csv", "long"), ("json", "paper"), ("html", "paper")],
)
def test_report_equals_the_cli(fmt, layout):
    text = a.report(UNIT, fmt, layout=layout, bootstrap=0, terms="QNBK")
    assert text.encode() == cli_bytes("--format", fmt, "--layout", layout, "--bootstrap", "0", "--terms", "QNBK")


def test_report_json_carries_the_unit():
    doc = json.loads(a.report(UNIT, "json", bootstrap=0))
    channels = {e["channel"] for e in doc["entries"]}
    assert len(doc["runs"]) == 2 and len(channels) == 8
    # Every N of the MPO column is a positive number in its report unit.
    ns = [e for e in doc["entries"] if e["term"] == "N" and e["method"] == "mpo"]
    assert len(ns) == 8 and all(e["mean"] > 0 and e["unit"] for e in ns)


def test_figure_svg_equals_the_cli():
    svg = a.figure(UNIT, "svg", channels=["FOG1"], residuals=False, bootstrap=0)
    assert svg.startswith("<svg") and "<metadata>" in svg
    assert svg.encode() == cli_bytes("--format", "svg", "--channel", "FOG1", "--no-residuals", "--bootstrap", "0")


def test_figure_png_has_the_size_asked():
    png = a.figure(UNIT, "png", channels=["MA1", "FOG1"], width_mm=100.0, height_mm=50.8, dpi=100.0, bootstrap=0)
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = struct.unpack(">II", png[16:24])
    assert (width, height) == (round(100 / 25.4 * 100), 200)
    assert png == cli_bytes(
        "--format", "png", "--channel", "MA1", "--channel", "FOG1",
        "--width-mm", "100", "--height-mm", "50.8", "--dpi", "100", "--bootstrap", "0",
    )


def test_report_errors_are_clear(tmp_path):
    with pytest.raises(ValueError, match="format=\"svgz\": one of md, csv, json, html, svg, png"):
        a.report(UNIT, "svgz")
    with pytest.raises(ValueError, match="figure\\(\\) writes SVG and PNG"):
        a.report(UNIT, "svg")
    with pytest.raises(ValueError, match="report\\(\\) writes tables"):
        a.figure(UNIT, "md")
    with pytest.raises(ValueError, match="dpi=0"):
        a.figure(UNIT, "png", dpi=0.0)
    with pytest.raises(a.DataError, match="no channel GYRO9 in .*: it has MA1"):
        a.figure(UNIT, channels=["GYRO9"])
    missing = tmp_path / "absent.toml"
    with pytest.raises(a.DataError, match="absent.toml"):
        a.report(missing)
