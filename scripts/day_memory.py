#!/usr/bin/env python3
"""Peak memory and time of `analyze` on long recordings, to extrapolate to a day at 1 kHz.

Writes seeded 6-channel raw binary recordings (f32, little-endian, interleaved: a 1 kHz IMU
log of rates) of 2^23, 2^24 and 2^25 samples per channel, runs the whole `analyze` on each
(octave taus, intervals, MPO, JSON) under /usr/bin/time, and prints the wall time and the
peak resident memory against the samples' size as f64 (8 bytes x samples x channels), then
the linear extrapolation to 24 h at 1 kHz (86.4 M samples per channel).

Usage: python3 scripts/day_memory.py [target/release/allan-studio] [max power of 2 | day]
("day" runs the whole 24 h recording itself: a 2.1 GB file, about 4 GiB of memory.)
Needs: numpy; /usr/bin/time (GNU time, Debian package `time`).
"""
import os, re, subprocess, sys, tempfile

import numpy as np

CHANNELS, DT = 6, 0.001
DAY = 86_400_000  # samples per channel in 24 h at 1 kHz


def write_run(path, n):
    rng = np.random.default_rng(2026)
    with open(path, "wb") as f:
        for start in range(0, n, 1 << 22):
            k = min(1 << 22, n - start)
            # White rate noise plus a bias per channel (what a static IMU shows).
            block = rng.standard_normal((k, CHANNELS), dtype=np.float32) * 1e-3 + 0.01
            f.write(block.astype("<f4").tobytes())


def measure(binary, path):
    out = subprocess.run(
        ["/usr/bin/time", "-f", "%e %M", binary, "analyze", "--binary", f"f32le:{CHANNELS}",
         "--input", "rate", "--dt", str(DT), "--format", "json", path],
        check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    wall, peak_kb = re.findall(r"^([\d.]+) (\d+)$", out.stderr, re.M)[-1]
    return float(wall), int(peak_kb) * 1024


def main():
    binary = sys.argv[1] if len(sys.argv) > 1 else "target/release/allan-studio"
    if len(sys.argv) > 2 and sys.argv[2] == "day":
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "imu_day.bin")
            write_run(path, DAY)
            wall, peak = measure(binary, path)
        f64 = 8 * DAY * CHANNELS
        print(f"24 h at 1 kHz, {CHANNELS} channels: {wall:.1f} s, peak RSS {peak / 2**30:.2f} GiB"
              f" = {peak / f64:.3f} x the f64 size ({f64 / 2**30:.2f} GiB)")
        return
    top = int(sys.argv[2]) if len(sys.argv) > 2 else 25
    rows = []
    with tempfile.TemporaryDirectory() as d:
        for p in range(top - 2, top + 1):
            n = 1 << p
            path = os.path.join(d, f"imu_{p}.bin")
            write_run(path, n)
            wall, peak = measure(binary, path)
            os.remove(path)
            f64 = 8 * n * CHANNELS
            rows.append((n, wall, peak, f64))
            print(f"2^{p} samples x {CHANNELS} channels: {wall:.2f} s, peak RSS {peak / 2**30:.2f} GiB"
                  f" = {peak / f64:.2f} x the f64 size ({f64 / 2**30:.2f} GiB)")
    (n0, w0, m0, _), (n1, w1, m1, _) = rows[0], rows[-1]
    per_sample_s = (w1 - w0) / (n1 - n0)
    per_sample_b = (m1 - m0) / (n1 - n0)
    print(f"time per sample and channel set: {per_sample_s * 1e9:.1f} ns; memory {per_sample_b:.1f} bytes"
          f" ({per_sample_b / (8 * CHANNELS):.2f} x f64)")
    day_s = w1 + per_sample_s * (DAY - n1)
    day_b = m1 + per_sample_b * (DAY - n1)
    print(f"24 h at 1 kHz (extrapolated): {day_s:.0f} s, peak {day_b / 2**30:.1f} GiB"
          f" ({day_b / (8 * CHANNELS * DAY):.2f} x its f64 size)")
    fits = (16 * 2**30 - (m1 - per_sample_b * n1)) / per_sample_b
    print(f"largest in 16 GiB: {fits / 1e6:.0f} M samples per channel ({fits * DT / 3600:.0f} h at 1 kHz)")


if __name__ == "__main__":
    main()
