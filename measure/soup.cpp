// A document's frame 0 as one triangle soup (see surface_distance.h). Kept
// apart from surface_distance.cpp so that callers of this alone never wait
// for CGAL.
#include "surface_distance.h"

namespace aam::measure {

TriangleSoup soup_from_document(const Document& doc) {
  TriangleSoup soup;
  soup.positions.reserve(doc.vertex_count());
  soup.indices.reserve(3 * doc.triangle_count());
  for (const Object& o : doc.objects) {
    const uint32_t base = static_cast<uint32_t>(soup.positions.size());
    soup.positions.insert(soup.positions.end(), o.positions.begin(), o.positions.end());
    for (const Group& g : o.groups)
      for (const Triangle& t : g.triangles)
        for (uint32_t v : t.v)
          soup.indices.push_back(base + v);
  }
  return soup;
}

} // namespace aam::measure
