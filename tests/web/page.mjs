// Runs in the browser: loads one glTF/glb with three.js as an application
// would (GLTFLoader with the Draco and meshopt decoders), counts triangles
// per glTF node, and renders one frame with a camera that frames the scene.
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { DRACOLoader } from 'three/addons/loaders/DRACOLoader.js';
import { MeshoptDecoder } from 'three/addons/libs/meshopt_decoder.module.js';

// The background; countNonBackground below counts the pixels that differ.
const BACKGROUND = [51, 77, 102];

const canvas = document.getElementById('view');
// preserveDrawingBuffer: the frame must still be there when the runner's
// screenshot is taken, after this script has returned.
const renderer = new THREE.WebGLRenderer({ canvas, antialias: false, preserveDrawingBuffer: true });
renderer.setPixelRatio(1);
renderer.setSize(canvas.width, canvas.height, false);

// One loader for the whole session: the Draco decoder's wasm and workers are
// made once, not per file.
const draco = new DRACOLoader();
draco.setDecoderPath('/three/examples/jsm/libs/draco/');
const loader = new GLTFLoader();
loader.setDRACOLoader(draco);
loader.setMeshoptDecoder(MeshoptDecoder);

let current = null; // the last scene, disposed before the next load

function dispose(root) {
  root.traverse((o) => {
    if (o.geometry) o.geometry.dispose();
    const ms = Array.isArray(o.material) ? o.material : o.material ? [o.material] : [];
    for (const m of ms) {
      for (const v of Object.values(m)) if (v && v.isTexture) v.dispose();
      m.dispose();
    }
  });
}

function triangles(mesh) {
  const g = mesh.geometry;
  const drawn = g.index ? g.index.count : g.attributes.position.count;
  const count = Math.min(drawn, g.drawRange.count); // drawRange.count is Infinity unless set
  return Math.floor(count / 3);
}

// Triangles per glTF node, by the node's name in the file (not three's
// sanitized unique name). A mesh belongs to the nearest named glTF node at
// or above it: a node with one primitive is the Mesh itself, with several
// its primitives are child Meshes of a Group, and a writer may hang the mesh
// on an unnamed child node (a pivot offset, a dequantization transform).
// Meshes under no named node count under "#INDEX" of their nearest node.
function countPerNode(gltf) {
  const assoc = gltf.parser.associations;
  const nodes = gltf.parser.json.nodes || [];
  const nodeOf = (o) => { const a = assoc.get(o); return a && a.nodes !== undefined ? a.nodes : -1; };
  const perNode = {};
  let total = 0;
  gltf.scene.traverse((o) => {
    if (!o.isMesh) return;
    let nearest = -1, named = null;
    for (let p = o; p && named === null; p = p.parent) {
      const i = nodeOf(p);
      if (i < 0) continue;
      if (nearest < 0) nearest = i;
      if (nodes[i].name !== undefined) named = nodes[i].name;
    }
    const name = named ?? (nearest >= 0 ? `#${nearest}` : '(no node)');
    const n = triangles(o);
    perNode[name] = (perNode[name] || 0) + n;
    total += n;
  });
  return { perNode, total };
}

// A camera on a fixed diagonal, far enough that the bounding sphere fits.
function frame(scene) {
  const box = new THREE.Box3().setFromObject(scene);
  const camera = new THREE.PerspectiveCamera(40, canvas.width / canvas.height, 0.01, 1000);
  if (box.isEmpty()) return camera;
  const sphere = box.getBoundingSphere(new THREE.Sphere());
  const r = Math.max(sphere.radius, 1e-6);
  const dist = r / Math.sin(THREE.MathUtils.degToRad(camera.fov / 2)) * 1.15;
  const dir = new THREE.Vector3(1, 0.8, 1.2).normalize();
  camera.position.copy(sphere.center).addScaledVector(dir, dist);
  camera.near = dist / 100;
  camera.far = dist + 2 * r;
  camera.lookAt(sphere.center);
  camera.updateProjectionMatrix();
  return camera;
}

window.loadModel = async function (url) {
  if (current) { dispose(current); current = null; }
  const gltf = await loader.loadAsync(url);
  const { perNode, total } = countPerNode(gltf);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color().setRGB(...BACKGROUND.map((c) => c / 255), THREE.SRGBColorSpace);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x444444, 2.0));
  const sun = new THREE.DirectionalLight(0xffffff, 2.0);
  sun.position.set(1, 2, 3);
  scene.add(sun);
  // Both faces drawn: the camera's side is arbitrary, and the check is that
  // the geometry arrived and draws, not which way a single plane faces.
  gltf.scene.traverse((o) => {
    const ms = Array.isArray(o.material) ? o.material : o.material ? [o.material] : [];
    for (const m of ms) m.side = THREE.DoubleSide;
  });
  scene.add(gltf.scene);
  renderer.render(scene, frame(gltf.scene));
  current = gltf.scene;
  return { perNode, total, extensionsUsed: gltf.parser.json.extensionsUsed || [] };
};

// Counts the pixels of a PNG (the runner's screenshot, as a data URL) that
// differ from the background: the browser decodes the PNG for us.
window.countNonBackground = async function (dataUrl) {
  const img = new Image();
  img.src = dataUrl;
  await img.decode();
  const c = document.createElement('canvas');
  c.width = img.width;
  c.height = img.height;
  const ctx = c.getContext('2d');
  ctx.drawImage(img, 0, 0);
  const px = ctx.getImageData(0, 0, c.width, c.height).data;
  let differing = 0;
  for (let i = 0; i < px.length; i += 4) {
    const d = Math.max(Math.abs(px[i] - BACKGROUND[0]), Math.abs(px[i + 1] - BACKGROUND[1]),
                       Math.abs(px[i + 2] - BACKGROUND[2]));
    if (d > 8) differing++;
  }
  return { differing, pixels: c.width * c.height };
};

window.pageReady = true;
