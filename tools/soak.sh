#!/usr/bin/env bash
# Soak: EPISODES episodes back to back through the whole stack (dafctl
# launch of config/launch/find_fallen.yaml, the full agent, the learned
# segmenter), sampling every SAMPLE seconds each component's resident
# memory and open file descriptors, and the number of Fast DDS files in
# /dev/shm. Writes results/soak/samples.csv and prints the verdict:
# resident memory flat within 5 % after warm-up (the first 10 % of the run),
# no growth of descriptors or shared-memory files.
#   tools/soak.sh [EPISODES=500] [SAMPLE=5]
set -euo pipefail
cd "$(dirname "$0")/.."
EPISODES=${1:-500}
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
echo "t_s,component,pid,rss_kb,fds,shm_files,episodes" > "$OUT/samples.csv"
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
    [ -n "$name" ] && echo "$t,$name,$pid,$rss,$fds,$shm,$done_eps" >> "$OUT/samples.csv"
  done
done
wait $launch || { echo "soak: the launch failed (see $OUT/launch.log)"; exit 1; }
echo "soak: $(wc -l < "$OUT/episodes.jsonl") episodes in $(( $(date +%s) - t0 )) s; Fast DDS files in /dev/shm after: $(shm_files)"
/usr/bin/python3 - "$OUT/samples.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
end = max(int(r["t_s"]) for r in rows)
ok = True
print(f"{'component':18} {'restarts':>8} {'RSS after warm-up kB':>21} {'RSS end kB':>11} {'change':>7} {'fds':>9} ")
for name in sorted({r["component"] for r in rows}):
    rs = [r for r in rows if r["component"] == name]
    pids = {r["pid"] for r in rs}
    warm = [r for r in rs if int(r["t_s"]) >= 0.1 * end]
    first, last = warm[:3], warm[-3:]
    rss0 = sum(int(r["rss_kb"]) for r in first) / len(first)
    rss1 = sum(int(r["rss_kb"]) for r in last) / len(last)
    change = (rss1 - rss0) / rss0
    fd0, fd1 = int(first[0]["fds"]), int(last[-1]["fds"])
    flat = abs(change) <= 0.05 and fd1 <= fd0 and len(pids) == 1
    ok &= flat
    print(f"{name:18} {len(pids) - 1:8d} {rss0:21.0f} {rss1:11.0f} {100 * change:+6.1f}% {fd0:4d}->{fd1:<4d} {'' if flat else 'NOT FLAT'}")
shm = [int(r["shm_files"]) for r in rows if int(r["t_s"]) >= 0.1 * end]
shm_flat = shm[-1] <= shm[0]
ok &= shm_flat
print(f"Fast DDS files in /dev/shm after warm-up: {shm[0]} at first, {min(shm)} to {max(shm)}, {shm[-1]} at the end"
      f"{'' if shm_flat else ' GREW'}")
print("verdict:", "flat" if ok else "NOT flat")
PY
