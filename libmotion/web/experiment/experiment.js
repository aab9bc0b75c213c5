// The perceptual experiment: four walks per trial, the participant picks the two most alike.
// Answers are kept in localStorage under the plan's id, so a reload resumes where it stopped.
"use strict";

const plan = window.EXPERIMENT;
const storageKey = "motiongraph-experiment:" + plan.id;
const $ = (id) => document.getElementById(id);
const fresh = () => ({ participant: "", answers: [], onBreak: false });

// Where the browser keeps no storage (blocked, private mode, full), the experiment still runs;
// only a reload would lose the answers, and the page says so.
function load() {
  try {
    const saved = JSON.parse(localStorage.getItem(storageKey) || "null");
    if (saved && Array.isArray(saved.answers)) return saved;
  } catch (e) {
    $("storage-warning").hidden = false;
  }
  return fresh();
}
let state = load();

function save() {
  try {
    localStorage.setItem(storageKey, JSON.stringify(state));
  } catch (e) {
    $("storage-warning").hidden = false;
  }
}

function votesJson() {
  const trials = state.answers.map((a) => ({ shown: a.shown, chosen: a.chosen, participant: a.participant }));
  return JSON.stringify({ clips: plan.clips, trials: trials }, null, 2) + "\n";
}

function download() {
  const url = URL.createObjectURL(new Blob([votesJson()], { type: "application/json" }));
  const link = document.createElement("a");
  link.href = url;
  link.download = "votes.json";
  document.body.appendChild(link);
  link.click();
  link.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

// A neutral figure: grey bones as cylinders and joints as spheres, played in a loop.
class Figure {
  constructor(motion, material) {
    this.motion = motion;
    this.group = new THREE.Group();
    this.bones = motion.bones.map(() => {
      const mesh = new THREE.Mesh(Figure.bone, material);
      this.group.add(mesh);
      return mesh;
    });
    this.joints = [];
    for (let k = 0; k < motion.points; ++k) {
      const mesh = new THREE.Mesh(Figure.joint, material);
      this.group.add(mesh);
      this.joints.push(mesh);
    }
  }

  point(frame, k, out) {
    const at = 3 * (frame * this.motion.points + k);
    const p = this.motion.positions;
    return out.set(p[at], p[at + 1], p[at + 2]);
  }

  show(seconds) {
    const frame = Math.floor(seconds * plan.fps) % this.motion.frames;
    const a = new THREE.Vector3(), b = new THREE.Vector3(), up = new THREE.Vector3(0, 1, 0);
    this.joints.forEach((mesh, k) => this.point(frame, k, mesh.position));
    this.motion.bones.forEach(([child, parent], n) => {
      this.point(frame, child, a);
      this.point(frame, parent, b);
      const mesh = this.bones[n];
      const length = a.distanceTo(b);
      mesh.visible = length > 1e-6;
      if (!mesh.visible) return;
      mesh.position.copy(a).add(b).multiplyScalar(0.5);
      mesh.scale.set(1, length, 1);
      mesh.quaternion.setFromUnitVectors(up, b.sub(a).normalize());
    });
  }
}
// The names of three.js release 111 and of today's (its *BufferGeometry went in 144).
Figure.bone = new THREE.CylinderGeometry(0.025, 0.025, 1, 8);
Figure.joint = new THREE.SphereGeometry(0.035, 10, 8);

// One panel per shown walk, all with the same camera: a side view framing the tallest figure.
class Panel {
  constructor(index) {
    this.element = document.createElement("div");
    this.element.className = "panel";
    this.element.id = "panel-" + index;
    this.label = document.createElement("div");
    this.label.className = "label";
    this.label.textContent = "ABCD"[index];
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setSize(320, 400);
    this.renderer.setClearColor(0xffffff);
    this.element.appendChild(this.renderer.domElement);
    this.element.appendChild(this.label);
    this.scene = new THREE.Scene();
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x888888, 1.0));
    const light = new THREE.DirectionalLight(0xffffff, 0.6);
    light.position.set(1, 2, 3);
    this.scene.add(light);
    const floor = new THREE.GridHelper(4 * plan.height, 8, 0xbbbbbb, 0xdddddd);
    this.scene.add(floor);
    this.camera = new THREE.PerspectiveCamera(30, 320 / 400, 0.01, 100 * plan.height);
    const distance = 2.6 * plan.height;
    this.camera.position.set(0, 0.55 * plan.height, distance);
    this.camera.lookAt(0, 0.5 * plan.height, 0);
    this.material = new THREE.MeshLambertMaterial({ color: 0x8a8a8a });
    this.figure = null;
  }

  play(name) {
    if (this.figure) this.scene.remove(this.figure.group);
    this.figure = new Figure(plan.motions[name], this.material);
    this.scene.add(this.figure.group);
    this.element.dataset.clip = name;
  }

  draw(seconds) {
    if (!this.figure) return;
    this.figure.show(seconds);
    this.renderer.render(this.scene, this.camera);
  }
}

const panels = [0, 1, 2, 3].map((k) => new Panel(k));
panels.forEach((panel) => $("panels").appendChild(panel.element));
let picked = [];
let shownTrial = -1;

function showPicks() {
  panels.forEach((panel, k) => panel.element.classList.toggle("picked", picked.includes(k)));
  $("confirm").disabled = picked.length !== 2;
}

// A double click is two clicks: the second, on the same walk within 0.3 s, would unpick it.
let lastClick = { index: -1, time: 0 };

function pick(index) {
  const now = performance.now();
  if (index === lastClick.index && now - lastClick.time < 300) return;
  lastClick = { index: index, time: now };
  const at = picked.indexOf(index);
  if (at >= 0) picked.splice(at, 1);
  else if (picked.length < 2) picked.push(index);
  showPicks();
}
panels.forEach((panel, k) => panel.element.addEventListener("click", () => pick(k)));

function showScreen(id) {
  for (const screen of document.querySelectorAll(".screen")) screen.hidden = screen.id !== id;
}

function render() {
  const done = state.answers.length;
  const total = plan.trials.length;
  $("progress-fill").style.width = total > 0 ? (100 * done) / total + "%" : "0";
  $("download").disabled = done === 0;
  if (!state.participant) {
    $("progress").textContent = total + " trials";
    showScreen("start-screen");
  } else if (done >= total) {
    $("progress").textContent = "Done: " + total + " of " + total;
    showScreen("done-screen");
  } else if (state.onBreak) {
    $("progress").textContent = done + " of " + total + " answered";
    showScreen("break-screen");
  } else {
    $("progress").textContent = "Trial " + (done + 1) + " of " + total;
    if (shownTrial !== done) {
      plan.trials[done].shown.forEach((name, k) => panels[k].play(name));
      shownTrial = done;
      picked = [];
      showPicks();
    }
    showScreen("trial-screen");
  }
}

$("participant").addEventListener("input", () => {
  $("start").disabled = $("participant").value.trim() === "";
});
$("start").addEventListener("click", () => {
  state.participant = $("participant").value.trim();
  save();
  render();
});
$("confirm").addEventListener("click", () => {
  if (picked.length !== 2) return;
  const trial = plan.trials[state.answers.length];
  const chosen = picked.slice().sort((a, b) => a - b).map((k) => trial.shown[k]);
  state.answers.push({ shown: trial.shown, chosen: chosen, participant: state.participant });
  const done = state.answers.length;
  state.onBreak = plan.break_every > 0 && done % plan.break_every === 0 && done < plan.trials.length;
  save();
  render();
});
$("continue").addEventListener("click", () => {
  state.onBreak = false;
  save();
  render();
});
$("next-participant").addEventListener("click", () => {
  if (!window.confirm("Start again for a new participant? Download this one's votes first.")) return;
  state = fresh();
  save();
  shownTrial = -1;
  $("participant").value = "";
  $("start").disabled = true;
  render();
});
$("download").addEventListener("click", download);

function animate(milliseconds) {
  if (!$("trial-screen").hidden) panels.forEach((panel) => panel.draw(milliseconds / 1000));
  requestAnimationFrame(animate);
}

render();
requestAnimationFrame(animate);
