// Materials of the glTF writer (see gltf_write_materials.h).
#include "gltf_write_materials.h"

#include <aam/aamio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace aam::gltf_write {

using json = nlohmann::ordered_json;

double srgb_to_linear(double c) {
  c = std::clamp(c, 0.0, 1.0);
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

double short_float(float f) {
  char text[32];
  for (int digits = 1; digits <= 9; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, double(f));
    if (std::strtof(text, nullptr) == f) return std::strtod(text, nullptr);
  }
  return double(f);
}

std::string file_uri(const std::string& file) {
  const size_t slash = file.find_last_of("/\\");
  const std::string name = slash == std::string::npos ? file : file.substr(slash + 1);
  std::string uri;
  for (unsigned char c : name) {
    if ((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '.' ||
        c == '_' || c == '~') {
      uri += char(c);
    } else {
      char hex[4];
      std::snprintf(hex, sizeof hex, "%%%02X", c);
      uri += hex;
    }
  }
  return uri;
}

namespace {

/// The glTF image type of `bytes` by their signature, or null.
const char* image_mime_type(const std::string& bytes) {
  if (bytes.size() >= 8 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) return "image/png";
  if (bytes.size() >= 3 && bytes.compare(0, 3, "\xFF\xD8\xFF") == 0) return "image/jpeg";
  return nullptr;
}

} // namespace

int Materials::texture_of(const std::string& file, const Material& material, const char* slot) {
  const std::string uri = file_uri(file);
  if (auto known = texture_index_.find(uri); known != texture_index_.end()) return known->second;
  auto left_out = [&](const std::string& why) {
    if (notes_)
      notes_->push_back("texture '" + file + "' (" + (material.name ? "'" + *material.name + "' " : "") +
                        slot + ") " + why + ": left out, " +
                        (std::string(slot) == "TS" ? "no lighting map" : "the material shows its colour"));
    texture_index_.emplace(uri, -1);
    return -1;
  };
  if (directory_.empty()) return left_out("not looked up");
  const std::optional<std::string> path = find_texture(directory_, file);
  if (!path) return left_out("not found next to the input");
  std::string error;
  const std::optional<std::string> bytes = read_bytes(*path, &error);
  if (!bytes) return left_out("cannot be read (" + error + ")");
  const char* mime = image_mime_type(*bytes);
  if (!mime) return left_out("is neither PNG nor JPEG, the image types glTF takes");
  images_.push_back(json{{"name", uri}, {"bufferView", buffers_.add_raw_view(*bytes)}, {"mimeType", mime}});
  textures_.push_back(json{{"source", int(images_.size() - 1)}});
  texture_index_.emplace(uri, int(textures_.size() - 1));
  return int(textures_.size() - 1);
}

int Materials::index_of(const Material& m) {
  auto found = index_.find(&m);
  if (found != index_.end()) return found->second;

  json out;
  if (m.name) out["name"] = *m.name;
  const Color di = m.diffuse.value_or(Color{0.8f, 0.8f, 0.8f});
  const float tr = std::clamp(m.transparency.value_or(0.0f), 0.0f, 1.0f);
  const int base_texture =
      m.primary.flag == Flag::Yes && m.primary.texture.file && !m.primary.texture.file->empty()
          ? texture_of(*m.primary.texture.file, m, "Tx")
          : -1;
  const bool textured = base_texture >= 0;
  json pbr;
  // glTF multiplies the texture by baseColorFactor; XVR (like 3ds Max)
  // shows a diffuse map instead of the diffuse colour: white then.
  if (textured) {
    pbr["baseColorFactor"] = {1.0, 1.0, 1.0, short_float(1.0f - tr)};
    pbr["baseColorTexture"] = json{{"index", base_texture}, {"texCoord", 0}};
  } else {
    pbr["baseColorFactor"] = {short_float(float(srgb_to_linear(di.r))),
                              short_float(float(srgb_to_linear(di.g))),
                              short_float(float(srgb_to_linear(di.b))), short_float(1.0f - tr)};
  }
  // AAM's materials are Phong/Blinn dielectrics: not metal; glossier with
  // a higher Sh (0..1).
  pbr["metallicFactor"] = 0.0;
  pbr["roughnessFactor"] = short_float(1.0f - std::clamp(m.shininess.value_or(0.0f), 0.0f, 1.0f));
  out["pbrMetallicRoughness"] = pbr;
  if (tr > 0) out["alphaMode"] = "BLEND";
  const int lightmap =
      m.secondary.flag == Flag::Yes && m.secondary.texture.file && !m.secondary.texture.file->empty()
          ? texture_of(*m.secondary.texture.file, m, "TS")
          : -1;
  if (lightmap >= 0) {
    out["extensions"]["MOZ_lightmap"] = json{{"index", lightmap}, {"texCoord", 1}, {"intensity", 1.0}};
    lightmap_used_ = true;
  }
  materials_.push_back(out);
  const int index = int(materials_.size() - 1);
  index_.emplace(&m, index);
  return index;
}

} // namespace aam::gltf_write
