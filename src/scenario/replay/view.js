// The replay page's script (src/scenario/replay.rs writes it inline after three.js, bound to
// `THREE`). World W is z up; the deck S, the top platform T, the slewing base G and the arm A are
// nested groups posed as docs/model.md defines them; the frames' data is documented in replay.rs.
"use strict";

const body = document.body;
const errors = [];
function fail(message) {
  errors.push(String(message));
  body.dataset.status = "error: " + errors[0];
  body.dataset.errors = String(errors.length);
  const box = document.getElementById("message") || body.appendChild(Object.assign(document.createElement("div"), { id: "message" }));
  box.textContent = "replay error: " + errors[0];
}
window.addEventListener("error", (event) => fail(event.message));
window.addEventListener("unhandledrejection", (event) => fail(event.reason));
const consoleError = console.error.bind(console);
console.error = (...args) => { fail(args.join(" ")); consoleError(...args); };

const data = JSON.parse(document.getElementById("replay-data").textContent);
const F = data.frames;
const frameCount = F.count;
const legCount = data.leg_count;
const geometry = data.geometry;
const sea = data.sea;
const duration = F.t[frameCount - 1];

// ---- the diverging colour scale of the leg forces (ColorBrewer RdBu, colour-blind safe):
// blue pulls, red pushes, near white none; symmetric about zero.
const RDBU = ["#2166ac", "#4393c3", "#92c5de", "#d1e5f0", "#f7f7f7", "#fddbc7", "#f4a582", "#d6604d", "#b2182b"];
const rdbu = RDBU.map((hex) => new THREE.Color(hex));
function niceScale(x) {
  if (!(x > 0)) return 1;
  const power = Math.pow(10, Math.floor(Math.log10(x)));
  for (const m of [1, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10]) if (m * power >= x) return m * power;
  return 10 * power;
}
const forceScale = niceScale(data.largest_leg_force);
function forceColour(force, target) {
  const u = Math.max(-1, Math.min(1, force / forceScale));
  const x = (u + 1) / 2 * (rdbu.length - 1);
  const k = Math.min(rdbu.length - 2, Math.floor(x));
  return target.copy(rdbu[k]).lerp(rdbu[k + 1], x - k);
}

// ---- the frames: linear interpolation between the two frames about a time; quaternions
// are stored in one hemisphere frame to frame, so a normalised component-wise blend is a rotation.
function frameAt(time) {
  const t = F.t;
  if (time <= t[0]) return [0, 0];
  if (time >= t[frameCount - 1]) return [frameCount - 1, 0];
  let lo = 0, hi = frameCount - 1;
  while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (t[mid] <= time) lo = mid; else hi = mid; }
  return [lo, (time - t[lo]) / (t[hi] - t[lo])];
}
function value(channel, stride, k, at) {
  const [i, u] = at;
  const a = channel[i * stride + k];
  if (u === 0) return a;
  return a + (channel[(i + 1) * stride + k] - a) * u;
}
function pose(channel, at, position, quaternion) {
  position.set(value(channel, 7, 0, at), value(channel, 7, 1, at), value(channel, 7, 2, at));
  quaternion.set(value(channel, 7, 3, at), value(channel, 7, 4, at), value(channel, 7, 5, at), value(channel, 7, 6, at)).normalize();
}

// ---- the scene
THREE.Object3D.DEFAULT_UP.set(0, 0, 1);
const container = document.getElementById("view");
let renderer;
try {
  renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
} catch (error) {
  fail("WebGL is not available in this browser: " + error.message);
  throw error;
}
renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
renderer.setSize(window.innerWidth, window.innerHeight);
container.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color("#1c232b");
scene.add(new THREE.HemisphereLight("#dfe8f2", "#3a3328", 1.6));
const sun = new THREE.DirectionalLight("#ffffff", 2.2);
sun.position.set(-3, -5, 8);
scene.add(sun);

const material = (colour, extra) => new THREE.MeshLambertMaterial(Object.assign({ color: colour }, extra || {}));
const steel = material("#9aa4ad");
const darkSteel = material("#5d6770");
const yellow = material("#e3b505");
const Y = new THREE.Vector3(0, 1, 0);

// A cylinder of `radius` from a to b (local coordinates of its parent), moved by placeBetween.
function rod(radius, mat) {
  const mesh = new THREE.Mesh(new THREE.CylinderGeometry(radius, radius, 1, 16), mat);
  return mesh;
}
const direction = new THREE.Vector3();
function placeBetween(mesh, a, b) {
  direction.subVectors(b, a);
  const length = direction.length();
  mesh.position.addVectors(a, b).multiplyScalar(0.5);
  mesh.scale.set(1, Math.max(length, 1e-6), 1);
  if (length > 0) mesh.quaternion.setFromUnitVectors(Y, direction.divideScalar(length));
}
function ball(radius, mat) {
  return new THREE.Mesh(new THREE.SphereGeometry(radius, 16, 12), mat);
}

// The landing point's horizontal direction from the deck's origin sets the deck's layout and
// the camera's framing.
const landingFixed = data.landing.fixed;
const landing0 = landingFixed || [F.landing[0], F.landing[1], F.landing[2]];
const reach = Math.hypot(landing0[0], landing0[1]) || 1;
const towards = new THREE.Vector3(landing0[0] / reach, landing0[1] / reach, 0);
const side0 = new THREE.Vector3(-towards.y, towards.x, 0);

// W: the fixed reference (the sea surface with a [sea], else a grid) and the landing structure.
const referenceZ = sea ? sea.waterline_z : Math.min(-0.6, landing0[2] - 1.6);
let water = null;
const waterCells = 36, waterCell = 3;
const centre = new THREE.Vector3(landing0[0] / 2, landing0[1] / 2, 0);
if (sea) {
  // A 108 m square of 3 m cells about the machine (the shipped sea's waves are 15 to 150 m long),
  // with its cell lines drawn so that its heave and slope read.
  const plane = new THREE.PlaneGeometry(waterCells * waterCell, waterCells * waterCell, waterCells, waterCells);
  water = new THREE.Mesh(plane, new THREE.MeshPhongMaterial({ color: "#2f6f95", transparent: true, opacity: 0.85, shininess: 40, side: THREE.DoubleSide }));
  water.add(new THREE.Mesh(plane, new THREE.MeshBasicMaterial({ color: "#7fb3d1", wireframe: true, transparent: true, opacity: 0.35 })));
  water.position.set(centre.x, centre.y, 0);
  scene.add(water);
} else {
  const grid = new THREE.GridHelper(12, 24, "#5c6b78", "#36424d");
  grid.rotation.x = Math.PI / 2;
  grid.position.set(centre.x, centre.y, referenceZ);
  scene.add(grid);
}
const landingGroup = new THREE.Group();
scene.add(landingGroup);
const landingPad = new THREE.Mesh(new THREE.BoxGeometry(0.5, 0.5, 0.05), material("#d9822b"));
landingPad.position.z = -0.05;
landingGroup.add(landingPad);
const landingMark = ball(0.045, material("#ffe14d", { emissive: "#5a4a00" }));
landingGroup.add(landingMark);
const ring = new THREE.Mesh(new THREE.TorusGeometry(0.12, 0.012, 8, 32), material("#ffe14d", { emissive: "#5a4a00" }));
landingGroup.add(ring);
if (landingFixed) {
  // A structure fixed in the world carries a world-fixed landing point: a post to the reference.
  const postLength = landing0[2] - 0.075 - (sea ? referenceZ - 2 : referenceZ);
  const post = new THREE.Mesh(new THREE.CylinderGeometry(0.07, 0.07, postLength, 12), material("#b36a20"));
  post.rotation.x = Math.PI / 2;
  post.position.z = -0.075 - postLength / 2;
  landingGroup.add(post);
  landingGroup.position.set(landing0[0], landing0[1], landing0[2]);
}

// S: the deck, moved by the frames.
const deck = new THREE.Group();
scene.add(deck);
const deckSize = Math.max(2.6, 5 * geometry.r_base);
const slab = new THREE.Mesh(new THREE.BoxGeometry(deckSize, deckSize, 0.08), material("#6b7480"));
slab.position.set(-0.5 * towards.x, -0.5 * towards.y, -0.04 - 0.002);
deck.add(slab);
const deckGrid = new THREE.GridHelper(deckSize, 13, "#8b949e", "#7b848e");
deckGrid.rotation.x = Math.PI / 2;
deckGrid.position.set(slab.position.x, slab.position.y, 0.001);
deck.add(deckGrid);
const bow = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(-0.5 * towards.x - deckSize * 0.38, -0.5 * towards.y - deckSize * 0.38, 0.01), 0.6, "#ffffff", 0.14, 0.08);
deck.add(bow);
for (const b of geometry.base_joints) {
  const joint = ball(0.03, darkSteel);
  joint.position.set(b[0], b[1], b[2]);
  deck.add(joint);
}
const baseRing = new THREE.Mesh(new THREE.TorusGeometry(geometry.r_base, 0.015, 8, 64), darkSteel);
deck.add(baseRing);

// T: the top platform, posed in S.
const top = new THREE.Group();
deck.add(top);
// The plate: the polygon through the top joints (in angle order), widened by 12 %.
const outline = geometry.top_joints.map((p) => [Math.atan2(p[1], p[0]), p]).sort((a, b) => a[0] - b[0]);
const plateShape = new THREE.Shape(outline.map(([, p]) => new THREE.Vector2(1.12 * p[0], 1.12 * p[1])));
const plate = new THREE.Mesh(new THREE.ExtrudeGeometry(plateShape, { depth: 0.035, bevelEnabled: false }), material("#8d99a6"));
plate.position.z = 0.004;
top.add(plate);
for (const p of geometry.top_joints) {
  const joint = ball(0.028, darkSteel);
  joint.position.set(p[0], p[1], p[2]);
  top.add(joint);
}

// The legs (in S) between B_i and T_i: a barrel from the base and a rod from the top.
const strokePart = 0.55 * geometry.leg_max;
const legs = [];
for (let i = 0; i < legCount; i++) {
  const barrelMaterial = material("#f7f7f7");
  const rodMaterial = material("#f7f7f7");
  const barrel = rod(0.04, barrelMaterial);
  const piston = rod(0.022, rodMaterial);
  deck.add(barrel, piston);
  const label = document.createElement("div");
  label.className = "leg";
  label.textContent = String(i + 1);
  legs.push({ barrel, piston, barrelMaterial, rodMaterial, label, mid: new THREE.Vector3() });
}
const centreChain = legCount === 3 ? rod(0.022, steel) : null;
if (centreChain) deck.add(centreChain);

// G: the slewing base, turned about z_T by γ; A: the arm at P_b, turned about y by −α.
const slew = new THREE.Group();
top.add(slew);
const pedestal = new THREE.Mesh(new THREE.CylinderGeometry(0.09, 0.11, geometry.h_b, 20), steel);
pedestal.rotation.x = Math.PI / 2;
pedestal.position.z = geometry.h_b / 2;
slew.add(pedestal);
const arm = new THREE.Group();
arm.position.set(0, 0, geometry.h_b);
slew.add(arm);
const mainLength = geometry.l5_min;
const mainArm = new THREE.Mesh(new THREE.BoxGeometry(mainLength + 0.15, 0.2, 0.12), yellow);
mainArm.position.x = (mainLength + 0.15) / 2 - 0.15;
arm.add(mainArm);
const teleLength = Math.min(geometry.l5_min, geometry.l5_max - geometry.l5_min + 0.3);
const tele = new THREE.Mesh(new THREE.BoxGeometry(teleLength, 0.15, 0.08), material("#c99a04"));
arm.add(tele);
const tip = new THREE.Object3D();
arm.add(tip);
const tipMark = ball(0.03, material("#ffffff"));
tip.add(tipMark);
const person = new THREE.Group();
const torso = new THREE.Mesh(new THREE.CapsuleGeometry(0.05, 0.16, 4, 10), material("#2a9d8f"));
torso.rotation.x = Math.PI / 2;
torso.position.z = 0.13;
const head = ball(0.045, material("#f1c9a5"));
head.position.z = 0.31;
person.add(torso, head);
person.visible = data.person_mass > 0;
arm.add(person);
// The luffing cylinder in G's x–z plane: C0 = P_b + l_b1·dir(psi_c), C1 = P_b + l_b2·dir(psi_c + α + σ).
const luffBarrel = rod(0.03, darkSteel);
const luffRod = rod(0.017, steel);
slew.add(luffBarrel, luffRod);
const c0 = new THREE.Vector3(geometry.l_b1 * Math.cos(geometry.psi_c), 0, geometry.h_b + geometry.l_b1 * Math.sin(geometry.psi_c));
const c1 = new THREE.Vector3();
const pivot = ball(0.03, darkSteel);
pivot.position.copy(c0);
slew.add(pivot);

// ---- labels: HTML over the canvas at projected points.
const labelLayer = document.getElementById("labels");
const labels = [];
function addLabel(text, object, offset, className) {
  const element = document.createElement("div");
  element.textContent = text;
  if (className) element.className = className;
  labelLayer.appendChild(element);
  labels.push({ element, object, offset: new THREE.Vector3(...offset) });
}
addLabel("landing point", landingMark, [0, 0, 0.1]);
addLabel("tip", tipMark, [0, 0, -0.05], "below");
if (person.visible) addLabel(`person ${Math.round(data.person_mass)} kg`, head, [0, 0, 0.06]);
addLabel("deck (S)", slab, [-0.25 * deckSize, 0.3 * deckSize, 0]);
addLabel("bow", bow, [0.75, 0, 0.05]);
addLabel("top platform (T)", plate, [0, 0, -0.06]);
addLabel("luffing cylinder", luffBarrel, [0, 0, 0.05]);
if (sea) addLabel(`sea surface (Hs ${sea.hs} m, Tp ${sea.tp} s)`, water, [1.5 * towards.x + 5 * side0.x, 1.5 * towards.y + 5 * side0.y, sea.waterline_z]);
else addLabel("fixed reference plane (W)", scene, [centre.x - 4, centre.y - 4, referenceZ]);
for (const leg of legs) labelLayer.appendChild(leg.label);
const projected = new THREE.Vector3();
function placeLabel(element, point, width, height) {
  projected.copy(point).project(camera);
  const visible = projected.z < 1 && Math.abs(projected.x) < 1.1 && Math.abs(projected.y) < 1.1;
  element.style.display = visible ? "" : "none";
  element.style.left = ((projected.x + 1) / 2 * width).toFixed(1) + "px";
  element.style.top = ((1 - projected.y) / 2 * height).toFixed(1) + "px";
}
function placeLabels() {
  const width = window.innerWidth, height = window.innerHeight;
  const point = new THREE.Vector3();
  for (const label of labels) {
    label.object.getWorldPosition(point);
    placeLabel(label.element, point.add(label.offset), width, height);
  }
  for (const leg of legs) placeLabel(leg.label, deck.localToWorld(point.copy(leg.mid)), width, height);
}

// ---- the machine at a time
const deckPosition = new THREE.Vector3(), deckQuaternion = new THREE.Quaternion();
const topPosition = new THREE.Vector3(), topQuaternion = new THREE.Quaternion();
const baseJoints = geometry.base_joints.map((b) => new THREE.Vector3(...b));
const topJoints = geometry.top_joints.map((p) => new THREE.Vector3(...p));
const topInS = new THREE.Vector3(), along = new THREE.Vector3(), end = new THREE.Vector3();
const legLengthsShown = new Array(legCount).fill(0);
const colour = new THREE.Color();
function poseMachine(at) {
  pose(F.deck, at, deckPosition, deckQuaternion);
  deck.position.copy(deckPosition);
  deck.quaternion.copy(deckQuaternion);
  pose(F.top, at, topPosition, topQuaternion);
  top.position.copy(topPosition);
  top.quaternion.copy(topQuaternion);
  const gamma = value(F.gangway, 4, 0, at), alpha = value(F.gangway, 4, 1, at);
  const l5 = value(F.gangway, 4, 2, at), lpp = value(F.gangway, 4, 3, at);
  slew.rotation.set(0, 0, gamma);
  arm.rotation.set(0, -alpha, 0);
  tele.position.x = l5 - teleLength / 2;
  tip.position.set(l5, 0, 0);
  person.position.set(lpp, 0, 0.06);
  c1.set(Math.cos(geometry.psi_c + alpha + geometry.sigma), 0, Math.sin(geometry.psi_c + alpha + geometry.sigma)).multiplyScalar(geometry.l_b2);
  c1.z += geometry.h_b;
  const luffLength = c0.distanceTo(c1);
  const luffPart = 0.6 * luffLength;
  along.subVectors(c1, c0).normalize();
  placeBetween(luffBarrel, c0, end.copy(c0).addScaledVector(along, luffPart));
  placeBetween(luffRod, end.copy(c1).addScaledVector(along, -0.5 * luffLength), c1);
  for (let i = 0; i < legCount; i++) {
    const leg = legs[i];
    topInS.copy(topJoints[i]).applyQuaternion(topQuaternion).add(topPosition);
    const b = baseJoints[i];
    const length = b.distanceTo(topInS);
    legLengthsShown[i] = length;
    along.subVectors(topInS, b).divideScalar(length);
    const part = Math.min(strokePart, 0.97 * length);
    placeBetween(leg.barrel, b, end.copy(b).addScaledVector(along, part));
    placeBetween(leg.piston, end.copy(topInS).addScaledVector(along, -part), topInS);
    leg.mid.copy(b).addScaledVector(along, 0.45 * length);
    const force = value(F.legs, legCount, i, at);
    forceColour(force, colour);
    leg.barrelMaterial.color.copy(colour);
    leg.rodMaterial.color.copy(colour).lerp(new THREE.Color("#ffffff"), 0.25);
  }
  if (centreChain) placeBetween(centreChain, new THREE.Vector3(0, 0, 0), topPosition);
  if (!landingFixed) {
    landingGroup.position.set(value(F.landing, 3, 0, at), value(F.landing, 3, 1, at), value(F.landing, 3, 2, at));
  }
}

// The sea surface at a time: η(x, y, t) = Σ a·cos(ω·t + φ − kx·x − ky·y) at each vertex (x, y in
// W). On the regular grid each component's phasor a·e^{i(ωt + φ − k·r)} steps from vertex to
// vertex by one complex product (e^{−i·kx·Δ} along a row, e^{−i·ky·Δ} between rows): no cosine
// per vertex and component.
const seaElevation = sea ? new Float64Array((waterCells + 1) * (waterCells + 1)) : null;
let seaTime = null;
function poseSea(time) {
  if (!water || time === seaTime) return;
  seaTime = time;
  const c = sea.components, count = sea.component_count, n = waterCells + 1, half = waterCells * waterCell / 2;
  // PlaneGeometry's vertices run row by row from (−half, +half) to (+half, −half).
  const x0 = water.position.x - half, y0 = water.position.y + half;
  seaElevation.fill(sea.waterline_z);
  for (let j = 0; j < count; j++) {
    const o = 5 * j, a = c[o], kx = c[o + 3], ky = c[o + 4];
    const phase = c[o + 2] * time + c[o + 1] - kx * x0 - ky * y0;
    let rowRe = a * Math.cos(phase), rowIm = a * Math.sin(phase);
    const sxRe = Math.cos(kx * waterCell), sxIm = -Math.sin(kx * waterCell);
    const syRe = Math.cos(ky * waterCell), syIm = Math.sin(ky * waterCell);
    for (let row = 0, v = 0; row < n; row++) {
      let re = rowRe, im = rowIm;
      for (let column = 0; column < n; column++, v++) {
        seaElevation[v] += re;
        const next = re * sxRe - im * sxIm;
        im = re * sxIm + im * sxRe;
        re = next;
      }
      const next = rowRe * syRe - rowIm * syIm;
      rowIm = rowRe * syIm + rowIm * syRe;
      rowRe = next;
    }
  }
  const positions = water.geometry.attributes.position.array;
  for (let v = 0; v < n * n; v++) positions[3 * v + 2] = seaElevation[v];
  water.geometry.attributes.position.needsUpdate = true;
  water.geometry.computeVertexNormals();
}

// ---- the page checks itself against the model at every frame: its tip in W against the run's
// landing point + tip error, its legs against the run's leg lengths (both in mm).
function selfCheck() {
  let tipMismatch = 0, legMismatch = 0;
  const tipWorld = new THREE.Vector3(), expected = new THREE.Vector3();
  for (let i = 0; i < frameCount; i++) {
    const at = [i, 0];
    poseMachine(at);
    scene.updateMatrixWorld(true);
    tip.getWorldPosition(tipWorld);
    const landing = landingFixed || [F.landing[3 * i], F.landing[3 * i + 1], F.landing[3 * i + 2]];
    expected.set(landing[0] + F.tip_error[3 * i], landing[1] + F.tip_error[3 * i + 1], landing[2] + F.tip_error[3 * i + 2]);
    tipMismatch = Math.max(tipMismatch, 1000 * tipWorld.distanceTo(expected));
    for (let k = 0; k < legCount; k++) {
      legMismatch = Math.max(legMismatch, 1000 * Math.abs(legLengthsShown[k] - F.leg_lengths[legCount * i + k]));
    }
  }
  body.dataset.tipMismatchMm = tipMismatch.toFixed(3);
  body.dataset.legMismatchMm = legMismatch.toFixed(3);
  if (sea) {
    let seaMismatch = 0;
    const [x, y] = sea.reference_point;
    for (let i = 0; i < frameCount; i++) seaMismatch = Math.max(seaMismatch, 1000 * Math.abs(elevationAt(x, y, F.t[i]) - F.elevation[i]));
    body.dataset.seaMismatchMm = seaMismatch.toFixed(3);
  }
}
// The elevation above the calm waterline at (x, y) in W (m) summed component by component.
function elevationAt(x, y, time) {
  const c = sea.components;
  let eta = 0;
  for (let j = 0; j < sea.component_count; j++) {
    const o = 5 * j;
    eta += c[o] * Math.cos(c[o + 2] * time + c[o + 1] - c[o + 3] * x - c[o + 4] * y);
  }
  return eta;
}

// ---- camera: framing the deck's origin and the landing point from the starboard quarter;
// drag to turn about the target, wheel to zoom.
const camera = new THREE.PerspectiveCamera(38, window.innerWidth / window.innerHeight, 0.05, 400);
const target = new THREE.Vector3(landing0[0] * 0.45, landing0[1] * 0.45, 0.55);
const side = new THREE.Vector3(-towards.y, towards.x, 0);
const radius = 0.5 * reach + 1.6;
const view = { distance: radius / Math.tan((camera.fov * Math.PI / 180) / 2) * 0.95, azimuth: 0, elevation: 0.42 };
{
  const from = towards.clone().multiplyScalar(-0.3).addScaledVector(side, -1);
  view.azimuth = Math.atan2(from.y, from.x);
}
// The panel covers the view's left: the picture's centre moves right by half its width.
function frameView() {
  const width = window.innerWidth, height = window.innerHeight;
  camera.aspect = width / height;
  const shift = width > 700 ? panel.offsetWidth / 2 + 10 : 0;
  camera.setViewOffset(width, height, -shift, 0, width, height);
  camera.updateProjectionMatrix();
}
function placeCamera() {
  const ce = Math.cos(view.elevation);
  camera.position.set(target.x + view.distance * ce * Math.cos(view.azimuth), target.y + view.distance * ce * Math.sin(view.azimuth), target.z + view.distance * Math.sin(view.elevation));
  camera.lookAt(target);
}
let dragging = null;
renderer.domElement.addEventListener("pointerdown", (e) => { dragging = { x: e.clientX, y: e.clientY }; renderer.domElement.setPointerCapture(e.pointerId); });
renderer.domElement.addEventListener("pointerup", () => { dragging = null; });
renderer.domElement.addEventListener("pointermove", (e) => {
  if (!dragging) return;
  view.azimuth -= (e.clientX - dragging.x) * 0.006;
  view.elevation = Math.max(-0.2, Math.min(1.5, view.elevation + (e.clientY - dragging.y) * 0.006));
  dragging = { x: e.clientX, y: e.clientY };
  dirty = true;
});
renderer.domElement.addEventListener("wheel", (e) => {
  e.preventDefault();
  view.distance = Math.max(0.8, Math.min(80, view.distance * Math.exp(e.deltaY * 0.001)));
  dirty = true;
}, { passive: false });

// ---- the panel: controls, readout, legend (names from the run's files go in as text)
const panel = document.getElementById("panel");
const text = (x) => String(x).replace(/[&]/g, "&amp;").replace(/[<]/g, "&lt;").replace(/[>]/g, "&gt;").replace(/["]/g, "&quot;");
const fixed = (x, digits) => { const text = x.toFixed(digits); return Number(text) === 0 ? (0).toFixed(digits) : text; };
const kN = (x) => fixed(x / 1000, 2);
const legRows = data.leg_force_columns.map((name, i) => `<tr><td><span class="swatch" id="sw${i}"></span>${text(name)}</td><td class="v" id="leg${i}"></td><td class="u">kN</td><td class="v" id="len${i}"></td><td class="u">m</td></tr>`).join("");
const gradient = RDBU.map((c, i) => `${c} ${(100 * i / (RDBU.length - 1)).toFixed(1)}%`).join(", ");
const frameNote = `${frameCount} frames, every ${data.frame_stride}${data.frame_stride === 1 ? "" : "th"} step of ${data.time_step} s`;
const seaNote = !sea ? "" : sea.component_count === sea.all_components
  ? `; the sea: all ${sea.all_components} wave components, ${text(sea.vessel)}`
  : `; the sea: the ${sea.component_count} largest of ${sea.all_components} wave components (${(100 * sea.variance_kept).toFixed(1)} % of the elevation's variance), ${text(sea.vessel)}`;
panel.innerHTML = `
<h1></h1>
<div class="sub">${text(data.platform_kind)} platform, scheme “${text(data.scheme)}”</div>
<div class="controls"><button id="play" type="button">Pause</button>
<label>speed <select id="speed">${[0.1, 0.25, 0.5, 1, 2, 5, 10, 30, 100].map((s) => `<option value="${s}"${s === 1 ? " selected" : ""}>${s}×</option>`).join("")}</select></label>
<span class="time" id="time"></span></div>
<input id="slider" type="range" min="0" max="${duration}" step="any" value="0" aria-label="time">
<table>
${legRows}
<tr><td>T1 slewing</td><td class="v" id="T1"></td><td class="u">N·m</td></tr>
<tr><td>F4 luffing</td><td class="v" id="F4"></td><td class="u">kN</td></tr>
<tr><td>F5 telescope</td><td class="v" id="F5"></td><td class="u">N</td></tr>
<tr><td>tip error</td><td class="v" id="tip"></td><td class="u">mm</td></tr>
${sea ? '<tr><td>wave at O</td><td class="v" id="wave"></td><td class="u">m</td></tr>' : ""}
</table>
<div class="legend">leg force (blue pulls, red pushes)
<div class="bar" style="background: linear-gradient(to right, ${gradient})"></div>
<div class="scale"><span>−${kN(forceScale)} kN</span><span>0</span><span>+${kN(forceScale)} kN</span></div></div>
<div class="note">${frameNote}${seaNote}. Drag to turn, wheel to zoom.</div>`;
panel.querySelector("h1").textContent = data.description;
const playButton = document.getElementById("play");
const speedSelect = document.getElementById("speed");
const slider = document.getElementById("slider");
const timeText = document.getElementById("time");
const cells = {
  legs: data.leg_force_columns.map((_, i) => document.getElementById("leg" + i)),
  lengths: data.leg_force_columns.map((_, i) => document.getElementById("len" + i)),
  swatches: data.leg_force_columns.map((_, i) => document.getElementById("sw" + i)),
  T1: document.getElementById("T1"), F4: document.getElementById("F4"), F5: document.getElementById("F5"), tip: document.getElementById("tip"),
};
function readout(at, time) {
  timeText.textContent = `t = ${time.toFixed(2)} / ${duration.toFixed(1)} s`;
  slider.value = String(time);
  for (let i = 0; i < legCount; i++) {
    const force = value(F.legs, legCount, i, at);
    cells.legs[i].textContent = kN(force);
    cells.lengths[i].textContent = value(F.leg_lengths, legCount, i, at).toFixed(3);
    cells.swatches[i].style.background = "#" + forceColour(force, colour).getHexString();
  }
  cells.T1.textContent = fixed(value(F.actuators, 3, 0, at), 1);
  cells.F4.textContent = kN(value(F.actuators, 3, 1, at));
  cells.F5.textContent = fixed(value(F.actuators, 3, 2, at), 0);
  const e = [0, 1, 2].map((k) => value(F.tip_error, 3, k, at));
  cells.tip.textContent = fixed(1000 * Math.hypot(...e), 1);
  if (sea) document.getElementById("wave").textContent = fixed(value(F.elevation, 1, 0, at), 2);
}

// ---- time: playing advances it by the wall clock times the speed, looping; `#t=SECONDS` in
// the address shows that time, paused.
let time = 0, playing = true, dirty = true, lastClock = null;
function setPlaying(on) {
  playing = on;
  playButton.textContent = on ? "Pause" : "Play";
  lastClock = null;
}
function readHash() {
  const match = /(?:^#|&)t=([0-9.eE+-]+)/.exec(location.hash);
  if (match && Number.isFinite(Number(match[1]))) {
    time = Math.max(0, Math.min(duration, Number(match[1])));
    setPlaying(false);
    dirty = true;
  }
}
playButton.addEventListener("click", () => setPlaying(!playing));
slider.addEventListener("input", () => { time = Number(slider.value); setPlaying(false); dirty = true; });
window.addEventListener("hashchange", readHash);
window.addEventListener("resize", () => {
  frameView();
  renderer.setSize(window.innerWidth, window.innerHeight);
  dirty = true;
});

function draw() {
  const at = frameAt(time);
  poseMachine(at);
  poseSea(time);
  readout(at, time);
  placeCamera();
  scene.updateMatrixWorld(true);
  renderer.render(scene, camera);
  placeLabels();
  dirty = false;
}
function tick(clock) {
  if (playing) {
    if (lastClock !== null) {
      time += (clock - lastClock) / 1000 * Number(speedSelect.value);
      if (time > duration) time = duration > 0 ? time % duration : 0;
    }
    lastClock = clock;
    dirty = true;
  }
  if (dirty) draw();
  requestAnimationFrame(tick);
}

selfCheck();
frameView();
readHash();
draw();
if (!errors.length) body.dataset.status = "ready";
requestAnimationFrame(tick);
