// aamio — bridge between AAM objects and OpenMesh triangle meshes.
//
// The only public header that includes OpenMesh; it belongs to the library
// aamio::openmesh. A Mesh carries everything of an object's geometry that
// filters need, as OpenMesh properties with stable names:
//
//   halfedge texcoords2D (built-in) UV layer 0 (primary, `Tx`) of the corner
//   "aam:uv1"      HProp Vec2f      UV layer 1 (secondary / lighting map, `TS`)
//   "aam:tv0", "aam:tv1" HProp int  TV_List index of the corner per layer, -1 = none
//   "aam:smoothing" FProp uint32    smoothing-group mask of the triangle
//   "aam:group"    FProp int        index into "aam:groups" (not the group id)
//   "aam:object"   FProp int        object index (scene meshes only)
//   "aam:vertex"   VProp int        V_List index the vertex came from, -1 = new
//   "aam:frame<k>" VProp Vec3f      position in frame k >= 1 of a Full animation
//   "aam:groups"   MProp vector<GroupInfo>   the object's groups, in file order
//   "aam:tex_coords" MProp vector<Vec2f>     the object's TV_List as read
//
// Filters that move UVs should set "aam:tv0"/"aam:tv1" of changed corners to
// -1; from_openmesh then gives them new texture vertices.
#pragma once

// note: MeshIO.hh must come before the kernel header (OpenMesh requirement).
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <aam/document.h>

#include <cstdint>
#include <string>
#include <vector>

namespace aam {

struct MeshTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3f;
  using Normal = OpenMesh::Vec3f;
  using TexCoord2D = OpenMesh::Vec2f;
  VertexAttributes(OpenMesh::Attributes::Status);
  HalfedgeAttributes(OpenMesh::Attributes::PrevHalfedge | OpenMesh::Attributes::TexCoord2D);
  EdgeAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status);
};

/// The exchange mesh type of aamopt.
using Mesh = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;

/// One entry of "aam:groups": the group id and which UV layers its corners have.
struct GroupInfo {
  int32_t id = 0;
  std::array<bool, 2> has_uv{false, false};
};

/// Handles of the named properties above, fetched (or added) on a mesh.
struct MeshProperties {
  OpenMesh::HPropHandleT<OpenMesh::Vec2f> uv1;
  std::array<OpenMesh::HPropHandleT<int32_t>, 2> tv_index;
  OpenMesh::FPropHandleT<uint32_t> smoothing;
  OpenMesh::FPropHandleT<int32_t> group;
  OpenMesh::FPropHandleT<int32_t> object;
  OpenMesh::VPropHandleT<int32_t> source_vertex;
  std::vector<OpenMesh::VPropHandleT<OpenMesh::Vec3f>> frames; ///< frames[k-1] = "aam:frame<k>"
  OpenMesh::MPropHandleT<std::vector<GroupInfo>> groups;
  OpenMesh::MPropHandleT<std::vector<OpenMesh::Vec2f>> tex_coords;

  /// Adds every property missing from `mesh` (frames: `frame_count - 1` of
  /// them) and returns the handles. Requests halfedge texcoords2D too.
  static MeshProperties attach(Mesh& mesh, size_t frame_count = 1);
  /// Fetches the properties present; absent ones have invalid handles.
  static MeshProperties find(const Mesh& mesh);
};

/// What a conversion had to do to keep every triangle.
struct BridgeStats {
  size_t faces = 0;
  /// Vertices added because OpenMesh refused a face (complex edge or vertex,
  /// repeated face): each refused face gets three fresh copies of its
  /// vertices, linked to the originals through "aam:vertex".
  size_t duplicated_vertices = 0;
  size_t refused_faces = 0;
};

/// An object's geometry as an OpenMesh mesh: every vertex of V_List (isolated
/// ones too, in order, so vertex i is V_List[i] unless duplicated), every
/// triangle in group order, both UV layers (mapped with
/// texture_layer_of_stream), smoothing masks, groups and Full frames.
/// No triangle is ever dropped.
Mesh to_openmesh(const Document& doc, const Object& object, BridgeStats* stats = nullptr);

/// Replaces the geometry of `object` (positions, frame_positions, tex_coords,
/// groups) with the mesh's, keeping its other fields. Vertices linked through
/// "aam:vertex" go back to their index (duplicates merge again); corner UVs
/// whose "aam:tv<k>" index still holds the same value in "aam:tex_coords"
/// keep that index, others get new texture vertices. Groups keep their ids and
/// order from "aam:groups" (one group with id 0 when the mesh has none).
/// UV layers map back to TI streams through the object's material, the
/// inverse of to_openmesh.
void from_openmesh(const Mesh& mesh, const Document& doc, Object& object);

/// All objects of frame 0 in one mesh ("aam:object" tells them apart), for
/// exports and viewers. Frames are not included.
Mesh scene_to_openmesh(const Document& doc, BridgeStats* stats = nullptr);

/// A document with one object made from a mesh (for imports from OBJ, PLY,
/// OFF, STL): no material (MatID -1), groups from "aam:groups" or one group
/// with id 0, layer 0 from the halfedge texcoords when the mesh has them.
Document document_from_openmesh(const Mesh& mesh, const std::string& object_name);

/// Registers the `.aam` reader and writer with OpenMesh's IO manager, so that
/// OpenMesh::IO::read_mesh(mesh, "scene.aam") and write_mesh(mesh, "x.aam")
/// work (all objects of frame 0, with the properties above when the mesh is an
/// aam::Mesh). Explicit, not a static initializer, so static links keep it.
/// Safe to call more than once. Thread safety: call before other threads use
/// OpenMesh IO.
void register_openmesh_module();

} // namespace aam
