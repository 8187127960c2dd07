// Growing values into texels that have none (see fill.h).
//
// Both are a breadth-first growth from the known texels, one ring at a
// time: a ring's values are computed from the rings before it only and
// committed together, in texel order, so the result does not depend on
// the order texels are visited in.
#include "fill.h"

#include <algorithm>
#include <cstdint>

namespace aam::filters::baker {

namespace {

/// One breadth-first growth. `open(i)`: texel i may receive a value;
/// `joins(i, j)`: known texel j may give its value to texel i. The values
/// grown are `channels` floats per texel in each of `layers`.
template <class Open, class Joins>
size_t grow(uint32_t width, uint32_t height, std::vector<uint8_t>* known,
            std::vector<std::vector<float>*> layers, std::vector<int> channels, Open open, Joins joins) {
  const size_t size = static_cast<size_t>(width) * height;
  auto neighbours = [&](size_t i, auto visit) {
    const int64_t x = static_cast<int64_t>(i % width), y = static_cast<int64_t>(i / width);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const int64_t nx = x + dx, ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
        visit(static_cast<size_t>(ny) * width + static_cast<size_t>(nx));
      }
  };
  // The first ring: open texels touching a known one.
  std::vector<size_t> ring;
  std::vector<uint8_t> queued(size, 0);
  for (size_t i = 0; i < size; ++i) {
    if ((*known)[i] || !open(i)) continue;
    bool near = false;
    neighbours(i, [&](size_t j) { near = near || ((*known)[j] && joins(i, j)); });
    if (near) {
      ring.push_back(i);
      queued[i] = 1;
    }
  }
  size_t grown = 0;
  std::vector<float> values;
  while (!ring.empty()) {
    values.clear();
    for (size_t i : ring)
      for (size_t l = 0; l < layers.size(); ++l) {
        const int c = channels[l];
        float sum[3] = {0, 0, 0};
        int count = 0;
        neighbours(i, [&](size_t j) {
          if (!(*known)[j] || !joins(i, j)) return;
          ++count;
          for (int k = 0; k < c; ++k)
            sum[k] += (*layers[l])[c * j + k];
        });
        for (int k = 0; k < c; ++k)
          values.push_back(count ? sum[k] / count : 0.0f);
      }
    size_t at = 0;
    for (size_t i : ring) {
      for (size_t l = 0; l < layers.size(); ++l)
        for (int k = 0; k < channels[l]; ++k)
          (*layers[l])[channels[l] * i + k] = values[at++];
      (*known)[i] = 1;
    }
    grown += ring.size();
    std::vector<size_t> next;
    for (size_t i : ring)
      neighbours(i, [&](size_t j) {
        if ((*known)[j] || queued[j] || !open(j) || !joins(j, i)) return;
        queued[j] = 1;
        next.push_back(j);
      });
    std::sort(next.begin(), next.end());
    ring = std::move(next);
  }
  return grown;
}

} // namespace

size_t fill_inside(LightPage* page) {
  const size_t size = page->size();
  std::vector<uint8_t> known(size);
  for (size_t i = 0; i < size; ++i)
    known[i] = page->state[i] == TexelState::Lit;
  grow(
      page->width, page->height, &known, {&page->exact.rgb, &page->noisy.rgb, &page->variance}, {3, 3, 1},
      [&](size_t i) { return page->state[i] == TexelState::Inside; },
      [&](size_t i, size_t j) { return page->chart[i] == page->chart[j]; });
  // What no Lit texel reached (a chart wholly inside geometry) stays dark.
  for (size_t i = 0; i < size; ++i)
    if (page->state[i] == TexelState::Inside && !known[i]) {
      for (int c = 0; c < 3; ++c)
        page->exact.at(i)[c] = page->noisy.at(i)[c] = 0;
      page->variance[i] = 0;
    }
  size_t inside = 0;
  for (size_t i = 0; i < size; ++i)
    if (page->state[i] == TexelState::Inside) {
      page->state[i] = TexelState::Lit;
      ++inside;
    }
  return inside;
}

void fill_inside(PageImage* image, const LightPage& page) {
  const size_t size = page.size();
  std::vector<uint8_t> known(size);
  for (size_t i = 0; i < size; ++i)
    known[i] = page.state[i] == TexelState::Lit;
  grow(
      page.width, page.height, &known, {&image->rgb}, {3},
      [&](size_t i) { return page.state[i] == TexelState::Inside; },
      [&](size_t i, size_t j) { return page.chart[i] == page.chart[j]; });
  for (size_t i = 0; i < size; ++i)
    if (page.state[i] == TexelState::Inside && !known[i])
      for (int c = 0; c < 3; ++c)
        image->at(i)[c] = 0;
}

size_t dilate(PageImage* image, const std::vector<TexelState>& state) {
  const size_t size = static_cast<size_t>(image->width) * image->height;
  std::vector<uint8_t> known(size);
  for (size_t i = 0; i < size; ++i)
    known[i] = state[i] != TexelState::Empty;
  return grow(
      image->width, image->height, &known, {&image->rgb}, {3}, [](size_t) { return true; },
      [](size_t, size_t) { return true; });
}

} // namespace aam::filters::baker
