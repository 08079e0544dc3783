// The lane types of the refactorization kernel (library-internal; sparse_refactor.cpp and
// sparse_refine.cpp): PivotedLu::kLanes frequencies side by side, each lane in its own IEEE
// rounding (the GCC and clang vector extension; sparse_refactor.hpp).
#pragma once

#include <cstddef>

#include "locus/core/detail/vector_math.hpp"
#include "sparse_refactor.hpp"

namespace locus::detail::lanes {

constexpr int kLanes = PivotedLu::kLanes;
using Block = PivotedLu::Block;

// Four doubles as one value (locus::detail::Double4: one AVX2 register, two SSE2 ones), and
// a lane mask (-1 where true, 0 where false).
using V = Double4;
using Mask = decltype(V{} < V{});
constexpr int kWidth = 4;
// kLanes = kGroups x kWidth lanes: kGroups independent chains of vector operations (1 group
// measured best on the 10,000-state chains: 2 no faster, 3 and 4 slower; README.md).
constexpr int kGroups = kLanes / kWidth;
static_assert(kWidth == 4 && kGroups * kWidth == kLanes);
// kLanes complex numbers, and kLanes reals or masks.
struct C {
  V re[kGroups], im[kGroups];
};
struct R {
  V x[kGroups];
};
struct B {
  Mask x[kGroups];
};
static_assert(alignof(C) <= alignof(Block));
// Blocks that hold `count` values of type T.
template <typename T>
inline std::size_t BlocksFor(std::size_t count) {
  return (count * sizeof(T) + sizeof(Block) - 1) / sizeof(Block);
}

// Whether any lane, or every lane, of a mask is set (an OR / AND of the lanes, no branches).
inline bool Any(const B& m) {
  Mask t = m.x[0];
  for (int h = 1; h < kGroups; ++h) t |= m.x[h];
  return ((t[0] | t[1]) | (t[2] | t[3])) != 0;
}
inline bool All(const B& m) {
  Mask t = m.x[0];
  for (int h = 1; h < kGroups; ++h) t &= m.x[h];
  return ((t[0] & t[1]) & (t[2] & t[3])) != 0;
}

template <typename T>
T* As(PivotedLu::Scratch& blocks) {
  return reinterpret_cast<T*>(blocks.Data());
}

}  // namespace locus::detail::lanes
