// Checks of a glTF export: the Khronos glTF validator finds no error and no warning, and three.js
// (GLTFLoader, AnimationMixer, in node) puts every point where `graphbuild fk` puts it.
import fs from "node:fs";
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
  if (gltf.animations.length !== 1 || problems.length) {
    problems.push(`${gltf.animations.length} animations, expected 1`);
    return { problems, summary: "" };
  }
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
