// `locus merge SHARD... [--out FILE]`: joins the outputs of `locus sweep --shard I/N` (all CSV or
// all JSON, in any order) into the bytes the unsharded sweep writes. Overlapping, missing or
// foreign shards exit 2 naming the file.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "command.hpp"
#include "locus/core/error.hpp"
#include "locus/core/read_file.hpp"
#include "locus/io/io.hpp"
#include "locus/io/study_io.hpp"
#include "study_options.hpp"

namespace locus::cli::merge_command {
namespace {

struct State {
  std::vector<std::string> shards;
  std::string out;
};

int RunMerge(const State& s) {
  std::vector<std::string> contents;
  for (const auto& path : s.shards) {
    contents.push_back(ReadRegularFile(path, "shard file"));
  }
  const std::string merged = io::MergeSweepOutputs(contents, s.shards);
  if (s.out.empty()) {
    std::cout << merged;
    return 0;
  }
  const std::string want = OutputFormat(s.out, "--out");
  const bool json = merged.front() == '{';
  if ((want == "json") != json) {
    throw InputError({.input = "--out", .text = s.out},
                     std::string("the shards are ") + (json ? "JSON" : "CSV") +
                         ": name the output ." + (json ? "json" : "csv"));
  }
  io::WriteFileAtomic(s.out, merged);
  return 0;
}

Runner Setup(CLI::App& sub) {
  auto s = std::make_shared<State>();
  sub.add_option("SHARDS", s->shards, "the shard outputs of locus sweep --shard I/N (all of them)")
      ->required();
  sub.add_option("--out", s->out, "write FILE.csv or FILE.json (default: stdout)")
      ->type_name("FILE");
  return [s] { return RunMerge(*s); };
}

}  // namespace

LOCUS_COMMAND(Command{.name = "merge",
                      .description = "join the shards of a sweep into the unsharded output",
                      .setup = Setup,
                      .order = 61});

}  // namespace locus::cli::merge_command
