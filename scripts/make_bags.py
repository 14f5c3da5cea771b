#!/usr/bin/env python3
"""Test fixtures for the bag readers: the same simulated IMU recording written as a ROS 1 bag,
a ROS 2 SQLite bag and a ROS 2 MCAP bag (by the `rosbags` package, no ROS needed), each with
a second topic of another type, and the samples as CSV (float repr: exact round trip).
Also a ROS 1 bag with one duplicated stamp and one dropped message, one whose header stamps
are zero, and an empty ROS 2 bag.

    pip install rosbags numpy
    python3 scripts/make_bags.py tests/data/bags
    python3 scripts/make_bags.py --big DIR HOURS RATE_HZ   # the speed test's bags, no CSV
"""
import shutil
import sys
from pathlib import Path

import numpy as np
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin, Writer as Writer2
from rosbags.typesys import Stores, get_typestore

OUT = Path(sys.argv[1] if len(sys.argv) > 1 and sys.argv[1] != "--big" else "tests/data/bags")
RATE_HZ = 100.0
COUNT = 400
T0_NS = 1_700_000_000 * 10**9 + 123_456_789
IMU = "/imu0"
OTHER = "/status"

# ROS 2 types for the ROS 2 bags; ROS 1 (Noetic) types for the ROS 1 bag, whose Header has
# the seq field.
STORES = {2: get_typestore(Stores.ROS2_HUMBLE), 1: get_typestore(Stores.ROS1_NOETIC)}


def samples(seed, count):
    """White rate noise (gyro 1e-3 rad/s, accel 1e-2 m/s^2 per sample) on a bias, gravity on z."""
    rng = np.random.default_rng(seed)
    gyro = rng.normal(0.0, 1e-3, (count, 3)) + [0.01, -0.02, 0.005]
    accel = rng.normal(0.0, 1e-2, (count, 3)) + [0.1, -0.05, 9.80665]
    return gyro, accel


def message(ros, stamp_ns, g, a):
    t = STORES[ros].types
    Imu, Header, Quat, Vec3 = (t[k] for k in ["sensor_msgs/msg/Imu", "std_msgs/msg/Header", "geometry_msgs/msg/Quaternion", "geometry_msgs/msg/Vector3"])
    Time = t["builtin_interfaces/msg/Time"]
    stamp = Time(sec=stamp_ns // 10**9, nanosec=stamp_ns % 10**9)
    header = Header(seq=0, stamp=stamp, frame_id="imu") if ros == 1 else Header(stamp=stamp, frame_id="imu")
    zeros = np.zeros(9)
    return Imu(
        header=header,
        orientation=Quat(x=0.0, y=0.0, z=0.0, w=1.0),
        orientation_covariance=np.full(9, -1.0),
        angular_velocity=Vec3(x=g[0], y=g[1], z=g[2]),
        angular_velocity_covariance=zeros,
        linear_acceleration=Vec3(x=a[0], y=a[1], z=a[2]),
        linear_acceleration_covariance=zeros,
    )


def stamps(count, dt_ns):
    return [T0_NS + i * dt_ns for i in range(count)]


def write_csv(path, ts, gyro, accel):
    with open(path, "w") as f:
        f.write("time,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z\n")
        for t, g, a in zip(ts, gyro, accel):
            f.write(",".join([repr(t / 1e9)] + [repr(float(v)) for v in (*g, *a)]) + "\n")


def text(ros, data):
    return STORES[ros].types["std_msgs/msg/String"](data=data)


def fill(w, ros, ts, gyro, accel, stamped=True):
    """The Imu messages (recorded 2 ms after their stamp, as a driver would; the stamps zero
    unless `stamped`) and a status string every 100 of them, serialised for ROS `ros` (1 or
    2), into the open writer `w`."""
    store = STORES[ros]
    serialize = store.serialize_ros1 if ros == 1 else store.serialize_cdr
    imu = w.add_connection(IMU, "sensor_msgs/msg/Imu", typestore=store)
    other = w.add_connection(OTHER, "std_msgs/msg/String", typestore=store)
    for i, (t, g, a) in enumerate(zip(ts, gyro, accel)):
        body = message(ros, t if stamped else 0, g, a)
        w.write(imu, t + 2_000_000, serialize(body, "sensor_msgs/msg/Imu"))
        if i % 100 == 0:
            w.write(other, t + 3_000_000, serialize(text(ros, f"ok {i}"), "std_msgs/msg/String"))


def write_ros1(path, ts, gyro, accel, compression=None, stamped=True):
    path.unlink(missing_ok=True)
    w = Writer1(path)
    if compression:
        w.set_compression(compression)
    with w:
        fill(w, 1, ts, gyro, accel, stamped)


def write_ros2(path, ts, gyro, accel, plugin):
    shutil.rmtree(path, ignore_errors=True)
    with Writer2(path, version=8, storage_plugin=plugin) as w:
        fill(w, 2, ts, gyro, accel)


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    dt_ns = int(1e9 / RATE_HZ)
    gyro, accel = samples(7, COUNT)
    ts = stamps(COUNT, dt_ns)
    write_csv(OUT / "imu.csv", ts, gyro, accel)
    write_ros1(OUT / "imu.bag", ts, gyro, accel, compression=Writer1.CompressionFormat.BZ2)
    write_ros2(OUT / "imu_db3", ts, gyro, accel, StoragePlugin.SQLITE3)
    write_ros2(OUT / "imu_mcap", ts, gyro, accel, StoragePlugin.MCAP)
    # 100 messages, the 40th stamp repeated, the 70th message dropped.
    g, a = samples(8, 101)
    t = stamps(101, dt_ns)
    t[40] = t[39]
    keep = [i for i in range(101) if i != 70]
    write_ros1(OUT / "imu_gaps.bag", [t[i] for i in keep], g[keep], a[keep])
    write_ros2(OUT / "empty_db3", [], [], [], StoragePlugin.SQLITE3)
    # 50 messages whose header stamps are all zero (dt from the record times).
    g, a = samples(10, 50)
    write_ros1(OUT / "imu_nostamp.bag", stamps(50, dt_ns), g, a, stamped=False)
    for p in sorted(OUT.rglob("*")):
        if p.is_file():
            print(f"{p} {p.stat().st_size} bytes")


def big(out, hours, rate_hz):
    """One recording of `hours` at `rate_hz` in the three formats (for README's speed figure)."""
    out.mkdir(parents=True, exist_ok=True)
    count = int(hours * 3600 * rate_hz)
    dt_ns = int(round(1e9 / rate_hz))
    gyro, accel = samples(9, count)
    ts = stamps(count, dt_ns)
    write_ros1(out / "big.bag", ts, gyro, accel)
    write_ros2(out / "big_db3", ts, gyro, accel, StoragePlugin.SQLITE3)
    write_ros2(out / "big_mcap", ts, gyro, accel, StoragePlugin.MCAP)
    for p in sorted(out.rglob("*")):
        if p.is_file():
            print(f"{p} {p.stat().st_size} bytes")


if __name__ == "__main__":
    if sys.argv[1:2] == ["--big"]:
        big(Path(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]))
    else:
        main()
