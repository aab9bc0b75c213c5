// glTF exports of every kind of clip in the shared data (Bandai Namco, CMU, the CMU-skeleton
// styles, PyMO's sample, the edge cases), and the glTF that synth, path and period --loop-out
// write, each checked by the Khronos validator and by three.js against `graphbuild fk`
// (gltf_checks.mjs). Synthesized motion is written as BVH too, with the same seed, for fk. Three
// exports are drawn by three.js in headless Chromium, their screenshots kept in WORK_DIR.
//   node gltf_test.mjs GRAPHBUILD DATA_DIR WORK_DIR
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import { checkGltf, renderInBrowser } from "./gltf_checks.mjs";

const [graphbuild, dataDir, work] = process.argv.slice(2);
fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
const run = (...args) => execFileSync(graphbuild, args, { encoding: "utf8" });
const data = (...parts) => path.join(dataDir, ...parts);
const firstIn = (...parts) => data(...parts, fs.readdirSync(data(...parts)).filter((f) => f.endsWith(".bvh")).sort()[0]);
const edgeCases = fs.readdirSync(data("edge_cases"), { recursive: true }).filter((f) => f.endsWith(".bvh"))
  .sort().map((f) => data("edge_cases", f));

let failures = 0;
/// Checks glTF `file` against fk of BVH `bvh`, lengths in `metres` per file unit.
async function check(file, bvh, metres = 0.01) {
  const info = JSON.parse(run("info", "--json", bvh))[0];
  // About 40 frames of each clip, the last among them.
  const stride = Math.max(1, Math.floor(info.frames / 40));
  const fk = JSON.parse(run("fk", bvh, "--stride", String(stride)));
  if (fk.frame_indices.at(-1) !== info.frames - 1) {
    const last = JSON.parse(run("fk", bvh, "--start", String(info.frames - 1)));
    fk.frame_indices.push(info.frames - 1);
    fk.frames.push(last.frames[0]);
  }
  const { problems, summary } = await checkGltf(file, fk, metres, info.length_unit);
  console.log(`${problems.length ? "FAILED" : "ok"}  ${path.basename(file)}: ${summary}`);
  for (const p of problems) console.log(`      ${p}`);
  failures += problems.length > 0;
}

const clips = [
  firstIn("walk_styles", "bandai_namco_1"), firstIn("walk_styles", "bandai_namco_2"),
  firstIn("locomotion", "bandai_namco_2_normal"), data("cmu", "131_02.bvh"), data("cmu", "01_01.bvh"),
  firstIn("walk_styles", "xia_cmu_skeleton"), firstIn("walk_styles", "pymo_emotional"), ...edgeCases,
];
for (const [k, clip] of clips.entries()) {
  // Every other clip as text .gltf, CMU's in their own unit.
  const out = path.join(work, path.basename(clip, ".bvh") + (k % 2 ? ".gltf" : ".glb"));
  const metres = clip.includes("cmu") ? 0.056444 : 0.01;
  run("export", clip, "--out", out, "--metres-per-unit", String(metres));
  await check(out, clip, metres);
}

// Motion the toolkit makes: a random walk, a walk to a goal, one period looped.
const graph = path.join(work, "graph.json");
const locomotion = fs.readdirSync(data("locomotion", "bandai_namco_2_normal")).sort().filter((f) => f.includes("walk"))
  .slice(0, 8).map((f) => data("locomotion", "bandai_namco_2_normal", f));
run("build", ...locomotion, "--out", graph);
for (const [name, args] of [
  ["synth", ["synth", graph, "--seconds", "6", "--seed", "4"]],
  ["path", ["path", graph, "--goal", "150,300"]],
  ["period", ["period", locomotion[0], "--loop-out"]],
]) {
  const bvh = path.join(work, name + ".bvh"), glb = path.join(work, name + ".glb");
  run(...args, ...(name === "period" ? [bvh] : ["--out", bvh]));
  run(...args, ...(name === "period" ? [glb] : ["--out", glb]));
  await check(glb, bvh);
}
// Three of them rendered by three.js in headless Chromium, for the eye: screenshots in WORK_DIR.
const rendered = [path.join(work, "synth.glb"), path.join(work, path.basename(clips[2], ".bvh") + ".glb"),
                  path.join(work, "01_01.glb")];
for (const file of rendered) {
  const { problems, picture } = await renderInBrowser(file, 1.0);
  console.log(`${problems.length ? "FAILED" : "ok"}  ${path.basename(file)} drawn by three.js in Chromium: ${picture}`);
  for (const p of problems) console.log(`      ${p}`);
  failures += problems.length > 0;
}
if (failures) {
  console.error(`FAILED: ${failures} of ${clips.length + 3 + rendered.length} glTF checks`);
  process.exit(1);
}
