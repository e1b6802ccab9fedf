#!/usr/bin/env python3
"""Where a sound's position estimate loses: bearing or range.

Reads the predictions of `dafctl eval-sound --predictions F` (one JSON line per
sound and method, egocentric x forward, y left) and prints, per split and
method, the mean error, the error it would make given the true bearing with
its own range (and the true range with its own bearing), the bearing error and
the share of front/back confusions (the estimate's bearing more than 60
degrees off while its front/back mirror lies within 30 degrees of the truth),
and the error left if every front/back doubt were settled right (the
estimate or its mirror, whichever is nearer the truth: what a listener that
turns its head could at best gain).

    /usr/bin/python3 tools/error_decomposition.py predictions.jsonl [--json out.json]
"""
import argparse
import json
import math
from collections import defaultdict


def polar(x, y):
    return math.hypot(x, y), math.atan2(y, x)


def angle_gap(a, b):
    return abs((a - b + math.pi) % (2 * math.pi) - math.pi)


def decompose(rows):
    n = len(rows)
    err = oracle_bearing = oracle_range = resolved = 0.0
    bearing_errors, confusions = [], 0
    for r in rows:
        (ex, ey), (tx, ty) = r["ego"], r["true_ego"]
        er, eb = polar(ex, ey)
        tr, tb = polar(tx, ty)
        err += math.hypot(ex - tx, ey - ty)
        oracle_bearing += abs(er - tr)  # own range on the true bearing
        oracle_range += math.hypot(tr * math.cos(eb) - tx, tr * math.sin(eb) - ty)
        gap = angle_gap(eb, tb)
        bearing_errors.append(math.degrees(gap))
        resolved += min(math.hypot(ex - tx, ey - ty), math.hypot(-ex - tx, ey - ty))
        mirror = math.atan2(ey, -ex)
        confusions += gap > math.radians(60) and angle_gap(mirror, tb) < math.radians(30)
    bearing_errors.sort()
    return {
        "count": n,
        "position_error_mean_m": err / n,
        "given_true_bearing_m": oracle_bearing / n,
        "given_true_range_m": oracle_range / n,
        "bearing_error_median_deg": bearing_errors[n // 2],
        "bearing_error_mean_deg": sum(bearing_errors) / n,
        "front_back_confusions": confusions / n,
        "front_back_resolved_m": resolved / n,
        "true_range_mean_m": sum(polar(*r["true_ego"])[0] for r in rows) / n,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("predictions")
    ap.add_argument("--json", help="write {split: {method: figures}}")
    a = ap.parse_args()
    groups = defaultdict(list)
    with open(a.predictions) as f:
        for line in f:
            p = json.loads(line)
            groups[(p["split"], p["method"])].append(p)
    out = defaultdict(dict)
    print(f"{'split':<16} {'method':<22} {'count':>6} {'mean m':>7} {'|true bearing':>13} {'|true range':>11}"
          f" {'bearing med':>11} {'mean':>6} {'f/b':>6} {'f/b settled':>11} {'range':>6}")
    for (split, method), rows in sorted(groups.items()):
        d = decompose(rows)
        out[split][method] = d
        print(f"{split:<16} {method:<22} {d['count']:>6} {d['position_error_mean_m']:>7.3f} {d['given_true_bearing_m']:>13.3f}"
              f" {d['given_true_range_m']:>11.3f} {d['bearing_error_median_deg']:>11.1f} {d['bearing_error_mean_deg']:>6.1f}"
              f" {d['front_back_confusions']:>6.3f} {d['front_back_resolved_m']:>11.3f} {d['true_range_mean_m']:>6.2f}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=2)
            f.write("\n")


if __name__ == "__main__":
    main()
