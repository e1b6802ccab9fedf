#!/usr/bin/env bash
# The Foxglove bridge's benchmarks (./daf bench; figures in docs/performance.md):
#  A. One client (tests/node/bench_foxglove.mjs) takes the 30 Hz camera (the
#     probe source, 256 x 256 like the stack's camera) and the maps of a
#     running stack (an eval-nav of the full agent): frames lost per 30, and
#     the latency the bridge adds, per channel.
#  B. 200-action episodes without the bridge, with the bridge and a client of
#     the web view's channels (what a viewer subscribes to), and with a client
#     of every channel (CDR and views: the worst case): eval-nav of the
#     modular baseline on the same episodes, alternating, the step clock's
#     mean step and the episode seconds of each run, and the CPU seconds the
#     bridge and the client used (they share the 2 cores with the stack).
#     Also with the bridge and no client (idle). DAF_BENCH_RUNS rounds (3).
#   tools/bench_foxglove.sh BUILD [OUT]
set -euo pipefail
BUILD=$1
OUT=${2:-$BUILD/bench/foxglove}
BIN=$BUILD/bin
NODE=tests/node
mkdir -p "$OUT"
rm -rf "$OUT"/a_nav "$OUT"/b_*
export DAF_DOMAIN_ID=${DAF_DOMAIN_ID:-$((170 + RANDOM % 40))}
unset DAF_TOPIC_PREFIX

bridge() {  # starts dafctl foxglove; sets BRIDGE and PORT
  "$BIN/dafctl" foxglove --port 0 --stats "$1" > "$1.log" 2>&1 &
  BRIDGE=$!
  for _ in $(seq 100); do grep -q serving "$1.log" 2>/dev/null && break; sleep 0.1; done
  PORT=$(grep -o 'ws://127.0.0.1:[0-9]*' "$1.log" | cut -d: -f3)
}

echo "== A: the 30 Hz camera and the maps to one client (domain $DAF_DOMAIN_ID)"
bridge "$OUT/a_stats.json"
DAF_TOPIC_PREFIX=bench/ "$BIN/daf_probe_source" --set frames=750 --set frame_width=256 --set frame_height=256 --set poses=0 \
  --set audio=0 --set rate_hz=30 --set subscribers=0 --set start_delay=0 > "$OUT/a_source.log" 2>&1 &
SOURCE=$!
"$BIN/dafctl" eval-nav --episodes 2 --seed 3 --split val --variants full --out "$OUT/a_nav" > "$OUT/a_nav.log" 2>&1 &
NAV=$!
node "$NODE/bench_foxglove.mjs" "ws://127.0.0.1:$PORT" --seconds 20 --camera 'bench/frames/image$' --hz 30 \
  --subscribe 'bench/frames/image$,occupancy/grid$,semantic/grid$,loss_map/grid$,belief/grid$' --json "$OUT/a_client.json" > /dev/null
kill $SOURCE 2>/dev/null || true
wait $NAV || true
kill -INT $BRIDGE; wait $BRIDGE || true

cpu_s() {  # user + system CPU seconds of a live process
  awk -v t="$(getconf CLK_TCK)" '{ print ($14 + $15) / t }' "/proc/$1/stat"
}
VIEW='rgbd/image$,semantic/grid$,occupancy/grid$,belief/grid$,loss_map/grid$,pose/json$,candidates/json$,truth/json$,episode_start/json$,episode_status/json$'
echo "== B: 200-action episodes without the bridge, with a client of the web view's channels, with a client of every channel"
RUNS=${DAF_BENCH_RUNS:-3}
for run in $(seq "$RUNS"); do
  for mode in without idle view all; do
    if [ $mode != without ]; then
      bridge "$OUT/b_stats_${mode}_$run.json"
      subscribe=$([ $mode = all ] && echo all || echo "$VIEW")
      [ $mode = idle ] && subscribe='^nothing$'  # a client that subscribes to nothing
      node "$NODE/bench_foxglove.mjs" "ws://127.0.0.1:$PORT" --seconds 100000 --subscribe "$subscribe" > /dev/null &
      CLIENT=$!
    fi
    "$BIN/dafctl" eval-nav --episodes 6 --seed 11 --split val --variants modular_baseline --out "$OUT/b_${mode}_$run" \
      --json "$OUT/b_${mode}_$run.json" > "$OUT/b_${mode}_$run.log" 2>&1
    if [ $mode != without ]; then
      echo "{\"bridge_cpu_s\": $(cpu_s $BRIDGE), \"client_cpu_s\": $(cpu_s $CLIENT)}" > "$OUT/b_cpu_${mode}_$run.json"
      kill $CLIENT 2>/dev/null || true; kill -INT $BRIDGE; wait $BRIDGE || true
    fi
  done
done

/usr/bin/python3 - "$OUT" <<'PY'
import json, sys, glob, statistics
out = sys.argv[1]
a = json.load(open(f"{out}/a_client.json"))
st = json.load(open(f"{out}/a_stats.json"))
print(f"{'A: channel':48} {'msgs':>6} {'MB':>7} {'lat med ms':>10} {'p95 ms':>8} {'lost/30':>8}")
for topic, c in sorted(a["channels"].items()):
    lost = f"{c['lost_per_30']:.2f}" if "lost_per_30" in c else ""
    med = f"{c['latency_ms_median']:.2f}" if c["latency_ms_median"] is not None else "-"
    p95 = f"{c['latency_ms_p95']:.2f}" if c["latency_ms_p95"] is not None else "-"
    print(f"{topic:48} {c['messages']:6d} {c['megabytes']:7.1f} {med:>10} {p95:>8} {lost:>8}")
print(f"bridge: sent {st['sent']}, dropped {st['dropped']} for slow clients")
rows = []
modes = ("without", "idle", "view", "all")
runs = sorted({int(f.split("_")[-1].split(".")[0]) for f in glob.glob(f"{out}/b_without_*.json")})
for run in runs:
    for mode in modes:
        v = json.load(open(f"{out}/b_{mode}_{run}.json"))["splits"]["val"]["modular_baseline"]
        cpu = json.load(open(f"{out}/b_cpu_{mode}_{run}.json")) if mode != "without" else {"bridge_cpu_s": 0, "client_cpu_s": 0}
        rows.append({"mode": mode, "run": run, "step_ms": v["step_clock"]["step_ms"], "seconds_per_full_episode": v["seconds_per_full_episode"],
                     "episode_seconds_mean": v["episode_seconds_mean"], "seconds": v["seconds"], **cpu})
        r = rows[-1]
        print(f"B: run {run} {mode:8} step {r['step_ms']:.2f} ms, full episode {r['seconds_per_full_episode']:.2f} s, "
              f"episode mean {r['episode_seconds_mean']:.2f} s; CPU of the bridge {r['bridge_cpu_s']:.1f} s, of the client {r['client_cpu_s']:.1f} s")
mean = lambda m, k: statistics.mean(r[k] for r in rows if r["mode"] == m)
summary = {"a": a, "a_bridge": st, "b": rows}
for m in ("idle", "view", "all"):
    summary[f"b_step_ratio_{m}"] = mean(m, "step_ms") / mean("without", "step_ms")
    summary[f"b_episode_ratio_{m}"] = mean(m, "episode_seconds_mean") / mean("without", "episode_seconds_mean")
    what = {"idle": "no client", "view": "a client of the web view's channels", "all": "a client of every channel"}[m]
    print(f"B: with the bridge and {what}: the step takes {summary[f'b_step_ratio_{m}']:.3f} x, "
          f"the episode {summary[f'b_episode_ratio_{m}']:.3f} x (target <= 1.05)")
json.dump(summary, open(f"{out}/summary.json", "w"), indent=2)
PY
