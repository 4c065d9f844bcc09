#!/usr/bin/env python3
"""Precision-recall of the second look's violation score over the runs of scripts/hard_cases.sh.

  scripts/verification_pr.py FOLDER [FOLDER ...] [--exclude REGEX]

Every loop and relocalisation candidate of every run's stats.json that passed the dense alignment (a) (it has
`scores`) is labelled true or false against the ground truth (`false`, eval::check_match 0.1 m / 5 degrees).
Its score is the worst violation, max(free_space_violation, volume_violation), each the worse of the two
ways; a candidate the target's keyframe did not see (free space unmeasured) fails at every limit, as the
verification fails it. Prints one markdown row: true / false accepted at each limit, then the lowest score of
a false candidate (the first false acceptance) and the candidates closest to it on either side.
"""
import argparse
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from hard_cases_table import rows as runs  # noqa: E402  (the run folders' stats.json, by name)

LIMITS = [0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.075, 0.1, 0.15, 0.2, 0.35]


def candidates(folder, exclude):
    for run, stats in runs(folder, None):
        if exclude and re.search(exclude, run):
            continue
        lists = [stats.get("loops", {}).get("candidates", []), stats.get("relocalisation_candidates") or []]
        for entries in lists:
            for c in entries:
                s = c.get("scores")
                if not s or "false" not in c:
                    continue
                fs, vol = s.get("free_space_violation", -1.0), s.get("volume_violation", -1.0)
                score = float("inf") if fs < 0 else max(fs, vol)
                yield run, bool(c["false"]), score, c


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("folders", nargs="+")
    parser.add_argument("--exclude", default="identical", help="runs to leave out (regex; default: identical)")
    args = parser.parse_args()
    for folder in args.folders:
        if not os.path.isdir(folder):
            raise SystemExit(f"verification_pr: {folder} is not a folder (run scripts/hard_cases.sh first)")
    rows = [r for folder in args.folders for r in candidates(folder, args.exclude)]
    if not rows:
        raise SystemExit("verification_pr: no candidate with scores under " + ", ".join(args.folders))
    true_n = sum(1 for r in rows if not r[1])
    print("| limit | " + " | ".join(f"{l:g}" for l in LIMITS) + " |")
    print("|---|" + "---|" * len(LIMITS))
    cells = []
    for limit in LIMITS:
        t = sum(1 for r in rows if not r[1] and r[2] <= limit)
        f = sum(1 for r in rows if r[1] and r[2] <= limit)
        cells.append(f"{t} / {f}")
    print("| true / false | " + " | ".join(cells) + " |")
    false_scores = sorted((r for r in rows if r[1]), key=lambda r: r[2])
    print(f"\n{true_n} true and {len(rows) - true_n} false candidates.")
    if false_scores:
        run, _, score, c = false_scores[0]
        print(f"First false acceptance at {score:.3f}: {run}, {c.get('error_m', -1):.3f} m / "
              f"{c.get('error_deg', -1):.1f} deg off")
        above = sorted((r for r in rows if not r[1] and r[2] >= score), key=lambda r: r[2])[:3]
        below = sorted((r for r in rows if not r[1] and r[2] < score), key=lambda r: -r[2])[:3]
        for name, group in (("true just below", below), ("true at or above", above)):
            print(f"{name}: " + ", ".join(f"{r[0]} {r[2]:.3f}" for r in group))


if __name__ == "__main__":
    main()
