#!/usr/bin/env node
// tools/bunny/bunny_to_gltf.mjs — convert the Stanford bunny from the npm
// package bunny@1.0.1 (public domain) into the glTF 2.0 scene qraster renders:
//   <outdir>/bunny.gltf  (JSON)  +  <outdir>/bunny.bin  (external buffer, uri "bunny.bin")
//
// Regenerate the committed asset (from the repository root):
//   cd tools/bunny && npm ci && node bunny_to_gltf.mjs ../../assets
//
// What it does:
//   * checks the triangle winding: glTF front faces are counter-clockwise, so
//     the cross-product face normals must point outward; if most of them point
//     towards the mesh centre, every triangle is flipped (count printed);
//   * drops degenerate (zero-area) triangles (count printed); positions are
//     kept exactly as given (object frame = the bunny's own coordinates);
//   * computes smooth vertex normals: area-weighted sum of the face normals
//     around each vertex, normalised (zero sum -> the vertex's first face normal);
//   * writes POSITION (float32 VEC3, min/max), NORMAL (float32 VEC3), indices
//     (UNSIGNED_SHORT when < 65536 vertices), a Phong material, a perspective
//     camera and a KHR_lights_punctual point light;
//   * writes both files to *.tmp in the output folder, then renames them.
// No npm dependency other than bunny@1.0.1.

import { createRequire } from 'node:module';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

// ---------------------------------------------------------------------------
// Tunables (scene frame = bunny object frame; y up, bunny y in [0, ~9.65]).
// ---------------------------------------------------------------------------
const CAMERA_DISTANCE = 27.0;      // camera z; it looks down -Z at the bunny
const CAMERA_HEIGHT = 4.8;         // camera y (about half the bunny's height)
const CAMERA_YFOV = 0.5;           // vertical field of view, radians
const CAMERA_ASPECT = 1.0;         // 240x240 screen
const CAMERA_ZNEAR = 1.0;          // no zfar: infinite projection
const LIGHT_POSITION = [0.0, 30.0, 0.0];   // seed: point light at (0,30,0)
const LIGHT_COLOR = [1.0, 1.0, 1.0];
const LIGHT_INTENSITY = 1.0;
const BUNNY_COLOR = [0.80, 0.62, 0.48];    // Cd (diffuse), also Ca (ambient)
const SPECULAR_COLOR = [1.0, 1.0, 1.0];    // Cs
const KA = 0.15, KD = 0.55, KS = 0.30;     // Ka + Kd + Ks = 1
const SHININESS = 100;                     // s

const BUNNY_VERSION = '1.0.1';
const TOOL = 'bunny_to_gltf';

function fail(msg) {
  console.error(`${TOOL}: error: ${msg}`);
  process.exit(1);
}

// ---------------------------------------------------------------------------
// Load the bunny package.
// ---------------------------------------------------------------------------
const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(import.meta.url);
let bunny, bunnyPkg;
try {
  bunny = require('bunny');
  bunnyPkg = require('bunny/package.json');
} catch (e) {
  if (e && e.code === 'MODULE_NOT_FOUND') {
    fail(`npm package bunny@${BUNNY_VERSION} not found; run "npm ci" in ${here} first`);
  }
  fail(`cannot load npm package bunny: ${e && e.message ? e.message.split('\n')[0] : e}`);
}
if (bunnyPkg.version !== BUNNY_VERSION) {
  fail(`expected npm package bunny@${BUNNY_VERSION}, found bunny@${bunnyPkg.version}; run "npm ci" in ${here}`);
}

const outDir = path.resolve(process.argv[2] ?? path.join(here, '..', '..', 'assets'));
if (process.argv.length > 3) fail('usage: node bunny_to_gltf.mjs [OUTPUT_DIR]');

const srcPositions = bunny.positions;
const srcCells = bunny.cells;
if (!Array.isArray(srcPositions) || !Array.isArray(srcCells)) {
  fail('bunny package does not export {positions, cells} arrays');
}
const nv = srcPositions.length;
if (nv === 0) fail('bunny has no vertices');

// Positions as stored (float32): all geometry below uses these exact values.
const pos = new Float32Array(nv * 3);
for (let i = 0; i < nv; i++) {
  const p = srcPositions[i];
  if (!Array.isArray(p) || p.length !== 3 || !p.every(Number.isFinite)) {
    fail(`position ${i} is not a finite [x, y, z]`);
  }
  pos[3 * i] = p[0]; pos[3 * i + 1] = p[1]; pos[3 * i + 2] = p[2];
}
for (let f = 0; f < srcCells.length; f++) {
  const c = srcCells[f];
  if (!Array.isArray(c) || c.length !== 3 || !c.every((i) => Number.isInteger(i) && i >= 0 && i < nv)) {
    fail(`cell ${f} is not a triangle of valid vertex indices`);
  }
}

// ---------------------------------------------------------------------------
// Geometry helpers (float64 arithmetic on the float32 positions).
// ---------------------------------------------------------------------------
function faceCross(a, b, c) {           // (pb - pa) x (pc - pa); |n| = 2 * area
  const ax = pos[3 * a], ay = pos[3 * a + 1], az = pos[3 * a + 2];
  const ux = pos[3 * b] - ax, uy = pos[3 * b + 1] - ay, uz = pos[3 * b + 2] - az;
  const vx = pos[3 * c] - ax, vy = pos[3 * c + 1] - ay, vz = pos[3 * c + 2] - az;
  return [uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx];
}
const len3 = (v) => Math.hypot(v[0], v[1], v[2]);

// ---------------------------------------------------------------------------
// 1. Drop degenerate (zero-area) triangles.
// ---------------------------------------------------------------------------
let faces = [];
let degenerate = 0;
for (const [a, b, c] of srcCells) {
  if (a === b || b === c || a === c || len3(faceCross(a, b, c)) === 0) { degenerate++; continue; }
  faces.push([a, b, c]);
}
if (faces.length === 0) fail('every triangle is degenerate');

// ---------------------------------------------------------------------------
// 2. Winding: outward cross-product normals <=> counter-clockwise front faces.
// ---------------------------------------------------------------------------
const bbMin = [Infinity, Infinity, Infinity], bbMax = [-Infinity, -Infinity, -Infinity];
for (let i = 0; i < nv; i++) {
  for (let k = 0; k < 3; k++) {
    bbMin[k] = Math.min(bbMin[k], pos[3 * i + k]);
    bbMax[k] = Math.max(bbMax[k], pos[3 * i + k]);
  }
}
const centre = [0, 1, 2].map((k) => 0.5 * (bbMin[k] + bbMax[k]));

function windingStats(fs_) {
  let outward = 0, inward = 0, volume6 = 0;
  for (const [a, b, c] of fs_) {
    const n = faceCross(a, b, c);
    const g = [0, 1, 2].map((k) => (pos[3 * a + k] + pos[3 * b + k] + pos[3 * c + k]) / 3 - centre[k]);
    const d = n[0] * g[0] + n[1] * g[1] + n[2] * g[2];
    if (d > 0) outward++; else if (d < 0) inward++;
    // n . (centroid - centre) = n . (a - centre) = 6 x signed volume of the
    // tetrahedron (centre, a, b, c); the sum is > 0 for an outward-oriented
    // closed surface
    volume6 += d;
  }
  return { outward, inward, volume: volume6 / 6 };
}

const before = windingStats(faces);
let flipped = 0;
if (before.outward < before.inward) {
  faces = faces.map(([a, b, c]) => [a, c, b]);
  flipped = faces.length;
}
const after = windingStats(faces);
if (after.outward <= after.inward) fail('winding check failed: most face normals still point inward');
if (after.volume <= 0) {
  console.warn(`${TOOL}: warning: signed volume ${after.volume} is not positive although most faces point outward`);
}

// Topology facts (for the report): boundary edges and inconsistently wound
// neighbour pairs (a directed edge used twice in the same direction).
const directed = new Map();
for (const [a, b, c] of faces) {
  for (const [u, v] of [[a, b], [b, c], [c, a]]) {
    const key = u * nv + v;
    directed.set(key, (directed.get(key) ?? 0) + 1);
  }
}
let boundaryEdges = 0, inconsistentEdges = 0;
for (const [key, count] of directed) {
  const u = Math.floor(key / nv), v = key % nv;
  if (count > 1) inconsistentEdges += count - 1;
  if (!directed.has(v * nv + u)) boundaryEdges++;
}

// ---------------------------------------------------------------------------
// 3. Smooth vertex normals (area-weighted: the raw cross product is 2 * area
//    times the unit face normal, so summing raw cross products weights by area).
// ---------------------------------------------------------------------------
const nsum = new Float64Array(nv * 3);
const firstFace = new Int32Array(nv).fill(-1);
faces.forEach(([a, b, c], f) => {
  const n = faceCross(a, b, c);
  for (const v of [a, b, c]) {
    nsum[3 * v] += n[0]; nsum[3 * v + 1] += n[1]; nsum[3 * v + 2] += n[2];
    if (firstFace[v] < 0) firstFace[v] = f;
  }
});
const nrm = new Float32Array(nv * 3);
let zeroSum = 0, unreferenced = 0;
for (let v = 0; v < nv; v++) {
  let n = [nsum[3 * v], nsum[3 * v + 1], nsum[3 * v + 2]];
  let l = len3(n);
  if (!(l > 0)) {
    if (firstFace[v] < 0) {                 // not used by any triangle
      unreferenced++;
      n = [0, 1, 0]; l = 1;
    } else {
      zeroSum++;
      n = faceCross(...faces[firstFace[v]]); l = len3(n);
    }
  }
  nrm[3 * v] = n[0] / l; nrm[3 * v + 1] = n[1] / l; nrm[3 * v + 2] = n[2] / l;
}

// ---------------------------------------------------------------------------
// 4. Binary buffer: POSITION | NORMAL | indices (each 4-byte aligned).
// ---------------------------------------------------------------------------
if (os.endianness() !== 'LE') fail('big-endian host: glTF buffers must be little-endian');
const useShort = nv < 65536;
const IndexArray = useShort ? Uint16Array : Uint32Array;
const indices = new IndexArray(faces.length * 3);
faces.forEach(([a, b, c], f) => { indices[3 * f] = a; indices[3 * f + 1] = b; indices[3 * f + 2] = c; });

const align4 = (n) => (n + 3) & ~3;
const posBytes = pos.byteLength, nrmBytes = nrm.byteLength, idxBytes = indices.byteLength;
const posOffset = 0;
const nrmOffset = align4(posOffset + posBytes);
const idxOffset = align4(nrmOffset + nrmBytes);
const binLength = align4(idxOffset + idxBytes);
const bin = Buffer.alloc(binLength);                      // zero padding
Buffer.from(pos.buffer, pos.byteOffset, posBytes).copy(bin, posOffset);
Buffer.from(nrm.buffer, nrm.byteOffset, nrmBytes).copy(bin, nrmOffset);
Buffer.from(indices.buffer, indices.byteOffset, idxBytes).copy(bin, idxOffset);

// Accessor min/max: exact float32 values of the stored positions.
const pMin = [Infinity, Infinity, Infinity], pMax = [-Infinity, -Infinity, -Infinity];
for (let i = 0; i < nv; i++) {
  for (let k = 0; k < 3; k++) {
    pMin[k] = Math.min(pMin[k], pos[3 * i + k]);
    pMax[k] = Math.max(pMax[k], pos[3 * i + k]);
  }
}

// ---------------------------------------------------------------------------
// 5. glTF JSON.
// ---------------------------------------------------------------------------
const ARRAY_BUFFER = 34962, ELEMENT_ARRAY_BUFFER = 34963;
const FLOAT = 5126, UNSIGNED_SHORT = 5123, UNSIGNED_INT = 5125;
const TRIANGLES = 4;

const gltf = {
  asset: {
    version: '2.0',
    generator: `qraster tools/bunny/bunny_to_gltf.mjs from npm bunny@${BUNNY_VERSION}`,
    copyright: `Stanford bunny: public domain (npm bunny@${BUNNY_VERSION})`,
  },
  extensionsUsed: ['KHR_lights_punctual'],
  extensions: {
    KHR_lights_punctual: {
      lights: [
        { name: 'light', type: 'point', color: LIGHT_COLOR, intensity: LIGHT_INTENSITY },
      ],
    },
  },
  scene: 0,
  scenes: [{ name: 'scene', nodes: [0] }],
  nodes: [
    { name: 'scene', children: [1, 2, 3] },
    { name: 'bunny', mesh: 0 },
    { name: 'camera', camera: 0, translation: [0.0, CAMERA_HEIGHT, CAMERA_DISTANCE] },
    { name: 'light', translation: LIGHT_POSITION, extensions: { KHR_lights_punctual: { light: 0 } } },
  ],
  cameras: [
    {
      name: 'camera',
      type: 'perspective',
      perspective: { yfov: CAMERA_YFOV, aspectRatio: CAMERA_ASPECT, znear: CAMERA_ZNEAR },
    },
  ],
  meshes: [
    {
      name: 'bunny',
      primitives: [
        { attributes: { POSITION: 0, NORMAL: 1 }, indices: 2, material: 0, mode: TRIANGLES },
      ],
    },
  ],
  materials: [
    {
      name: 'bunny_phong',
      pbrMetallicRoughness: { baseColorFactor: [...BUNNY_COLOR, 1.0], metallicFactor: 0.0 },
      extras: {
        phong: {
          ka: KA, kd: KD, ks: KS, shininess: SHININESS,
          ambient: [...BUNNY_COLOR], specular: [...SPECULAR_COLOR],
        },
      },
    },
  ],
  accessors: [
    { name: 'POSITION', bufferView: 0, byteOffset: 0, componentType: FLOAT, count: nv, type: 'VEC3', min: pMin, max: pMax },
    { name: 'NORMAL', bufferView: 1, byteOffset: 0, componentType: FLOAT, count: nv, type: 'VEC3' },
    { name: 'indices', bufferView: 2, byteOffset: 0, componentType: useShort ? UNSIGNED_SHORT : UNSIGNED_INT, count: indices.length, type: 'SCALAR' },
  ],
  bufferViews: [
    { name: 'POSITION', buffer: 0, byteOffset: posOffset, byteLength: posBytes, target: ARRAY_BUFFER },
    { name: 'NORMAL', buffer: 0, byteOffset: nrmOffset, byteLength: nrmBytes, target: ARRAY_BUFFER },
    { name: 'indices', buffer: 0, byteOffset: idxOffset, byteLength: idxBytes, target: ELEMENT_ARRAY_BUFFER },
  ],
  buffers: [{ name: 'bunny', uri: 'bunny.bin', byteLength: binLength }],
};

// JSON with two-space indent, but arrays of numbers/strings on one line.
function toJson(value, indent = '') {
  if (Array.isArray(value)) {
    if (value.every((x) => x === null || typeof x !== 'object')) {
      return `[${value.map((x) => JSON.stringify(x)).join(', ')}]`;
    }
    const inner = indent + '  ';
    return `[\n${value.map((x) => inner + toJson(x, inner)).join(',\n')}\n${indent}]`;
  }
  if (value !== null && typeof value === 'object') {
    const inner = indent + '  ';
    const entries = Object.entries(value).map(([k, v]) => `${inner}${JSON.stringify(k)}: ${toJson(v, inner)}`);
    return entries.length ? `{\n${entries.join(',\n')}\n${indent}}` : '{}';
  }
  return JSON.stringify(value);
}

// ---------------------------------------------------------------------------
// 6. Atomic write: <name>.tmp in the output folder, fsync, rename.
// ---------------------------------------------------------------------------
function writeAtomic(file, data) {
  const tmp = `${file}.tmp`;
  try {
    const fd = fs.openSync(tmp, 'w');
    try {
      fs.writeSync(fd, data);
      fs.fsyncSync(fd);
    } finally {
      fs.closeSync(fd);
    }
    fs.renameSync(tmp, file);
  } catch (e) {
    try { fs.unlinkSync(tmp); } catch { /* nothing to clean */ }
    fail(`cannot write ${file}: ${e.message}`);
  }
}

try {
  fs.mkdirSync(outDir, { recursive: true });
} catch (e) {
  fail(`cannot create output folder ${outDir}: ${e.message}`);
}
const binPath = path.join(outDir, 'bunny.bin');
const gltfPath = path.join(outDir, 'bunny.gltf');
writeAtomic(binPath, bin);                       // buffer first, then the JSON that refers to it
writeAtomic(gltfPath, Buffer.from(toJson(gltf) + '\n', 'utf8'));

// ---------------------------------------------------------------------------
// 7. Report.
// ---------------------------------------------------------------------------
const fmt = (v) => `[${Array.from(v, (x) => Number(x.toFixed(6))).join(', ')}]`;
console.log(`${TOOL}: source npm bunny@${bunnyPkg.version}: ${nv} vertices, ${srcCells.length} triangles`);
console.log(`${TOOL}: degenerate (zero-area) triangles dropped: ${degenerate}`);
console.log(`${TOOL}: winding as given: ${before.outward} faces outward, ${before.inward} inward (signed volume ${before.volume.toFixed(3)})`);
console.log(`${TOOL}: faces flipped: ${flipped}${flipped ? ' (all windings reversed)' : ' (already counter-clockwise / outward)'}`);
console.log(`${TOOL}: topology: ${boundaryEdges} boundary edges, ${inconsistentEdges} inconsistently wound edges`);
console.log(`${TOOL}: vertex normals: ${zeroSum} zero-sum (used first face normal), ${unreferenced} unreferenced vertices`);
console.log(`${TOOL}: bounds min ${fmt(pMin)} max ${fmt(pMax)}`);
console.log(`${TOOL}: wrote ${gltfPath} and ${binPath} (${binLength} bytes): ${nv} vertices, ${faces.length} triangles, ${useShort ? 'UNSIGNED_SHORT' : 'UNSIGNED_INT'} indices`);
