// The viewer: motions side by side, a panel each whose camera follows its figure over the floor,
// played in step with play, pause and a time slider (shorter motions loop); the walk's log and
// the graph beside them. window.viewer is for scripts and tests.
"use strict";

const data = window.VIEWER;
const $ = (id) => document.getElementById(id);
const palette = [0x4878d0, 0xee854a, 0x6acc64, 0xd65f5f, 0x956cb4, 0x8c613c, 0xdc7ec0, 0x797979];
// From the first frame's time to the last's of the longest motion.
const duration = Math.max(...data.motions.map((m) => (m.frames - 1) / data.fps), 0);

// A figure: bones as cylinders and joints as spheres in the motion's colour.
class Figure {
  constructor(motion, colour) {
    this.motion = motion;
    const material = new THREE.MeshLambertMaterial({ color: colour });
    this.group = new THREE.Group();
    this.bones = motion.bones.map(() => this.add(new THREE.Mesh(Figure.bone, material)));
    this.joints = [];
    for (let k = 0; k < motion.points; ++k) this.joints.push(this.add(new THREE.Mesh(Figure.joint, material)));
  }

  add(mesh) {
    this.group.add(mesh);
    return mesh;
  }

  frameAt(seconds) {
    return Math.max(0, Math.floor(seconds * data.fps + 1e-6)) % this.motion.frames;
  }

  point(frame, k, out) {
    const at = 3 * (frame * this.motion.points + k);
    const p = this.motion.positions;
    return out.set(p[at], p[at + 1], p[at + 2]);
  }

  show(seconds) {
    const frame = this.frameAt(seconds);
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
    return frame;
  }

  pelvis(seconds, out) {
    return this.point(this.frameAt(seconds), this.motion.pelvis, out);
  }
}
// The names of three.js release 111 and of today's (its *BufferGeometry went in 144).
Figure.bone = new THREE.CylinderGeometry(0.02, 0.02, 1, 8);
Figure.joint = new THREE.SphereGeometry(0.03, 10, 8);

const hex = (colour) => "#" + colour.toString(16).padStart(6, "0");

// A panel per motion, each its own scene and camera, drawn into one canvas side by side (three
// a row): the camera follows the figure's pelvis from a turn the user can drag, the floor's grid
// moves under it.
class Panel {
  constructor(motion, colour, index) {
    this.figure = new Figure(motion, colour);
    this.scene = new THREE.Scene();
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x888888, 1.0));
    const light = new THREE.DirectionalLight(0xffffff, 0.6);
    light.position.set(1, 2, 3);
    this.scene.add(light);
    // A patch of floor around the figure, all of it in front of the camera (lines that pass
    // behind it are lost by some renderers, SwiftShader's among them).
    this.floor = new THREE.GridHelper(6, 12, 0xaaaaaa, 0xcfcfcf);
    this.scene.add(this.floor);
    this.scene.add(this.figure.group);
    this.camera = new THREE.PerspectiveCamera(35, 1, 0.01, 500);
    this.label = document.createElement("div");
    this.label.className = "panel-label";
    this.label.textContent = `${index + 1}. ${motion.name}`;
    this.label.style.color = hex(colour);
    $("stage").appendChild(this.label);
  }

  draw(seconds, box) {
    const frame = this.figure.show(seconds);
    const target = this.figure.pelvis(seconds, new THREE.Vector3());
    target.y = 0.6;
    const distance = 3.8;
    this.camera.aspect = box.width / box.height;
    this.camera.updateProjectionMatrix();
    this.camera.position.set(target.x + distance * Math.sin(azimuth), 1.3, target.z + distance * Math.cos(azimuth));
    this.camera.lookAt(target);
    // The grid moves by whole cells (0.5), so that the figure is seen to travel over it.
    this.floor.position.set(Math.round(2 * target.x) / 2, 0, Math.round(2 * target.z) / 2);
    renderer.setViewport(box.x, box.y, box.width, box.height);
    renderer.setScissor(box.x, box.y, box.width, box.height);
    renderer.render(this.scene, this.camera);
    this.label.style.left = box.x + 8 + "px";
    this.label.style.top = box.top + 6 + "px";
    return frame;
  }
}

const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setClearColor(0xffffff);
renderer.setScissorTest(true);
$("stage").appendChild(renderer.domElement);
let azimuth = 0.6;
const panels = data.motions.map((m, k) => new Panel(m, palette[k % palette.length], k));
const columns = Math.min(3, panels.length), rows = Math.ceil(panels.length / columns);

data.motions.forEach((m, k) => {
  const item = document.createElement("li");
  item.innerHTML = `<span class="swatch"></span><span class="name"></span> <span class="frame"></span>`;
  item.querySelector(".swatch").style.background = hex(palette[k % palette.length]);
  item.querySelector(".name").textContent = m.name;
  item.id = "motion-" + k;
  $("motions").appendChild(item);
});

let dragging = null;
renderer.domElement.addEventListener("pointerdown", (e) => (dragging = e.clientX));
window.addEventListener("pointerup", () => (dragging = null));
window.addEventListener("pointermove", (e) => {
  if (dragging === null) return;
  azimuth -= (e.clientX - dragging) * 0.01;
  dragging = e.clientX;
  draw();
});

// The log: what the first motion plays now, and a strip of its segments over its length. A log
// comes with its graph, whose clips give the strip its colours.
const segments = data.log || [];
const walkSeconds = data.motions[0].frames / data.fps;
const clipColour = {};
(data.graph ? data.graph.clips : []).forEach((name, k) => {
  clipColour[name] = `hsl(${(k * 137.5) % 360}, 55%, 62%)`;
});
// The first motion's own time: it loops while a longer one plays on.
const walkTime = (seconds) => panels[0].figure.frameAt(seconds) / data.fps;
function segmentAt(seconds) {
  const t = walkTime(seconds);
  return segments.find((s) => t >= s.begin && t < s.end) || null;
}
function describe(s) {
  if (!s) return "";
  if (s.kind === "clip") return `${s.from}, frames ${s.first_frame} to ${s.end_frame - 1}`;
  const what = s.kind === "bridge" ? "Bridge" : "Transition";
  return `${what} from ${s.from} (frame ${s.first_frame}) to ${s.to} (frame ${s.end_frame}), cost ${s.cost.toFixed(3)}`;
}
function drawTimeline(seconds) {
  const canvas = $("timeline");
  const g = canvas.getContext("2d");
  g.clearRect(0, 0, canvas.width, canvas.height);
  const x = (t) => (t / walkSeconds) * canvas.width;
  for (const s of segments) {
    g.fillStyle = s.kind === "clip" ? clipColour[s.from] || "#999" : s.kind === "bridge" ? "#d62728" : "#222";
    g.fillRect(x(s.begin), s.kind === "clip" ? 6 : 2, Math.max(1, x(s.end) - x(s.begin)), s.kind === "clip" ? 24 : 32);
  }
  g.fillStyle = "#000";
  g.fillRect(x(walkTime(seconds)) - 1, 0, 2, canvas.height);
}
if (data.log) {
  $("log-panel").hidden = false;
  $("timeline").addEventListener("click", (e) => {
    const box = e.target.getBoundingClientRect();
    setTime(((e.clientX - box.left) / box.width) * walkSeconds);
    pause();
  });
}

// The graph: transition counts clip by clip, and coverage.
if (data.graph) {
  const graph = data.graph;
  $("graph-panel").hidden = false;
  $("graph-summary").textContent = `${graph.clips.length} clips, ${graph.transition_count} transitions.`;
  const largest = Math.max(1, ...graph.transitions.flat());
  const header = document.createElement("tr");
  header.appendChild(document.createElement("th"));
  graph.clips.forEach((name, k) => {
    const th = document.createElement("th");
    th.textContent = k + 1;
    th.title = name;
    header.appendChild(th);
  });
  $("matrix").appendChild(header);
  graph.transitions.forEach((row, a) => {
    const tr = document.createElement("tr");
    const th = document.createElement("th");
    th.textContent = a + 1;
    th.title = graph.clips[a];
    tr.appendChild(th);
    row.forEach((count, b) => {
      const td = document.createElement("td");
      td.textContent = count || "";
      td.title = `${graph.clips[a]} to ${graph.clips[b]}: ${count}`;
      const shade = count ? 0.15 + 0.85 * (count / largest) : 0;
      td.style.background = count ? `rgba(72, 120, 208, ${shade})` : "";
      td.style.color = shade > 0.6 ? "#fff" : "";
      tr.appendChild(td);
    });
    $("matrix").appendChild(tr);
  });
  graph.clips.forEach((name, k) => {
    const tr = document.createElement("tr");
    const percent = (100 * graph.coverage[k]).toFixed(0);
    tr.innerHTML = `<td>${k + 1}</td><td><span class="swatch"></span><span class="name"></span></td>` +
      `<td><span class="bar"></span> ${percent} %</td>`;
    tr.querySelector(".name").textContent = name;
    tr.querySelector(".swatch").style.background = clipColour[name]; // its colour in the log's strip
    tr.querySelector(".bar").style.width = 0.8 * percent + "px";
    $("coverage").appendChild(tr);
  });
}

// Time, play and pause.
let time = 0, playing = true, last = null, framesDrawn = 0;
$("scrub").max = duration;
$("scrub").step = 1 / data.fps;
function draw() {
  const width = $("stage").clientWidth || 800;
  const panelWidth = Math.floor(width / columns), panelHeight = Math.round(Math.min(1.1 * panelWidth, 620));
  const height = rows * panelHeight;
  if (renderer.domElement.width !== width || renderer.domElement.height !== height) renderer.setSize(width, height);
  // Viewports count from the canvas's bottom left; labels from its top left.
  const frames = panels.map((panel, k) => {
    const column = k % columns, row = Math.floor(k / columns);
    return panel.draw(time, { x: column * panelWidth, y: height - (row + 1) * panelHeight, top: row * panelHeight,
                              width: panelWidth, height: panelHeight });
  });
  $("scrub").value = time;
  $("time").textContent = `${time.toFixed(2)} s of ${duration.toFixed(2)} s, frame ${Math.floor(time * data.fps + 1e-6)}`;
  frames.forEach((frame, k) => ($("motion-" + k).querySelector(".frame").textContent = `frame ${frame} of ${data.motions[k].frames}`));
  if (data.log) {
    $("now-playing").textContent = describe(segmentAt(time));
    drawTimeline(time);
  }
  ++framesDrawn;
}
function setTime(seconds) {
  time = Math.min(duration, Math.max(0, seconds));
  draw();
}
function pause() {
  playing = false;
  $("play").textContent = "Play";
}
function play() {
  playing = true;
  last = null;
  if (time >= duration) time = 0;
  $("play").textContent = "Pause";
}
$("play").addEventListener("click", () => (playing ? pause() : play()));
$("scrub").addEventListener("input", () => {
  pause();
  setTime(Number($("scrub").value));
});
window.addEventListener("keydown", (e) => {
  if (e.code !== "Space" || e.target.tagName === "INPUT") return;
  e.preventDefault();
  playing ? pause() : play();
});
function animate(milliseconds) {
  if (playing) {
    if (last !== null) time += (milliseconds - last) / 1000;
    if (time > duration) time = 0; // loops
    draw();
  }
  last = milliseconds;
  requestAnimationFrame(animate);
}
draw();
requestAnimationFrame(animate);

window.viewer = {
  duration,
  get time() { return time; },
  get framesDrawn() { return framesDrawn; },
  setTime,
  pause,
  play,
  /// The box around every joint of every figure as drawn now, in length units (each figure in
  /// its own panel's scene, all from the origin).
  boundingBox() {
    const box = new THREE.Box3();
    panels.forEach((p) => p.figure.joints.forEach((j) => box.expandByPoint(j.position)));
    return { min: box.min.toArray(), max: box.max.toArray() };
  },
};
