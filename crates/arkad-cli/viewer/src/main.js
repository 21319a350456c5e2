// The page of `arkad view`. Every number it shows comes from the arkad server's JSON API
// (documented in crates/arkad-cli/src/commands/view/mod.rs); this file only places the
// points and transforms it is given and draws them with three.js.

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const $ = (id) => document.getElementById(id);

// ---------------------------------------------------------------------------------------
// Talking to the server

async function api(method, path, body, contentType = 'application/json') {
  const init = { method, headers: {} };
  if (body !== undefined) {
    init.body = body;
    init.headers['Content-Type'] = contentType;
  }
  const response = await fetch(path, init);
  let value = null;
  try {
    value = await response.json();
  } catch (e) {
    throw new Error(`${path}: HTTP ${response.status}, not JSON`);
  }
  if (!response.ok) {
    throw new Error(value && value.error ? value.error : `${path}: HTTP ${response.status}`);
  }
  return value;
}

// A mesh, fetched once by its id and kept: every element naming it reuses the same parts.
const meshCache = new Map(); // id → Promise<[{ geometry, color }]>
let meshFetches = 0;

function fetchMesh(id) {
  if (!meshCache.has(id)) {
    meshFetches += 1;
    document.body.dataset.meshFetches = String(meshFetches);
    meshCache.set(id, fetch(`/api/mesh/${id}`).then(async (response) => {
      if (!response.ok) throw new Error(`/api/mesh/${id}: HTTP ${response.status}`);
      return decodeMesh(await response.arrayBuffer());
    }));
  }
  return meshCache.get(id);
}

// The server's mesh encoding (crates/arkad-cli/src/commands/view/scene.rs): little-endian
// 4-byte fields, read in place by typed arrays (little-endian on every platform browsers run on).
function decodeMesh(buffer) {
  const view = new DataView(buffer);
  const magic = String.fromCharCode(...new Uint8Array(buffer, 0, 4));
  if (magic !== 'ARKM' || view.getUint32(4, true) !== 1) throw new Error('not an arkad mesh');
  const parts = [];
  let at = 12;
  for (let p = view.getUint32(8, true); p > 0; p -= 1) {
    const vertices = view.getUint32(at, true);
    const triangles = view.getUint32(at + 4, true);
    const color = view.getUint32(at + 8, true)
      ? [0, 1, 2, 3].map((k) => view.getFloat32(at + 12 + 4 * k, true))
      : null;
    at += 28;
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(buffer, at, 3 * vertices), 3));
    at += 12 * vertices;
    geometry.setIndex(new THREE.BufferAttribute(new Uint32Array(buffer, at, 3 * triangles), 1));
    at += 12 * triangles;
    geometry.computeVertexNormals();
    parts.push({ geometry, color });
  }
  return parts;
}

function showStatus(message) {
  $('status').textContent = message || '';
}

// ---------------------------------------------------------------------------------------
// Formatting

function fixed(v, digits = 6) {
  if (typeof v !== 'number' || !Number.isFinite(v)) return '∞';
  const s = v.toFixed(digits);
  return /^-0\.0*$/.test(s) ? s.slice(1) : s;
}

function scientific(v) {
  if (typeof v !== 'number' || !Number.isFinite(v)) return '∞';
  return v.toExponential(6);
}

// Row-major 4×4 nested list → THREE.Matrix4.
function matrix(rows) {
  const m = new THREE.Matrix4();
  m.set(...rows[0], ...rows[1], ...rows[2], ...rows[3]);
  return m;
}

const vec = (p) => new THREE.Vector3(p[0], p[1], p[2]);

// ---------------------------------------------------------------------------------------
// The 3-D scene (optional: the readouts work without WebGL)

class Scene {
  constructor(container, length) {
    this.length = length;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xfbfcfd);
    this.camera = new THREE.PerspectiveCamera(40, 1, length * 1e-3, length * 100);
    this.camera.up.set(0, 0, 1);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener('change', () => this.requestRender());

    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8894a0, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(1, -2, 3);
    this.scene.add(sun);

    const grid = new THREE.GridHelper(2 * length, 20, 0xb8c0ca, 0xdde2e8);
    grid.rotation.x = Math.PI / 2; // the world's x-y plane (z up)
    // The world's floor grid and axes: the reference the grid toggle shows or hides.
    this.grid = new THREE.Group();
    this.grid.add(grid, this.triad(0.08 * length, 0.004 * length));
    this.scene.add(this.grid);

    this.linkRadius = 0.012 * length;
    this.cylinder = new THREE.CylinderGeometry(1, 1, 1, 20);
    this.sphere = new THREE.SphereGeometry(1, 24, 16);
    this.linkMaterial = new THREE.MeshStandardMaterial({ color: 0x8a96a3, metalness: 0.2, roughness: 0.55 });
    this.jointMaterial = new THREE.MeshStandardMaterial({ color: 0xe8892b, roughness: 0.5 });
    this.prismaticMaterial = new THREE.MeshStandardMaterial({ color: 0x2b9be8, roughness: 0.5 });

    this.links = new THREE.Group();
    this.axes = new THREE.Group();
    this.frames = new THREE.Group();
    this.scene.add(this.links, this.axes, this.frames);

    // The links' shapes: per link one group placed at world_from_link, its elements inside.
    this.visuals = new THREE.Group();
    this.collisions = new THREE.Group();
    this.fallback = new THREE.Group();
    this.scene.add(this.visuals, this.collisions, this.fallback);
    this.collisionMaterial = new THREE.MeshStandardMaterial({
      color: 0xd8513b, transparent: true, opacity: 0.35, depthWrite: false, side: THREE.DoubleSide,
    });
    // Links in collision: every shape of theirs is drawn with this material instead.
    this.collidingMaterial = new THREE.MeshStandardMaterial({ color: 0xff0000, roughness: 0.6 });
    this.linkNames = [];
    this.drawnVisuals = 0;
    this.userMoved = false;
    this.controls.addEventListener('start', () => { this.userMoved = true; });

    this.ee = this.triad(0.12 * length, 0.006 * length);
    this.ee.matrixAutoUpdate = false;
    this.scene.add(this.ee);

    this.ellipsoid = new THREE.Mesh(
      this.sphere,
      new THREE.MeshStandardMaterial({ color: 0x3b6fd8, transparent: true, opacity: 0.3, depthWrite: false }),
    );
    this.ellipsoid.matrixAutoUpdate = false;
    this.scene.add(this.ellipsoid);

    this.framed = false;
    this.pending = false;
    new ResizeObserver(() => this.resize(container)).observe(container);
    this.resize(container);
  }

  resize(container) {
    const w = Math.max(container.clientWidth, 1);
    const h = Math.max(container.clientHeight, 1);
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.requestRender();
  }

  requestRender() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      this.renderer.render(this.scene, this.camera);
      this.drawn = (this.drawn || 0) + 1;
      document.body.dataset.frames = String(this.drawn);
    });
  }

  // Red, green, blue arrows along a frame's x, y, z.
  triad(size, radius) {
    const group = new THREE.Group();
    const colors = [0xd83b3b, 0x3bb24a, 0x3b6fd8];
    const directions = [new THREE.Vector3(1, 0, 0), new THREE.Vector3(0, 1, 0), new THREE.Vector3(0, 0, 1)];
    const shaft = new THREE.CylinderGeometry(radius, radius, size * 0.8, 12);
    const head = new THREE.ConeGeometry(radius * 2.4, size * 0.2, 16);
    const up = new THREE.Vector3(0, 1, 0);
    directions.forEach((d, k) => {
      const material = new THREE.MeshStandardMaterial({ color: colors[k], roughness: 0.6 });
      const s = new THREE.Mesh(shaft, material);
      const h = new THREE.Mesh(head, material);
      const q = new THREE.Quaternion().setFromUnitVectors(up, d);
      s.quaternion.copy(q);
      h.quaternion.copy(q);
      s.position.copy(d).multiplyScalar(size * 0.4);
      h.position.copy(d).multiplyScalar(size * 0.9);
      group.add(s, h);
    });
    return group;
  }

  // A cylinder of the given radius between two points (nothing for coincident points).
  bar(start, end, radius, material) {
    const dir = new THREE.Vector3().subVectors(end, start);
    const len = dir.length();
    const mesh = new THREE.Mesh(this.cylinder, material);
    if (len > 0) mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), dir.divideScalar(len));
    mesh.position.addVectors(start, end).multiplyScalar(0.5);
    mesh.scale.set(radius, Math.max(len, 1e-9), radius);
    return mesh;
  }

  // A material of an RGBA colour in 0..1 (sRGB, as URDF and COLLADA give it).
  static paint(rgba) {
    const color = new THREE.Color().setRGB(rgba[0], rgba[1], rgba[2], THREE.SRGBColorSpace);
    const opaque = rgba[3] >= 1;
    return new THREE.MeshStandardMaterial({
      color, metalness: 0.1, roughness: 0.6, side: THREE.DoubleSide,
      transparent: !opaque, opacity: rgba[3], depthWrite: opaque,
    });
  }

  // One element's object: the primitive, or the mesh's parts once fetched (`then` is called
  // with the object when it is in the scene). Colour: the URDF material, else the mesh's own,
  // else grey.
  element(e, material, then) {
    const holder = new THREE.Group();
    holder.matrixAutoUpdate = false;
    holder.matrix.copy(matrix(e.origin));
    const own = material || (e.rgba ? Scene.paint(e.rgba) : null);
    const primitive = {
      box: () => new THREE.BoxGeometry(...e.size),
      // three.js cylinders run along y, URDF's along z.
      cylinder: () => new THREE.CylinderGeometry(e.radius, e.radius, e.length, 32).rotateX(Math.PI / 2),
      sphere: () => new THREE.SphereGeometry(e.radius, 32, 16),
    }[e.type];
    if (primitive) {
      holder.add(new THREE.Mesh(primitive(), own || this.linkMaterial));
      then(holder);
    } else if (e.type === 'mesh' && e.mesh !== null) {
      holder.matrix.multiply(new THREE.Matrix4().makeScale(...e.scale));
      return fetchMesh(e.mesh).then((parts) => {
        for (const part of parts) {
          const m = own || (part.color ? Scene.paint(part.color) : this.greyMaterial());
          holder.add(new THREE.Mesh(part.geometry, m));
        }
        then(holder);
      });
    }
    return Promise.resolve();
  }

  greyMaterial() {
    if (!this.grey) this.grey = Scene.paint([0.69, 0.71, 0.74, 1]);
    return this.grey;
  }

  // Builds every link's visual and collision objects; resolves when every mesh is drawn.
  buildGeometry(geometry) {
    const pending = [];
    this.linkNames = geometry.links.map((l) => l.link);
    for (const link of geometry.links) {
      const v = new THREE.Group();
      const c = new THREE.Group();
      for (const g of [v, c]) g.matrixAutoUpdate = false;
      this.visuals.add(v);
      this.collisions.add(c);
      for (const e of link.visuals) {
        pending.push(this.element(e, null, (o) => { v.add(o); this.drawnVisuals += 1; this.requestRender(); }));
      }
      for (const e of link.collisions) {
        pending.push(this.element(e, this.collisionMaterial, (o) => { c.add(o); this.requestRender(); }));
      }
    }
    return Promise.allSettled(pending);
  }

  clear(group) {
    for (const child of [...group.children]) {
      group.remove(child);
      if (child.userData.ownMaterial) child.material.dispose();
    }
  }

  update(state, kinds, show) {
    const r = this.linkRadius;
    this.clear(this.links);
    for (const [a, b] of state.links) {
      this.links.add(this.bar(vec(a), vec(b), r, this.linkMaterial));
    }
    this.clear(this.axes);
    this.clear(this.frames);
    state.joints.forEach((j, k) => {
      const o = vec(j.origin);
      const u = vec(j.axis);
      const prismatic = kinds[k] === 'prismatic';
      const material = prismatic ? this.prismaticMaterial : this.jointMaterial;
      // The joint: a short thick cylinder along its axis.
      const half = u.clone().multiplyScalar(2.5 * r);
      this.links.add(this.bar(o.clone().sub(half), o.clone().add(half), 2.0 * r, material));
      // The axis line, drawn well past the joint.
      const reach = u.clone().multiplyScalar(0.09 * this.length);
      this.axes.add(this.bar(o.clone().sub(reach), o.clone().add(reach), 0.25 * r, material));
      const frame = this.triad(0.05 * this.length, 0.0025 * this.length);
      frame.matrixAutoUpdate = false;
      frame.matrix.copy(matrix(j.pose));
      this.frames.add(frame);
    });
    state.link_poses.forEach((pose, k) => {
      for (const group of [this.visuals.children[k], this.collisions.children[k]]) {
        if (group) group.matrix.copy(matrix(pose));
      }
    });
    this.paintCollisions(state.collision ? state.collision.colliding_links : []);
    this.clear(this.fallback);
    for (const [a, b] of state.fallback_links) {
      this.fallback.add(this.bar(vec(a), vec(b), r, this.linkMaterial));
    }
    this.links.visible = show.skeleton;
    this.visuals.visible = show.visual;
    this.fallback.visible = show.visual && !show.skeleton;
    this.collisions.visible = show.collision;
    this.grid.visible = show.grid;
    this.axes.visible = show.axes;
    this.frames.visible = show.frames;
    this.ee.matrix.copy(matrix(state.ee.pose));
    this.ellipsoid.matrix.copy(matrix(state.ellipsoid.world_from_ellipsoid));
    this.ellipsoid.visible = show.ellipsoid;
    if (!this.framed) {
      this.frameView();
      this.framed = true;
    }
    this.requestRender();
  }

  // Draws the shapes of the links named in red, and every other link's in its own material.
  paintCollisions(names) {
    const red = new Set(names);
    this.linkNames.forEach((name, k) => {
      for (const group of [this.visuals.children[k], this.collisions.children[k]]) {
        if (!group) continue;
        group.traverse((o) => {
          if (!o.isMesh) return;
          if (o.userData.baseMaterial === undefined) o.userData.baseMaterial = o.material;
          o.material = red.has(name) ? this.collidingMaterial : o.userData.baseMaterial;
        });
      }
    });
  }

  // The colour (hex) a link's first visual shape is drawn with, for tests.
  linkColour(name) {
    const k = this.linkNames.indexOf(name);
    const group = k < 0 ? null : this.visuals.children[k];
    let found = null;
    if (group) group.traverse((o) => { if (found === null && o.isMesh) found = o.material.color.getHexString(); });
    return found;
  }

  // Points the camera at the robot from the front-right, above, at a distance that shows all
  // of it: its drawn shapes when there are any, else the stick figure.
  frameView() {
    this.scene.updateMatrixWorld(true);
    const box = new THREE.Box3().setFromObject(this.links);
    if (this.drawnVisuals > 0) box.union(new THREE.Box3().setFromObject(this.visuals));
    const center = box.getCenter(new THREE.Vector3());
    const radius = Math.max(box.getBoundingSphere(new THREE.Sphere()).radius, 0.1 * this.length);
    // The bounding sphere fits the narrower of the two fields of view, with a 15 % margin.
    const vertical = THREE.MathUtils.degToRad(this.camera.fov) / 2;
    const half = Math.min(vertical, Math.atan(Math.tan(vertical) * this.camera.aspect));
    const distance = (1.15 * radius) / Math.sin(half);
    this.controls.target.copy(center);
    this.camera.position.copy(center).add(new THREE.Vector3(1.1, -1.5, 0.8).normalize().multiplyScalar(distance));
    this.controls.update();
    this.requestRender();
  }

  // The camera's view-projection (column-major) and the canvas, for tests that check where
  // the robot is drawn.
  cameraInfo() {
    this.camera.updateMatrixWorld(true);
    const m = new THREE.Matrix4().multiplyMatrices(this.camera.projectionMatrix, this.camera.matrixWorldInverse);
    const rect = this.renderer.domElement.getBoundingClientRect();
    return { viewProjection: m.elements, left: rect.left, top: rect.top, width: rect.width, height: rect.height };
  }
}

// ---------------------------------------------------------------------------------------
// The page

const page = {
  model: null,
  scene: null,
  sliders: [],
  valueLabels: [],
  queue: new Map(), // joint name → value, waiting to be sent
  sending: false,
  trajectory: null,
  playing: false,
  time: 0,
  renders: 0,
  show: { visual: true, collision: false, skeleton: true, axes: true, frames: false, ellipsoid: true, grid: true },
  lastState: null,
};

function jointKinds() {
  return page.model.joints.map((j) => j.kind);
}

function render(state, { moveSliders = true } = {}) {
  page.lastState = state;
  const ee = state.ee;
  [['ee-x', ee.position[0]], ['ee-y', ee.position[1]], ['ee-z', ee.position[2]],
    ['ee-roll', ee.rpy[0]], ['ee-pitch', ee.rpy[1]], ['ee-yaw', ee.rpy[2]],
    ['ee-roll-deg', state.ee_rpy_deg[0]], ['ee-pitch-deg', state.ee_rpy_deg[1]], ['ee-yaw-deg', state.ee_rpy_deg[2]],
    ['ee-qw', ee.quaternion_wxyz[0]], ['ee-qx', ee.quaternion_wxyz[1]],
    ['ee-qy', ee.quaternion_wxyz[2]], ['ee-qz', ee.quaternion_wxyz[3]]]
    .forEach(([id, v]) => { $(id).textContent = fixed(v); });
  const m = state.manipulability;
  $('manipulability').textContent = scientific(m.measure);
  $('condition').textContent = m.condition_number === null ? '∞' : scientific(m.condition_number);
  state.ellipsoid.radii.forEach((v, k) => { $(`ellipsoid-r${k + 1}`).textContent = fixed(v); });
  $('warnings').textContent = state.warnings.join('; ');
  const c = state.collision;
  $('collision-panel').hidden = !c;
  if (c) {
    $('collision-state').textContent = c.in_collision ? 'COLLISION' : 'free';
    $('collision-pair').textContent = c.closest ? `${c.closest.a} – ${c.closest.b}` : '–';
    $('collision-distance').textContent = c.closest ? fixed(c.closest.distance) : '–';
    $('collision-links').textContent = c.colliding_links.join(', ') || '–';
  }
  state.q.forEach((v, k) => {
    const j = page.model.joints[k];
    page.valueLabels[k].textContent = `${fixed(v, 4)} ${j.unit}`;
    if (moveSliders && !page.queue.has(j.name)) page.sliders[k].value = String(v);
  });
  if (page.scene) page.scene.update(state, jointKinds(), page.show);
  page.renders += 1;
  document.body.dataset.q = JSON.stringify(state.q);
  document.body.dataset.renders = String(page.renders);
}

// Sends the queued joint moves one at a time; a move made while one is on its way replaces
// any older queued move of the same joint.
async function sendQueue() {
  if (page.sending) return;
  page.sending = true;
  while (page.queue.size > 0) {
    const [joint, value] = page.queue.entries().next().value;
    page.queue.delete(joint);
    try {
      const state = await api('POST', '/api/joint', JSON.stringify({ joint, value }));
      showStatus('');
      render(state);
    } catch (e) {
      showStatus(e.message);
      if (page.lastState) render(page.lastState);
    }
  }
  page.sending = false;
}

function buildSliders() {
  const box = $('sliders');
  box.textContent = '';
  page.model.joints.forEach((j) => {
    const row = document.createElement('div');
    row.className = 'joint';
    const label = document.createElement('label');
    label.textContent = `${j.name} (${j.kind})`;
    const value = document.createElement('span');
    value.className = 'value';
    const input = document.createElement('input');
    input.type = 'range';
    input.className = 'joint-slider';
    input.dataset.joint = j.name;
    input.min = String(j.min);
    input.max = String(j.max);
    input.step = 'any';
    input.id = `slider-${j.name}`;
    label.htmlFor = input.id;
    const limits = document.createElement('span');
    limits.className = 'limits';
    limits.textContent = j.lower === null && j.upper === null
      ? `no limits (slider ${fixed(j.min, 4)} … ${fixed(j.max, 4)} ${j.unit})`
      : `limits ${j.lower === null ? '−∞' : fixed(j.lower, 4)} … ${j.upper === null ? '∞' : fixed(j.upper, 4)} ${j.unit}`;
    input.addEventListener('input', () => {
      stopPlayback(false);
      page.queue.set(j.name, Number(input.value));
      sendQueue();
    });
    row.append(label, value, input, limits);
    box.appendChild(row);
    page.sliders.push(input);
    page.valueLabels.push(value);
  });
}

// ---------------------------------------------------------------------------------------
// Trajectory playback: the frames are states computed by the server; the page shows the
// last frame whose time has come.

function frameAt(t) {
  const frames = page.trajectory.frames;
  const t0 = frames[0].t;
  let lo = 0;
  let hi = frames.length - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (frames[mid].t - t0 <= t) lo = mid; else hi = mid - 1;
  }
  return frames[lo];
}

function showTime(t) {
  page.time = Math.min(Math.max(t, 0), page.trajectory.duration);
  const frame = frameAt(page.time);
  render(frame.state);
  $('traj-time').value = String(page.time);
  $('traj-clock').textContent = `${fixed(page.time, 3)} / ${fixed(page.trajectory.duration, 3)} s`;
  return frame;
}

function setTrajectory(t) {
  stopPlayback(false);
  page.trajectory = t;
  $('traj-source').textContent = `${t.source}: ${t.samples} samples over ${fixed(t.duration, 3)} s, ${t.frames.length} frames shown`
    + (t.warnings.length ? ` — ${t.warnings.join('; ')}` : '');
  $('traj-play').disabled = false;
  $('traj-time').disabled = false;
  $('traj-time').max = String(t.duration);
  showTime(0);
}

function play() {
  if (!page.trajectory) return;
  if (page.time >= page.trajectory.duration) page.time = 0;
  page.playing = true;
  $('traj-play').textContent = 'Pause';
  const speed = Number($('traj-speed').value);
  const start = performance.now() - (page.time / speed) * 1000;
  const step = (now) => {
    if (!page.playing) return;
    const t = ((now - start) / 1000) * speed;
    showTime(t);
    if (t >= page.trajectory.duration) stopPlayback(true);
    else requestAnimationFrame(step);
  };
  requestAnimationFrame(step);
}

// Stops playback; with `sync` the server takes the shown configuration as its own, so that
// the sliders go on from there.
async function stopPlayback(sync) {
  const was = page.playing;
  page.playing = false;
  $('traj-play').textContent = 'Play';
  if ((was || sync) && page.trajectory) {
    try {
      render(await api('POST', '/api/state', JSON.stringify({ q: frameAt(page.time).state.q })));
    } catch (e) {
      showStatus(`the sliders stay where they were: ${e.message}`);
    }
  }
}

async function uploadTrajectory(file) {
  try {
    const text = await file.text();
    const t = await api('POST', `/api/trajectory?name=${encodeURIComponent(file.name)}`, text, 'text/csv');
    showStatus('');
    setTrajectory(t);
  } catch (e) {
    showStatus(e.message);
  }
}

// ---------------------------------------------------------------------------------------

async function main() {
  try {
    page.model = await api('GET', '/api/model');
  } catch (e) {
    showStatus(`cannot reach the arkad server: ${e.message}`);
    return;
  }
  const m = page.model;
  document.title = `arkad view: ${m.name}`;
  $('robot-name').textContent = m.name;
  $('description').textContent = m.description;
  $('ee-frame').textContent = m.ee_frame;
  $('task').textContent = m.task;
  $('ellipsoid-seconds').textContent = fixed(m.ellipsoid_seconds, 3);
  buildSliders();
  try {
    page.scene = new Scene($('scene'), m.length);
    document.body.dataset.webgl = 'yes';
  } catch (e) {
    page.scene = null;
    document.body.dataset.webgl = 'no';
    $('scene-message').textContent = `3-D view unavailable (WebGL: ${e.message}); the readouts stay live.`;
  }
  const geometry = m.geometry;
  const collisions = geometry.links.reduce((n, l) => n + l.collisions.length, 0);
  // With shapes to draw, the stick figure is off at first (the unresolved links get sticks
  // anyway); without, it is the drawing.
  page.show.skeleton = geometry.visuals === 0;
  $('show-skeleton').checked = page.show.skeleton;
  $('show-visual').disabled = geometry.visuals === 0;
  $('show-collision').disabled = collisions === 0;
  document.body.dataset.visuals = String(geometry.visuals);
  if (geometry.unresolved.length > 0) {
    $('unresolved').textContent = `Drawn as sticks, their meshes were not found or not read: ${geometry.unresolved.join(', ')}`;
  }
  document.body.dataset.unresolved = JSON.stringify(geometry.unresolved);
  let meshesDrawn = Promise.resolve();
  if (page.scene) {
    meshesDrawn = page.scene.buildGeometry(geometry);
  }
  window.arkadCamera = () => (page.scene ? page.scene.cameraInfo() : null);
  window.arkadLinkColour = (name) => (page.scene ? page.scene.linkColour(name) : null);
  for (const [id, key] of [['show-visual', 'visual'], ['show-collision', 'collision'], ['show-skeleton', 'skeleton'],
    ['show-axes', 'axes'], ['show-frames', 'frames'], ['show-ellipsoid', 'ellipsoid'], ['show-grid', 'grid']]) {
    $(id).addEventListener('change', () => {
      page.show[key] = $(id).checked;
      if (page.lastState) render(page.lastState, { moveSliders: false });
    });
  }
  $('traj-file').addEventListener('change', () => {
    const file = $('traj-file').files[0];
    if (file) uploadTrajectory(file);
  });
  $('traj-play').addEventListener('click', () => (page.playing ? stopPlayback(true) : play()));
  $('traj-time').addEventListener('input', () => {
    page.playing = false;
    $('traj-play').textContent = 'Play';
    showTime(Number($('traj-time').value));
  });
  $('traj-time').addEventListener('change', () => stopPlayback(true));
  try {
    render(await api('GET', '/api/state'));
    const t = await api('GET', '/api/trajectory');
    if (t) {
      setTrajectory(t);
      await stopPlayback(true);
    }
  } catch (e) {
    showStatus(e.message);
  }
  // Once every mesh is in (and placed by the first state), the camera is fitted to all of it.
  await meshesDrawn;
  if (page.scene) {
    document.body.dataset.drawnVisuals = String(page.scene.drawnVisuals);
    if (!page.scene.userMoved) page.scene.frameView();
  }
  document.body.dataset.meshesReady = 'yes';
  document.body.dataset.ready = 'yes';
}

main();
