// Procedural AAM documents for tests and benchmarks.
//
// Every generator is deterministic: the same arguments give the same document
// on every machine (values come from an integer hash, never from libm or the
// standard distributions, whose output is implementation-defined). Every
// document is valid: aam::check_document is empty, and its text and binary
// forms read back without a diagnostic.
#pragma once

#include <aam/document.h>

#include <cstddef>
#include <cstdint>

namespace aam::testing {

/// A height-field grid of nx x ny quads (two triangles each), the smallest
/// grid with at least `target_triangles` triangles (at least one quad), in one
/// object with MatID 0.
///
/// Material 0 is a multi-material with 4 sub-materials, each with a primary
/// texture (`Tx: Y`) and a lighting map (`TS: Y`, `Ch: 5`). Every triangle has
/// two `TI:` lines. The two UV layers share TV_List but have different seams:
/// layer 0 is cut into 8 x 8-quad charts, layer 1 into 12 x 12-quad charts
/// shifted by 5 quads, so texture indices differ from vertex indices and
/// from each other. The rows are split into up to 6 bands, one group each,
/// with ids band % 4 (so two groups may share a sub-material). Smoothing
/// masks vary by 16 x 16-quad region (one bit, two bits, or 0 = flat).
///
/// Sizes (shortest floats): about 135 bytes of CR LF text and 69 bytes of
/// binary per triangle, so 400k triangles give a text file of about 54 MB.
Document make_large_mesh(size_t target_triangles, uint32_t seed);

/// An AAM_CHARACTER with Animation_mode Keyframe (NFrames: 100): two
/// materials, five objects with Piv:, Mir:, TM:, parents (a chain of four
/// bones and a free prop), UserProp and SKIN: N on some; every one of the 8
/// track kinds appears, each track with 3 to 6 keys, and one object has
/// `Anim_Ctrl: N`.
Document make_character_all_tracks(uint32_t seed);

/// Material 0 is a multi-material nested `depth` levels deep (depth 0: a
/// plain material), each level with `fanout` sub-materials; the leaves are
/// Standard materials with both texture blocks. Material 1 is a plain
/// material without textures. Object 0 (MatID 0) has one group per top-level
/// sub-material (ids 0 .. fanout-1, two triangles with two TI: lines each);
/// object 1 (MatID 1) has one group with id 1.
/// Must: depth >= 0, fanout >= 1; the document holds fanout^depth leaves.
Document make_nested_multimaterial(int depth, int fanout);

/// An AAM_MESH_MULTIFRAME with Animation_mode Full and `frames` frames
/// (labels 0 .. frames-1): object 0 is a triangle strip over `vertices`
/// vertices (one texture vertex per vertex, TI: equal to I:, as newer 3ds Max
/// exports write), object 1 a single untextured triangle; every frame moves
/// every vertex. Must: frames >= 1.
Document make_full_animation(int frames, size_t vertices, uint32_t seed);

} // namespace aam::testing
