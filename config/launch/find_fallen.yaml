# The whole stack on the embedded simulator: the simulator plays episodes,
# the DAF and the modular predictor hear the sound, the vision mapper builds
# the maps, the agent searches. The launch ends when the simulator has played
# its episodes (dafctl launch config/launch/find_fallen.yaml).
# Each component declares its input and output roles; every process checks
# its declaration when it starts, and `dafctl launch FILE --graph` (or --dot)
# draws the topic graph from them.
topic_prefix: ff/
# RGB-D frames go from the simulator to the vision mapper by Fast DDS
# data-sharing (two copies of a frame, not four: docs/performance.md); a
# frame may have up to this many bytes serialized (a 300 x 300 view with its
# labels has 900 156). A larger camera needs more; 0 sends frames through the
# transport. The simulator refuses a camera whose frames would not fit.
frame_bytes: 1048576
components:
  - name: sim_bridge
    executable: daf_sim_bridge
    config: ../sim/serve.yaml
    params: {episodes: 3, seed: 1, records: results/find_fallen/episodes.jsonl, labels: false}
    inputs: [action]
    outputs: [episode_start, pose, audio, rgbd, episode_status, truth]   # truth: only with publish_truth
    shutdown_on_exit: true
  - name: sound_perception
    executable: daf_sound_perception
    params: {threads: 1}
    inputs: [episode_start, pose, audio]
    outputs: [inference, loss_map]
    restart: on-failure
  - name: modular_predictor
    executable: daf_sound_perception
    params: {model: models/modular_predictor, threads: 1}
    remap: {inference: modular_inference, loss_map: modular/loss_map}   # its loss map is never published
    inputs: [episode_start, pose, audio]
    outputs: [inference, loss_map]
    restart: on-failure
  - name: vision_mapper
    executable: daf_vision_mapper
    params: {segmentation: model, threads: 2}   # the step waits for it: both cores
    # libgomp put the second thread to sleep between the segmenter's parallel
    # regions here (about 80 sleeps and wake-ups a frame, none in
    # bench_vision; its documented throttling when it counts more OpenMP
    # threads than CPUs is the likely cause): a frame took 8.7 ms against 5.
    # Waiting actively for 10 000 spins keeps it awake through a frame and
    # lets it sleep soon after, out of the renderer's and the agent's way: a
    # step 1.18 times faster (30 000: 1.14; docs/performance.md).
    env: {OMP_WAIT_POLICY: active, GOMP_SPINCOUNT: "10000"}
    inputs: [episode_start, rgbd]
    outputs: [occupancy, semantic, candidates]
    restart: on-failure
  - name: agent
    executable: daf_agent
    params: {position_source: daf, category_source: daf, use_loss_map: true, belief_search: true}
    inputs: [episode_start, pose, occupancy, candidates, inference, loss_map, modular_inference, truth]
    outputs: [action, belief]   # belief: only with belief_search
    restart: on-failure
