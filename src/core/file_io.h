// The files a run leaves behind, written so that a failed write is never silent: every write,
// flush and close is checked, and a failure throws IoError naming the file and the reason
// (ENOSPC on a full disk, EFBIG past a file-size limit). Guarded by tests/core/file_io_test.cc
// and, for whole runs on a size-limited disk, tests/app/full_disk_test.sh.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>
#include <utility>

namespace interceptor {

// PATH holds exactly `contents` when this returns; IoError otherwise.
void WriteFile(const std::string& path, std::string_view contents);

// PATH's bytes; an empty string where it cannot be read (a file a run did not write).
std::string ReadFileOrEmpty(const std::string& path);

// PATH is replaced by `contents` whole, or not at all: they go to PATH.tmp first, which is
// renamed over PATH only once written and closed; a failed write removes PATH.tmp and leaves
// PATH as it was (a checkpoint stays the last good one). The IoError names PATH.
void ReplaceFile(const std::string& path, std::string_view contents);

// A file written piece by piece (a line log, an index). Writes are buffered; Write, Flush and
// Close throw IoError once the system refuses a byte. The destructor closes without checking:
// the owner calls Close() where the file is finished.
class OutFile {
 public:
  enum class Mode { kTruncate, kAppend };
  OutFile() = default;
  OutFile(const std::string& path, Mode mode) { Open(path, mode); }
  OutFile(const OutFile&) = delete;
  OutFile& operator=(const OutFile&) = delete;
  OutFile(OutFile&& o) noexcept : path_(std::move(o.path_)), file_(o.file_) { o.file_ = nullptr; }
  OutFile& operator=(OutFile&& o) noexcept;
  ~OutFile();

  void Open(const std::string& path, Mode mode);
  void Write(std::string_view bytes);
  void Flush();
  void Close();
  bool is_open() const { return file_ != nullptr; }
  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void Fail(const char* what);
  std::string path_;
  std::FILE* file_ = nullptr;
};

}  // namespace interceptor
