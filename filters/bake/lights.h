// The lights of a bake: suns, point lights and a uniform sky, from the
// filter's text parameters (`--sun DX,DY,DZ:E[:R,G,B][:ANGLE]`, `--point
// X,Y,Z:I[:R,G,B][:RADIUS]`, several separated by ';') and from a lights
// file (schema aamopt-lights/1, see bake.h).
#pragma once

#include <aam/diagnostics.h>

#include <string>
#include <string_view>
#include <vector>

namespace aam::filters::baker {

struct Rgb {
  double r = 0, g = 0, b = 0;
};

/// A directional light: the direction towards it (unit), the irradiance it
/// gives a surface facing it, and its angular radius (0: a point on the sky,
/// hard shadows).
struct Sun {
  double dir[3] = {0, 0, 1};
  Rgb irradiance;
  double angle_radians = 0;
};

/// A point light: intensity I (the irradiance at unit distance facing it,
/// falling off as 1/d^2) and its radius (0: hard shadows).
struct PointLight {
  double pos[3] = {0, 0, 0};
  Rgb intensity;
  double radius = 0;
};

struct Lights {
  std::vector<Sun> suns;
  std::vector<PointLight> points;
  Rgb sky; ///< radiance of a uniform sky, times the cosine-weighted unoccluded fraction
  bool empty() const { return suns.empty() && points.empty() && sky.r <= 0 && sky.g <= 0 && sky.b <= 0; }
};

/// Parses `text`: lights separated by ';', each as the flag takes it. A sun:
/// `DX,DY,DZ:E[:R,G,B][:ANGLE]` (direction towards the sun, any length not
/// 0; E >= 0; colour components >= 0, default 1,1,1; ANGLE in degrees,
/// 0..45). A point: `X,Y,Z:I[:R,G,B][:RADIUS]`. Returns "" or one line
/// naming the light and the field.
std::string parse_suns(std::string_view text, std::vector<Sun>* out);
std::string parse_points(std::string_view text, std::vector<PointLight>* out);

/// Reads a lights file (JSON, schema "aamopt-lights/1": {"schema", "suns":
/// [{"direction": [x,y,z], "irradiance": E, "color": [r,g,b], "angle": deg}],
/// "points": [{"position": [x,y,z], "intensity": I, "color": [r,g,b],
/// "radius": r}], "sky": [r,g,b]}; every key but schema optional) and adds
/// its lights to `lights`. A file that cannot be read is an IoError, a bad
/// one InvalidInput naming the key.
Status read_lights_file(const std::string& path, Lights* lights);

} // namespace aam::filters::baker
