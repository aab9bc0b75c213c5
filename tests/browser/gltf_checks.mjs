// Checks of a glTF export: the Khronos glTF validator finds no error and no warning, and three.js
// (GLTFLoader, AnimationMixer, in node) puts every point where `graphbuild fk` puts it.
import fs from "node:fs";
import http from "node:http";
import path from "node:path";
import { fileURLToPath } from "node:url";
import puppeteer from "puppeteer-core";
import validator from "gltf-validator";
import * as THREE from "three";
import { GLTFLoader } from "three/addons/loaders/GLTFLoader.js";

// three.js reads a .gltf's data URI with fetch and reports progress with the browser's
// ProgressEvent, which node lacks.
globalThis.ProgressEvent ??= class extends Event {
  constructor(type, init = {}) {
    super(type);
    Object.assign(this, init);
  }
};

/// The problems found in glTF `file` against `fk` (`graphbuild fk` of the same motion, file
/// units): validator errors and warnings, and points further than 1e-4 length units (`unit`, in
/// file units) from fk at its frames, the glTF's lengths divided by `metres` per file unit.
/// Returns { problems: [...], summary }.
export async function checkGltf(file, fk, metres, unit) {
  const problems = [];
  const bytes = new Uint8Array(fs.readFileSync(file));
  const report = await validator.validateBytes(bytes, { maxIssues: 50 });
  for (const m of report.issues.messages)
    if (m.severity <= 1) problems.push(`validator: ${m.code} at ${m.pointer ?? "?"}: ${m.message}`);

  const data = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  const text = file.endsWith(".gltf");
  const gltf = await new Promise((resolve, reject) =>
    new GLTFLoader().parse(text ? new TextDecoder().decode(bytes) : data, "", resolve, reject));
  // The glTF node behind each three.js object: the exporter's node k is the clip's point k.
  const objectOfNode = [];
  let mesh = null;
  gltf.scene.traverse((object) => {
    if (object.isSkinnedMesh) mesh = object;
    const association = gltf.parser.associations.get(object);
    if (association?.nodes !== undefined && !object.isSkinnedMesh) objectOfNode[association.nodes] ??= object;
  });
  const points = fk.joints.length;
  for (let p = 0; p < points; ++p) {
    if (!objectOfNode[p]) problems.push(`node ${p} (${fk.joints[p]}) is not in the scene`);
    else if (objectOfNode[p].name !== THREE.PropertyBinding.sanitizeNodeName(fk.joints[p]))
      problems.push(`node ${p} is named ${objectOfNode[p].name}, not ${fk.joints[p]}`);
  }
  if (gltf.animations.length !== 1) problems.push(`${gltf.animations.length} animations, expected 1`);
  if (problems.length) return { problems, summary: "" };
  const times = gltf.animations[0].tracks[0].times;
  const mixer = new THREE.AnimationMixer(gltf.scene);
  const action = mixer.clipAction(gltf.animations[0]);
  action.setLoop(THREE.LoopOnce);
  action.clampWhenFinished = true;  // the last key is a pose, not the start again
  action.play();
  let worst = 0, worstAt = "", worstBone = 0, worstBoneAt = "";
  const world = new THREE.Vector3(), vertex = new THREE.Vector3();
  const distance = (v, [x, y, z]) => Math.hypot(v.x / metres - x, v.y / metres - y, v.z / metres - z) / unit;
  const joints = mesh?.geometry.getAttribute("skinIndex");
  fk.frame_indices.forEach((frame, k) => {
    mixer.setTime(times[frame]);
    gltf.scene.updateMatrixWorld(true);
    for (let p = 0; p < points; ++p) {
      objectOfNode[p].getWorldPosition(world);
      const error = distance(world, fk.frames[k][p]);
      if (error > worst) [worst, worstAt] = [error, `frame ${frame}, ${fk.joints[p]}`];
    }
    // The mesh follows the skeleton: each bone's triangles start at its ends, the joint it is
    // skinned to (even triangles) and one of that joint's children (odd ones).
    for (let t = 0; mesh && t < joints.count / 3; ++t) {
      mesh.getVertexPosition(3 * t, vertex);
      const joint = joints.getX(3 * t);
      const ends = t % 2 ? fk.parents.flatMap((parent, c) => (parent === joint ? [c] : [])) : [joint];
      const error = Math.min(...ends.map((c) => distance(vertex, fk.frames[k][c])));
      if (error > worstBone) [worstBone, worstBoneAt] = [error, `frame ${frame}, triangle ${t} of ${fk.joints[joint]}`];
    }
  });
  if (!(worst <= 1e-4))
    problems.push(`three.js puts a point ${worst.toExponential(2)} length units from graphbuild fk (${worstAt})`);
  if (!mesh) problems.push("no skinned mesh");
  else if (!(worstBone <= 1e-4))
    problems.push(`a bone's end is ${worstBone.toExponential(2)} length units from its joint (${worstBoneAt})`);
  const { numErrors, numWarnings, numInfos, numHints } = report.issues;
  return {
    problems,
    summary: `validator ${numErrors} errors, ${numWarnings} warnings, ${numInfos} infos, ${numHints} hints; ` +
      `three.js within ${worst.toExponential(2)} length units of fk, ${fk.frame_indices.length} frames x ${points} points, ` +
      `bones within ${worstBone.toExponential(2)}`,
  };
}

const threeRoot = path.join(path.dirname(fileURLToPath(import.meta.url)), "node_modules", "three");

// The page that draws one glTF file at one time with three.js from npm (ES modules, so served
// over HTTP from this process: browsers load no modules from file://).
const page = (seconds) => `<!DOCTYPE html><html><body style="margin:0">
<script type="importmap">{"imports": {"three": "/three/build/three.module.js", "three/addons/": "/three/examples/jsm/"}}</script>
<script type="module">
import * as THREE from "three";
import { GLTFLoader } from "three/addons/loaders/GLTFLoader.js";
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setSize(640, 480);
document.body.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xffffff);
scene.add(new THREE.HemisphereLight(0xffffff, 0x666666, 1.5));
const sun = new THREE.DirectionalLight(0xffffff, 1.5);
sun.position.set(2, 4, 3);
scene.add(sun);
const gltf = await new GLTFLoader().loadAsync("/model.glb");
scene.add(gltf.scene);
const mixer = new THREE.AnimationMixer(gltf.scene);
mixer.clipAction(gltf.animations[0]).play();
mixer.setTime(${seconds});
gltf.scene.updateMatrixWorld(true);
// Framed on the joints: the skeleton's bones as posed now.
const box = new THREE.Box3();
const joint = new THREE.Vector3();
gltf.scene.traverse((o) => o.isBone && box.expandByPoint(o.getWorldPosition(joint)));
const centre = box.getCenter(new THREE.Vector3()), size = box.getSize(new THREE.Vector3()).length();
const grid = new THREE.GridHelper(4 * size, 16, 0xaaaaaa, 0xdddddd);
grid.position.set(centre.x, box.min.y, centre.z);
scene.add(grid);
const camera = new THREE.PerspectiveCamera(35, 640 / 480, size / 100, size * 100);
camera.position.set(centre.x + 0.8 * size, centre.y + 0.3 * size, centre.z + 1.0 * size);
camera.lookAt(centre);
renderer.render(scene, camera);
window.drawn = true;
</script></body></html>`;

/// Draws glTF `file` at `seconds` with three.js in headless Chromium and saves FILE.png beside
/// it. Returns { problems: [...], picture }: console errors, and a picture with too little drawn.
export async function renderInBrowser(file, seconds, chromium = "/usr/bin/chromium") {
  const server = http.createServer((request, response) => {
    const url = decodeURIComponent(request.url);
    if (url === "/favicon.ico") return response.writeHead(204).end();
    const target = url === "/" ? null : url === "/model.glb" ? file :
      url.startsWith("/three/") ? path.join(threeRoot, path.normalize(url.slice(7))) : undefined;
    if (target === null) {
      response.writeHead(200, { "content-type": "text/html" });
      return response.end(page(seconds));
    }
    if (!target || !fs.existsSync(target)) {
      response.writeHead(404);
      return response.end();
    }
    response.writeHead(200, { "content-type": target.endsWith(".js") ? "text/javascript" : "model/gltf-binary" });
    response.end(fs.readFileSync(target));
  });
  await new Promise((resolve) => server.listen(0, "127.0.0.1", resolve));
  const browser = await puppeteer.launch({
    executablePath: chromium,
    headless: true,
    args: ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader"],
  });
  const problems = [];
  const picture = file + ".png";
  try {
    const tab = await browser.newPage();
    await tab.setViewport({ width: 640, height: 480 });
    tab.on("pageerror", (e) => problems.push(String(e)));
    tab.on("console", (m) => m.type() === "error" && problems.push(m.text()));
    await tab.goto(`http://127.0.0.1:${server.address().port}/`, { waitUntil: "load" });
    await tab.waitForFunction(() => window.drawn === true, { timeout: 20000 });
    await tab.screenshot({ path: picture });
    // The bone mesh is grey-blue and lit: some thousands of its pixels, not the white background.
    const shaded = await tab.evaluate(() => {
      const c = document.querySelector("canvas");
      const copy = document.createElement("canvas");
      copy.width = c.width;
      copy.height = c.height;
      const g = copy.getContext("2d");
      g.drawImage(c, 0, 0);
      const data = g.getImageData(0, 0, c.width, c.height).data;
      let n = 0;
      for (let k = 0; k < data.length; k += 4) n += data[k + 2] > data[k] + 12 && data[k + 2] < 250;
      return n;
    });
    if (shaded < 2000) problems.push(`only ${shaded} pixels of the bone mesh drawn`);
  } catch (e) {
    problems.push(String(e));
  } finally {
    await browser.close();
    server.close();
  }
  return { problems, picture };
}
