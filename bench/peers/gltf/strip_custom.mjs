// Writes IN.glb without its custom vertex attributes (names starting with
// "_", such as aamopt's _AAM_SMOOTHING and _AAM_GROUP), everything else as
// read: the input of bench/gltf_peers.sh's "same attributes" column, so that
// the glTF-Transform / aamopt difference can be told apart from the bytes of
// the attributes draco_transcoder and gltfpack drop.
// usage: node strip_custom.mjs IN.glb OUT.glb
import { NodeIO } from '@gltf-transform/core';
import { prune } from '@gltf-transform/functions';

const [input, output] = process.argv.slice(2);
if (!input || !output) {
  console.error('usage: node strip_custom.mjs IN.glb OUT.glb');
  process.exit(2);
}
const io = new NodeIO();
const doc = await io.read(input);
let dropped = 0;
for (const mesh of doc.getRoot().listMeshes()) {
  for (const prim of mesh.listPrimitives()) {
    for (const semantic of prim.listSemantics()) {
      if (semantic.startsWith('_')) {
        prim.setAttribute(semantic, null);
        dropped++;
      }
    }
  }
}
await doc.transform(prune());
await io.write(output, doc);
console.log(JSON.stringify({ dropped }));
