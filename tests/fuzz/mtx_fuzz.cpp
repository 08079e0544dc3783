// libFuzzer target: the Matrix Market reader (ParseMatrixMarket, sparse_model.hpp). Any text must
// either give a matrix or throw InputError naming the file and a line; anything else (a crash,
// an uncaught exception, a sanitizer report, an allocation beyond libFuzzer's limit) is a
// finding. The reader is called with a bound of kFuzzMaxDimension rows and columns, not the
// default tol::kMatrixMarketMaxDimension (1e8): a matrix of 1e8 columns holds a 400 MB column
// index by design, which under ASan takes longer than the fuzzer's time-out to fill and write
// back (the CI run of stop 18 found the size line "100000000 100000000 0" that way). The bound
// check and every other path are the same at either bound. A matrix that parses must also hold
// together:
//   * its size is within kFuzzMaxDimension and every stored value is finite;
//   * written back as "coordinate real general" with %.17g (round-trip) values, it parses again
//     into the same matrix, entry for entry.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "locus/core/error.hpp"
#include "locus/scenario/sparse_model.hpp"
#include "locus/sparse/tolerances.hpp"

namespace {

constexpr long kFuzzMaxDimension = 1'000'000;

[[noreturn]] void Finding(const char* what) {
  std::fprintf(stderr, "mtx_fuzz finding: %s\n", what);
  std::abort();
}

std::string WriteCoordinate(const locus::SparseMatrixD& m) {
  std::string out = "%%MatrixMarket matrix coordinate real general\n";
  out += std::to_string(m.rows()) + " " + std::to_string(m.cols()) + " " +
         std::to_string(m.nonZeros()) + "\n";
  char buffer[64];
  for (Eigen::Index k = 0; k < m.outerSize(); ++k) {
    for (locus::SparseMatrixD::InnerIterator it(m, k); it; ++it) {
      std::snprintf(buffer, sizeof buffer, "%ld %ld %.17g\n", static_cast<long>(it.row()) + 1,
                    static_cast<long>(it.col()) + 1, it.value());
      out += buffer;
    }
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return -1;  // long inputs only repeat entry lines that short ones test
  const std::string text(reinterpret_cast<const char*>(data), size);
  locus::SparseMatrixD m;
  try {
    m = locus::ParseMatrixMarket(text, "fuzz.mtx", kFuzzMaxDimension);
  } catch (const locus::InputError& e) {
    if (e.where().input != "fuzz.mtx" || !e.where().line) Finding("error without file and line");
    return 0;
  }
  if (m.rows() < 0 || m.cols() < 0 || m.rows() > kFuzzMaxDimension ||
      m.cols() > kFuzzMaxDimension) {
    Finding("matrix size out of range");
  }
  for (Eigen::Index k = 0; k < m.outerSize(); ++k) {
    for (locus::SparseMatrixD::InnerIterator it(m, k); it; ++it) {
      if (!std::isfinite(it.value())) Finding("non-finite value");
    }
  }
  locus::SparseMatrixD again;
  try {
    again = locus::ParseMatrixMarket(WriteCoordinate(m), "again.mtx", kFuzzMaxDimension);
  } catch (const locus::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    Finding("the matrix written back does not parse");
  }
  if (again.rows() != m.rows() || again.cols() != m.cols() || again.nonZeros() != m.nonZeros()) {
    Finding("round trip changed the size or the entry count");
  }
  for (Eigen::Index k = 0; k < m.outerSize(); ++k) {
    for (locus::SparseMatrixD::InnerIterator it(m, k); it; ++it) {
      if (again.coeff(it.row(), it.col()) != it.value()) Finding("round trip changed a value");
    }
  }
  return 0;
}
