"""ROS bags read: the samples equal the CSV written beside them by the program that wrote
the bags (scripts/make_bags.py, with the `rosbags` package), and their analysis is the
CLI's."""

import csv

import numpy as np
import pytest

import allan_studio
from conftest import BAGS

BAG_FILES = ["imu.bag", "imu_db3", "imu_mcap", "imu_lz4.mcap", "imu_zstd.mcap"]


def csv_columns():
    with open(BAGS / "imu.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], np.array(rows[1:], dtype=float)
    return header, body


@pytest.mark.parametrize("name", BAG_FILES)
def test_bag_samples_are_those_written(name):
    header, body = csv_columns()
    rec = allan_studio.read(BAGS / name)
    assert rec.names == header[1:] == ["gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z"]
    for i, channel in enumerate(rec.names, start=1):
        np.testing.assert_array_equal(rec[channel], body[:, i])
        assert rec[channel].dtype == np.float64
    assert rec.units == {n: ("rad/s" if n.startswith("gyro") else "m/s^2") for n in rec.names}
    # The CSV's float seconds near 1.7e9 s hold the bag's nanosecond stamps to 2.4e-7 s.
    stamps = body[:, 0]
    assert rec.dt == pytest.approx((stamps[-1] - stamps[0]) / (len(stamps) - 1), rel=1e-6)
    assert rec.topic == "/imu0"


@pytest.mark.parametrize("name", ["imu.bag", "imu_db3"])
def test_bag_analysis_from_read_samples_is_the_cli(name):
    """The curve of read() samples equals the curve analyze() (= the CLI) gives the bag."""
    rec = allan_studio.read(BAGS / name)
    for channel in allan_studio.analyze(BAGS / name):
        curve = allan_studio.allan_variance(rec[channel["name"]], rec.dt, input="rate")
        assert channel["dt"] == rec.dt
        assert channel["samples"] == len(rec[channel["name"]])
        assert list(curve.avar) == channel["avar"]


def test_a_bag_with_a_dropped_message_says_so():
    rec = allan_studio.read(BAGS / "imu_gaps.bag", ignore_gaps=True)
    assert rec.notes, "the repeated stamp and dropped message are noted"
