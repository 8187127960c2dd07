// glTF writer, part 3: AAM materials -> glTF materials, textures and images
// (PNG and JPEG embedded), the lighting map (TS) as MOZ_lightmap on
// TEXCOORD_1.
#pragma once

#include "gltf_write_buffers.h"

#include <aam/document.h>

#include <nlohmann/json.hpp>

#include <map>
#include <string>
#include <vector>

namespace aam::gltf_write {

class Materials {
public:
  /// Textures are looked up in `texture_directory` (empty: none is) and
  /// embedded into `buffers`; what is left out goes to `notes` (may be null).
  Materials(std::string texture_directory, Buffers& buffers, std::vector<std::string>* notes)
      : directory_(std::move(texture_directory)), buffers_(buffers), notes_(notes) {}

  /// The glTF material of an AAM (sub-)material, made on first use.
  int index_of(const Material& material);

  nlohmann::ordered_json materials() const { return materials_; }
  nlohmann::ordered_json textures() const { return textures_; }
  nlohmann::ordered_json images() const { return images_; }
  bool lightmap_used() const { return lightmap_used_; }

private:
  /// The glTF texture of a file the material names, or -1 when it is
  /// missing or neither PNG nor JPEG (said once per file in the notes).
  int texture_of(const std::string& file, const Material& material, const char* slot);

  std::string directory_;
  Buffers& buffers_;
  std::vector<std::string>* notes_;
  std::map<const Material*, int> index_;
  std::map<std::string, int> texture_index_;
  nlohmann::ordered_json materials_ = nlohmann::ordered_json::array();
  nlohmann::ordered_json textures_ = nlohmann::ordered_json::array();
  nlohmann::ordered_json images_ = nlohmann::ordered_json::array();
  bool lightmap_used_ = false;
};

/// An sRGB component (as AAM colours are: what 3ds Max displays) in linear
/// light, which is what glTF's baseColorFactor holds.
double srgb_to_linear(double c);

/// The shortest decimal that reads back to `f` as a float, as a double (so
/// that JSON says 0.8, not 0.800000011920929).
double short_float(float f);

/// A file name as a URI reference: its last path component (after `/` or
/// `\`), with every byte outside RFC 3986's unreserved set percent-encoded.
std::string file_uri(const std::string& file);

} // namespace aam::gltf_write
