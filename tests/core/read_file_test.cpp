// ReadRegularFile (issue 24): a regular file is read whole; a directory, a FIFO (with no
// writer: the read must not block), a character device and a missing path are refused by what
// they are, with the path as the input.
#include "locus/core/read_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "locus/core/error.hpp"

namespace locus {
namespace {

namespace fs = std::filesystem;

class ReadRegularFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("locus_read_file_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  // The message of reading `path`, which must fail, and its input name.
  std::string Refusal(const std::string& path) {
    try {
      (void)ReadRegularFile(path, "scenario file");
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().input, path);
      return e.message();
    }
    ADD_FAILURE() << path << " was read";
    return "";
  }

  fs::path dir_;
};

TEST_F(ReadRegularFileTest, ReadsARegularFileWhole) {
  std::string content(200000, 'x');
  content[7] = '\0';  // binary content is kept as it is
  std::ofstream(Path("a.toml"), std::ios::binary) << content;
  EXPECT_EQ(ReadRegularFile(Path("a.toml"), "scenario file"), content);
  std::ofstream(Path("empty.toml"), std::ios::binary);
  EXPECT_EQ(ReadRegularFile(Path("empty.toml"), "scenario file"), "");
}

TEST_F(ReadRegularFileTest, RefusesWhatIsNotARegularFile) {
  fs::create_directories(Path("d.toml"));
  EXPECT_EQ(Refusal(Path("d.toml")), "is a directory, not a scenario file");
  ASSERT_EQ(::mkfifo(Path("f.toml").c_str(), 0600), 0);
  EXPECT_EQ(Refusal(Path("f.toml")).rfind("is a FIFO, not a regular file", 0), 0u);
  EXPECT_EQ(Refusal("/dev/zero").rfind("is a character device, not a regular file", 0), 0u);
  EXPECT_EQ(Refusal("/dev/null").rfind("is a character device", 0), 0u);
  // Through a symbolic link, what the link names counts.
  fs::create_symlink("/dev/zero", Path("z.toml"));
  EXPECT_EQ(Refusal(Path("z.toml")).rfind("is a character device", 0), 0u);
}

TEST_F(ReadRegularFileTest, RefusesAMissingPathWithTheSystemReason) {
  EXPECT_EQ(Refusal(Path("missing.toml")),
            "cannot open the scenario file: No such file or directory");
  EXPECT_EQ(Refusal(""), "cannot open the scenario file: the file name is empty");
}

}  // namespace
}  // namespace locus
