# Three processes in a line: source -> relay -> sink. The sink checks that
# every frame, pose and audio clip arrived complete, in order and intact, then
# ends the launch with its verdict as the exit code.
topic_prefix: probe/
components:
  - name: sink
    executable: daf_probe_sink
    config: ../probe/sink.yaml
    remap: {frames: relayed/frames, poses: relayed/poses, audio: relayed/audio}
    inputs: [frames, poses, audio]
    outputs: []
    shutdown_on_exit: true
  - name: relay
    executable: daf_probe_relay
    remap: {frames_in: raw/frames, poses_in: raw/poses, audio_in: raw/audio,
            frames_out: relayed/frames, poses_out: relayed/poses, audio_out: relayed/audio}
    inputs: [frames_in, poses_in, audio_in]
    outputs: [frames_out, poses_out, audio_out]
    restart: on-failure
  - name: source
    executable: daf_probe_source
    config: ../probe/source.yaml
    remap: {frames: raw/frames, poses: raw/poses, audio: raw/audio}
    inputs: []
    outputs: [frames, poses, audio]
