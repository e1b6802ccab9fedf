#!/usr/bin/env bash
# The main job of ./daf demo: start the demo stack with dafctl launch, watch
# the frame topic with dafctl topic hz while it runs, then print the report.
set -euo pipefail
BUILD=$1
BIN=$BUILD/bin
export DAF_DOMAIN_ID=${DAF_DOMAIN_ID:-42}
mkdir -p results/demo
rm -f results/demo/probe_report.json

echo "== dafctl launch config/launch/demo.yaml (domain $DAF_DOMAIN_ID) =="
"$BIN/dafctl" launch config/launch/demo.yaml > results/demo/launch.log 2>&1 &
launch=$!
sleep 1
echo "== dafctl topic hz demo/relayed/frames (while the stack runs) =="
"$BIN/dafctl" topic hz demo/relayed/frames --timeout 4 || true
echo "== dafctl topic list =="
"$BIN/dafctl" topic list --wait 1.5 | sort || true
status=0
wait $launch || status=$?
echo "== launch log (results/demo/launch.log), last lines =="
tail -n 6 results/demo/launch.log | cut -c1-160
echo "== what arrived (results/demo/probe_report.json) =="
python3 - <<'PY'
import json
r = json.load(open("results/demo/probe_report.json"))
print(f"{'stream':8} {'received':>9} {'expected':>9} {'intact':>7} {'rate Hz':>8} {'latency median us':>18} {'MB':>8}")
for k in ("frames", "poses", "audio"):
    s = r[k]
    print(f"{k:8} {s['received']:9d} {s['expected']:9d} {str(s['in_order_and_intact']):>7} {s['rate_hz']:8.1f} "
          f"{s['latency_us']['median']:18.0f} {s['bytes']/1e6:8.1f}")
print("verdict:", "every message arrived complete, in order and intact" if r["ok"] else "FAILED")
PY

# The DAF on a sound it never heard: a trial in a held-out (test) study room.
echo "== dafctl sim impact --family study --room 29 --seed 1: a fallen object, heard binaurally =="
"$BIN/dafctl" sim impact --family study --room 29 --seed 1 --out results/demo/impact.wav --meta results/demo/impact.json
read -r pose truth < <(python3 -c "
import json, math; m = json.load(open('results/demo/impact.json')); a = m['agent']
print('%.3f,%.3f,%.2f' % (a['x'], a['y'], math.degrees(a['yaw'])), '%.3f,%.3f' % tuple(m['global_position']))
print('truth: %s (%s), world (%.2f, %.2f) m, ego (%.2f, %.2f) m' % (m['category_name'], m['material'],
      *m['global_position'], *m['egocentric_position']), file=__import__('sys').stderr)")
echo "== dafctl lossmap --model models/daf --pose $pose (results/demo/lossmap.png) =="
"$BIN/dafctl" lossmap --model models/daf --audio results/demo/impact.wav --pose "$pose" --truth "$truth" \
  --npy results/demo/lossmap.npy --png results/demo/lossmap.png

# What the agent sees: the ray-traced RGB-D view of an episode's start, and after a few steps.
echo "== dafctl sim view: episode 0 of seed 1, after 5 turns and 15 steps (results/demo/view/) =="
"$BIN/dafctl" sim view --config config/sim/serve.yaml --seed 1 --index 0 --actions lllllfffffffffffffff --out results/demo/view

# The main job: the whole stack (simulator, DAF, modular predictor, vision
# mapper with the learned segmenter, agent: separate processes over DDS)
# finds fallen objects in held-out rooms; the modular planning baseline
# plays the same episodes beside it.
# The live view (docs/live_view.md): the bridge serves the running stack to
# a browser, and to Foxglove or Lichtblick, while the episodes play.
"$BIN/dafctl" foxglove --port "${DAF_LIVE_PORT:-8765}" > results/demo/foxglove.log 2>&1 &
live=$!
sleep 0.5
if kill -0 $live 2>/dev/null; then
  echo "== live view: open http://127.0.0.1:${DAF_LIVE_PORT:-8765}/ in a browser, or connect Foxglove / Lichtblick to ws://127.0.0.1:${DAF_LIVE_PORT:-8765} =="
else
  echo "== live view: not started (results/demo/foxglove.log: $(tail -n 1 results/demo/foxglove.log)) =="
fi
echo "== dafctl eval-nav: the full agent and the modular baseline, 10 episodes in held-out rooms (results/demo/nav/) =="
"$BIN/dafctl" eval-nav --episodes 10 --seed 1 --variants modular_baseline,full --out results/demo/nav \
  --json results/demo/nav/eval_nav.json --figures results/demo/figures --figure-episodes 3 || status=1
kill -INT $live 2>/dev/null && wait $live 2>/dev/null || true
exit $status
