#!/usr/bin/env python3
"""tools/error_decomposition.py against cases computed by hand."""
import importlib.util
import math
import sys

spec = importlib.util.spec_from_file_location("ed", sys.argv[1])
ed = importlib.util.module_from_spec(spec)
spec.loader.exec_module(ed)


def row(ego, true_ego):
    return {"ego": ego, "true_ego": true_ego}


def near(a, b, what):
    if not math.isclose(a, b, abs_tol=1e-9):
        sys.exit(f"FAIL {what}: {a} != {b}")


# Truth 2 m ahead, heard 2 m behind: a front/back confusion, 180 degrees off.
# Its own range on the true bearing is exact; the true range on its own bearing errs 4 m.
d = ed.decompose([row([-2, 0], [2, 0])])
near(d["position_error_mean_m"], 4, "error")
near(d["given_true_bearing_m"], 0, "given the bearing")
near(d["given_true_range_m"], 4, "given the range")
near(d["bearing_error_median_deg"], 180, "bearing")
near(d["front_back_confusions"], 1, "confusion")
near(d["front_back_resolved_m"], 0, "its mirror is the truth")

# Right bearing, wrong range (1 m for 3 m), and a lateral source 90 degrees
# off to the other side, whose front/back mirror is just as wrong: no confusion.
d = ed.decompose([row([0, 1], [0, 3]), row([0, -2], [2, 0])])
near(d["position_error_mean_m"], (2 + math.hypot(2, 2)) / 2, "error")
near(d["given_true_bearing_m"], (2 + 0) / 2, "given the bearing")
near(d["given_true_range_m"], (0 + math.hypot(2, 2)) / 2, "given the range")
near(d["bearing_error_mean_deg"], 45, "bearing mean")
near(d["front_back_confusions"], 0, "confusion")
near(d["true_range_mean_m"], 2.5, "range")
near(d["front_back_resolved_m"], (2 + math.hypot(2, 2)) / 2, "mirrors no nearer")
print("pass: the decomposition equals the hand-computed cases")
