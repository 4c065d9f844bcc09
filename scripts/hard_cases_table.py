#!/usr/bin/env python3
"""Tabulates the loop and relocalisation decisions of the runs under a folder (scripts/hard_cases.sh).
   hard_cases_table.py FOLDER [RUN ...]     (RUN: the run folders to show; default all under FOLDER)

For each run folder holding a stats.json: the tracked fraction, ATE, and every decision counted against the
ground truth that `fdslam run` wrote into stats.json (`false`: eval::check_match, 0.1 m / 5 degrees):
  loops  acc T/F  accepted loop candidates whose pose was right / wrong;
         rej T    rejected candidates whose pose estimate was right (a loop missed at verification);
         avail    sub-map pairs among the candidates whose keyframes are truly within 0.5 m and 30 degrees
                  (the tracker's reach) or accepted right, with recall = pairs accepted right / avail;
  reloc  acc T/F  relocalisations (accepted) right / wrong; cand F: relocalisation candidates rejected
                  but wrong, shown to see what verification stopped; refused T/F: verified relocalisations
                  refused as jumps the camera could not have made while lost, right / wrong.
Exit status 1 when any accepted loop or relocalisation was false."""
import json
import math
import os
import sys


def rows(folder, names):
    for name in sorted(names or os.listdir(folder)):
        path = os.path.join(folder, name, "stats.json")
        if os.path.isfile(path):
            with open(path) as f:
                yield name, json.load(f)


def near(c):
    return c.get("gt_distance_m", math.inf) <= 0.5 and c.get("gt_angle_deg", math.inf) <= 30.0


def loop_counts(stats):
    cands = stats.get("loops", {}).get("candidates", [])
    acc_t = sum(1 for c in cands if c.get("accepted") and "false" in c and not c["false"])
    acc_f = sum(1 for c in cands if c.get("accepted") and c.get("false"))
    rej_t = sum(1 for c in cands if not c.get("accepted") and "false" in c and not c["false"])
    avail = {(c["submap"], c["target_submap"]) for c in cands if near(c)}
    got = {(c["submap"], c["target_submap"]) for c in cands
           if c.get("accepted") and "false" in c and not c["false"]}
    avail |= got  # a true loop accepted farther than that was available too
    return acc_t, acc_f, rej_t, len(avail), len(got)


def reloc_counts(stats):
    rel = stats.get("relocalisations", [])
    acc_t = sum(1 for r in rel if "false" in r and not r["false"])
    acc_f = sum(1 for r in rel if r.get("false"))
    cand_f = sum(1 for c in stats.get("relocalisation_candidates", [])
                 if not c.get("accepted", True) and c.get("false"))
    refused = stats.get("refused_relocalisations", [])
    ref_t = sum(1 for r in refused if "false" in r and not r["false"])
    ref_f = sum(1 for r in refused if r.get("false"))
    return acc_t, acc_f, cand_f, ref_t, ref_f


def main():
    folder = sys.argv[1] if len(sys.argv) > 1 else "out/hard/defaults"
    names = sys.argv[2:]  # the runs to show (default: every run folder there)
    print("| run | tracked | ATE (m) | loops acc T / F | loops rej T | avail | recall | relocs acc T / F |"
          " reloc cand rej F | relocs refused T / F | verify ms |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    total = [0] * 10
    for name, s in rows(folder, names):
        lt, lf, lr, av, got = loop_counts(s)
        rt, rf, rcf, xt, xf = reloc_counts(s)
        ate = s.get("ate_rmse")
        ate_text = f"{ate:.4f}" if ate is not None else "-"
        recall = f"{got / av:.2f}" if av else "-"
        ms = s.get("loops", {}).get("median_verify_ms")
        ms_text = f"{ms:.0f}" if ms else "-"
        print(f"| {name} | {s.get('tracked_fraction', float('nan')):.3f} | {ate_text} | {lt} / {lf} | {lr} | "
              f"{av} | {recall} | {rt} / {rf} | {rcf} | {xt} / {xf} | {ms_text} |")
        for i, v in enumerate((lt, lf, lr, av, got, rt, rf, rcf, xt, xf)):
            total[i] += v
    recall = f"{total[4] / total[3]:.2f}" if total[3] else "-"
    print(f"| **all** | | | {total[0]} / {total[1]} | {total[2]} | {total[3]} | {recall} | "
          f"{total[5]} / {total[6]} | {total[7]} | {total[8]} / {total[9]} | |")
    return 1 if total[1] + total[6] > 0 else 0


if __name__ == "__main__":
    sys.exit(main())
