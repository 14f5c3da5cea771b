#!/usr/bin/env python3
"""Write a simulated IMU recording at real-time pace, as a logger would, to try `--follow`.

The whole run is first made by the project's own simulator (`allan-studio simulate`, so the
truth N, B, K is known), then copied to OUT at the pace: the header first, then row i at wall
time start + i/(RATE*SPEED). It writes a burst every 0.2 s (flushed, as loggers do), each cut
at an arbitrary byte inside its last line, so the follower sees half-written lines whose rest
comes in the next burst. With --binary, OUT gets raw little-endian f64 records of the channels
only (no time column, no header), cut the same way. Ctrl+C stops it cleanly.

Example (a 3 min run, 100 Hz, one minute of data each second), then in another terminal:
    python3 scripts/record.py /tmp/rec.csv --hours 0.05 --speed 60
    allan-studio analyze /tmp/rec.csv --input rate --follow --format jsonl
Standard library only (Python 3.11).
"""
import argparse, os, random, shlex, struct, subprocess, sys, tempfile, time
from pathlib import Path

BURST = 0.2  # s between writes
DEFAULT_STUDIO = Path(__file__).resolve().parent.parent / "target" / "release" / "allan-studio"


def say(*parts):
    print(*parts, file=sys.stderr, flush=True)


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("out", metavar="OUT.csv", help="the recording to write")
    p.add_argument("--rate", type=float, default=100.0, help="sample rate (Hz)")
    p.add_argument("--hours", type=float, default=3.0, help="length of the run (h of data)")
    p.add_argument("--speed", type=float, default=1.0, help="data seconds per wall second")
    p.add_argument("--channels", type=int, default=3, help="channels (gx gy gz, then c4 ...)")
    p.add_argument("--n", type=float, default=1e-3, help="white noise N (u/sqrt(s))")
    p.add_argument("--b", type=float, default=1e-4, help="bias instability B (u/s)")
    p.add_argument("--k", type=float, default=1e-5, help="rate random walk K (u/s^1.5)")
    p.add_argument("--bias", type=float, default=0.0, help="constant rate (u/s)")
    p.add_argument("--seed", type=int, default=1, help="seed of the simulator and the cuts")
    p.add_argument("--binary", action="store_true", help="raw f64le records, no time/header")
    p.add_argument("--studio", type=Path, default=DEFAULT_STUDIO, help="allan-studio binary")
    a = p.parse_args()
    for name in ("rate", "hours", "speed"):
        if not getattr(a, name) > 0:  # also refuses nan
            p.error(f"--{name} must be > 0 (got {getattr(a, name)})")
    if a.channels < 1:
        p.error(f"--channels must be >= 1 (got {a.channels})")
    if not (a.studio.is_file() and os.access(a.studio, os.X_OK)):
        p.error(f"simulator binary not found: {a.studio} (build it with `cargo build "
                "--release`, or give --studio PATH)")
    a.samples = round(a.rate * a.hours * 3600)
    if a.samples < 2:
        p.error("the run has fewer than 2 samples: raise --rate or --hours")
    return a


def simulate(a, names, tmp):
    cmd = [str(a.studio), "simulate", "--dt", repr(1 / a.rate), "--samples", str(a.samples),
           "--time", "--rate", "--seed", str(a.seed), "-o", tmp]
    for name in names:
        cmd += ["--channel", f"{name}:n={a.n!r},b={a.b!r},k={a.k!r},bias={a.bias!r}"]
    if subprocess.run(cmd).returncode != 0:
        say("record.py: the simulator failed:", shlex.join(cmd))
        sys.exit(1)


def replay(a, src, out, count):
    """Copy the run to `out` at the pace; count[0] whole rows and count[1] bytes written."""
    rng = random.Random(a.seed)
    pack = struct.Struct(f"<{a.channels}d").pack
    header = src.readline()
    if not a.binary:
        out.write(header.encode()); out.flush(); count[1] = len(header)
    sent, pending, last = 0, bytearray(), 0  # last: length of the last whole row queued
    start, per_s, tick = time.monotonic(), a.rate * a.speed, 0
    while sent < a.samples or pending:
        due = min(a.samples, int((time.monotonic() - start) * per_s) + 1)
        for _ in range(due - sent):
            line = src.readline()
            row = pack(*map(float, line.split(",")[1:])) if a.binary else line.encode()
            pending += row; last = len(row)
        sent = due
        # Hold back a random part (1 byte .. all but 1) of the last row, unless all is due.
        keep = rng.randint(1, last - 1) if sent < a.samples and pending and last > 1 else 0
        cut = len(pending) - keep
        if cut > 0:
            chunk = bytes(pending[:cut]); del pending[:cut]
            out.write(chunk); out.flush(); count[1] += cut
            count[0] = count[1] // (8 * a.channels) if a.binary else count[0] + chunk.count(b"\n")
        if sent < a.samples or pending:
            tick += 1
            time.sleep(max(0.0, start + tick * BURST - time.monotonic()))


def main():
    a = parse_args()
    names = (["gx", "gy", "gz"] + [f"c{i}" for i in range(4, a.channels + 1)])[:a.channels]
    fd, tmp = tempfile.mkstemp(prefix="record_", suffix=".csv"); os.close(fd)
    try:
        simulate(a, names, tmp)
        data_s = a.samples / a.rate
        say(f"truth (rate samples, unit u/s; every channel {', '.join(names)}): "
            f"N = {a.n:g} u/sqrt(s), B = {a.b:g} u/s, K = {a.k:g} u/s^1.5, bias = {a.bias:g} u/s")
        say(f"length: {a.samples} rows at {a.rate:g} Hz = {data_s:g} s of data "
            f"({data_s / 3600:g} h); pace x{a.speed:g}: about {data_s / a.speed:.1f} s of "
            f"wall time, a burst every {BURST} s cut mid-line")
        follow = [str(a.studio), "analyze", a.out, "--input", "rate", "--follow",
                  "--format", "jsonl"]
        if a.binary:
            follow += ["--binary", f"f64le:{a.channels}:0", "--dt", f"{1 / a.rate:.12g}"]
        say("follow it with:", shlex.join(follow))
        count = [0, 0]  # whole rows, bytes
        try:
            with open(tmp) as src, open(a.out, "wb") as out:
                replay(a, src, out, count)
        except KeyboardInterrupt:
            say(f"\nrecord.py: stopped by Ctrl+C after {count[0]} of {a.samples} rows")
        say(f"record.py: wrote {count[0]} rows ({count[1]} bytes) to {a.out}")
    except KeyboardInterrupt:
        say("\nrecord.py: stopped by Ctrl+C")
    finally:
        try:
            os.remove(tmp)
        except OSError:
            pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
