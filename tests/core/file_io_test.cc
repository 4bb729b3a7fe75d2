#include "core/file_io.h"

#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/resource.h>
#include <unistd.h>

#include "core/error.h"

namespace interceptor {
namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string TempDir(const char* name) {
  const std::string d =
      std::filesystem::temp_directory_path() / (std::string("file_io_test_") + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// /dev/full refuses every byte with ENOSPC, as a full disk does.
TEST(FileIo, AWriteToAFullDiskThrowsNamingTheFile) {
  try {
    WriteFile("/dev/full", "some bytes");
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full: cannot write: No space left on device"), std::string::npos)
        << e.what();
  }
}

TEST(FileIo, ABufferedWriteFailsAtTheLatestOnClose) {
  OutFile f("/dev/full", OutFile::Mode::kAppend);
  f.Write("a line\n");  // fits the buffer
  EXPECT_THROW(f.Close(), IoError);
  EXPECT_FALSE(f.is_open());
}

TEST(FileIo, AFileInAMissingFolderIsNotOpened) {
  EXPECT_THROW(OutFile("/nonexistent-folder/x.txt", OutFile::Mode::kTruncate), IoError);
}

TEST(FileIo, ReplaceFileLeavesTheNewContentsAndNoTemporary) {
  const std::string d = TempDir("replace");
  WriteFile(d + "/c.json", "old");
  ReplaceFile(d + "/c.json", "new");
  EXPECT_EQ(Slurp(d + "/c.json"), "new");
  EXPECT_FALSE(std::filesystem::exists(d + "/c.json.tmp"));
  std::filesystem::remove_all(d);
}

// In a child: 0 if replacing `path` by 10,000 bytes under a 4 KiB file-size limit throws the
// IoError that names it.
[[noreturn]] void ReplaceOverTheLimit(const std::string& path) {
  std::signal(SIGXFSZ, SIG_IGN);
  rlimit lim{};
  lim.rlim_cur = lim.rlim_max = 4096;
  ::setrlimit(RLIMIT_FSIZE, &lim);
  try {
    ReplaceFile(path, std::string(10000, 'x'));
  } catch (const IoError& e) {
    std::_Exit(std::string(e.what()).find("c.json: cannot write: File too large") == std::string::npos ? 3 : 0);
  }
  std::_Exit(2);
}

// Past the process's file-size limit (RLIMIT_FSIZE, SIGXFSZ ignored) a write fails with EFBIG:
// the replaced file keeps its old contents and the temporary is gone. In a child process, so
// that the limit binds nothing else.
TEST(FileIo, AFailedReplaceKeepsTheOldFile) {
  const std::string d = TempDir("keep");
  WriteFile(d + "/c.json", "the last good one");
  EXPECT_EXIT(ReplaceOverTheLimit(d + "/c.json"), ::testing::ExitedWithCode(0), "");
  EXPECT_EQ(Slurp(d + "/c.json"), "the last good one");
  EXPECT_FALSE(std::filesystem::exists(d + "/c.json.tmp"));
  std::filesystem::remove_all(d);
}

}  // namespace
}  // namespace interceptor
