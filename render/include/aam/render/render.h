// aam_render — pictures of a document, as `aamopt render` draws them and
// the asset pipeline's reports and previews show them: Embree primary rays
// (aam_raytrace), smoothing-group normals, the materials' colours and
// textures, and the baked lighting map where there is one.
//
// Beside the layers: it uses libaamio, aam_raytrace and aam_image. The
// library never prints: what could not be used (a texture file missing or
// unreadable) comes back in the RenderReport.
//
// What a picture shows (each choice is documented where its option is):
//
// - Geometry: the frame-0 positions of every object's triangles, as stored
//   (no TM applied, as document_box counts them), seen through a pinhole
//   camera framed automatically (RenderOptions::azimuth). Both sides of a
//   triangle are drawn and lit (no culling: open shells and single-sided
//   cards stay visible).
// - Normals: the render normals (Object::normals through
//   Group::normal_indices, as the `normals` filter computes them from the
//   smoothing groups), interpolated with the hit's barycentric
//   coordinates; a group without them is drawn with flat face normals.
// - Colour: the group's material (aam::group_material: sub-materials of a
//   multi-material by group id); its `Tx` texture sampled through the UV
//   layer 0 stream, else its `Di` colour, else grey (kDefaultGrey, also for
//   objects without a material). Material colours are taken as the values
//   XVR puts on screen, i.e. sRGB-encoded, and are linearised for shading.
// - Light: with a lighting map (`TS: Y`, a readable image, a UV layer 1
//   stream) the colour times the map's texel, as XVR multiplies light by
//   diffuse; otherwise a head light (kAmbient).
//
// Deterministic: the same document and options give the same pixels for
// any number of threads (rows are traced and shaded independently, each
// row with the same ray stream).
#pragma once

#include <aam/document.h>
#include <aam/image/image.h>

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace aam::render {

/// Vertical field of view of the camera, degrees: about a 45 mm lens on
/// 35 mm film, a normal lens (little perspective distortion, still a sense
/// of depth). The horizontal one follows from the picture's aspect ratio.
constexpr double kFieldOfView = 30.0;
/// Part of the picture's height (and width) the framed box may fill at
/// most: the box's projection is centred and kept 5 % from each edge.
constexpr double kFrameFill = 0.9;
/// The head light: a directional light from the camera (along the view
/// direction, the same for every pixel). A surface gets
/// colour * (kAmbient + (1 - kAmbient) * max(0, n . l)), n the shading
/// normal turned to the viewer's side, l the unit vector towards the camera.
constexpr float kAmbient = 0.1f;
/// The colour (sRGB-encoded) of objects without a material and of
/// materials without `Di`.
constexpr float kDefaultGrey = 0.75f;

/// What to do with the lighting maps (`TS: Y` textures, UV layer 1).
enum class Lightmap : uint8_t {
  On,  ///< colour times the lighting map where a group has one, head light elsewhere
  Off, ///< ignored: head light everywhere (the TS files are not even read)
  Only ///< the lighting map alone (white diffuse); head light on white where there is none
};

/// Which axis of the document points up: AAM files keep what the exporter
/// wrote; 3ds Max exports are Z-up.
enum class UpAxis : uint8_t { Z, Y };

/// The decoded images of texture files, by path, each decoded once: for a
/// caller drawing several pictures of one document (or several documents
/// sharing textures). Not thread-safe: render uses it before it starts
/// its threads.
class TextureCache {
public:
  /// The image of the file at `path`, decoded once (aam_image's decode),
  /// or nullptr with `*error` set (`PATH: why`: the file cannot be read or
  /// decoded; the failure is remembered too). The pointer stays valid as
  /// long as the cache. Only `path` is the key: a file changed on disk
  /// after its first use is not read again.
  const image::Image* get(const std::string& path, std::string* error);

  size_t size() const { return entries_.size(); }

private:
  struct Entry {
    image::Image image;
    std::string error; ///< "" when the image is good
  };
  std::map<std::string, Entry> entries_;
};

struct RenderOptions {
  /// Picture size in pixels. Must: 1..kMaxSide each, at most kMaxPixels.
  int width = 800, height = 600;
  static constexpr int kMaxSide = 16384;
  static constexpr long long kMaxPixels = 64LL << 20;

  /// The view, degrees. The camera looks at the centre of the box of the
  /// triangles' frame-0 positions from the direction given by `azimuth`
  /// (around the up axis; 0 = from the front, i.e. from -Y looking along +Y
  /// for Z-up, from +Z looking along -Z for Y-up; positive turns the camera
  /// towards +X) and `elevation` (-90..90; positive looks down from above).
  /// It is placed as close as the whole box (all 8 corners) allows with a
  /// kFieldOfView vertical field of view and kFrameFill of the picture, and
  /// the box's projection is centred by shifting the lens (the picture
  /// plane stays perpendicular to the view direction, so vertical edges
  /// converge as with any camera looking down or up).
  double azimuth = 30, elevation = 25;
  UpAxis up = UpAxis::Z;

  Lightmap lightmap = Lightmap::On;
  /// Where nothing is hit, sRGB-encoded 0..1 as the picture shows it.
  Color background{0.25f, 0.25f, 0.28f};
  /// 2x2 rays per pixel (at the quarter points), averaged in linear light:
  /// smoother edges, four times the rays.
  bool supersample = false;

  /// The directory texture names are looked up in (aam::find_texture: the
  /// AAM file's directory; "" = the current one).
  std::string texture_directory;
  /// Decoded textures to use and fill; nullptr = a cache for this call.
  TextureCache* textures = nullptr;
};

/// A texture file that could not be used (reported once per FN: name).
struct TextureNote {
  std::string file;        ///< as written after FN:
  std::string material;    ///< "Mat# 0", "Mat# 0 Sub 2" (of its first use)
  int layer = 0;           ///< 0 = primary (Tx), 1 = secondary (TS, lighting map)
  SourcePosition position; ///< of the FN: tag, as the reader recorded it
  std::string problem;     ///< "not found in DIR", or why it cannot be decoded
};

struct RenderReport {
  size_t triangles = 0;           ///< drawn (every triangle of frame 0)
  size_t textures = 0;            ///< distinct Tx image files drawn
  size_t lighting_maps = 0;       ///< distinct TS image files drawn
  size_t flat_groups = 0;         ///< groups without render normals, drawn flat
  std::vector<TextureNote> notes; ///< in file order of their FN: tags
};

/// Draws `doc` into `*out` (options.width x options.height, 3 channels,
/// linear RGB; image::encode_png makes the file).
///
/// Errors: InvalidInput for options out of range or a document whose
/// indices do not address its lists (check_document would say so);
/// Unsupported when Embree cannot build the scene. A texture that cannot
/// be used is not an error: a note in `*report`, and the material colour
/// (or the head light, for a lighting map) is drawn instead.
/// Cost: a BVH build (O(n log n) in the triangles), then one ray per pixel
/// (four with supersample) on every core TBB gives; textures are decoded
/// once each on the calling thread.
Status render(const Document& doc, const RenderOptions& options, image::Image* out,
              RenderReport* report = nullptr);

} // namespace aam::render
