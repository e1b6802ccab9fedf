#!/usr/bin/env bash
# Soak: EPISODES episodes back to back through the whole stack (dafctl
# launch of config/launch/find_fallen.yaml, the full agent, the learned
# segmenter), sampling every SAMPLE seconds each component's resident
# memory and open file descriptors, and the number of Fast DDS files in
# /dev/shm. Writes results/soak/samples.csv and the curve (soak_curve.png:
# each component's resident memory against the episodes played), and prints
# the verdict: each process's resident memory at the end (the mean of the
# last three samples) within 2 % of its value after 100 episodes (a tenth of
# a shorter run), no growth of descriptors or shared-memory files, no
# restart. The largest deviation on the way is printed too: a passing peak
# (a large room's sound, say) is not growth.
#   tools/soak.sh [EPISODES=2000] [SAMPLE=5]
set -euo pipefail
cd "$(dirname "$0")/.."
EPISODES=${1:-2000}
SAMPLE=${2:-5}
BIN=build/release/bin
OUT=results/soak
rm -rf "$OUT" && mkdir -p "$OUT"
export DAF_DOMAIN_ID=${DAF_DOMAIN_ID:-77} DAF_TOPIC_PREFIX=soak$$/
sed -e "s|episodes: 3, seed: 1, records: results/find_fallen/episodes.jsonl|episodes: $EPISODES, seed: 3, records: $OUT/episodes.jsonl|" \
  config/launch/find_fallen.yaml > "$OUT/stack.yaml"
# The launch file's relative paths are taken from its own directory.
sed -i -e "s|config: ../sim/serve.yaml|config: $PWD/config/sim/serve.yaml|" -e "s|model: models/|model: $PWD/models/|" "$OUT/stack.yaml"
shm_files() { ls /dev/shm | grep -c -E '^(sem\.)?fast(rtps|_datasharing)' || true; }
# glibc's malloc arenas: heaps of 64 MiB reserved at 64 MiB-aligned addresses
# (one per thread that allocates, up to 8 per core), counted as the
# anonymous read-write mappings starting at such an address. Memory that
# grows in steps with this count is allocator spread across threads, not a leak.
arenas() {
  local n=0 a
  while read -r a; do (( 16#$a % 67108864 == 0 )) && n=$((n + 1)); done < <(
    awk '$2 == "rw-p" && NF == 5 && $5 == 0 { split($1, r, "-"); print r[1] }' "/proc/$1/maps" 2>/dev/null)
  echo "$n"
}
echo "t_s,component,pid,rss_kb,fds,shm_files,episodes,arenas" > "$OUT/samples.csv"
"$BIN/dafctl" launch "$OUT/stack.yaml" > "$OUT/launch.log" 2>&1 &
launch=$!
t0=$(date +%s)
while kill -0 $launch 2>/dev/null; do
  sleep "$SAMPLE"
  t=$(( $(date +%s) - t0 ))
  done_eps=$( [ -f "$OUT/episodes.jsonl" ] && wc -l < "$OUT/episodes.jsonl" || echo 0)
  shm=$(shm_files)
  for pid in $(pgrep -P $launch || true); do
    name=$(tr '\0' '\n' < /proc/$pid/environ 2>/dev/null | sed -n 's/^DAF_COMPONENT_NAME=//p')
    rss=$(awk '/^VmRSS/ {print $2}' /proc/$pid/status 2>/dev/null || echo 0)
    fds=$(ls /proc/$pid/fd 2>/dev/null | wc -l)
    [ -n "$name" ] && echo "$t,$name,$pid,$rss,$fds,$shm,$done_eps,$(arenas "$pid")" >> "$OUT/samples.csv"
  done
done
wait $launch || { echo "soak: the launch failed (see $OUT/launch.log)"; exit 1; }
echo "soak: $(wc -l < "$OUT/episodes.jsonl") episodes in $(( $(date +%s) - t0 )) s; Fast DDS files in /dev/shm after: $(shm_files)"
/usr/bin/python3 - "$OUT/samples.csv" "$EPISODES" "$OUT/soak_curve.png" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
episodes = int(sys.argv[2])
warm_at = min(100, max(1, episodes // 10))  # the reference: the value after this many episodes
ok = True
print(f"reference: each process after {warm_at} episodes; milestones in MB")
marks = [m for m in (100, 250, 500, 1000, 1500, 2000, 3000, 5000) if m <= episodes and m >= warm_at]
print(f"{'component':18} {'restarts':>8} " + " ".join(f"{m:>7d}" for m in marks) + f" {'end':>7} {'change':>7} {'max dev':>7} {'fds':>9} {'arenas':>7}")
curves = {}
for name in sorted({r["component"] for r in rows}):
    rs = [r for r in rows if r["component"] == name]
    pids = {r["pid"] for r in rs}
    warm = [r for r in rs if int(r["episodes"]) >= warm_at]
    if not warm:
        print(f"{name:18} no sample after {warm_at} episodes"); ok = False; continue
    ref = int(warm[0]["rss_kb"])
    at = lambda m: next((int(r["rss_kb"]) for r in warm if int(r["episodes"]) >= m), int(warm[-1]["rss_kb"]))
    end = sum(int(r["rss_kb"]) for r in warm[-3:]) / len(warm[-3:])
    dev = max(abs(int(r["rss_kb"]) - ref) / ref for r in warm)
    fd0, fd1 = int(warm[0]["fds"]), int(warm[-1]["fds"])
    flat = abs(end - ref) / ref <= 0.02 and fd1 <= fd0 and len(pids) == 1  # the end against the reference; dev also counts passing peaks
    ok &= flat
    curves[name] = [(int(r["episodes"]), int(r["rss_kb"]) / 1024) for r in rs]
    print(f"{name:18} {len(pids) - 1:8d} " + " ".join(f"{at(m) / 1024:7.1f}" for m in marks) +
          f" {end / 1024:7.1f} {100 * (end - ref) / ref:+6.1f}% {100 * dev:6.1f}% {fd0:4d}->{fd1:<4d} {warm[0]['arenas']:>3}->{warm[-1]['arenas']:<3} {'' if flat else 'NOT FLAT'}")
shm = [int(r["shm_files"]) for r in rows if int(r["episodes"]) >= warm_at]
shm_flat = bool(shm) and shm[-1] <= shm[0]
ok &= shm_flat
if shm:
    print(f"Fast DDS files in /dev/shm after warm-up: {shm[0]} at first, {min(shm)} to {max(shm)}, {shm[-1]} at the end"
          f"{'' if shm_flat else ' GREW'}")
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for name, c in curves.items():
        ax.plot([e for e, _ in c], [m for _, m in c], label=name)
    ax.axvline(warm_at, color="grey", linestyle=":", label=f"reference ({warm_at} episodes)")
    ax.set_xlabel("episodes played"); ax.set_ylabel("resident memory (MB)"); ax.legend(fontsize=8); ax.grid(alpha=0.3)
    ax.set_title(f"soak: {episodes} episodes, the whole stack")
    fig.tight_layout(); fig.savefig(sys.argv[3], dpi=100)
    print("curve:", sys.argv[3])
except ImportError:
    print("no matplotlib (python3-matplotlib): no curve drawn")
print("verdict:", "flat" if ok else "NOT flat")
PY
