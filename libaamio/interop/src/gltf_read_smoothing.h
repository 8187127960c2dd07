// glTF reader, internal: smoothing groups rebuilt from per-corner normals,
// for glTF files without _AAM_SMOOTHING.
//
// The rule:
//  1. Positions are welded by exact equality (glTF splits vertices at UV
//     seams and hard edges; welding sees through that).
//  2. Two triangles sharing a welded edge are smooth across it when, at both
//     ends of the edge, their corner normals agree (angle below ~2.6 degrees,
//     dot >= 0.999, which survives 10-bit normal quantization).
//  3. Triangles connected by smooth edges form a region. A region of one
//     triangle is flat: mask 0.
//  4. Regions get one bit each, greedily in order of their first triangle:
//     the lowest of the 32 bits that no region touching it (sharing a welded
//     vertex; 3ds Max smooths across shared vertices, not only edges) holds.
//     When all 32 are taken, the bit held by the fewest touching regions
//     (lowest on ties): shading there may blend, nothing else breaks.
#pragma once

#include <aam/document.h>

#include <array>
#include <cstdint>
#include <vector>

namespace aam::gltf_read {

/// One mask per triangle. `corner_normals[3 * t + k]` is the normal at corner
/// k of triangle t (need not be unit length).
std::vector<uint32_t> smoothing_from_normals(const std::vector<Vec3>& positions,
                                             const std::vector<std::array<uint32_t, 3>>& triangles,
                                             const std::vector<Vec3>& corner_normals);

} // namespace aam::gltf_read
