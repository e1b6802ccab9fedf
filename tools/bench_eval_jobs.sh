#!/usr/bin/env bash
# One stack against stacks side by side (./daf bench; figures in
# docs/performance.md, "The step"): `dafctl eval-nav --jobs 1` and `--jobs 2`
# of the same episodes of one variant, alternating which goes first, ROUNDS
# rounds; prints each run's wall time for the variant, the median ratio, and
# checks that both give the same figures (every key but the timings).
#   tools/bench_eval_jobs.sh BUILD [OUT] [EPISODES=100] [ROUNDS=1] [VARIANT=full]
set -euo pipefail
BUILD=$1
OUT=${2:-$BUILD/bench/eval_jobs}
EPISODES=${3:-100}
ROUNDS=${4:-1}
VARIANT=${5:-full}
unset DAF_DOMAIN_ID DAF_TOPIC_PREFIX  # each stack leases a domain of its own
rm -rf "$OUT" && mkdir -p "$OUT"
for r in $(seq "$ROUNDS"); do
  order="1 2"; [ $((r % 2)) -eq 0 ] && order="2 1"
  for j in $order; do
    "$BUILD/bin/dafctl" eval-nav --episodes "$EPISODES" --seed 7 --split test --variants "$VARIANT" --jobs "$j" \
      --out "$OUT/r${r}_jobs$j" > "$OUT/r${r}_jobs$j.log" 2>&1
  done
done
/usr/bin/python3 - "$OUT" "$ROUNDS" "$VARIANT" "$EPISODES" <<'PY'
import json, statistics, sys
out, rounds, variant, episodes = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
timing = {"seconds", "episode_seconds_mean", "full_length_episode_seconds_mean", "seconds_per_full_episode", "records", "step_clock"}
ratios, ok = [], True
for r in range(1, rounds + 1):
    f = {j: json.load(open(f"{out}/r{r}_jobs{j}/evaluation.json"))["splits"]["test"][variant] for j in (1, 2)}
    same = [k for k in f[1] if k not in timing and f[1][k] != f[2].get(k)]
    ok &= not same
    ratios.append(f[1]["seconds"] / f[2]["seconds"])
    print(f"round {r}: {episodes} episodes of {variant}: one stack {f[1]['seconds']:.1f} s, two side by side {f[2]['seconds']:.1f} s "
          f"(ratio {ratios[-1]:.2f}); a step {f[1]['step_clock']['step_ms']:.1f} against {f[2]['step_clock']['step_ms']:.1f} ms"
          + ("" if not same else f"; FIGURES DIFFER: {same}"))
print(f"median ratio one stack / two: {statistics.median(ratios):.2f}; the same figures: {'yes' if ok else 'NO'}")
sys.exit(0 if ok else 1)
PY
