// dvr's 3-D plan viewer (dvr view, docs/viewer.md): a player of the trajectory JSON that the page
// carries in <script id="dvr-trajectory" type="application/json"> (motion::Trajectory::to_json).
// Every pose comes from that file: per slice the world pose of each frame that carries shapes
// (robot links, objects, the table); the page only interpolates between slices. Bundled with
// three.js by build.mjs into one script, which the dvr binary inlines into the page.
import {
  BoxGeometry,
  CapsuleGeometry,
  Color,
  CylinderGeometry,
  DirectionalLight,
  EdgesGeometry,
  ExtrudeGeometry,
  Group,
  HemisphereLight,
  LineBasicMaterial,
  LineSegments,
  Mesh,
  MeshBasicMaterial,
  MeshLambertMaterial,
  PerspectiveCamera,
  Quaternion,
  Scene,
  Shape,
  SphereGeometry,
  SRGBColorSpace,
  Vector3,
  WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

// The default camera (docs/viewer.md): world coordinates (z up, the table top at z = 0.6 in the
// shipped scenes), vertical field of view in degrees. A pinhole camera at `position` looking at
// `target` with +z up; the canvas fills the window, so the aspect ratio is the window's.
const CAMERA = { position: [0.0, 2.5, 2.2], target: [0.0, -0.05, 0.75], fov: 40 };

// Colours (docs/viewer.md). Objects: the i-th object frame with shapes, in the trajectory's
// `bodies` order, gets OBJECT_COLOURS[i % 8], unlit, so that it shows exactly that colour.
const OBJECT_COLOURS = ['#d62728', '#1f77b4', '#ff7f0e', '#9467bd', '#8c564b', '#e377c2', '#bcbd22', '#17becf'];
const COLOURS = { background: '#e8ecf0', robot: '#c3c7ce', table: '#b08d66', goal: '#2ca02c', edges: '#222222' };

// Errors go to the page's own error log (window.dvrReportError, set up by the page before this
// script runs, so that it also catches a script that fails to load).
function reportError(message) {
  window.dvrReportError(message);
}

function geometryOf(shape) {
  switch (shape.type) {
    case 'box':
      return new BoxGeometry(shape.size[0], shape.size[1], shape.size[2]);
    case 'cylinder':
      // three.js builds cylinders and capsules along y; dvr's axis is z.
      return new CylinderGeometry(shape.radius, shape.radius, shape.height, 32).rotateX(Math.PI / 2);
    case 'sphere':
      return new SphereGeometry(shape.radius, 24, 16);
    case 'capsule':
      return new CapsuleGeometry(shape.radius, shape.length, 6, 20).rotateX(Math.PI / 2);
    case 'prism': {
      const outline = new Shape(shape.points.map(([x, y]) => ({ x, y })));
      return new ExtrudeGeometry(outline, { depth: shape.height, bevelEnabled: false }).translate(0, 0, -shape.height / 2);
    }
    default:
      throw new Error(`unknown shape type '${shape.type}'`);
  }
}

function setPose(object, pose) {
  object.position.set(pose.xyz[0], pose.xyz[1], pose.xyz[2]);
  object.quaternion.set(pose.quat[1], pose.quat[2], pose.quat[3], pose.quat[0]);
}

// One mesh per shape (with dark edges for objects and the goal, whose faces are unlit).
function shapeMesh(item, material, edges) {
  const geometry = geometryOf(item.shape);
  const mesh = new Mesh(geometry, material);
  setPose(mesh, item.pose);
  if (edges) mesh.add(new LineSegments(new EdgesGeometry(geometry, 30), edges));
  return mesh;
}

function actionNames(data) {
  const phases = Math.max(1, Math.round((data.slices.length - 1) / data.steps_per_phase));
  const names = [];
  for (let i = 0; i < phases; ++i) names.push((data.actions && data.actions[i]) || `phase ${i + 1}`);
  return names;
}

function start() {
  const data = JSON.parse(document.getElementById('dvr-trajectory').textContent);
  const tau = data.tau;
  const slices = data.slices;
  const duration = (slices.length - 1) * tau;
  const actions = actionNames(data);
  const phaseSeconds = data.steps_per_phase * tau;

  const scene = new Scene();
  scene.background = new Color(COLOURS.background);
  scene.add(new HemisphereLight(0xffffff, 0x707070, 2.2));
  const sun = new DirectionalLight(0xffffff, 1.6);
  sun.position.set(-1.0, -2.0, 4.0);
  scene.add(sun);

  const edges = new LineBasicMaterial({ color: COLOURS.edges });
  const robot = new MeshLambertMaterial({ color: COLOURS.robot });
  const table = new MeshLambertMaterial({ color: COLOURS.table });
  let objectIndex = 0;
  const groups = data.bodies.map((body) => {
    const group = new Group();
    group.name = body.frame;
    let material = robot;
    let withEdges = null;
    if (body.kind === 'object') {
      material = new MeshBasicMaterial({ color: OBJECT_COLOURS[objectIndex % OBJECT_COLOURS.length] });
      withEdges = edges;
      objectIndex += 1;
    } else if (body.kind === 'static') {
      material = table;
    }
    for (const item of body.shapes) group.add(shapeMesh(item, material, withEdges));
    scene.add(group);
    return group;
  });
  const goal = new MeshBasicMaterial({ color: COLOURS.goal, transparent: true, opacity: 0.45, depthWrite: false });
  for (const item of data.goal || []) scene.add(shapeMesh(item, goal, edges));

  const canvas = document.getElementById('dvr-canvas');
  const renderer = new WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.outputColorSpace = SRGBColorSpace;
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  const camera = new PerspectiveCamera(CAMERA.fov, 1, 0.05, 50);
  camera.up.set(0, 0, 1);
  const controls = new OrbitControls(camera, canvas);
  const resetCamera = () => {
    camera.position.set(...CAMERA.position);
    controls.target.set(...CAMERA.target);
    camera.lookAt(controls.target);
    controls.update();
  };
  resetCamera();

  const slider = document.getElementById('dvr-slider');
  const playButton = document.getElementById('dvr-play');
  const timeLabel = document.getElementById('dvr-time');
  const actionLabel = document.getElementById('dvr-action');
  slider.max = String(duration);
  slider.step = String(tau / 10);
  document.getElementById('dvr-scene').textContent = `${data.scene || 'trajectory'}${data.feasible === false ? ' (infeasible)' : ''}`;

  let time = 0;
  let playing = false;
  const a = new Vector3();
  const b = new Vector3();
  const qa = new Quaternion();
  const qb = new Quaternion();

  function render() {
    renderer.render(scene, camera);
  }
  function resize() {
    const w = window.innerWidth;
    const h = window.innerHeight;
    renderer.setSize(w, h, false);
    canvas.style.width = `${w}px`;
    canvas.style.height = `${h}px`;
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    render();
  }
  function actionIndex(t) {
    return Math.min(actions.length - 1, Math.max(0, Math.ceil(t / phaseSeconds - 1e-9) - 1));
  }
  // Poses at time t: slice k = t / tau (slice 0 is the start), linear in position and spherical
  // in rotation between two slices.
  function setTime(t) {
    time = Math.min(duration, Math.max(0, Number(t) || 0));
    const u = time / tau;
    const k = Math.min(slices.length - 1, Math.floor(u + 1e-9));
    const k1 = Math.min(slices.length - 1, k + 1);
    const f = Math.min(1, Math.max(0, u - k));
    groups.forEach((group, i) => {
      const p = slices[k].bodies[i];
      const q = slices[k1].bodies[i];
      a.set(p[0], p[1], p[2]);
      b.set(q[0], q[1], q[2]);
      group.position.copy(a).lerp(b, f);
      qa.set(p[4], p[5], p[6], p[3]);
      qb.set(q[4], q[5], q[6], q[3]);
      group.quaternion.copy(qa).slerp(qb, f);
    });
    const i = actionIndex(time);
    slider.value = String(time);
    timeLabel.textContent = `t = ${time.toFixed(2)} s / ${duration.toFixed(2)} s`;
    actionLabel.textContent = `action ${i + 1}/${actions.length}: ${actions[i]}`;
    document.body.dataset.dvrTime = time.toFixed(3);
    document.body.dataset.dvrAction = actions[i];
    render();
  }
  function setPlaying(on) {
    playing = on;
    playButton.textContent = playing ? 'Pause' : 'Play';
    if (playing && time >= duration) setTime(0);
    if (playing) requestAnimationFrame(tick(performance.now()));
  }
  function tick(last) {
    return (now) => {
      if (!playing) return;
      setTime(time + (now - last) / 1000);
      if (time >= duration) {
        setPlaying(false);
        return;
      }
      requestAnimationFrame(tick(now));
    };
  }
  // #t=2.5, ?t=2.5 or t=end: jump there and pause.
  function timeFromUrl() {
    const params = new URLSearchParams(window.location.hash.slice(1));
    const query = new URLSearchParams(window.location.search);
    const value = params.get('t') ?? query.get('t');
    if (value === null) return null;
    return value === 'end' ? duration : Number(value);
  }

  playButton.addEventListener('click', () => setPlaying(!playing));
  slider.addEventListener('input', () => {
    setPlaying(false);
    setTime(slider.value);
  });
  controls.addEventListener('change', render);
  window.addEventListener('resize', resize);
  window.addEventListener('hashchange', () => {
    const t = timeFromUrl();
    if (t !== null) {
      setPlaying(false);
      setTime(t);
    }
  });
  window.addEventListener('keydown', (event) => {
    if (event.target instanceof HTMLInputElement && event.key !== ' ') return;
    const keys = {
      ' ': () => setPlaying(!playing),
      ArrowRight: () => setTime(Math.round(time / tau + 1) * tau),
      ArrowLeft: () => setTime(Math.round(time / tau - 1) * tau),
      Home: () => setTime(0),
      End: () => setTime(duration),
      r: () => {
        resetCamera();
        render();
      },
    };
    if (keys[event.key]) {
      event.preventDefault();
      if (event.key !== ' ' && event.key !== 'r') setPlaying(false);
      keys[event.key]();
    }
  });

  window.dvrViewer = {
    setTime,
    play: () => setPlaying(true),
    pause: () => setPlaying(false),
    state: () => ({ time, duration, playing, action: actions[actionIndex(time)] }),
    errors: window.dvrErrors,
    camera: CAMERA,
  };
  resize();
  const t0 = timeFromUrl();
  setTime(t0 ?? 0);
  if (window.dvrErrors.length === 0) document.body.dataset.dvrState = 'ready';
  if (t0 === null) setPlaying(true);
}

try {
  start();
} catch (e) {
  reportError(e && e.stack ? e.stack.split('\n')[0] : e);
}
