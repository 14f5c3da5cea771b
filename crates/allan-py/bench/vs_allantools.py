"""Speed of allan_studio against AllanTools in the same process, on the same samples.

    python3 crates/allan-py/bench/vs_allantools.py [--samples 2700000] [--repeat 5]

Cases: one channel on the octave grid (the README's figure), 100 log-spaced taus asked
(91 distinct factors m at 2.7 M samples), and eight channels; each the best of --repeat
runs (wall time). The octave and log-spaced curves are checked equal (1e-12) first.
"""

import argparse
import os
import platform
import time

import allantools
import numpy as np

import allan_studio


def best(f, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=2_700_000)
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    rate = 250.0
    g = np.random.default_rng(1)
    x = 0.2 + 0.01 * g.normal(size=a.samples) + 1e-6 * np.cumsum(g.normal(size=a.samples))
    channels = [x + 0.001 * g.normal(size=a.samples) for _ in range(8)]
    log_m = np.unique(np.logspace(0, np.log10(a.samples / 3), 100).astype(int))

    # Equal first (AllanTools' octave grid stops where the estimator has terms).
    for grid, taus_s in (("octave", "octave"), ([int(m) for m in log_m], log_m / rate)):
        taus, devs, _, _ = allantools.oadev(x, rate=rate, data_type="freq", taus=taus_s)
        ours = allan_studio.allan_variance(x, 1 / rate, taus=grid, input="rate")
        theirs = dict(zip(np.rint(taus * rate).astype(int), devs**2))
        common = [(m, v) for m, v in zip(ours.m.astype(int), ours.avar) if m in theirs]
        assert len(common) >= len(ours) - 1, (len(common), len(ours))
        worst = max(abs(v / theirs[m] - 1) for m, v in common)
        assert worst < 1e-12, worst

    cases = [
        ("1 channel, octave",
         lambda: allantools.oadev(x, rate=rate, data_type="freq", taus="octave"),
         lambda: allan_studio.allan_variance(x, 1 / rate, taus="octave", input="rate")),
        (f"1 channel, {len(log_m)} log-spaced taus",
         lambda: allantools.oadev(x, rate=rate, data_type="freq", taus=log_m / rate),
         lambda: allan_studio.allan_variance(x, 1 / rate, taus=[int(m) for m in log_m], input="rate")),
        ("8 channels, octave",
         lambda: [allantools.oadev(c, rate=rate, data_type="freq", taus="octave") for c in channels],
         lambda: [allan_studio.allan_variance(c, 1 / rate, taus="octave", input="rate") for c in channels]),
        ("1 channel, octave, with the MPO fit",
         None,
         lambda: allan_studio.fit(allan_studio.allan_variance(x, 1 / rate, input="rate"))),
    ]
    print(f"{a.samples} samples, {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"AllanTools {allantools.__version__}, NumPy {np.__version__}; best of {a.repeat}")
    print(f"{'case':42} {'AllanTools':>11} {'allan_studio':>13} {'ratio':>7}")
    for name, peer, mine in cases:
        t_mine = best(mine, a.repeat)
        if peer is None:
            print(f"{name:42} {'':>11} {t_mine * 1e3:10.1f} ms")
            continue
        t_peer = best(peer, a.repeat)
        print(f"{name:42} {t_peer * 1e3:8.1f} ms {t_mine * 1e3:10.1f} ms {t_peer / t_mine:6.1f}x")


if __name__ == "__main__":
    main()
