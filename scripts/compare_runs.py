#!/usr/bin/env python3
"""Compares two behaviour snapshots (scripts/behaviour_snapshot.sh) run by run.

For each run folder in both: trajectory.txt, submaps.txt and lost_frames.txt byte for byte, and stats.json key
by key, leaving out the figures that measure time or the process (names with ms, fps, seconds, rss, memory,
timing, ...). Prints one line per run (with its ATE and accepted loops and relocalisations in A and B) and
every difference; exits 1 when any run differs or is missing.

Runs with the back-end are not repeatable bit for bit by default: when the worker's poses arrive depends on
thread timing, so two snapshots of one build differ in them too. Take both snapshots with
pipeline.synchronous_backend (behaviour_snapshot.sh's CONFIG argument) to compare them exactly, or judge
them against the spread of two snapshots of the build before; the --no-backend runs must be identical.
  scripts/compare_runs.py SNAPSHOT_A SNAPSHOT_B
"""
import json
import re
import sys
from pathlib import Path

# Keys whose values are timings or process measurements, not behaviour.
VOLATILE = re.compile(r"(^|_)(ms|fps|s|seconds|time|times|timing|timings|rss|mb|memory|bytes|elapsed|"
                      r"wall|cpu|threads|date|version|command|out|path)(_|$)|_ms_|rss_mb", re.I)
FILES = ["trajectory.txt", "submaps.txt", "lost_frames.txt"]


def diff_json(a, b, path, out):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if VOLATILE.search(k):
                continue
            if k not in a or k not in b:
                out.append(f"{path}/{k}: only in {'B' if k not in a else 'A'}")
            else:
                diff_json(a[k], b[k], f"{path}/{k}", out)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append(f"{path}: {len(a)} against {len(b)} entries")
        for i, (x, y) in enumerate(zip(a, b)):
            diff_json(x, y, f"{path}[{i}]", out)
    elif a != b:
        out.append(f"{path}: {a!r} against {b!r}")


def figures(run):
    try:
        s = json.loads((run / "stats.json").read_text())
    except (OSError, ValueError):
        return "?"
    loops = sum(1 for c in s.get("loops", {}).get("candidates", []) if c.get("accepted"))
    return f"ATE {s.get('ate_rmse', float('nan')):.5f}, {loops} loops, {len(s.get('relocalisations', []))} relocs"


def summary(a, b):
    return f"  (A: {figures(a)}; B: {figures(b)})" if a.is_dir() and b.is_dir() else ""


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    a_root, b_root = Path(sys.argv[1]), Path(sys.argv[2])
    runs = sorted({p.name for p in a_root.iterdir() if p.is_dir()} | {p.name for p in b_root.iterdir() if p.is_dir()})
    bad = 0
    for run in runs:
        a, b = a_root / run, b_root / run
        problems = []
        if not a.is_dir() or not b.is_dir():
            problems.append("missing in " + ("A" if not a.is_dir() else "B"))
        else:
            for f in FILES:
                fa, fb = a / f, b / f
                if fa.exists() != fb.exists():
                    problems.append(f"{f}: only in {'A' if fa.exists() else 'B'}")
                elif fa.exists() and fa.read_bytes() != fb.read_bytes():
                    problems.append(f"{f}: differs")
            try:
                sa = json.loads((a / "stats.json").read_text())
                sb = json.loads((b / "stats.json").read_text())
                diff_json(sa, sb, "stats.json", problems)
            except (OSError, ValueError) as e:
                problems.append(f"stats.json: {e}")
        print(f"{run}: {'identical' if not problems else 'DIFFERS'}{summary(a, b)}")
        for p in problems[:40]:
            print("   ", p)
        bad += bool(problems)
    print(f"{len(runs) - bad} of {len(runs)} runs identical")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
