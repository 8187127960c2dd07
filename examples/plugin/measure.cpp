// measure: an example aamopt filter plugin. It changes nothing and reports
// the triangle count and the surface area of the document's frame-0
// geometry, in the file's units times `scale`.
//
// Everything a plugin needs is in <aam/filter.h>: describe the filter and
// its parameters (FilterInfo, ParamSpec), implement apply(), and list the
// filter objects in AAM_DECLARE_PLUGIN. The host checks the ABI and aamio
// versions the plugin was built with before it calls anything.
#include <aam/filter.h>

#include <cmath>

namespace {

class MeasureFilter final : public aam::Filter {
public:
  const aam::FilterInfo& info() const override {
    // A function-local static: built on first use, so no static
    // initialization order problem between libraries.
    static const aam::FilterInfo info = [] {
      aam::FilterInfo i;
      i.id = "measure"; // snake_case, stable: command lines and pipelines name it
      i.name = "Measure surface";
      i.description = "Reports the number of triangles and the total surface area of every object "
                      "(frame 0, positions as stored, so character objects are measured in their own "
                      "frames). The document is not changed.";
      i.category = aam::FilterCategory::Measure;
      aam::ParamSpec scale;
      scale.name = "scale";
      scale.type = aam::ParamType::Float;
      scale.label = "Length scale";
      scale.help = "Lengths are multiplied by this before measuring (0.01: centimetres to metres); "
                   "the area scales by its square.";
      scale.default_value = 1.0;
      scale.min = 0.0;
      scale.max = 1e6;
      i.params.push_back(scale);
      return i;
    }();
    return info;
  }

  aam::FilterResult apply(aam::Document& doc, const aam::ParamSet& params,
                          aam::Progress& progress) const override {
    aam::FilterResult result;
    const double scale = params.get_float("scale");
    int64_t triangles = 0;
    double area = 0.0;
    for (size_t i = 0; i < doc.objects.size(); ++i) {
      // Report progress now and then, and stop when asked (Ctrl-C).
      if (!progress.update(static_cast<double>(i) / static_cast<double>(doc.objects.size()))) {
        result.status = aam::Status::cancelled("measure: cancelled");
        return result;
      }
      const aam::Object& o = doc.objects[i];
      for (const aam::Group& g : o.groups)
        for (const aam::Triangle& t : g.triangles) {
          const aam::Vec3& a = o.positions[t.v[0]];
          const aam::Vec3& b = o.positions[t.v[1]];
          const aam::Vec3& c = o.positions[t.v[2]];
          // Half the length of the cross product of two edges, in double.
          const double ux = double(b.x) - a.x, uy = double(b.y) - a.y, uz = double(b.z) - a.z;
          const double vx = double(c.x) - a.x, vy = double(c.y) - a.y, vz = double(c.z) - a.z;
          const double cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
          area += 0.5 * std::sqrt(cx * cx + cy * cy + cz * cz);
          ++triangles;
        }
    }
    area *= scale * scale;
    progress.update(1.0);
    // Named outputs, in a fixed order: the CLI prints the summary, and
    // `--json REPORT` holds the outputs.
    result.add("triangle_count", triangles);
    result.add("surface_area", area);
    result.summary = std::to_string(triangles) + " triangles, surface area " + aam::param_value_text(area);
    return result;
  }
};

const MeasureFilter kMeasure;

} // namespace

AAM_DECLARE_PLUGIN("measure", &kMeasure);
