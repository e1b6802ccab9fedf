// The probe source's messages (components/probe_node/probe_pattern.cpp),
// written again from its formulas: the n-th message of each kind is a pure
// function of n. "" when a decoded message is exactly the n-th, else what differs.
const f32 = Math.fround;

export function checkFrame(m) {
  const n = m.header.seq;
  for (let i = 0; i < m.rgb.length; ++i)
    if (m.rgb[i] !== ((n * 131 + i * 7) & 255)) return `frame ${n}: rgb[${i}] = ${m.rgb[i]}`;
  if (m.rgb.length !== 3 * m.width * m.height) return `frame ${n}: ${m.rgb.length} rgb bytes for ${m.width}x${m.height}`;
  if (m.depth.length !== m.width * m.height) return `frame ${n}: ${m.depth.length} depth values`;
  for (let i = 0; i < m.depth.length; ++i)
    if (m.depth[i] !== f32(f32((n + i) % 4096) * f32(0.001))) return `frame ${n}: depth[${i}] = ${m.depth[i]}`;
  return "";
}

export function checkPose(m) {
  const n = m.header.seq;
  if (m.x !== n * 0.25 || m.y !== -0.5 * n || m.yaw !== (n % 12) * 0.5) return `pose ${n}: (${m.x}, ${m.y}, ${m.yaw})`;
  return "";
}

export function checkAudio(m) {
  const n = m.header.seq;
  if (m.sample_rate !== 44100 || m.channels !== 2) return `audio ${n}: ${m.sample_rate} Hz, ${m.channels} channels`;
  for (let i = 0; i < m.samples.length; ++i)
    if (m.samples[i] !== f32(f32(f32((n * 7919 + i) % 65536) / 65536) - 0.5)) return `audio ${n}: sample ${i} = ${m.samples[i]}`;
  return "";
}

// The check of a topic by its name's last part, as the probe source names its outputs.
export function checkerFor(topic) {
  if (topic.endsWith("frames")) return checkFrame;
  if (topic.endsWith("poses")) return checkPose;
  if (topic.endsWith("audio")) return checkAudio;
  return undefined;
}
