// The viewer in headless Chromium: a graph built from real walks, a 4 s synthesized walk with its
// log and two longer source clips beside it. The page must load from its folder with no server
// and no network, draw its first frame with no console error, move the figures when the time
// slider moves, say what the log plays at that time (the walk looping while the clips play on),
// end on the last frames, and show the graph's matrix and coverage; a page of one clip alone
// too. Screenshots go to the artifacts folder.
//   node viewer_test.mjs GRAPHBUILD DATA_DIR WORK_DIR [CHROMIUM]
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import puppeteer from "puppeteer-core";

const [graphbuild, dataDir, work, chromium = "/usr/bin/chromium"] = process.argv.slice(2);
const fail = (message) => {
  console.error("FAILED: " + message);
  process.exit(1);
};
const check = (ok, message) => ok || fail(message);

fs.rmSync(work, { recursive: true, force: true });
const page = path.join(work, "page"), artifacts = path.join(work, "screenshots");
for (const dir of [page, artifacts]) fs.mkdirSync(dir, { recursive: true });
const folder = path.join(dataDir, "locomotion", "bandai_namco_2_normal");
const clips = fs.readdirSync(folder).filter((f) => f.includes("walk_normal")).sort().slice(0, 6).map((f) => path.join(folder, f));
const graph = path.join(work, "graph.json"), walk = path.join(work, "walk.bvh"), log = path.join(work, "walk.log.json");
const run = (...args) => execFileSync(graphbuild, args, { encoding: "utf8", stdio: ["ignore", "pipe", "pipe"] });
run("build", ...clips, "--out", graph, "--quiet");
run("synth", graph, "--seconds", "4", "--seed", "2", "--out", walk, "--log", log);
run("view", walk, clips[0], clips[1], "--graph", graph, "--log", log, "--out", page);
const alone = path.join(work, "alone");
run("view", clips[2], "--out", alone);
const graphJson = JSON.parse(fs.readFileSync(graph, "utf8"));
const logJson = JSON.parse(fs.readFileSync(log, "utf8"));

const browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  args: ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--window-size=1400,900"],
});
try {
  const tab = await browser.newPage();
  await tab.setViewport({ width: 1400, height: 900 });
  const errors = [], remote = [];
  tab.on("pageerror", (e) => errors.push(String(e)));
  tab.on("console", (m) => m.type() === "error" && errors.push(m.text()));
  await tab.setRequestInterception(true);
  tab.on("request", (request) => {
    if (request.url().startsWith("file://")) return request.continue();
    remote.push(request.url());
    request.abort();
  });
  await tab.goto("file://" + path.join(page, "index.html"), { waitUntil: "load" });
  await tab.waitForFunction(() => window.viewer && window.viewer.framesDrawn > 0, { timeout: 20000 });
  const text = (selector) => tab.$eval(selector, (e) => e.textContent);

  // Scrubs with the slider as a user would, then reads where the figures are.
  const scrubTo = async (seconds) => {
    await tab.$eval("#scrub", (slider, s) => {
      slider.value = s;
      slider.dispatchEvent(new Event("input", { bubbles: true }));
    }, seconds);
    return tab.evaluate(() => ({ time: window.viewer.time, box: window.viewer.boundingBox() }));
  };
  const early = await scrubTo(1);
  await tab.screenshot({ path: path.join(artifacts, "viewer_1s.png") });
  const late = await scrubTo(3.5);
  await tab.screenshot({ path: path.join(artifacts, "viewer_3.5s.png") });
  check(Math.abs(early.time - 1) < 0.05 && Math.abs(late.time - 3.5) < 0.05, `the slider set the time to ${early.time} and ${late.time}, not 1 and 3.5`);
  check(await tab.$eval("#play", (b) => b.textContent === "Play"), "scrubbing did not pause the playback");
  const moved = Math.max(...[0, 2].map((axis) => Math.abs(late.box.min[axis] - early.box.min[axis])));
  check(moved > 0.5, `the figures' bounding box moved ${moved.toFixed(3)} length units between 1 s and 3.5 s of walking`);
  await scrubTo(7);
  check(early.box.max[1] > 1, `the figures are ${early.box.max[1]} length units tall: not drawn`);

  // What the log plays at 7 s, as the page says it: the 4 s walk has looped (120 frames at the
  // page's 30 fps) and is at its frame 90.
  const at = Math.floor(7 / logJson.frame_time + 1e-6) % logJson.frames;
  const segment = logJson.segments.find((s) => at >= s.output[0] && at < s.output[1]);
  check(segment, "the log has no segment at 7 s");
  const nowPlaying = await text("#now-playing");
  const clipName = segment.kind === "clip" ? segment.clip_name : segment.from.clip_name;
  const expected = segment.kind === "clip" ? clipName : (segment.bridge ? "Bridge from " : "Transition from ") + clipName;
  check(nowPlaying.startsWith(expected),
        `at 7 s the page says '${nowPlaying}'; the log plays ${JSON.stringify(segment)}`);

  // The graph: a row per clip (and the header) in the matrix, a coverage row per clip, and as
  // many transitions in the matrix as the graph holds.
  const rows = await tab.$$eval("#matrix tr", (r) => r.length);
  check(rows === graphJson.clips.length + 1, `the matrix has ${rows} rows for ${graphJson.clips.length} clips`);
  const counted = await tab.$$eval("#matrix td", (cells) => cells.reduce((sum, c) => sum + Number(c.textContent || 0), 0));
  check(counted === graphJson.transitions.length, `the matrix counts ${counted} transitions, the graph has ${graphJson.transitions.length}`);
  const coverage = await tab.$$eval("#coverage tr", (r) => r.length);
  check(coverage === graphJson.clips.length, `coverage has ${coverage} rows for ${graphJson.clips.length} clips`);

  // The slider's end is every motion's last frame, or the looping walk's frame there.
  await scrubTo(1e6);
  const frames = await tab.$$eval("#motions .frame", (items) => items.map((i) => i.textContent));
  const last = await tab.evaluate(() => VIEWER.motions.map((m) => m.frames));
  const longest = Math.max(...last);
  frames.forEach((text, k) => {
    const expected = (longest - 1) % last[k];
    check(text === `frame ${expected} of ${last[k]}`, `at the end motion ${k + 1} shows '${text}', not frame ${expected} of ${last[k]}`);
  });

  // Play runs the time on.
  await tab.click("#play");
  await new Promise((r) => setTimeout(r, 600));
  const playing = await tab.evaluate(() => window.viewer.time);
  // From the end Play starts again at 0.
  check(playing > 0.1 && playing < 3, `0.6 s after Play at the end the time is ${playing}`);

  // One clip alone: no log, no graph, no error.
  await tab.goto("file://" + path.join(alone, "index.html"), { waitUntil: "load" });
  await tab.waitForFunction(() => window.viewer && window.viewer.framesDrawn > 0, { timeout: 20000 });
  await scrubTo(2);
  check(await tab.$eval("#log-panel", (e) => e.hidden) && await tab.$eval("#graph-panel", (e) => e.hidden),
        "the page of one clip shows a log or a graph panel");
  await tab.screenshot({ path: path.join(artifacts, "viewer_one_clip.png") });

  check(remote.length === 0, "the page asked the network for " + remote.join(", "));
  check(errors.length === 0, "the page logged errors: " + errors.join("; "));
  console.log(`viewer: first frame drawn, the figures moved ${moved.toFixed(2)} length units from 1 s to 3.5 s, ` +
              `'${nowPlaying}' at 7 s, ${rows - 1} x ${rows - 1} matrix; screenshots in ${artifacts}`);
} finally {
  await browser.close();
}
