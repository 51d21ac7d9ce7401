// The demo page: streams an asset through the EXT_wavemesh_compression plugin and shows
// each level as it arrives. window.wavemeshDemo is what the browser tests drive.
import * as THREE from 'three';
import { loadWavemeshGLTF } from '../three/index.js';

const $ = (id) => document.getElementById(id);
const canvas = $('canvas');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(1);
const BACKGROUND = 0x20242b;
const scene = new THREE.Scene();
scene.background = new THREE.Color(BACKGROUND);
scene.add(new THREE.HemisphereLight(0xffffff, 0x404050, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 2);
sun.position.set(3, 5, 4);
scene.add(sun);
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 1000);
let content = null;
let current = 0;  // load generation: a newer load wins

function resize() {
  const w = canvas.clientWidth || 640;
  const h = canvas.clientHeight || 480;
  renderer.setSize(w, h, false);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', () => { resize(); render(); });

function frame(object) {
  const box = new THREE.Box3().setFromObject(object);
  if (box.isEmpty()) return;
  const size = box.getSize(new THREE.Vector3()).length() || 1;
  const center = box.getCenter(new THREE.Vector3());
  camera.near = size / 100;
  camera.far = size * 100;
  camera.position.copy(center).add(new THREE.Vector3(0.6, 0.45, 1).normalize().multiplyScalar(size * 1.1));
  camera.lookAt(center);
  camera.updateProjectionMatrix();
}

function render() { renderer.render(scene, camera); }

const state = { level: -1, levels: 0, bytes: 0, streamBytes: 0, triangles: 0, vertices: 0, error: null, events: [] };

function show() {
  $('level').textContent = state.level < 0 ? '-' : `${state.level} of ${state.levels - 1}`;
  $('bytes').textContent = `${state.bytes.toLocaleString('en')} / ${state.streamBytes.toLocaleString('en')}`;
  $('triangles').textContent = state.triangles.toLocaleString('en');
  $('vertices').textContent = state.vertices.toLocaleString('en');
  $('bar').firstElementChild.style.width = `${state.streamBytes ? (100 * state.bytes) / state.streamBytes : 0}%`;
  $('error').textContent = state.error ? `Error: ${state.error}` : '';
}

/** Loads `url`; resolves with a summary once every stream is done (or failed). */
async function load(url, { throttle = 0, maxLevel, progressive = true, capture = false } = {}) {
  const generation = ++current;
  const started = performance.now();
  if (content) { scene.remove(content); content = null; }
  Object.assign(state, { level: -1, levels: 0, bytes: 0, streamBytes: 0, triangles: 0, vertices: 0, error: null, events: [] });
  $('log').textContent = '';
  show();
  render();
  const perPrimitive = new Map();
  const served = throttle > 0 ? `/throttle/${throttle}${url}` : url;
  const levels = [];
  const onLevel = (event) => {
    if (generation !== current) return;
    perPrimitive.set(`${event.meshIndex}/${event.primitiveIndex}`, event);
    const all = [...perPrimitive.values()];
    state.level = Math.min(...all.map((e) => e.level));
    state.levels = Math.max(...all.map((e) => e.levelCount));
    state.bytes = all.reduce((s, e) => s + e.bytesReceived, 0);
    state.streamBytes = all.reduce((s, e) => s + e.streamBytes, 0);
    state.triangles = all.reduce((s, e) => s + e.triangles, 0);
    state.vertices = all.reduce((s, e) => s + e.vertices, 0);
    const ms = performance.now() - started;
    $('time').textContent = `${ms.toFixed(0)} ms`;
    $('log').textContent += `mesh ${event.meshIndex}.${event.primitiveIndex} level ${event.level}: ${event.triangles} tris, ${event.bytesReceived} B, ${ms.toFixed(0)} ms\n`;
    const record = { mesh: event.meshIndex, primitive: event.primitiveIndex, level: event.level, final: event.final,
      triangles: event.triangles, vertices: event.vertices, bytesReceived: event.bytesReceived, ms };
    if (capture) record.geometry = captureGeometry(event.mesh.geometry);
    levels.push(record);
    show();
    if (content) render();
  };
  const onError = (error) => {
    if (generation !== current) return;
    state.error = error.message;
    show();
  };
  let gltf;
  try {
    gltf = await loadWavemeshGLTF(served, { onLevel, onError, maxLevel, progressive });
  } catch (error) {
    if (generation === current) { state.error = error.message; show(); }
    return { error: error.message, code: error.code ?? null, levels };
  }
  if (generation !== current) return { superseded: true };
  content = gltf.scene;
  scene.add(content);
  frame(content);
  render();
  const firstMs = performance.now() - started;
  let error = null;
  try {
    await gltf.userData.wavemesh.whenComplete();
  } catch (e) {
    error = e;
    state.error = e.message;
    show();
  }
  render();
  return {
    error: error ? error.message : null, code: error?.code ?? null, levels, firstMs,
    completeMs: performance.now() - started, bytesRequested: gltf.userData.wavemesh.bytesRequested,
    requests: gltf.userData.wavemesh.requests.map((r) => ({ url: r.url, start: r.start, end: r.end })),
  };
}

// Every attribute of a geometry as base64 of its tightly packed values (for the tests).
function captureGeometry(geometry) {
  const pack = (a) => {
    let array = a.array;
    if (a.isInterleavedBufferAttribute) {
      const src = a.data.array;
      array = new src.constructor(a.count * a.itemSize);
      for (let i = 0; i < a.count; i++) for (let c = 0; c < a.itemSize; c++) array[i * a.itemSize + c] = src[i * a.data.stride + a.offset + c];
    }
    const bytes = new Uint8Array(array.buffer, array.byteOffset, array.byteLength);
    let s = '';
    for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
    return { type: array.constructor.name, itemSize: a.itemSize, count: a.count, data: btoa(s) };
  };
  const out = { attributes: {}, morph: {}, index: geometry.index ? pack(geometry.index) : null };
  for (const [k, a] of Object.entries(geometry.attributes)) out.attributes[k] = pack(a);
  for (const [k, list] of Object.entries(geometry.morphAttributes)) out.morph[k] = list.map(pack);
  return out;
}

/** Pixels of the canvas that are not the background colour. */
function coveredPixels() {
  render();
  const gl = renderer.getContext();
  const w = gl.drawingBufferWidth;
  const h = gl.drawingBufferHeight;
  const px = new Uint8Array(w * h * 4);
  gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
  const [r, g, b] = [(BACKGROUND >> 16) & 255, (BACKGROUND >> 8) & 255, BACKGROUND & 255];
  let n = 0;
  for (let i = 0; i < px.length; i += 4) if (Math.abs(px[i] - r) + Math.abs(px[i + 1] - g) + Math.abs(px[i + 2] - b) > 12) n++;
  return { covered: n, total: w * h };
}

window.wavemeshDemo = { load, coveredPixels, state, render };

// The controls.
async function init() {
  resize();
  render();
  let assets = [];
  try {
    assets = await (await fetch('/assets/index.json')).json();
  } catch {
    $('error').textContent = 'No demo assets: run `node demo/prepare.mjs` (npm run demo does it).';
  }
  for (const a of assets) $('asset').add(new Option(a.name, a.url));
  for (let k = 0; k < 12; k++) $('maxLevel').add(new Option(String(k), String(k)));
  $('load').onclick = () => {
    const maxLevel = $('maxLevel').value === '' ? undefined : Number($('maxLevel').value);
    load($('asset').value, { throttle: Number($('throttle').value), maxLevel });
  };
  const params = new URLSearchParams(location.search);
  if (params.has('asset')) $('asset').value = params.get('asset');
  if (params.has('throttle')) $('throttle').value = params.get('throttle');
  if (assets.length && !params.has('noload')) $('load').onclick();
}
window.wavemeshDemoReady = init();
