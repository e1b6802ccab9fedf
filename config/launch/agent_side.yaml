# The stack's agent side without a simulator: both sound perception
# processes, the vision mapper and the full agent, for any simulator that
# follows docs/simulator-contract.md (dafctl sim serve, or another one on
# the same domain and prefix: --domain, --prefix or DAF_DOMAIN_ID and
# DAF_TOPIC_PREFIX). It runs until stopped (SIGINT/SIGTERM).
#   dafctl sim conform -- dafctl launch config/launch/agent_side.yaml
components:
  - name: sound_perception
    executable: daf_sound_perception
    params: {threads: 1}
    inputs: [episode_start, pose, audio]
    outputs: [inference, loss_map]
    restart: on-failure
  - name: modular_predictor
    executable: daf_sound_perception
    params: {model: models/modular_predictor, threads: 1}
    remap: {inference: modular_inference, loss_map: modular/loss_map}
    inputs: [episode_start, pose, audio]
    outputs: [inference, loss_map]
    restart: on-failure
  - name: vision_mapper
    executable: daf_vision_mapper
    params: {segmentation: model, threads: 1}
    inputs: [episode_start, rgbd]
    outputs: [occupancy, semantic, candidates]
    restart: on-failure
  - name: agent
    executable: daf_agent
    params: {position_source: daf, category_source: daf, use_loss_map: true}
    inputs: [episode_start, pose, occupancy, candidates, inference, loss_map, modular_inference, truth]
    outputs: [action, belief]   # belief: only with belief_search
    restart: on-failure
