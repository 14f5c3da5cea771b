#!/usr/bin/env python3
"""Times Allan Studio against its peer on the same file: a 3-hour, 250 Hz, 8-channel run of
integer code increments (2.7 M rows), written here with a fixed seed.

  allan-studio:  the whole `analyze` process (load, octave OAVAR with intervals, MPO fit,
                 all 8 channels, JSON out)
  peer:          pandas.read_csv + allantools.oadev (octave taus) on every column, timed
                 after the imports
  report:        `report` of a unit of two such runs (the second with another seed), MPO and
                 LS with the bootstrap's 40 refits per fit (the README's 1 s target)

Usage: python3 scripts/compare_allantools.py [target/release/allan-studio]
Needs: pip install numpy pandas allantools
"""
import os, subprocess, sys, tempfile, time

import numpy as np

ROWS, COLS, DT = 2_700_000, 8, 0.004


def write_run(path, seed=2026):
    rng = np.random.default_rng(seed)
    data = rng.integers(-300, 301, size=(ROWS, COLS))
    header = ",".join(f"ch{i + 1}" for i in range(COLS))
    np.savetxt(path, data, fmt="%d", delimiter=",", header=header, comments="")


def main():
    binary = sys.argv[1] if len(sys.argv) > 1 else "target/release/allan-studio"
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "run.csv")
        write_run(path)
        size = os.path.getsize(path) / 1e6
        best = min(
            _time(lambda: subprocess.run([binary, "analyze", "--dt", str(DT), "--format", "json", path],
                                         check=True, stdout=subprocess.DEVNULL))
            for _ in range(3))
        write_run(os.path.join(d, "run2.csv"), seed=2027)
        unit = os.path.join(d, "unit.toml")
        with open(unit, "w") as f:
            f.write(f'name = "two 3-hour runs"\ndt = {DT}\nruns = ["run.csv", "run2.csv"]\n')
            for i in range(COLS):
                f.write(f'[[channel]]\nname = "ch{i + 1}"\nkind = "gyro"\ncolumn = "ch{i + 1}"\nscale = 1e-6\n')
        report = min(
            _time(lambda: subprocess.run([binary, "report", unit], check=True, stdout=subprocess.DEVNULL))
            for _ in range(3))
        import pandas as pd
        import allantools
        t0 = time.perf_counter()
        frame = pd.read_csv(path)
        t_read = time.perf_counter() - t0
        for col in frame.columns:
            allantools.oadev(frame[col].to_numpy(dtype=float) / DT, rate=1 / DT, data_type="freq", taus="octave")
        t_peer = time.perf_counter() - t0
    print(f"file: {ROWS} rows x {COLS} columns, {size:.0f} MB")
    print(f"allan-studio analyze (whole process, best of 3): {best:.2f} s")
    print(f"pandas.read_csv {t_read:.2f} s + allantools.oadev x {COLS}: {t_peer:.2f} s in all")
    print(f"ratio peer / allan-studio: {t_peer / best:.1f}")
    print(f"allan-studio report of two such runs, bootstrap 40 (best of 3): {report:.2f} s")


def _time(f):
    t0 = time.perf_counter()
    f()
    return time.perf_counter() - t0


if __name__ == "__main__":
    main()
