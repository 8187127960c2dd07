// measure: an example aamopt filter plugin. It changes nothing and reports
// the triangle count and the surface area of the document's frame-0
// geometry, in the file's units times `scale`.
//
// A plugin needs the filter contract only (aamio::filter): write the filter
// as a plain function with an options struct and a report struct, declare
// it once in a FilterBinding (each parameter bound to its member, each
// output to its report field), and list it in AAM_DECLARE_PLUGIN. The host
// checks the ABI and aamio versions the plugin was built with before it
// calls anything, lists the filter (`aamopt filters`, `aamopt help measure`)
// and runs it from `--filter measure:scale=0.01` or a pipeline file.
#include <aam/filter_binding.h>

#include <cmath>
#include <string>

namespace {

/// The parameters. The defaults here are the filter's defaults.
struct MeasureOptions {
  double scale = 1.0; ///< lengths are multiplied by this before measuring
};

/// What a run found.
struct MeasureReport {
  size_t triangle_count = 0;
  double surface_area = 0.0;
};

/// The filter itself: a pure function of the document and the options.
aam::Status measure(aam::Document& doc, const MeasureOptions& options, MeasureReport* report,
                    aam::Progress* progress) {
  MeasureReport r;
  for (size_t i = 0; i < doc.objects.size(); ++i) {
    // Report progress now and then, and stop when asked (Ctrl-C).
    if (progress && !progress->update(static_cast<double>(i) / static_cast<double>(doc.objects.size())))
      return aam::Status::cancelled("measure: cancelled");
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
        r.surface_area += 0.5 * std::sqrt(cx * cx + cy * cy + cz * cz);
        ++r.triangle_count;
      }
  }
  r.surface_area *= options.scale * options.scale;
  if (progress) progress->update(1.0);
  *report = r;
  return aam::Status::success();
}

/// The one line aamopt prints after the step.
std::string summary(const MeasureOptions&, const MeasureReport& r) {
  return std::to_string(r.triangle_count) + " triangles, surface area " +
         aam::param_value_text(aam::ParamValue{r.surface_area});
}

/// The declaration: who the filter is, its parameters and its outputs.
const aam::FilterBinding<MeasureOptions, MeasureReport> kMeasure{
    {"measure", "Measure surface", aam::FilterCategory::Measure,
     "Reports the number of triangles and the total surface area of every object (frame 0, positions as "
     "stored, so character objects are measured in their own frames). The document is not changed."},
    aam::ParamTable<MeasureOptions>().number("scale", &MeasureOptions::scale, "Length scale",
                                             "Lengths are multiplied by this before measuring (0.01: "
                                             "centimetres to metres); the area scales by its "
                                             "square.",
                                             0.0, 1e6),
    aam::OutputTable<MeasureReport>()
        .count("triangle_count", &MeasureReport::triangle_count, "Triangles measured.")
        .number("surface_area", &MeasureReport::surface_area, "Their total area, in scaled units squared."),
    measure,
    summary};

} // namespace

AAM_DECLARE_PLUGIN("measure", &kMeasure);
