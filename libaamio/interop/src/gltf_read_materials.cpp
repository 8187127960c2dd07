// glTF reader, internal: materials (see gltf_read_materials.h).
#include "gltf_read_materials.h"

#include <algorithm>
#include <cmath>

namespace aam::gltf_read {

double linear_to_srgb(double c) {
  c = std::clamp(c, 0.0, 1.0);
  return c <= 0.0031308 ? c * 12.92 : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

namespace {

/// A name fit for one AAM line and a plain file name.
std::string one_line(std::string s) {
  std::replace_if(
      s.begin(), s.end(), [](char c) { return c == '\r' || c == '\n'; }, ' ');
  return s;
}

/// A name fit to be a file beside the output: percent escapes decoded (the
/// writer names embedded images by their URI), no directory part, no
/// control character, not hidden or "..".
std::string safe_file_name(const std::string& s) {
  std::string decoded;
  if (!decode_uri_path(s, &decoded)) decoded = s;
  std::string out;
  for (unsigned char c : decoded)
    out += (c < 0x20 || c == '/' || c == '\\' || c == ':') ? '_' : char(c);
  while (!out.empty() && out[0] == '.')
    out[0] = '_';
  return out.empty() ? std::string("image") : out;
}

std::string extension_of(const std::string& mime) {
  if (mime == "image/png") return ".png";
  if (mime == "image/jpeg") return ".jpg";
  if (mime == "image/webp") return ".webp";
  return ".bin";
}

} // namespace

std::string MaterialReader::image_file(size_t i, const std::string& path) {
  auto found = image_names_.find(i);
  if (found != image_names_.end()) return found->second;
  const std::string p = "images[" + std::to_string(i) + "]";
  const Json& image = root_["images"][i];
  if (!image.is_object()) w_.expected(p, "an object", describe(image));
  std::string name;
  if (const Json* uri = member(image, "uri")) {
    if (!uri->is_string()) w_.expected(p + ".uri", "a string", describe(*uri));
    const std::string& u = uri->get_ref<const std::string&>();
    if (u.compare(0, 5, "data:") == 0) {
      // An embedded data: image: a side file like a bufferView image.
      size_t comma = u.find(',');
      std::string bytes;
      if (comma == std::string::npos || comma < 12 || u.compare(comma - 7, 7, ";base64") != 0 ||
          !decode_base64(std::string_view(u).substr(comma + 1), &bytes))
        w_.expected(p + ".uri", "a base64 data: URI", "\"" + u.substr(0, 40) + "\"");
      std::string mime = u.substr(5, comma - 12);
      name = string_member(w_, image, "name", p + ".name", "image" + std::to_string(i));
      name = safe_file_name(name);
      if (name.find('.') == std::string::npos) name += extension_of(mime);
      if (images_) images_->push_back({name, std::move(bytes)});
    } else if (!decode_uri_path(u, &name)) {
      w_.expected(p + ".uri", "a URI", "\"" + u + "\"");
    }
  } else if (member(image, "bufferView")) {
    size_t v = static_cast<size_t>(required_uint(w_, image, "bufferView", p + ".bufferView"));
    std::string_view bytes = data_.view(v, p + ".bufferView");
    name = safe_file_name(string_member(w_, image, "name", p + ".name", "image" + std::to_string(i)));
    if (name.find('.') == std::string::npos)
      name += extension_of(string_member(w_, image, "mimeType", p + ".mimeType", ""));
    // Two images with one name would overwrite each other beside the output.
    std::string stem = name, ext;
    if (size_t dot = name.rfind('.'); dot != std::string::npos)
      stem = name.substr(0, dot), ext = name.substr(dot);
    for (int k = 2; images_ && std::any_of(images_->begin(), images_->end(),
                                           [&](const GltfSideFile& f) { return f.name == name; });
         ++k)
      name = stem + "_" + std::to_string(k) + ext;
    if (images_) images_->push_back({name, std::string(bytes)});
  } else {
    w_.fail(p + ": expected a uri or a bufferView, found neither");
  }
  (void)path;
  return image_names_[i] = one_line(name);
}

std::string MaterialReader::texture_file(size_t t, const std::string& path) {
  if (t >= top_count(root_, "textures")) w_.fail(path + ": texture " + std::to_string(t) + " does not exist");
  const Json& tex = root_["textures"][t];
  const std::string p = "textures[" + std::to_string(t) + "]";
  if (!tex.is_object()) w_.expected(p, "an object", describe(tex));
  if (!member(tex, "source")) return {}; // e.g. only an extension's source: not an image AAM names
  size_t image = index_member(w_, tex, "source", p + ".source", "image", top_count(root_, "images"));
  return image_file(image, p + ".source");
}

std::array<std::array<double, 6>, 2> MaterialReader::uv_transforms(size_t i) {
  std::array<std::array<double, 6>, 2> out;
  out.fill({1, 0, 0, 0, 1, 0});
  const std::string p = "materials[" + std::to_string(i) + "]";
  const Json& m = root_["materials"][i];
  const Json* pbr = member(m, "pbrMetallicRoughness");
  const Json* ext = member(m, "extensions");
  const Json* infos[2] = {pbr ? member(*pbr, "baseColorTexture") : nullptr,
                          ext ? member(*ext, "MOZ_lightmap") : nullptr};
  const std::string paths[2] = {p + ".pbrMetallicRoughness.baseColorTexture", p + ".extensions.MOZ_lightmap"};
  for (size_t layer = 0; layer < 2; ++layer) {
    const Json* e = infos[layer] ? member(*infos[layer], "extensions") : nullptr;
    const Json* t = e ? member(*e, "KHR_texture_transform") : nullptr;
    if (!t) continue;
    const std::string tp = paths[layer] + ".extensions.KHR_texture_transform";
    if (!t->is_object()) w_.expected(tp, "an object", describe(*t));
    double offset[2] = {0, 0}, scale[2] = {1, 1};
    for (auto [key, values] : {std::pair<const char*, double*>{"offset", offset}, {"scale", scale}})
      if (const Json* a = array_member(w_, *t, key, tp + "." + key)) {
        if (a->size() != 2) w_.expected(tp + "." + key, "2 numbers", std::to_string(a->size()));
        for (size_t k = 0; k < 2; ++k) {
          if (!(*a)[k].is_number() || !std::isfinite((*a)[k].get<double>()))
            w_.expected(tp + "." + key + "[" + std::to_string(k) + "]", "a number", describe((*a)[k]));
          values[k] = (*a)[k].get<double>();
        }
      }
    const double r = number_member(w_, *t, "rotation", tp + ".rotation", 0.0);
    // T * R * S with R rotating counter-clockwise in the image (v points
    // down): the README's example (offset [0, 1], rotation pi/2, scale
    // 0.5 -> the lower left quadrant) and three.js agree on this sign.
    const double c = std::cos(r), s = std::sin(r);
    out[layer] = {c * scale[0], s * scale[1], offset[0], -s * scale[0], c * scale[1], offset[1]};
  }
  return out;
}

Material MaterialReader::material(size_t i) {
  const std::string p = "materials[" + std::to_string(i) + "]";
  const Json& m = root_["materials"][i];
  if (!m.is_object()) w_.expected(p, "an object", describe(m));
  Material out;
  out.name = one_line(string_member(w_, m, "name", p + ".name", "material" + std::to_string(i)));
  out.class_name = "Standard";
  Color di{1, 1, 1};
  float alpha = 1;
  if (const Json* pbr = object_member(w_, m, "pbrMetallicRoughness", p + ".pbrMetallicRoughness")) {
    const std::string pp = p + ".pbrMetallicRoughness";
    if (const Json* f = array_member(w_, *pbr, "baseColorFactor", pp + ".baseColorFactor")) {
      if (f->size() != 4) w_.expected(pp + ".baseColorFactor", "4 numbers", std::to_string(f->size()));
      float c[4];
      for (size_t k = 0; k < 4; ++k) {
        const Json& x = (*f)[k];
        if (!x.is_number() || !std::isfinite(x.get<double>()))
          w_.expected(pp + ".baseColorFactor[" + std::to_string(k) + "]", "a number", describe(x));
        c[k] = float(x.get<double>());
      }
      di = {float(linear_to_srgb(c[0])), float(linear_to_srgb(c[1])), float(linear_to_srgb(c[2]))};
      alpha = std::clamp(c[3], 0.0f, 1.0f);
    }
    if (const Json* t = object_member(w_, *pbr, "baseColorTexture", pp + ".baseColorTexture")) {
      const std::string tp = pp + ".baseColorTexture.index";
      std::string file =
          texture_file(index_member(w_, *t, "index", tp, "texture", top_count(root_, "textures")), tp);
      if (!file.empty()) {
        out.primary.flag = Flag::Yes;
        out.primary.texture.file = file;
      }
    }
    const double rough = number_member(w_, *pbr, "roughnessFactor", pp + ".roughnessFactor", 1.0);
    if (rough < 1.0) out.shininess = float(1.0 - std::clamp(rough, 0.0, 1.0));
  }
  out.diffuse = di;
  if (alpha < 1) out.transparency = 1 - alpha;
  if (const Json* ext = object_member(w_, m, "extensions", p + ".extensions"))
    if (const Json* lm = object_member(w_, *ext, "MOZ_lightmap", p + ".extensions.MOZ_lightmap")) {
      const std::string lp = p + ".extensions.MOZ_lightmap";
      std::string file =
          texture_file(index_member(w_, *lm, "index", lp + ".index", "texture", top_count(root_, "textures")),
                       lp + ".index");
      if (!file.empty()) {
        out.secondary.flag = Flag::Yes;
        out.secondary.texture.file = file;
        out.secondary.texture.channel = 5; // 3ds Max's self-illumination channel: XVR's lighting map
        out.secondary.texture.intensity = float(number_member(w_, *lm, "intensity", lp + ".intensity", 1.0));
        if (out.primary.flag != Flag::Yes) out.primary.flag = Flag::No;
      }
    }
  return out;
}

} // namespace aam::gltf_read
