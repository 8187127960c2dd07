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
// -1; from_openmesh then gives them new texture vertices. Halfedges without a
// face (boundary) get UV (0,0) and TV index -1 from the bridge.
//
// Conventions a filter must keep (OpenMesh gives new elements default
// property values, not -1):
// - a face's halfedge_handle() points to its first corner (the vertex the
//   `I:` record names first), so the corner order of every triangle
//   survives; OpenMesh's add_face already does this.
// - a vertex a filter adds should get "aam:vertex" = -1. A vertex linked to
//   an index whose position (or a frame position) differs from the first
//   vertex linked to it becomes a new vertex instead of merging, so a stale
//   link never moves geometry.
// - faces and vertices marked deleted (Status) are skipped, so there is no
//   need to call garbage_collection() first.
//
// Scene meshes (scene_to_openmesh, and the IO module's reader) hold several
// objects: "aam:vertex" then indexes the objects' V_Lists laid end to end,
// and "aam:groups", "aam:tex_coords" and the "aam:tv<k>" indices likewise
// cover the objects' groups and TV_Lists one after the other.
#pragma once

// note: MeshIO.hh must come before the kernel header (OpenMesh requirement).
// OpenMesh's VectorT leaves its values uninitialized on purpose, and g++ 12
// warns (-Wmaybe-uninitialized) where PropertyT copies a default one into a
// texcoord or frame property; the warning is about OpenMesh's code, not ours.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include <aam/diagnostics.h>
#include <aam/document.h>

#include <array>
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
/// No triangle is ever dropped, and OpenMesh is never asked for a face it
/// would refuse (so it logs nothing).
///
/// `object` must be valid (check_document); it need not be in `doc`, which
/// only supplies the materials. `stats` can be null.
/// Cost: linear in vertices + triangles.
Mesh to_openmesh(const Document& doc, const Object& object, BridgeStats* stats = nullptr);

/// Replaces the geometry of `object` (positions, frame_positions, tex_coords,
/// groups) with the mesh's, keeping its other fields. Vertices linked through
/// "aam:vertex" go back to their index (duplicates merge again; indices no
/// live vertex links to are dropped and the rest renumbered in order); new
/// vertices follow, in mesh order. Corner UVs whose "aam:tv<k>" index still
/// holds the same value in "aam:tex_coords" keep that index; others take the
/// first entry holding their exact value, or a new one; the TV list starts
/// as "aam:tex_coords", so unused entries survive. Groups keep their ids and
/// order from "aam:groups", empty ones included (one group with id 0 when the
/// mesh has none; faces whose "aam:group" is out of range go to the first
/// group); their triangles are in face order. UV layers map back to TI
/// streams through the object's material, the inverse of to_openmesh.
///
/// Object::normals are cleared (the mesh carries none, and the groups come
/// back without normal_indices): run the normals filter again if needed.
///
/// Frames: a `Full` document gets `frame_labels.size() - 1` frames, from
/// "aam:frame<k>" where present, else copies of frame 0; other documents get
/// none. Per-vertex colors (C_List) holding one color per old vertex follow
/// their vertex (new vertices without a link get black).
/// Cost: linear in vertices + faces (a hash map only when "aam:vertex"
/// values are far above the vertex count).
void from_openmesh(const Mesh& mesh, const Document& doc, Object& object);

/// All objects of frame 0 in one mesh ("aam:object" tells them apart, and the
/// other properties cover the objects one after the other, see above), for
/// exports and viewers. Frames are not included.
Mesh scene_to_openmesh(const Document& doc, BridgeStats* stats = nullptr);

/// A document with one object made from a mesh (for imports from OBJ, PLY,
/// OFF, STL): no material (MatID -1), groups from "aam:groups" or one group
/// with id 0, layer 0 from the halfedge texcoords when the mesh has them,
/// layer 1 from "aam:uv1" where "aam:groups" says so, smoothing from
/// "aam:smoothing" or 0, frame 0 only.
///
/// An aam::Mesh always has halfedge texcoords (a trait); after reading a file
/// without UVs, call mesh.release_halfedge_texcoords2D() to get no UV layer.
Document document_from_openmesh(const Mesh& mesh, const std::string& object_name);

/// Registers the `.aam` reader and writer with OpenMesh's IO manager, so that
/// OpenMesh::IO::read_mesh(mesh, "scene.aam") and write_mesh(mesh, "x.aam")
/// work. Explicit, not a static initializer, so static links keep it.
/// Safe to call more than once. Thread safety: call before other threads use
/// OpenMesh IO.
///
/// Reading gives all objects of frame 0 as scene_to_openmesh does, into any
/// OpenMesh mesh type: positions, faces, layer 0 as halfedge texcoords (when
/// the mesh has them or Options::FaceTexCoord asks; VertexTexCoord fills
/// vertex texcoords too, last corner wins), and the "aam:*" properties. The
/// returned Options say FaceTexCoord / VertexTexCoord when UVs were stored,
/// Binary for a binary file.
///
/// Writing makes a document with no material (MatID -1). With "aam:groups"
/// on the mesh it follows the "aam:*" properties as from_openmesh does: one
/// object "Object0" holding the whole mesh when the faces have at most one
/// "aam:object" value, else one object "Object<k>" per value with only the
/// vertices, TV entries and groups its faces use. Without them: one object
/// "Object0", one group (id 0), smoothing 0, and layer 0 when
/// Options::FaceTexCoord (halfedge) or VertexTexCoord asks and the mesh has
/// it. Options::Binary gives the binary encoding. Floats are written exactly
/// (the shortest text that reads back to the same float); OpenMesh's
/// precision argument is ignored. A group with only layer 1 is written as
/// one TI stream, which a reader without the material takes for layer 0.
void register_openmesh_module();

/// Why the last .aam read or write through OpenMesh's IO manager on this
/// thread failed (read_mesh/write_mesh only return false): the parse error
/// with file, line and column, or the I/O error. Success when it did not fail.
Status last_openmesh_io_status();

} // namespace aam
