// The page `fragkit view` writes: a run's balls and broken bonds in 3D, a time slider along
// which the bonds break, the load curve with a cursor, and the fragment table at the instant.
// Everything it shows comes from the JSON block #fragkit-data that render/viewer_page.cpp
// embeds; the definitions (intact bonds at t, fragments, colours) are the ones of
// analysis/instant.cpp, analysis/fragments.cpp and render/render.cpp, so the page agrees with
// `fragkit fragments` and `fragkit render` at the same instant.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

// Errors are collected where a test (and a person) can read them: #fk-status.
const errors = [];
window.addEventListener('error', (e) => errors.push(String(e.message)));
const consoleError = console.error.bind(console);
console.error = (...args) => {
  errors.push(args.map(String).join(' '));
  consoleError(...args);
};

// render/render.h, namespace palette.
const PALETTE = {
  tensile: [220, 20, 30],
  shear: [20, 70, 230],
  unspecified: [235, 140, 0],
  debris: [175, 175, 175],
  wall: [90, 90, 90],
  fragments: [[27, 158, 119], [230, 171, 2], [117, 112, 179], [102, 166, 30],
    [166, 118, 29], [231, 41, 138], [0, 160, 190], [120, 80, 40]],
};
const MODE_TENSILE = 1, MODE_SHEAR = 2;  // solver/laws/parallel_bond.h, BondState

function decode(b64, Type) {
  const bin = atob(b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  return new Type(bytes.buffer);
}

function rgb(c) { return `rgb(${c[0]},${c[1]},${c[2]})`; }

// The first index in a sorted array whose value is > t (upper bound).
function upperBound(a, t) {
  let lo = 0, hi = a.length;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (a[mid] <= t) lo = mid + 1; else hi = mid;
  }
  return lo;
}

class Run {
  constructor(d) {
    this.d = d;
    const b = d.blobs;
    this.n = d.balls;
    this.m = d.bonds;
    this.radius = decode(b.radius, Float32Array);
    this.mass = decode(b.mass, Float32Array);
    this.bondI = decode(b.bond_i, Uint32Array);
    this.bondJ = decode(b.bond_j, Uint32Array);
    this.q = decode(b.positions, Uint16Array);
    this.wallPoints = decode(b.wall_points, Float32Array);
    this.eventTime = decode(b.event_time, Float64Array);
    this.eventBond = decode(b.event_bond, Uint32Array);
    this.eventMode = decode(b.event_mode, Uint8Array);
    this.seriesTime = decode(b.series_time, Float64Array);
    this.seriesTravel = decode(b.series_travel_mm, Float32Array);
    this.seriesLoad = decode(b.series_load_kN, Float32Array);
    this.frameTime = Float64Array.from(d.frames.map((f) => f.time));
    this.totalMass = this.mass.reduce((s, v) => s + v, 0);
    this.installedBonds = new Uint16Array(this.n);
    for (let k = 0; k < this.m; ++k) {
      this.installedBonds[this.bondI[k]]++;
      this.installedBonds[this.bondJ[k]]++;
    }
    this.x = new Float32Array(3 * this.n);
  }

  get t0() { return Math.min(this.frameTime[0], this.seriesTime.length ? this.seriesTime[0] : Infinity); }
  get t1() {
    const last = this.frameTime[this.frameTime.length - 1];
    return this.seriesTime.length ? Math.max(last, this.seriesTime[this.seriesTime.length - 1]) : last;
  }

  // The snapshots around t and the weight of the later one: positions are linear between
  // them, held at the first and the last.
  bracket(t) {
    const F = this.frameTime.length;
    const k = Math.max(0, upperBound(this.frameTime, t) - 1);
    if (k >= F - 1) return { k: F - 1, k2: F - 1, w: 0 };
    const span = this.frameTime[k + 1] - this.frameTime[k];
    return { k, k2: k + 1, w: span > 0 ? Math.min(1, Math.max(0, (t - this.frameTime[k]) / span)) : 0 };
  }

  positionsAt(t) {
    const n3 = 3 * this.n, lo = this.d.quant.lo, s = this.d.quant.scale;
    const { k, k2, w } = this.bracket(t);
    const a = this.q.subarray(k * n3, (k + 1) * n3), b = this.q.subarray(k2 * n3, (k2 + 1) * n3);
    for (let i = 0; i < n3; ++i) {
      const c = i % 3;
      this.x[i] = lo[c] + s[c] * (a[i] + w * (b[i] - a[i]));
    }
    return this.x;
  }

  wallPointAt(wall, t) {
    const W = this.d.walls.length, { k, k2, w } = this.bracket(t);
    const at = (kk, c) => this.wallPoints[(kk * W + wall) * 3 + c];
    return [0, 1, 2].map((c) => at(k, c) + w * (at(k2, c) - at(k, c)));
  }

  // Bonds broken by t: the events with time <= t (analysis/instant.cpp).
  brokenBy(t) { return upperBound(this.eventTime, t); }

  // Fragments at t: connected components of the intact bonds, largest mass first.
  fragmentsAt(t) {
    const broken = this.brokenBy(t);
    const intact = new Uint8Array(this.m).fill(1);
    for (let e = 0; e < broken; ++e) intact[this.eventBond[e]] = 0;
    const parent = new Int32Array(this.n);
    for (let i = 0; i < this.n; ++i) parent[i] = i;
    const find = (i) => {
      while (parent[i] !== i) { parent[i] = parent[parent[i]]; i = parent[i]; }
      return i;
    };
    for (let k = 0; k < this.m; ++k) {
      if (!intact[k]) continue;
      const a = find(this.bondI[k]), b = find(this.bondJ[k]);
      if (a !== b) parent[Math.max(a, b)] = Math.min(a, b);
    }
    const massOf = new Map(), ballsOf = new Map();
    for (let i = 0; i < this.n; ++i) {
      const r = find(i);
      massOf.set(r, (massOf.get(r) || 0) + this.mass[i]);
      ballsOf.set(r, (ballsOf.get(r) || 0) + 1);
    }
    // Largest mass first; ties by the smallest ball index, as solver/components.h orders them.
    const roots = [...massOf.keys()].sort((a, b) => massOf.get(b) - massOf.get(a) || a - b);
    const rank = new Map(roots.map((r, k) => [r, k]));
    const fragmentOf = new Int32Array(this.n);
    for (let i = 0; i < this.n; ++i) fragmentOf[i] = rank.get(find(i));
    const pieces = roots.map((r, k) => ({
      id: k, balls: ballsOf.get(r), fraction: massOf.get(r) / this.totalMass,
    }));
    const main = pieces.filter((p) => p.fraction >= this.d.main_fraction - 1e-12).length;
    const singles = pieces.filter((p) => p.balls === 1).length;
    return { broken, intact, pieces, fragmentOf, main, singles };
  }
}

function makeCurve(svg, run, onPick) {
  const W = 420, H = 300, L = 52, R = 12, T = 14, B = 40;
  svg.setAttribute('viewBox', `0 0 ${W} ${H}`);
  const NS = 'http://www.w3.org/2000/svg';
  const el = (name, attrs, text) => {
    const e = document.createElementNS(NS, name);
    for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
    if (text !== undefined) e.textContent = text;
    svg.appendChild(e);
    return e;
  };
  const xs = run.seriesTravel, ys = run.seriesLoad;
  if (!xs.length) {  // an import (docs/interop.md): no wall forces, no curve
    svg.style.display = 'none';
    const note = document.createElement('p');
    note.textContent = `No load curve: this history (${run.d.source}) has no wall forces.`;
    svg.after(note);
    return () => ({ travel: NaN, load: NaN });
  }
  // (a loop, not Math.max(...xs): a long series would overflow the call's arguments)
  let xmax = 1e-9, ymax = 1e-9;
  for (let k = 0; k < xs.length; ++k) { xmax = Math.max(xmax, xs[k]); ymax = Math.max(ymax, ys[k]); }
  xmax *= 1.05;
  ymax *= 1.1;
  const px = (v) => L + (W - L - R) * (v / xmax), py = (v) => H - B - (H - T - B) * (v / ymax);
  const nice = (max) => {
    const raw = max / 5, p = Math.pow(10, Math.floor(Math.log10(raw)));
    return [1, 2, 2.5, 5, 10].map((m) => m * p).find((s) => s >= raw);
  };
  el('rect', { x: L, y: T, width: W - L - R, height: H - T - B, fill: '#fff', stroke: '#999' });
  for (let v = 0, s = nice(xmax); v <= xmax; v += s) {
    el('line', { x1: px(v), x2: px(v), y1: T, y2: H - B, stroke: '#eee' });
    el('text', { x: px(v), y: H - B + 15, 'text-anchor': 'middle', class: 'tick' }, +v.toFixed(3));
  }
  for (let v = 0, s = nice(ymax); v <= ymax; v += s) {
    el('line', { x1: L, x2: W - R, y1: py(v), y2: py(v), stroke: '#eee' });
    el('text', { x: L - 5, y: py(v) + 4, 'text-anchor': 'end', class: 'tick' }, +v.toFixed(2));
  }
  el('text', { x: (L + W - R) / 2, y: H - 6, 'text-anchor': 'middle', class: 'axis' }, 'top-wall travel (mm)');
  el('text', { x: 13, y: (T + H - B) / 2, 'text-anchor': 'middle', class: 'axis',
    transform: `rotate(-90 13 ${(T + H - B) / 2})` }, 'load (kN)');
  let pts = '';
  for (let k = 0; k < xs.length; ++k) pts += `${px(xs[k]).toFixed(1)},${py(ys[k]).toFixed(1)} `;
  el('polyline', { points: pts, fill: 'none', stroke: '#1f4e9a', 'stroke-width': 1.6 });
  const p = run.d.peak;
  if (p) el('circle', { cx: px(p.travel_mm), cy: py(p.load_kN), r: 4, fill: 'none', stroke: '#c00', 'stroke-width': 1.5 });
  const cursor = el('line', { x1: 0, x2: 0, y1: T, y2: H - B, stroke: '#d40', 'stroke-width': 1.5 });
  const dot = el('circle', { cx: 0, cy: 0, r: 4.5, fill: '#d40' });
  svg.addEventListener('click', (ev) => {
    const box = svg.getBoundingClientRect();
    const travel = ((ev.clientX - box.left) * (W / box.width) - L) / (W - L - R) * xmax;
    // The top wall moves at constant speed: the first sample at or past that travel.
    let k = 0;
    while (k < xs.length - 1 && xs[k] < travel) ++k;
    onPick(run.seriesTime[k]);
  });
  return (t) => {
    const k = Math.min(xs.length - 1, Math.max(0, upperBound(run.seriesTime, t) - 1));
    const k2 = Math.min(k + 1, xs.length - 1);
    const span = run.seriesTime[k2] - run.seriesTime[k];
    const w = span > 0 ? Math.min(1, Math.max(0, (t - run.seriesTime[k]) / span)) : 0;
    const travel = xs[k] + w * (xs[k2] - xs[k]), load = ys[k] + w * (ys[k2] - ys[k]);
    cursor.setAttribute('x1', px(travel));
    cursor.setAttribute('x2', px(travel));
    dot.setAttribute('cx', px(travel));
    dot.setAttribute('cy', py(load));
    return { travel, load };
  };
}

function main() {
  const d = JSON.parse(document.getElementById('fragkit-data').textContent);
  const run = new Run(d);
  const params = new URLSearchParams(location.search);
  const $ = (id) => document.getElementById(id);
  const status = { ready: false, errors };
  const writeStatus = () => { $('fk-status').textContent = JSON.stringify(status); };

  $('title').textContent = d.case;
  $('subtitle').textContent = `${run.n} balls, ${run.m} bonds, ${run.eventTime.length} breaks; stop: ${d.stop_reason || 'n/a'}`;

  const canvas = $('view');
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    $('fk-message').textContent = `This browser gives the page no WebGL: ${e.message}`;
    errors.push(`WebGL: ${e.message}`);
    writeStatus();
    return;
  }
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xffffff);
  const g = d.grain, R = g.radius;
  const centre = new THREE.Vector3(...g.centre);
  // A parallel projection, as fragkit render draws: debris thrown toward the viewer does not
  // loom, and sizes read the same across the grain. 1.45 R each side of the centre.
  const halfView = 1.45 * R;
  const camera = new THREE.OrthographicCamera(-halfView, halfView, halfView, -halfView, R * 0.01, R * 200);
  camera.up.set(0, 1, 0);
  scene.add(new THREE.AmbientLight(0xffffff, 1.4));
  const light = new THREE.DirectionalLight(0xffffff, 1.8);
  light.position.set(0.3, 0.5, 1);
  camera.add(light);
  scene.add(camera);
  const controls = new OrbitControls(camera, canvas);
  controls.target.copy(centre);

  const setView = (name) => {
    const dist = R * 20;
    const dir = name === 'oblique' ? new THREE.Vector3(0.55, -0.75, 0.65).normalize() : new THREE.Vector3(0, 0, 1);
    camera.position.copy(centre).addScaledVector(dir, dist);
    camera.up.set(0, name === 'oblique' ? 0 : 1, name === 'oblique' ? 1 : 0);
    controls.target.copy(centre);
    camera.lookAt(centre);
    // From the side the grain's height shows too: frame it whole.
    camera.zoom = name === 'oblique' ? 0.7 : 1;
    camera.updateProjectionMatrix();
    controls.update();
  };

  // Balls: one instanced sphere each.
  const sphere = new THREE.SphereGeometry(1, 14, 10);
  const ballMesh = new THREE.InstancedMesh(sphere, new THREE.MeshLambertMaterial(), run.n);
  ballMesh.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
  ballMesh.frustumCulled = false;
  scene.add(ballMesh);
  // Broken bonds: a disc across the contact, instance e is break event e, so the first
  // brokenBy(t) instances are the bonds broken by t.
  const E = run.eventTime.length;
  const disc = new THREE.CylinderGeometry(1, 1, 0.24, 14);
  const bondMesh = new THREE.InstancedMesh(disc, new THREE.MeshLambertMaterial(), Math.max(1, E));
  bondMesh.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
  bondMesh.frustumCulled = false;
  const colour = new THREE.Color();
  const setRGB = (mesh, k, c) => mesh.setColorAt(k, colour.setRGB(c[0] / 255, c[1] / 255, c[2] / 255, THREE.SRGBColorSpace));
  for (let e = 0; e < E; ++e) {
    const mode = run.eventMode[e];
    setRGB(bondMesh, e, mode === MODE_TENSILE ? PALETTE.tensile : mode === MODE_SHEAR ? PALETTE.shear : PALETTE.unspecified);
  }
  if (bondMesh.instanceColor) bondMesh.instanceColor.needsUpdate = true;
  bondMesh.count = 0;
  scene.add(bondMesh);

  // Walls, where they stand at t: plates as slabs, cylinders and knives as cylinders.
  const length = 2 * (g.z_hi - g.centre[2]);
  const wallMeshes = d.walls.map((w) => {
    const mat = new THREE.MeshLambertMaterial({ color: new THREE.Color().setRGB(...PALETTE.wall.map((v) => v / 255), THREE.SRGBColorSpace),
      transparent: true, opacity: 0.3, depthWrite: false });
    let mesh;
    if (w.kind === 'plate') {
      const thick = 0.05 * R;
      mesh = new THREE.Mesh(new THREE.BoxGeometry(thick, 1.4 * R, length), mat);
      mesh.rotation.z = Math.atan2(w.normal[1], w.normal[0]);
      mesh.userData.offset = -0.5 * thick;
    } else {
      mesh = new THREE.Mesh(new THREE.CylinderGeometry(w.radius, w.radius, length, 48), mat);
      mesh.rotation.x = Math.PI / 2;
      mesh.userData.offset = 0;
    }
    mesh.userData.normal = w.normal;
    scene.add(mesh);
    return mesh;
  });

  let t = run.t0, colorBy = params.get('color') || 'fragment', ballScale = +(params.get('ballscale') || 0.4);
  const slider = $('time'), ticks = +slider.max;
  const curveAt = makeCurve($('curve'), run, (tt) => setTime(tt));
  const m4 = new THREE.Matrix4(), q4 = new THREE.Quaternion(), v3 = new THREE.Vector3(), s3 = new THREE.Vector3();
  const yAxis = new THREE.Vector3(0, 1, 0), nrm = new THREE.Vector3();

  function ballColours(fr) {
    const out = new Array(run.n);
    if (colorBy === 'damage') {
      const broken = new Uint16Array(run.n);
      for (let k = 0; k < run.m; ++k) if (!fr.intact[k]) { broken[run.bondI[k]]++; broken[run.bondJ[k]]++; }
      for (let i = 0; i < run.n; ++i) {
        const dmg = run.installedBonds[i] ? broken[i] / run.installedBonds[i] : 0;
        out[i] = [235 - 20 * dmg, 235 - 160 * dmg, 235 - 215 * dmg];
      }
    } else if (colorBy === 'mode') {
      const tens = new Uint16Array(run.n), shear = new Uint16Array(run.n);
      for (let e = 0; e < fr.broken; ++e) {
        const k = run.eventBond[e], c = run.eventMode[e] === MODE_SHEAR ? shear : tens;
        c[run.bondI[k]]++;
        c[run.bondJ[k]]++;
      }
      for (let i = 0; i < run.n; ++i) {
        out[i] = tens[i] + shear[i] === 0 ? [225, 225, 225] : shear[i] > tens[i] ? PALETTE.shear : PALETTE.tensile;
      }
    } else {
      for (let i = 0; i < run.n; ++i) {
        const p = fr.pieces[fr.fragmentOf[i]];
        out[i] = p.fraction >= d.main_fraction - 1e-12 && p.id < 8 ? PALETTE.fragments[p.id] : PALETTE.debris;
      }
    }
    return out;
  }

  function fragmentTable(fr) {
    const rows = fr.pieces.slice(0, 8).map((p) =>
      `<tr><td><span class="sw" style="background:${colorBy === 'fragment' && p.fraction >= d.main_fraction - 1e-12 ? rgb(PALETTE.fragments[p.id]) : rgb(PALETTE.debris)}"></span>${p.id}</td>` +
      `<td>${p.balls}</td><td>${(100 * p.fraction).toFixed(2)}</td></tr>`).join('');
    $('frags').innerHTML = `<thead><tr><th>id</th><th>balls</th><th>mass %</th></tr></thead><tbody>${rows}</tbody>`;
    $('frag-summary').textContent = `${fr.pieces.length} pieces, ${fr.main} main (>= ${100 * d.main_fraction}% of the mass), ` +
      `largest ${(100 * fr.pieces[0].fraction).toFixed(1)}%, ${fr.singles} single balls`;
  }

  function draw() {
    const x = run.positionsAt(t);
    const fr = run.fragmentsAt(t);
    const cols = ballColours(fr);
    for (let i = 0; i < run.n; ++i) {
      const r = run.radius[i] * ballScale;
      m4.makeScale(r, r, r).setPosition(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
      ballMesh.setMatrixAt(i, m4);
      setRGB(ballMesh, i, cols[i]);
    }
    ballMesh.instanceMatrix.needsUpdate = true;
    ballMesh.instanceColor.needsUpdate = true;
    for (let e = 0; e < fr.broken; ++e) {
      const k = run.eventBond[e], a = run.bondI[k], b = run.bondJ[k];
      nrm.set(x[3 * b] - x[3 * a], x[3 * b + 1] - x[3 * a + 1], x[3 * b + 2] - x[3 * a + 2]);
      const len = nrm.length();
      if (len > 0) nrm.multiplyScalar(1 / len); else nrm.set(0, 1, 0);
      // As render/render.cpp draws them: a disc of radius 0.6 x the smaller ball radius,
      // in the middle of the gap between the two balls, its face across the line of centres.
      const ra = run.radius[a], rb = run.radius[b];
      const f = len > 0 ? (ra + 0.5 * (len - ra - rb)) : 0;
      v3.set(x[3 * a] + f * nrm.x, x[3 * a + 1] + f * nrm.y, x[3 * a + 2] + f * nrm.z);
      const rad = 0.6 * Math.min(ra, rb);
      q4.setFromUnitVectors(yAxis, nrm);
      m4.compose(v3, q4, s3.set(rad, rad, rad));
      bondMesh.setMatrixAt(e, m4);
    }
    bondMesh.count = fr.broken;
    bondMesh.instanceMatrix.needsUpdate = true;
    wallMeshes.forEach((mesh, w) => {
      const p = run.wallPointAt(w, t), n = mesh.userData.normal, o = mesh.userData.offset;
      mesh.position.set(p[0] + o * n[0], p[1] + o * n[1], centre.z);
    });
    const c = curveAt(t);
    $('readout').textContent = `t = ${(t * 1000).toFixed(2)} ms   ` +
      (Number.isFinite(c.travel) ? `travel ${c.travel.toFixed(3)} mm   load ${c.load.toFixed(3)} kN   ` : '') +
      `broken bonds ${fr.broken} of ${run.m}`;
    fragmentTable(fr);
    slider.value = Math.round((t - run.t0) / Math.max(1e-30, run.t1 - run.t0) * ticks);
    renderer.render(scene, camera);
    Object.assign(status, { time: t, broken: fr.broken, pieces: fr.pieces.length, main: fr.main,
      largest_fraction: fr.pieces[0].fraction, color: colorBy });
  }

  function resize() {
    const box = canvas.parentElement.getBoundingClientRect();
    renderer.setSize(box.width, box.height, false);
    const aspect = box.width / Math.max(1, box.height);
    camera.left = -halfView * Math.max(1, aspect);
    camera.right = halfView * Math.max(1, aspect);
    camera.top = halfView * Math.max(1, 1 / aspect);
    camera.bottom = -halfView * Math.max(1, 1 / aspect);
    camera.updateProjectionMatrix();
  }

  let pending = false;
  function requestDraw() {
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => { pending = false; draw(); writeStatus(); });
  }
  function setTime(tt) {
    t = Math.min(run.t1, Math.max(run.t0, tt));
    requestDraw();
  }

  slider.addEventListener('input', () => setTime(run.t0 + (+slider.value / ticks) * (run.t1 - run.t0)));
  $('color').value = colorBy;
  $('color').addEventListener('change', () => { colorBy = $('color').value; requestDraw(); });
  $('ballscale').value = ballScale;
  $('ballscale').addEventListener('input', () => { ballScale = +$('ballscale').value; requestDraw(); });
  $('axial').addEventListener('click', () => { setView('axial'); requestDraw(); });
  $('oblique').addEventListener('click', () => { setView('oblique'); requestDraw(); });
  controls.addEventListener('change', () => renderer.render(scene, camera));
  window.addEventListener('resize', () => { resize(); requestDraw(); });
  // Play: the whole run in about ten seconds.
  let playing = false, last = 0;
  const play = $('play');
  const tick = (now) => {
    if (!playing) return;
    if (last) t = Math.min(run.t1, t + (now - last) / 10000 * (run.t1 - run.t0));
    last = now;
    draw();
    writeStatus();
    if (t >= run.t1) { playing = false; play.textContent = 'play'; return; }
    requestAnimationFrame(tick);
  };
  play.addEventListener('click', () => {
    playing = !playing;
    play.textContent = playing ? 'pause' : 'play';
    if (playing) { if (t >= run.t1) t = run.t0; last = 0; requestAnimationFrame(tick); }
  });
  window.addEventListener('keydown', (ev) => {
    if (ev.target.tagName === 'INPUT' || ev.target.tagName === 'SELECT') return;
    const step = (run.t1 - run.t0) / ticks;
    if (ev.key === 'ArrowRight') setTime(t + step);
    else if (ev.key === 'ArrowLeft') setTime(t - step);
    else if (ev.key === ' ') { ev.preventDefault(); play.click(); }
  });

  // ?t=start|peak|end|SECONDS, ?color=fragment|damage|mode, ?view=axial|oblique, ?ballscale=F
  const tp = params.get('t');
  if (tp === 'end') t = run.t1;
  else if (tp === 'peak' && d.peak) t = d.peak.time;
  else if (tp && tp !== 'start' && Number.isFinite(+tp)) t = Math.min(run.t1, Math.max(run.t0, +tp));
  setView(params.get('view') === 'oblique' ? 'oblique' : 'axial');
  resize();
  draw();
  status.ready = true;
  writeStatus();
}

try {
  main();
} catch (e) {
  errors.push(`${e.message}\n${e.stack || ''}`);
  const s = document.getElementById('fk-status');
  if (s) s.textContent = JSON.stringify({ ready: false, errors });
  const m = document.getElementById('fk-message');
  if (m) m.textContent = `The viewer failed: ${e.message}`;
}
