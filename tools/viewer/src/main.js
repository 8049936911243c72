// The `utm view` page: replays one run in 3-D from the JSON that tools/viewer/view_page.cc embeds
// in <script type="application/json" id="utm-data"> (schema: docs/viewer.md). World frame as in
// the simulator: x east, y north, z up, metres. The URL hash sets the state on load:
// #t=SECONDS (pause at that time), &drone=ID (select a drone), &play (start playing).
// <pre id="utm-status"> holds a JSON summary of what is drawn (for tests and scripts).
import * as THREE from 'three';
import {OrbitControls} from 'three/examples/jsm/controls/OrbitControls.js';

import {buildIndex, dronePosition} from './replay.js';
import {buildLayout} from './ui.js';

const KIND_COLOURS = {
  hero: 0x1f77b4,
  friend: 0x2ca02c,
  adversary: 0xd62728,
  cooperative: 0x1f77b4,
  noncooperative: 0x7f7f7f,
  interceptor: 0xd62728,
};
const EVENT_COLOURS = {los: 0xffbf00, nmac: 0xff7f0e, collision: 0xe00000};
const FLAG_LOSS = 2;
const FLAG_NMAC = 4;
const FLAG_COLLISION = 8;
const TRAIL_FRAMES = 40;
const EVENT_SHOW_S = 2.0;

const errors = [];
const statusEl = document.getElementById('utm-status');
function reportError(message) {
  errors.push(String(message));
  if (statusEl) statusEl.textContent = JSON.stringify({ready: false, errors});
}
window.addEventListener('error', (e) => reportError(e.message));
// Errors and warnings the page logs (three.js reports shader and WebGL problems this way) go into
// the status too, so a test sees them.
for (const level of ['error', 'warn']) {
  const original = console[level].bind(console);
  console[level] = (...args) => {
    errors.push(`console.${level}: ${args.map(String).join(' ')}`);
    original(...args);
  };
}

function kindColour(kind) {
  return KIND_COLOURS[kind] !== undefined ? KIND_COLOURS[kind] : 0x9467bd;
}

function parseHash() {
  const out = {};
  for (const part of window.location.hash.replace(/^#/, '').split('&')) {
    if (!part) continue;
    const [k, v] = part.split('=');
    out[decodeURIComponent(k)] = v === undefined ? '' : decodeURIComponent(v);
  }
  return out;
}

function addStatic(scene, data, extent) {
  const a = data.airspace;
  if (a) {
    const box = new THREE.Box3(new THREE.Vector3(...a.lo), new THREE.Vector3(...a.hi));
    scene.add(new THREE.Box3Helper(box, 0x8899aa));
  }
  const buildingMaterial =
      new THREE.MeshLambertMaterial({color: 0xb0a090, transparent: true, opacity: 0.85});
  for (const o of data.obstacles || []) {
    let mesh;
    if (o.box) {
      const [lo, hi] = o.box;
      mesh = new THREE.Mesh(
          new THREE.BoxGeometry(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]), buildingMaterial);
      mesh.position.set((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2);
    } else {
      const [x, y, z, r, h] = o.cylinder;
      const g = new THREE.CylinderGeometry(r, r, h, 24);
      g.rotateX(Math.PI / 2);
      mesh = new THREE.Mesh(g, buildingMaterial);
      mesh.position.set(x, y, z + h / 2);
    }
    scene.add(mesh);
  }
  const t = data.tube;
  if (t) {
    const material = new THREE.MeshBasicMaterial(
        {color: 0x3399ff, transparent: true, opacity: 0.08, depthWrite: false});
    const h = t.ceiling - t.floor;
    for (let k = 0; k + 1 < t.centreline.length; ++k) {
      const [x0, y0] = t.centreline[k];
      const [x1, y1] = t.centreline[k + 1];
      const len = Math.hypot(x1 - x0, y1 - y0);
      const seg = new THREE.Mesh(new THREE.BoxGeometry(len, 2 * t.half_width, h), material);
      seg.position.set((x0 + x1) / 2, (y0 + y1) / 2, t.floor + h / 2);
      seg.rotation.z = Math.atan2(y1 - y0, x1 - x0);
      scene.add(seg);
      const edges = new THREE.LineSegments(
          new THREE.EdgesGeometry(seg.geometry), new THREE.LineBasicMaterial({color: 0x3399ff}));
      edges.position.copy(seg.position);
      edges.rotation.copy(seg.rotation);
      scene.add(edges);
    }
  }
  const grid = new THREE.GridHelper(extent.size * 1.4, 20, 0xcccccc, 0xe4e4e4);
  grid.rotateX(Math.PI / 2);
  grid.position.set(extent.centre.x, extent.centre.y, 0);
  scene.add(grid);
}

function sceneExtent(data) {
  const box = new THREE.Box3();
  if (data.airspace) {
    box.expandByPoint(new THREE.Vector3(...data.airspace.lo));
    box.expandByPoint(new THREE.Vector3(...data.airspace.hi));
  }
  for (const f of data.frames) {
    for (let k = 0; k + 3 < f.length; k += 4) {
      box.expandByPoint(new THREE.Vector3(f[k + 1], f[k + 2], f[k + 3]));
    }
  }
  if (box.isEmpty()) box.expandByPoint(new THREE.Vector3(0, 0, 0));
  const centre = box.getCenter(new THREE.Vector3());
  const size = Math.max(20, box.getSize(new THREE.Vector3()).length());
  return {centre, size};
}

function main() {
  buildLayout();
  const data = JSON.parse(document.getElementById('utm-data').textContent);
  const index = buildIndex(data);
  const n = data.drones.length;
  const extent = sceneExtent(data);

  const view = document.getElementById('view');
  const renderer =
      new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(view.clientWidth, view.clientHeight);
  renderer.setClearColor(0xf7f7f4);
  view.appendChild(renderer.domElement);

  const scene = new THREE.Scene();
  scene.add(new THREE.AmbientLight(0xffffff, 0.7));
  const sun = new THREE.DirectionalLight(0xffffff, 0.8);
  sun.position.set(0.4, -0.6, 1.0);
  scene.add(sun);

  const camera =
      new THREE.PerspectiveCamera(45, view.clientWidth / view.clientHeight, 0.1, extent.size * 20);
  camera.up.set(0, 0, 1);
  camera.position.set(extent.centre.x - 0.33 * extent.size, extent.centre.y - 0.9 * extent.size,
                      extent.centre.z + 0.66 * extent.size);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.copy(extent.centre);
  controls.update();

  addStatic(scene, data, extent);

  // Drones: spheres of the collision radius (at least 1/250 of the scene to stay visible).
  const radius = Math.max(data.zones.collision_radius, extent.size / 250);
  const droneMesh = new THREE.InstancedMesh(
      new THREE.SphereGeometry(radius, 12, 8), new THREE.MeshLambertMaterial(), Math.max(1, n));
  const colour = new THREE.Color();
  for (let i = 0; i < n; ++i) droneMesh.setColorAt(i, colour.setHex(kindColour(data.drones[i].kind)));
  scene.add(droneMesh);

  // Protected-zone rings (radius R_pz, horizontal, at each drone's altitude).
  const R = data.zones.protected_radius;
  const ringMesh = new THREE.InstancedMesh(
      new THREE.RingGeometry(R * 0.94, R, 48),
      new THREE.MeshBasicMaterial(
          {transparent: true, opacity: 0.55, side: THREE.DoubleSide, depthWrite: false}),
      Math.max(1, n));
  scene.add(ringMesh);

  // Trails: the last TRAIL_FRAMES frames of every drone, one segment per frame step.
  const trailPositions = new Float32Array(n * (TRAIL_FRAMES - 1) * 6);
  const trailGeometry = new THREE.BufferGeometry();
  trailGeometry.setAttribute('position', new THREE.BufferAttribute(trailPositions, 3));
  const trailColours = new Float32Array(trailPositions.length);
  for (let i = 0; i < n; ++i) {
    colour.setHex(kindColour(data.drones[i].kind));
    for (let k = 0; k < (TRAIL_FRAMES - 1) * 2; ++k) {
      trailColours.set([colour.r, colour.g, colour.b], (i * (TRAIL_FRAMES - 1) * 2 + k) * 3);
    }
  }
  trailGeometry.setAttribute('color', new THREE.BufferAttribute(trailColours, 3));
  const trails = new THREE.LineSegments(
      trailGeometry,
      new THREE.LineBasicMaterial({vertexColors: true, transparent: true, opacity: 0.6}));
  trails.frustumCulled = false;
  scene.add(trails);

  // Pairs in LoS (or worse) at the current frame: a line between the two drones.
  const maxPairs = Math.max(1, ...data.pairs.map((p) => p.length / 3));
  const pairPositions = new Float32Array(maxPairs * 6);
  const pairColours = new Float32Array(maxPairs * 6);
  const pairGeometry = new THREE.BufferGeometry();
  pairGeometry.setAttribute('position', new THREE.BufferAttribute(pairPositions, 3));
  pairGeometry.setAttribute('color', new THREE.BufferAttribute(pairColours, 3));
  const pairLines = new THREE.LineSegments(pairGeometry, new THREE.LineBasicMaterial({vertexColors: true}));
  pairLines.frustumCulled = false;
  scene.add(pairLines);

  // Event markers (entries into LoS / NMAC / collision), shown for EVENT_SHOW_S around their time.
  const eventMesh = new THREE.InstancedMesh(
      new THREE.SphereGeometry(radius * 1.8, 16, 12),
      new THREE.MeshBasicMaterial({transparent: true, opacity: 0.35, depthWrite: false}),
      Math.max(1, data.events.length));
  scene.add(eventMesh);

  // Controls.
  const slider = document.getElementById('time');
  const clock = document.getElementById('clock');
  const playButton = document.getElementById('play');
  const speedSelect = document.getElementById('speed');
  const droneSelect = document.getElementById('drone');
  const info = document.getElementById('info');
  const eventList = document.getElementById('events');
  const t0 = data.times.length ? data.times[0] : 0;
  const t1 = data.times.length ? data.times[data.times.length - 1] : 0;
  slider.min = t0;
  slider.max = t1;
  slider.step = data.dt;
  for (let i = 0; i < n; ++i) {
    const opt = document.createElement('option');
    opt.value = i;
    opt.textContent = `${data.drones[i].id} (${data.drones[i].kind})`;
    droneSelect.appendChild(opt);
  }
  // The event list: the first 300 events at or above the chosen severity.
  const SEVERITY = {los: 0, nmac: 1, collision: 2};
  const eventFilter = document.getElementById('event-filter');
  function listEvents() {
    eventList.textContent = '';
    const wanted = data.events.filter((ev) => SEVERITY[ev[1]] >= SEVERITY[eventFilter.value]);
    for (const ev of wanted.slice(0, 300)) {
      const li = document.createElement('li');
      li.className = ev[1];
      li.textContent = `${ev[0].toFixed(1)} s  ${ev[1].toUpperCase()}  ${data.drones[ev[2]].id} – ${data.drones[ev[3]].id}`;
      li.addEventListener('click', () => {
        setTime(ev[0]);
        select(ev[2]);
      });
      eventList.appendChild(li);
    }
    if (wanted.length > 300) {
      const li = document.createElement('li');
      li.textContent = `… ${wanted.length - 300} more`;
      eventList.appendChild(li);
    }
    if (!wanted.length) eventList.textContent = 'none';
  }
  eventFilter.addEventListener('change', listEvents);
  listEvents();
  document.getElementById('summary').textContent = data.summary_text;
  document.getElementById('title').textContent = data.title;

  let time = t0;
  let playing = false;
  let selected = -1;
  let lastWall = null;

  function frameAt(t) {
    // Last frame with time <= t.
    let lo = 0;
    let hi = data.times.length - 1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (data.times[mid] <= t + 1e-9) lo = mid; else hi = mid - 1;
    }
    return lo;
  }

  const hidden = new THREE.Matrix4().makeScale(0, 0, 0);
  const m = new THREE.Matrix4();
  const p = new THREE.Vector3();
  const q = new THREE.Vector3();

  function draw() {
    if (!data.times.length) {
      renderer.render(scene, camera);
      return;
    }
    const f = frameAt(time);
    const frac = f + 1 < data.times.length ?
        Math.min(1, Math.max(0, (time - data.times[f]) / (data.times[f + 1] - data.times[f]))) : 0;
    // Worst flag per drone at this frame.
    const worst = new Uint8Array(n);
    const pairs = data.pairs[f];
    let np = 0;
    for (let k = 0; k + 2 < pairs.length; k += 3) {
      const [i, j, flags] = [pairs[k], pairs[k + 1], pairs[k + 2]];
      worst[i] |= flags;
      worst[j] |= flags;
      if (dronePosition(data, index, f, i, 0, p) && dronePosition(data, index, f, j, 0, q)) {
        pairPositions.set([p.x, p.y, p.z, q.x, q.y, q.z], np * 6);
        colour.setHex(flags & FLAG_COLLISION ? EVENT_COLOURS.collision :
                      flags & FLAG_NMAC ? EVENT_COLOURS.nmac : EVENT_COLOURS.los);
        pairColours.set([colour.r, colour.g, colour.b, colour.r, colour.g, colour.b], np * 6);
        ++np;
      }
    }
    pairGeometry.setDrawRange(0, np * 2);
    pairGeometry.attributes.position.needsUpdate = true;
    pairGeometry.attributes.color.needsUpdate = true;

    const screen = [];
    const showAllRings = n <= 60;
    for (let i = 0; i < n; ++i) {
      if (!dronePosition(data, index, f, i, frac, p)) {
        droneMesh.setMatrixAt(i, hidden);
        ringMesh.setMatrixAt(i, hidden);
        continue;
      }
      const s = i === selected ? 1.8 : 1;
      droneMesh.setMatrixAt(i, m.makeScale(s, s, s).setPosition(p));
      const w = worst[i];
      if (w & FLAG_LOSS || showAllRings || i === selected) {
        ringMesh.setMatrixAt(i, m.makeTranslation(p.x, p.y, p.z));
        ringMesh.setColorAt(i, colour.setHex(
            w & FLAG_COLLISION ? EVENT_COLOURS.collision :
            w & FLAG_NMAC ? EVENT_COLOURS.nmac : w & FLAG_LOSS ? EVENT_COLOURS.los : 0x99aabb));
      } else {
        ringMesh.setMatrixAt(i, hidden);
      }
      const v = p.clone().project(camera);
      screen.push([data.drones[i].id, Math.round((v.x + 1) / 2 * view.clientWidth),
        Math.round((1 - v.y) / 2 * view.clientHeight)]);
    }
    droneMesh.instanceMatrix.needsUpdate = true;
    ringMesh.instanceMatrix.needsUpdate = true;
    if (ringMesh.instanceColor) ringMesh.instanceColor.needsUpdate = true;

    // Trails.
    const first = Math.max(0, f - TRAIL_FRAMES + 1);
    trailPositions.fill(0);
    for (let i = 0; i < n; ++i) {
      const base = i * (TRAIL_FRAMES - 1) * 6;
      let k = 0;
      for (let g = first; g < f; ++g) {
        if (dronePosition(data, index, g, i, 0, p) && dronePosition(data, index, g + 1, i, 0, q)) {
          trailPositions.set([p.x, p.y, p.z, q.x, q.y, q.z], base + k * 6);
        }
        ++k;
      }
    }
    trailGeometry.attributes.position.needsUpdate = true;

    // Event markers.
    let shownNow = 0;
    for (let e = 0; e < data.events.length; ++e) {
      const ev = data.events[e];
      if (Math.abs(ev[0] - time) <= EVENT_SHOW_S) {
        eventMesh.setMatrixAt(e, m.makeTranslation(ev[4], ev[5], ev[6]));
        eventMesh.setColorAt(e, colour.setHex(EVENT_COLOURS[ev[1]]));
        ++shownNow;
      } else {
        eventMesh.setMatrixAt(e, hidden);
      }
    }
    eventMesh.instanceMatrix.needsUpdate = true;
    if (eventMesh.instanceColor) eventMesh.instanceColor.needsUpdate = true;

    renderer.render(scene, camera);

    slider.value = time;
    clock.textContent = `t = ${time.toFixed(1)} s / ${t1.toFixed(1)} s`;
    updateInfo(f);
    if (statusEl) {
      statusEl.textContent = JSON.stringify({
        ready: true, errors, t: time, frame: f, drones: screen, pairs_in_los: np,
        events_shown: shownNow, selected: selected >= 0 ? data.drones[selected].id : null,
      });
    }
  }

  function updateInfo(f) {
    if (selected < 0) {
      info.textContent = 'Click a drone or pick one above.';
      return;
    }
    const d = data.drones[selected];
    const lines = [`${d.id}  (${d.kind})`];
    if (dronePosition(data, index, f, selected, 0, p)) {
      lines.push(`position  ${p.x.toFixed(1)}, ${p.y.toFixed(1)}, ${p.z.toFixed(1)} m`);
    } else {
      lines.push('not flying at this time');
    }
    const ex = data.explain;
    if (ex) {
      const row = ex.frames[f];
      let found = false;
      for (let k = 0; k + 4 < row.length; k += 5) {
        if (row[k] !== selected) continue;
        found = true;
        lines.push(`decision  ${ex.actions[row[k + 1]]}`);
        const name = (x) => (x >= 0 ? ex.features[x] : '-');
        lines.push(`top features  1. ${name(row[k + 2])}  2. ${name(row[k + 3])}  3. ${name(row[k + 4])}`);
      }
      if (!found) lines.push('no explained decision at this time');
    }
    info.textContent = lines.join('\n');
  }

  function setTime(t) {
    time = Math.min(t1, Math.max(t0, t));
    draw();
  }
  function select(i) {
    selected = i;
    droneSelect.value = String(i);
    draw();
  }
  function setPlaying(on) {
    playing = on;
    playButton.textContent = on ? 'Pause' : 'Play';
    lastWall = null;
    if (on) requestAnimationFrame(tick);
  }
  function tick(wall) {
    if (!playing) return;
    if (lastWall !== null) {
      time += (wall - lastWall) / 1000 * Number(speedSelect.value);
      if (time >= t1) {
        time = t1;
        setPlaying(false);
      }
    }
    lastWall = wall;
    draw();
    if (playing) requestAnimationFrame(tick);
  }

  slider.addEventListener('input', () => setTime(Number(slider.value)));
  playButton.addEventListener('click', () => setPlaying(!playing));
  droneSelect.addEventListener('change', () => select(Number(droneSelect.value)));
  controls.addEventListener('change', () => { if (!playing) draw(); });
  const raycaster = new THREE.Raycaster();
  renderer.domElement.addEventListener('dblclick', (e) => {
    const r = renderer.domElement.getBoundingClientRect();
    const pointer = new THREE.Vector2(
        ((e.clientX - r.left) / r.width) * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1);
    raycaster.setFromCamera(pointer, camera);
    const hit = raycaster.intersectObject(droneMesh);
    if (hit.length && hit[0].instanceId !== undefined) select(hit[0].instanceId);
  });
  window.addEventListener('resize', () => {
    camera.aspect = view.clientWidth / view.clientHeight;
    camera.updateProjectionMatrix();
    renderer.setSize(view.clientWidth, view.clientHeight);
    draw();
  });

  const hash = parseHash();
  if (hash.drone !== undefined) {
    const i = data.drones.findIndex((d) => d.id === hash.drone);
    if (i >= 0) selected = i;
    droneSelect.value = String(selected);
  }
  setTime(hash.t !== undefined ? Number(hash.t) : t0);
  if (hash.play !== undefined) setPlaying(true);
}

try {
  main();
} catch (e) {
  reportError(e && e.stack ? e.stack : e);
  throw e;
}
