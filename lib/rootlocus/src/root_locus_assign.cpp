// The assignment solver used to match branches to re-solved roots and to breakaway exits
// (Hungarian method).
#include <cstddef>
#include <limits>
#include <vector>

#include "locus/core/error.hpp"
#include "root_locus_detail.hpp"

namespace locus::detail {

std::vector<int> Assign(const std::vector<std::vector<double>>& cost) {
  // Kuhn-Munkres with potentials (1-based internally).
  const int n = static_cast<int>(cost.size());
  if (n == 0) return {};
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(static_cast<std::size_t>(n) + 1, 0.0), v(u);
  std::vector<int> p(static_cast<std::size_t>(n) + 1, 0), way(p);
  auto at = [&](int i, int j) {
    return cost[static_cast<std::size_t>(i - 1)][static_cast<std::size_t>(j - 1)];
  };
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<double> minv(static_cast<std::size_t>(n) + 1, inf);
    std::vector<char> used(static_cast<std::size_t>(n) + 1, 0);
    do {
      used[static_cast<std::size_t>(j0)] = 1;
      const int i0 = p[static_cast<std::size_t>(j0)];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= n; ++j) {
        const auto ju = static_cast<std::size_t>(j);
        if (used[ju]) continue;
        const double cur = at(i0, j) - u[static_cast<std::size_t>(i0)] - v[ju];
        if (cur < minv[ju]) {
          minv[ju] = cur;
          way[ju] = j0;
        }
        if (minv[ju] < delta) {
          delta = minv[ju];
          j1 = j;
        }
      }
      LOCUS_ASSERT(j1 != 0, "assignment: cost matrix must be finite");
      for (int j = 0; j <= n; ++j) {
        const auto ju = static_cast<std::size_t>(j);
        if (used[ju]) {
          u[static_cast<std::size_t>(p[ju])] += delta;
          v[ju] -= delta;
        } else {
          minv[ju] -= delta;
        }
      }
      j0 = j1;
    } while (p[static_cast<std::size_t>(j0)] != 0);
    do {
      const int j1 = way[static_cast<std::size_t>(j0)];
      p[static_cast<std::size_t>(j0)] = p[static_cast<std::size_t>(j1)];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> column(static_cast<std::size_t>(n), -1);
  for (int j = 1; j <= n; ++j) {
    const int row = p[static_cast<std::size_t>(j)];
    if (row > 0) column[static_cast<std::size_t>(row - 1)] = j - 1;
  }
  return column;
}

}  // namespace locus::detail
