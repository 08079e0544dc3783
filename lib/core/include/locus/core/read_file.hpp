// Reading an input file whole, for every reader of the library (expressions' scenario files,
// Matrix Market files, forcing CSVs, sweep shards): one place that refuses what is not a regular
// file by what it is, without blocking on it.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace locus {

/// Largest input file ReadRegularFile reads (1 GiB): beyond it the file is refused, not
/// allocated.
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{1} << 30;

/// The bytes of the regular file `path`. `what` names the kind of file in messages ("scenario
/// file", "Matrix Market file"). Throws InputError{input = path} when the path does not exist or
/// cannot be opened ("cannot open the scenario file: No such file or directory"), is a directory
/// ("is a directory, not a scenario file"), a FIFO, a device or a socket ("is a FIFO, not a
/// regular file"), cannot be read, or is larger than kMaxInputFileBytes. The path is checked
/// with stat before it is opened and opened with O_NONBLOCK, then checked again with fstat, so
/// a FIFO with no writer never blocks the caller.
std::string ReadRegularFile(const std::string& path, std::string_view what);

}  // namespace locus
