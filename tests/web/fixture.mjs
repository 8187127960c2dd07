// A small glb made in code, for the self-test of the checks themselves
// (selftest.mjs): node "Box", a unit cube as two primitives of 6 triangles
// with two materials, and its child node "Tri", one triangle. Known counts,
// so a failure of the web suite on aamopt's output can be told apart from a
// broken validator, browser or loader setup.

function cube() {
  // 24 vertices (4 per face, own normals), 12 triangles; faces 0-2 in the
  // first primitive, 3-5 in the second.
  const faces = [
    [[1, 0, 0], [0, 1, 0], [0, 0, 1]], [[-1, 0, 0], [0, 0, 1], [0, 1, 0]],
    [[0, 1, 0], [0, 0, 1], [1, 0, 0]], [[0, -1, 0], [1, 0, 0], [0, 0, 1]],
    [[0, 0, 1], [1, 0, 0], [0, 1, 0]], [[0, 0, -1], [0, 1, 0], [1, 0, 0]],
  ];
  const pos = [], nrm = [], idx = [];
  for (const [n, u, v] of faces) {
    const base = pos.length / 3;
    for (const [a, b] of [[-1, -1], [1, -1], [1, 1], [-1, 1]]) {
      for (let k = 0; k < 3; k++) pos.push(0.5 * n[k] + 0.5 * a * u[k] + 0.5 * b * v[k]);
      nrm.push(...n);
    }
    idx.push(base, base + 1, base + 2, base, base + 2, base + 3);
  }
  return { pos, nrm, idx };
}

function pad4(n) { return (n + 3) & ~3; }

// corrupt: an index accessor that reads past its buffer view (the validator
// must report errors, and three.js must fail or count differently).
// empty: the scene's one node has no mesh (valid, and draws nothing: the
// blank-frame check must say so).
export function makeGlb({ corrupt = false, empty = false } = {}) {
  const c = cube();
  const tri = { pos: [0, 0.8, 0, 0.5, 0.8, 0, 0, 0.8, 0.5], idx: [0, 1, 2] };
  const chunks = [];
  let offset = 0;
  const views = [];
  function addView(typed, target) {
    const bytes = new Uint8Array(typed.buffer, typed.byteOffset, typed.byteLength);
    views.push({ buffer: 0, byteOffset: offset, byteLength: bytes.length, target });
    chunks.push({ offset, bytes });
    offset = pad4(offset + bytes.length);
    return views.length - 1;
  }
  const minmax = (p) => {
    const min = [Infinity, Infinity, Infinity], max = [-Infinity, -Infinity, -Infinity];
    for (let i = 0; i < p.length; i += 3) for (let k = 0; k < 3; k++) {
      min[k] = Math.min(min[k], p[i + k]); max[k] = Math.max(max[k], p[i + k]);
    }
    return { min, max };
  };
  const vPos = addView(new Float32Array(c.pos), 34962);
  const vNrm = addView(new Float32Array(c.nrm), 34962);
  const vIdx = addView(new Uint16Array(c.idx), 34963);
  const vTriPos = addView(new Float32Array(tri.pos), 34962);
  const vTriIdx = addView(new Uint16Array(tri.idx), 34963);
  const accessors = [
    { bufferView: vPos, componentType: 5126, count: 24, type: 'VEC3', ...minmax(c.pos) },
    { bufferView: vNrm, componentType: 5126, count: 24, type: 'VEC3' },
    { bufferView: vIdx, byteOffset: 0, componentType: 5123, count: 18, type: 'SCALAR' },
    { bufferView: vIdx, byteOffset: 36, componentType: 5123, count: corrupt ? 180 : 18, type: 'SCALAR' },
    { bufferView: vTriPos, componentType: 5126, count: 3, type: 'VEC3', ...minmax(tri.pos) },
    { bufferView: vTriIdx, componentType: 5123, count: 3, type: 'SCALAR' },
  ];
  const json = {
    asset: { version: '2.0', generator: 'aamopt tests/web fixture' },
    scene: 0,
    scenes: [{ nodes: [0] }],
    nodes: empty ? [{ name: 'Empty' }]
      : [{ name: 'Box', mesh: 0, children: [1] }, { name: 'Tri', mesh: 1, translation: [0, 0.1, 0] }],
    meshes: [
      { primitives: [{ attributes: { POSITION: 0, NORMAL: 1 }, indices: 2, material: 0 },
                     { attributes: { POSITION: 0, NORMAL: 1 }, indices: 3, material: 1 }] },
      { primitives: [{ attributes: { POSITION: 4 }, indices: 5, material: 0 }] },
    ],
    materials: [
      { name: 'red', pbrMetallicRoughness: { baseColorFactor: [0.8, 0.1, 0.1, 1], metallicFactor: 0 } },
      { name: 'white', pbrMetallicRoughness: { baseColorFactor: [0.9, 0.9, 0.9, 1], metallicFactor: 0 } },
    ],
    accessors,
    bufferViews: views,
    buffers: [{ byteLength: offset }],
  };
  const bin = new Uint8Array(offset);
  for (const ch of chunks) bin.set(ch.bytes, ch.offset);
  const jsonBytes = new TextEncoder().encode(JSON.stringify(json));
  const jsonLen = pad4(jsonBytes.length);
  const total = 12 + 8 + jsonLen + 8 + bin.length;
  const out = new Uint8Array(total);
  const dv = new DataView(out.buffer);
  dv.setUint32(0, 0x46546c67, true); // 'glTF'
  dv.setUint32(4, 2, true);
  dv.setUint32(8, total, true);
  dv.setUint32(12, jsonLen, true);
  dv.setUint32(16, 0x4e4f534a, true); // 'JSON'
  out.fill(0x20, 20, 20 + jsonLen); // JSON chunk padded with spaces
  out.set(jsonBytes, 20);
  dv.setUint32(20 + jsonLen, bin.length, true);
  dv.setUint32(24 + jsonLen, 0x004e4942, true); // 'BIN\0'
  out.set(bin, 28 + jsonLen);
  return out;
}

// What the browser must count for the good fixture.
export const FIXTURE_TRIANGLES = { Box: 12, Tri: 1 };
