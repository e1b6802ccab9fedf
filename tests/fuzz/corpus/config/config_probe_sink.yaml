# daf_probe_sink: what it expects, and where it writes its report.
frames: 300
poses: 3000
audio: 3
timeout: 60          # seconds until it gives up and reports what it has
report: ""           # JSON report path ("" = log only)
profile: stream
