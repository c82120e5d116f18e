#!/usr/bin/env python3
"""The fleet command end to end, as a one-shot user meets it: a fresh process per sample.

Measures, in one run on the same files:
  - the process start: `fleet --version` (the launcher alone) and `fleet contour --help` (the
    command module and its libraries), against an empty process (/bin/true);
  - `fleet contour IN -v V -o OUT` for each input format, against its floor: mapping the input
    and touching each page (inflating it for .nii.gz; a .vti's own encoding is not undone) plus
    writing the bytes fleet wrote to a new file renamed onto the old, done here in the same run.
    The ratio is (contour - command start) / floor.
Each figure is the median of --reps runs; peak memory is the largest child's maximum RSS.

usage: python3 bench/cli_end_to_end.py [--fleet build/release/src/cli/fleet] [--size 256]
       [--field gyroid] [--value 0.3] [--reps 9] [--threads 2] [--out ply]
"""
import argparse
import gzip
import mmap
import os
import statistics
import subprocess
import tempfile
import time

p = argparse.ArgumentParser()
p.add_argument("--fleet", default="build/release/src/cli/fleet")
p.add_argument("--field", default="gyroid")
p.add_argument("--size", type=int, default=256)
p.add_argument("--type", default="float32")
p.add_argument("--value", default="0.3")
p.add_argument("--reps", type=int, default=9)
p.add_argument("--threads", type=int, default=2)
p.add_argument("--out", default="ply", help="output format (suffix)")
p.add_argument("--formats", default="raw,nii,vti,nii.gz")
a = p.parse_args()


def run(args):
    """Wall seconds and peak RSS (MiB) of one fleet process."""
    t = time.perf_counter()
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t
    err = proc.stderr.read().decode()
    proc.stderr.close()
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode != 0:
        raise SystemExit(f"{' '.join(args)}: exit {proc.returncode}\n{err}")
    return wall, usage.ru_maxrss / 1024.0


def median_run(args):
    runs = [run(args) for _ in range(a.reps)]
    return statistics.median(r[0] for r in runs) * 1e3, max(r[1] for r in runs)


def floor_ms(src, inflate, out_bytes, dst):
    """Median ms of the least a reader and a writer do: map src and touch each of its pages
    (inflate it for .gz), then write out_bytes to a new file renamed onto dst, as fleet does."""
    times = []
    for _ in range(a.reps):
        t = time.perf_counter()
        with open(src, "rb") as f, mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ) as m:
            view = memoryview(m)
            touched = bytes(view[::mmap.PAGESIZE])  # one byte a page
            if inflate:
                touched = gzip.decompress(view)
            view.release()
        tmp = dst + ".tmp"
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        with memoryview(out_bytes) as rest:
            while rest:
                rest = rest[os.write(fd, rest):]
        os.close(fd)
        os.rename(tmp, dst)
        times.append(time.perf_counter() - t)
        del touched
    return statistics.median(times) * 1e3


fleet = os.path.abspath(a.fleet)
with tempfile.TemporaryDirectory() as d:
    true_ms = median_run(["/bin/true"])[0]
    version_ms = median_run([fleet, "--version"])[0]
    start_ms = median_run([fleet, "contour", "--help"])[0]
    print(f"{a.field} {a.size}^3 {a.type}, iso {a.value}, {a.threads} thread(s), output "
          f".{a.out}, median of {a.reps} fresh processes")
    print(f"start: empty process {true_ms:.1f} ms; fleet --version {version_ms:.1f} ms; "
          f"fleet contour --help (command start) {start_ms:.1f} ms")
    print(f"{'input':8} {'size MiB':>8} {'contour ms':>10} {'- start':>8} {'floor ms':>9} "
          f"{'ratio':>6} {'peak MiB':>9}")
    for ext in a.formats.split(","):
        src = os.path.join(d, "in." + ext)
        subprocess.run([fleet, "gen", a.field, "--size", str(a.size), "--type", a.type, "-o", src],
                       check=True, capture_output=True)
        out = os.path.join(d, "out." + a.out)
        args = [fleet, "contour", src, "-v", a.value, "--threads", str(a.threads), "-o", out]
        total, peak = median_run(args)
        with open(out, "rb") as f:
            out_bytes = f.read()
        floor = floor_ms(src, ext.endswith(".gz"), out_bytes, os.path.join(d, "floor." + a.out))
        net = total - start_ms
        print(f".{ext:7} {os.path.getsize(src) / 2**20:8.1f} {total:10.1f} {net:8.1f} "
              f"{floor:9.1f} {net / floor:6.2f} {peak:9.0f}")
        os.remove(src)
