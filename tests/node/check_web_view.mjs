// The live web view in a real browser: Debian's Chromium, headless, driven
// by Playwright (playwright-core, no browser download), opens the page that
// `dafctl foxglove` serves on a running stack, waits until the page has
// drawn the camera, the semantic map and the belief (or loss map), takes a
// screenshot and checks its pixels (decoded with pngjs), panel by panel:
//   camera:   mostly lit, several colours (a rendered room, not a blank canvas);
//   semantic: floor grey where the map has free cells (at least half the
//             share the page says they fill: the overlay covers some), the
//             blue path and the green true object among its pixels;
//   belief:   a spread of the colour map's colours.
//   node check_web_view.mjs http://127.0.0.1:PORT/ SCREENSHOT.png [--seconds 90]
import fs from "node:fs";
import { chromium } from "playwright-core";
import { PNG } from "pngjs";

const [url, shot] = process.argv.slice(2);
const seconds = Number(process.argv[process.argv.indexOf("--seconds") + 1] || 90);
const failures = [];
const fail = (what) => failures.push(what);

// Flags as this machine needs them: no sandbox as root, no network chatter.
const browser = await chromium.launch({
  executablePath: "/usr/bin/chromium",
  args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync"],
});
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  const logs = [];
  page.on("console", (m) => logs.push(m.text()));
  page.on("pageerror", (e) => logs.push("page error: " + e.message));
  await page.goto(url);
  // Every panel drawn and a path that reaches a metre from the agent (the
  // map draws a metre as some 20 px: a path that stays nearer, or poses
  // turned in place, can hide under the agent's and the candidates' dots);
  // an episode that ends between the check and the screenshot (its path
  // starts again) means another try.
  const ready = () => window.dafView && dafView.drawn.camera > 2 && dafView.drawn.semantic > 2 && dafView.drawn.belief > 0 &&
    dafView.pathPoints >= 5 && dafView.pathReach >= 1.0;
  const snapshot = () => page.evaluate(() => ({ episode: dafView.episode, path: dafView.pathPoints, floor: dafView.semanticFloorShare }));
  let png = null, floorShare = 0;
  for (let attempt = 0; attempt < 5 && !png; ++attempt) {
    try {
      await page.waitForFunction(ready, null, { timeout: seconds * 1000, polling: 100 });
    } catch {
      fail(`the page did not draw every panel and a path within ${seconds} s: ${JSON.stringify(await page.evaluate(() => window.dafView))}; console: ${logs.join(" | ")}`);
      break;
    }
    const before = await snapshot();
    const bytes = await page.screenshot({ path: shot });
    const after = await snapshot();
    if (after.episode === before.episode && after.path >= before.path) {
      png = PNG.sync.read(bytes);
      floorShare = Math.min(before.floor, after.floor);  // a map redrawn during the screenshot: the smaller
    }
  }
  if (!png) {
    if (!failures.length) fail("every screenshot fell on an episode's start");
    console.log("FAIL:\n  " + failures.join("\n  "));
    throw new Error("no screenshot to check");  // the browser is closed below, then node exits non-zero
  }
  const boxes = await page.evaluate(() => Object.fromEntries(["camera", "semantic", "belief"].map((id) => {
    const r = document.getElementById(id).getBoundingClientRect();
    return [id, { x: Math.round(r.x), y: Math.round(r.y), w: Math.round(r.width), h: Math.round(r.height) }];
  })));
  const state = await page.evaluate(() => ({ drawn: dafView.drawn, episode: dafView.episode, errors: dafView.errors,
                                             text: document.getElementById("episode").textContent }));

  // Pixels of a panel, from the screenshot.
  const pixels = (b) => {
    const out = [];
    for (let y = b.y; y < b.y + b.h; ++y)
      for (let x = b.x; x < b.x + b.w; ++x) {
        const i = 4 * (y * png.width + x);
        out.push([png.data[i], png.data[i + 1], png.data[i + 2]]);
      }
    return out;
  };
  const colours = (px) => new Set(px.map(([r, g, b]) => ((r >> 3) << 10) | ((g >> 3) << 5) | (b >> 3))).size;
  const share = (px, f) => px.filter(f).length / px.length;
  const near = (c, [r, g, b], d = 12) => Math.abs(c[0] - r) <= d && Math.abs(c[1] - g) <= d && Math.abs(c[2] - b) <= d;

  const cam = pixels(boxes.camera), sem = pixels(boxes.semantic), bel = pixels(boxes.belief);
  const figures = {
    camera_colours: colours(cam), camera_lit: share(cam, ([r, g, b]) => r + g + b > 30),
    semantic_floor: share(sem, (c) => near(c, [150, 150, 150], 4)), semantic_path: share(sem, (c) => near(c, [51, 170, 255], 30)),
    semantic_truth: share(sem, (c) => near(c, [34, 238, 68], 30)),
    belief_colours: colours(bel),
  };
  // A view close to a wall can hold few colours (26 seen in a CI run, against 30 asked then):
  // enough that it is a rendered picture and not a blank or a flat canvas.
  if (figures.camera_colours < 8) fail(`camera panel: ${figures.camera_colours} colours`);
  if (figures.camera_lit < 0.5) fail(`camera panel: ${(100 * figures.camera_lit).toFixed(1)} % lit`);
  // Against the map the page drew, not a fixed share: a room seen from a corridor fills little of the panel.
  figures.semantic_floor_expected = floorShare;
  if (floorShare <= 0) fail("semantic panel: the map the page drew has no free cell");
  if (figures.semantic_floor < 0.5 * floorShare)
    fail(`semantic panel: ${(100 * figures.semantic_floor).toFixed(2)} % floor grey, the map's free cells fill ${(100 * floorShare).toFixed(2)} %`);
  if (figures.semantic_path <= 0) fail("semantic panel: no pixel of the path");
  if (figures.semantic_truth <= 0) fail("semantic panel: no pixel of the true object (the simulator publishes it in this test)");
  if (figures.belief_colours < 8) fail(`belief panel: ${figures.belief_colours} colours`);
  if (state.errors.length) fail(`the page reported errors: ${state.errors.join(" | ")}`);
  if (!/episode \d+/.test(state.text)) fail(`no episode line: '${state.text}'`);
  if (failures.length) {
    console.log("FAIL:\n  " + failures.join("\n  ") + "\n  figures " + JSON.stringify(figures) + " state " + JSON.stringify(state));
    process.exitCode = 1;
  } else {
    console.log(`web view ok: ${JSON.stringify(figures)}; drawn ${JSON.stringify(state.drawn)}; '${state.text}'; screenshot ${shot}`);
  }
} finally {
  await browser.close();
}
