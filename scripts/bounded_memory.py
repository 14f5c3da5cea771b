#!/usr/bin/env python3
"""Peak memory and time of `analyze` on inputs that must not fill the memory (issue 14):
/dev/zero, a FIFO, 64 MiB of zero bytes as text, a 1 GiB-output gzip bomb of zeros, a
1 GiB-output gzip bomb of valid rows (memory capped at 200 MB), 8 MiB of random bytes,
the bomb of zeros as compressed binary samples (capped at 200 MB).
Usage: scripts/bounded_memory.py [target/release/allan-studio]"""
import gzip, os, random, resource, subprocess, sys, tempfile, time

binary = sys.argv[1] if len(sys.argv) > 1 else "target/release/allan-studio"

def bomb(path, pattern, size):
    chunk = (pattern * ((1 << 20) // len(pattern) + 1))[: 1 << 20]
    with gzip.open(path, "wb", compresslevel=9) as f:
        for _ in range(size >> 20):
            f.write(chunk)

def run(label, path, env=None, extra=()):
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    t0 = time.time()
    p = subprocess.run([binary, "analyze", "--dt", "0.01", *extra, path], capture_output=True,
                       env={**os.environ, **(env or {})}, text=True, timeout=120)
    dt = time.time() - t0
    peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    # ru_maxrss of children is the largest so far: cases run from the smallest expected up.
    msg = p.stderr.strip().splitlines()[-1] if p.stderr.strip() else ""
    print(f"| {label} | exit {p.returncode} | {dt:.2f} s | {peak / 1024:.0f} MiB{'' if peak > before else ' (at most)'} | {msg} |")

with tempfile.TemporaryDirectory() as d:
    fifo = os.path.join(d, "pipe")
    os.mkfifo(fifo)
    zeros = os.path.join(d, "zeros.csv")
    with open(zeros, "wb") as f:
        f.write(bytes(64 << 20))
    rnd = os.path.join(d, "image.csv")
    with open(rnd, "wb") as f:
        f.write(random.Random(1).randbytes(8 << 20))
    zbomb = os.path.join(d, "zeros.csv.gz")
    bomb(zbomb, b"\0", 1 << 30)
    rbomb = os.path.join(d, "rows.csv.gz")
    bomb(rbomb, b"0\n", 1 << 30)
    print("| input | result | time | peak RSS | message |\n|---|---|---|---|---|")
    run("/dev/zero", "/dev/zero")
    run("FIFO", fifo)
    run("8 MiB random bytes", rnd)
    run("64 MiB of zero bytes", zeros)
    run(f"gzip bomb of zeros ({os.path.getsize(zbomb) >> 10} KiB -> 1 GiB)", zbomb)
    run(f"gzip bomb of rows ({os.path.getsize(rbomb) >> 10} KiB -> 1 GiB), limit 200 MB", rbomb,
        {"ALLAN_STUDIO_MEMORY_LIMIT": "200000000"})
    codes = os.path.join(d, "codes.bin.gz")
    os.rename(zbomb, codes)
    run(f"gzip bomb of zeros as i16 binary samples ({os.path.getsize(codes) >> 10} KiB -> "
        "1 GiB), limit 200 MB", codes, {"ALLAN_STUDIO_MEMORY_LIMIT": "200000000"},
        ("--binary", "i16le:1"))
