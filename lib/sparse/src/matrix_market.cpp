// Matrix Market files (coordinate and array, real/integer/pattern, general/symmetric/
// skew-symmetric) read into Eigen sparse matrices, with errors naming the file and line.
#include "locus/sparse/matrix_market.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "locus/core/error.hpp"
#include "locus/core/format.hpp"
#include "locus/core/read_file.hpp"
#include "locus/sparse/tolerances.hpp"

namespace locus {

namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

struct Token {
  std::string text;
  std::size_t column = 0;  // 1-based
};

std::vector<Token> Split(const std::string& line) {
  std::vector<Token> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i >= line.size()) break;
    const std::size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    out.push_back({line.substr(start, i - start), start + 1});
  }
  return out;
}

class MarketParser {
 public:
  MarketParser(const std::string& text, const std::string& name, long max_dimension)
      : in_(text), name_(name), max_dimension_(max_dimension) {}

  SparseMatrixD Parse() {
    std::string line;
    if (!Next(&line, false)) Fail(1, 1, "", "empty file: expected the %%MatrixMarket banner");
    const std::vector<Token> banner = Split(line);
    if (banner.size() != 5 || Lower(banner[0].text) != "%%matrixmarket" ||
        Lower(banner[1].text) != "matrix") {
      Fail(line_, 1, line,
           "expected the banner '%%MatrixMarket matrix coordinate|array real|integer|pattern "
           "general|symmetric|skew-symmetric'");
    }
    const std::string format = Lower(banner[2].text), field = Lower(banner[3].text),
                      symmetry = Lower(banner[4].text);
    if (format != "coordinate" && format != "array") {
      Fail(line_, banner[2].column, banner[2].text, "format must be coordinate or array");
    }
    if (field != "real" && field != "integer" && field != "pattern" && field != "double") {
      Fail(line_, banner[3].column, banner[3].text,
           "field must be real, integer or pattern (a complex model is not supported)");
    }
    if (symmetry != "general" && symmetry != "symmetric" && symmetry != "skew-symmetric") {
      Fail(line_, banner[4].column, banner[4].text,
           "symmetry must be general, symmetric or skew-symmetric");
    }
    if (format == "array" && field == "pattern") {
      Fail(line_, banner[3].column, banner[3].text, "an array file cannot be a pattern");
    }
    const bool pattern = field == "pattern";
    const bool integer = field == "integer";
    const int sym = symmetry == "general" ? 0 : (symmetry == "symmetric" ? 1 : -1);
    if (!Next(&line, true)) Fail(line_ + 1, 1, "", "missing the size line");
    const std::vector<Token> size = Split(line);
    const std::size_t want = format == "coordinate" ? 3 : 2;
    if (size.size() != want) {
      Fail(line_, 1, line,
           format == "coordinate" ? "expected the size line 'rows columns entries'"
                                  : "expected the size line 'rows columns'");
    }
    const long rows = Index(size[0], 0, max_dimension_, "rows");
    const long cols = Index(size[1], 0, max_dimension_, "columns");
    if (sym != 0 && rows != cols) {
      Fail(line_, 1, line, "a symmetric or skew-symmetric matrix must be square");
    }
    std::vector<Entry> t;
    if (format == "coordinate") {
      const long entries = Index(size[2], 0, 1L << 40, "entries");
      for (long e = 0; e < entries; ++e) {
        if (!Next(&line, true)) {
          Fail(line_ + 1, 1, "",
               "expected " + std::to_string(entries) + " entries, found " + std::to_string(e));
        }
        const std::vector<Token> tok = Split(line);
        if (tok.size() != (pattern ? 2u : 3u)) {
          Fail(line_, 1, line, pattern ? "expected 'row column'" : "expected 'row column value'");
        }
        const long i = Index(tok[0], 1, rows, "row index");
        const long j = Index(tok[1], 1, cols, "column index");
        const double v = pattern ? 1.0 : Value(tok[2], integer);
        if (sym != 0 && j > i) {
          Fail(line_, tok[1].column, tok[1].text,
               "a symmetric file lists the lower triangle only (row >= column)");
        }
        if (sym == -1 && i == j) {
          Fail(line_, tok[0].column, tok[0].text, "a skew-symmetric matrix has a zero diagonal");
        }
        Add(&t, i - 1, j - 1, v, tok[0].column, false);
        if (sym != 0 && i != j) Add(&t, j - 1, i - 1, sym * v, tok[0].column, true);
      }
    } else {
      const long total = rows * cols;
      long k = 0;
      for (long j = 0; j < cols; ++j) {
        for (long i = 0; i < rows; ++i) {
          if (sym != 0 && i < j) continue;
          if (sym == -1 && i == j) continue;
          if (!Next(&line, true)) {
            Fail(line_ + 1, 1, "",
                 "expected " + std::to_string(total) + " values, found " + std::to_string(k));
          }
          const std::vector<Token> tok = Split(line);
          if (tok.size() != 1) Fail(line_, 1, line, "expected one value per line");
          const double v = Value(tok[0], integer);
          ++k;
          if (v != 0.0) {
            Add(&t, i, j, v, 1, false);
            if (sym != 0 && i != j) Add(&t, j, i, sym * v, 1, true);
          }
        }
      }
    }
    if (Next(&line, true)) Fail(line_, 1, line, "more entries than the size line announces");
    return Assemble(rows, cols, &t);
  }

 private:
  /// One stored value: 0-based position, the file line and column it came from, and whether it
  /// is the mirror image of a listed entry (symmetric and skew-symmetric files). 32 bytes: rows
  /// and columns fit an int (at most tol::kMatrixMarketMaxDimension, 1e8).
  struct Entry {
    int row = 0, col = 0;
    double value = 0.0;
    std::size_t line = 0;
    std::uint32_t column = 0;
    bool mirror = false;
  };
  // Appends an entry read on the current line.
  void Add(std::vector<Entry>* t, long row, long col, double value, std::size_t column,
           bool mirror) const {
    t->push_back({static_cast<int>(row), static_cast<int>(col), value, line_,
                  static_cast<std::uint32_t>(column), mirror});
  }

  /// The compressed column-major matrix of `t`, built directly: one pass of counts over the
  /// columns, so the cost is O(entries log entries + columns), with no row-sized temporary (a
  /// column vector with 1e8 rows costs no more than one with 3). A position listed twice is an
  /// InputError at the earliest line that repeats one.
  SparseMatrixD Assemble(long rows, long cols, std::vector<Entry>* t) const {
    if (t->size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
      Fail(t->back().line, 1, "", "more stored values than a sparse matrix indexes (2^31 - 1)");
    }
    std::sort(t->begin(), t->end(), [](const Entry& a, const Entry& b) {
      if (a.col != b.col) return a.col < b.col;
      if (a.row != b.row) return a.row < b.row;
      return a.line < b.line;
    });
    const Entry* repeat = nullptr;
    for (std::size_t k = 1; k < t->size(); ++k) {
      const Entry& a = (*t)[k - 1];
      const Entry& b = (*t)[k];
      if (a.row == b.row && a.col == b.col && !b.mirror && (!repeat || b.line < repeat->line)) {
        repeat = &b;
      }
    }
    if (repeat) {
      const std::string i = std::to_string(repeat->row + 1), j = std::to_string(repeat->col + 1);
      Fail(repeat->line, repeat->column, i, "duplicate entry (" + i + ", " + j + ")");
    }
    SparseMatrixD m(rows, cols);  // compressed, every column empty
    m.resizeNonZeros(static_cast<Eigen::Index>(t->size()));
    int* outer = m.outerIndexPtr();
    int* inner = m.innerIndexPtr();
    double* values = m.valuePtr();
    for (std::size_t k = 0; k < t->size(); ++k) {
      const Entry& e = (*t)[k];
      ++outer[e.col + 1];
      inner[k] = e.row;
      values[k] = e.value;
    }
    for (long j = 0; j < cols; ++j) outer[j + 1] += outer[j];
    return m;
  }

  // Next line; with skip_comments, comment (%) and blank lines are skipped.
  bool Next(std::string* line, bool skip_comments) {
    while (std::getline(in_, *line)) {
      ++line_;
      if (!line->empty() && line->back() == '\r') line->pop_back();
      if (!skip_comments) return true;
      const std::vector<Token> tok = Split(*line);
      if (tok.empty() || tok[0].text[0] == '%') continue;
      return true;
    }
    return false;
  }

  [[noreturn]] void Fail(std::size_t line, std::size_t column, const std::string& text,
                         const std::string& message) const {
    throw InputError({.input = name_, .line = line, .column = column, .text = text}, message);
  }

  long Index(const Token& tok, long lo, long hi, const std::string& what) const {
    const bool digits = !tok.text.empty() && tok.text.size() <= 12 &&
                        tok.text.find_first_not_of("0123456789") == std::string::npos;
    const long v = digits ? std::stol(tok.text) : -1;
    if (!digits || v < lo || v > hi) {
      Fail(line_, tok.column, tok.text,
           what + " must be an integer from " + std::to_string(lo) + " to " + std::to_string(hi));
    }
    return v;
  }

  double Value(const Token& tok, bool integer) const {
    const char* begin = tok.text.c_str();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(begin, &end);
    if (end != begin + tok.text.size() || errno == ERANGE || !std::isfinite(v)) {
      Fail(line_, tok.column, tok.text, "not a finite number");
    }
    if (integer && v != std::floor(v)) Fail(line_, tok.column, tok.text, "not an integer");
    return v;
  }

  std::istringstream in_;
  std::string name_;
  long max_dimension_;
  std::size_t line_ = 0;
};

}  // namespace

SparseMatrixD ParseMatrixMarket(const std::string& text, const std::string& name,
                                long max_dimension) {
  if (!(max_dimension >= 0 && max_dimension <= tol::kMatrixMarketMaxDimension)) {
    throw std::invalid_argument("ParseMatrixMarket: max_dimension must be from 0 to " +
                                std::to_string(tol::kMatrixMarketMaxDimension));
  }
  return MarketParser(text, name, max_dimension).Parse();
}

SparseMatrixD ReadMatrixMarket(const std::string& path) {
  return ParseMatrixMarket(ReadRegularFile(path, "Matrix Market file"), path);
}

}  // namespace locus
