# daf_probe_source: what it publishes (see components/probe_node).
frames: 300          # RgbdFrame count
frame_width: 400     # 400 x 400: 480 KB of RGB + 640 KB of depth = 1.12 MB a frame
frame_height: 400
poses: 3000          # Pose2D count
audio: 3             # BinauralAudio clips
audio_frames: 88200  # 2 s at 44.1 kHz, stereo
rate_hz: 300         # messages per second of the most numerous kind; the others are spread
                     # evenly over the same run (here frames at 30 Hz); 0 = as fast as possible
subscribers: 1       # wait for this many subscribers per topic before publishing
wait_timeout: 30     # seconds
start_delay: 0      # seconds after the subscribers matched, for discovery to settle on their side
profile: stream
