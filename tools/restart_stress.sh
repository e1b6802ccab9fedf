#!/usr/bin/env bash
# The restart stress: kill -9 one component of the whole stack again and again
# and count the restarts after which it never works again. It reproduces, at
# one kill every few seconds instead of one per test run, the failure of
# Faults/vision_mapper (docs/reliability.md): a vision mapper restarted after
# kill -9 that never maps a view. A command, not a CI test.
#
#   tools/restart_stress.sh [--kills N] [--hog] [--old-ports] [--wait S] [--build DIR] [--out DIR]
#
#   --kills N      kills of the vision mapper (default 40)
#   --hog          two busy loops beside the stack (both cores of the 2-core machines)
#   --old-ports    the ablation: the restarted mapper takes the lowest free participant id
#                  (the dead one's, and its shared-memory ports): DAF_PARTICIPANT_ID=fastdds
#   --wait S       s a restarted mapper has to map its first view (default 30)
#   --build DIR    the build tree (default build/release)
#   --out DIR      the launch's output and the stack file (default results/restart_stress)
#
# The stack runs in a mount namespace of its own with a fresh /dev/shm (as the
# multi-process tests do), on a domain of its own. Each kill comes at a random
# moment 0 to 2 s after the mapper (first, or restarted) logged its first
# mapped view. Prints one line per kill and a summary; exits 1 if any restart
# never mapped a view.
set -uo pipefail
cd "$(dirname "$(readlink -f "$0")")/.."

kills=40 hog=0 old_ports=0 wait_s=30 build=build/release out=results/restart_stress
while [ $# -gt 0 ]; do
  case "$1" in
    --kills) kills=$2; shift 2 ;;
    --hog) hog=1; shift ;;
    --old-ports) old_ports=1; shift ;;
    --wait) wait_s=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --inside) inside=1; shift ;;
    *) echo "restart_stress: unknown argument '$1' (see the header of $0)" >&2; exit 2 ;;
  esac
done
case "$kills" in ''|*[!0-9]*|0) echo "restart_stress: --kills '$kills' is not a positive integer" >&2; exit 2 ;; esac
[ -x "$build/bin/dafctl" ] || { echo "restart_stress: no dafctl in '$build' (run ./daf build)" >&2; exit 2; }

# Re-enter in a private mount namespace with a fresh /dev/shm.
if [ -z "${inside:-}" ]; then
  args=(--kills "$kills" --wait "$wait_s" --build "$build" --out "$out" --inside)
  [ "$hog" = 1 ] && args+=(--hog)
  [ "$old_ports" = 1 ] && args+=(--old-ports)
  exec unshare --mount --propagation private sh -c 'mount -t tmpfs -o mode=1777 daf_stress_shm /dev/shm && exec "$0" "$@"' \
    "$(readlink -f "$0")" "${args[@]}"
fi

mkdir -p "$out"
domain=$(( 150 + RANDOM % 60 ))
log="$out/launch.log"
victim_env=''
[ "$old_ports" = 1 ] && victim_env=', env: {DAF_PARTICIPANT_ID: fastdds}'
cat >"$out/stack.yaml" <<EOF
components:
  - {name: sim_bridge, executable: daf_sim_bridge, config: $PWD/config/sim/serve.yaml,
     params: {episodes: 100000, seed: 9, max_steps: 60, labels: false}, shutdown_on_exit: true}
  - {name: sound_perception, executable: daf_sound_perception, params: {threads: 1}}
  - {name: modular_predictor, executable: daf_sound_perception,
     params: {model: $PWD/models/modular_predictor, threads: 1},
     remap: {inference: modular_inference, loss_map: modular/loss_map}}
  - {name: vision_mapper, executable: daf_vision_mapper, params: {segmentation: model, threads: 1},
     restart: on-failure, max_restarts: $(( kills + 1 )), backoff: 0$victim_env}
  - {name: agent, executable: daf_agent, params: {position_source: daf, category_source: daf, use_loss_map: true}}
EOF

hogs=()
cleanup() {
  [ ${#hogs[@]} -eq 0 ] || kill "${hogs[@]}" 2>/dev/null
  [ -n "${launch:-}" ] && kill -INT "$launch" 2>/dev/null && wait "$launch" 2>/dev/null
}
trap cleanup EXIT
if [ "$hog" = 1 ]; then
  for _ in 1 2; do sh -c 'while :; do :; done' & hogs+=($!); done
fi

"$build/bin/dafctl" --domain "$domain" launch "$out/stack.yaml" >"$log" 2>&1 &
launch=$!

mapped() { grep -c 'first view mapped' "$log"; }
victim_pid() {
  for e in /proc/[0-9]*/environ; do
    { grep -qzx 'DAF_COMPONENT_NAME=vision_mapper' "$e" && grep -qzx "DAF_DOMAIN_ID=$domain" "$e"; } 2>/dev/null || continue
    p=${e#/proc/}; echo "${p%/environ}"; return
  done
}

echo "restart_stress: $kills kills of the vision mapper on domain $domain$( [ "$hog" = 1 ] && echo ', beside two busy loops')$( [ "$old_ports" = 1 ] && echo ', old ports (ablation)'); output in $log"
now_ms() { date +%s%3N; }
never=0 t_sum=0 t_max=0 start=$(date +%s)
for ((k = 0; k <= kills; k++)); do
  # Incarnation k (0: the first start) must map a view within --wait s; the
  # first may take the whole start of the stack (models load): 120 s.
  limit=$(( (k == 0 ? 120 : wait_s) * 1000 ))
  t0=$(now_ms) ok=0
  while (( $(now_ms) - t0 < limit )); do
    (( $(mapped) + never > k )) && { ok=1; break; }
    kill -0 "$launch" 2>/dev/null || break
    sleep 0.1
  done
  dt=$(( $(now_ms) - t0 ))
  if [ "$ok" = 0 ]; then
    never=$((never + 1))  # and the next incarnation is judged on its own
    printf 'start %d: no view mapped in %d s\n' "$k" $(( dt / 1000 ))
    kill -0 "$launch" 2>/dev/null || { echo "restart_stress: the launch ended (see $log)"; break; }
  else
    (( k > 0 )) && { t_sum=$(( t_sum + dt )); (( dt > t_max )) && t_max=$dt; }
    printf 'start %d: first view mapped after %d.%01d s\n' "$k" $(( dt / 1000 )) $(( dt % 1000 / 100 ))
  fi
  (( k == kills )) && break
  sleep "$(( RANDOM % 20 / 10 )).$(( RANDOM % 10 ))"
  pid=$(victim_pid)
  [ -n "$pid" ] || { echo "restart_stress: no vision mapper process on domain $domain"; break; }
  kill -9 "$pid"
done
restarts=$k good=$(( k - never ))
printf 'restart_stress: %d restarts, %d never mapped a view; time to the first view after a restart: mean %d ms, max %d ms; %d s in all\n' \
  "$restarts" "$never" $(( good > 0 ? t_sum / good : 0 )) "$t_max" $(( $(date +%s) - start ))
[ "$never" -eq 0 ]
