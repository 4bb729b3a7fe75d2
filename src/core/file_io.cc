#include "core/file_io.h"

#include <cerrno>
#include <cstring>
#include <utility>

#include "core/error.h"

namespace interceptor {

namespace {
[[noreturn]] void Throw(const std::string& path, const char* what, int err) {
  throw IoError(path + ": cannot " + what + ": " + std::strerror(err));
}
}  // namespace

OutFile& OutFile::operator=(OutFile&& o) noexcept {
  if (this != &o) {
    if (file_) std::fclose(file_);
    path_ = std::move(o.path_);
    file_ = std::exchange(o.file_, nullptr);
  }
  return *this;
}

OutFile::~OutFile() {
  if (file_) std::fclose(file_);
}

void OutFile::Open(const std::string& path, Mode mode) {
  if (file_) std::fclose(std::exchange(file_, nullptr));
  path_ = path;
  file_ = std::fopen(path.c_str(), mode == Mode::kAppend ? "ab" : "wb");
  if (!file_) Throw(path, "open it for writing", errno);
}

void OutFile::Fail(const char* what) {
  const int err = errno ? errno : EIO;
  std::fclose(std::exchange(file_, nullptr));
  Throw(path_, what, err);
}

void OutFile::Write(std::string_view bytes) {
  if (!file_) Throw(path_, "write (not open)", EBADF);
  errno = 0;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) Fail("write");
}

void OutFile::Flush() {
  if (!file_) return;
  errno = 0;
  if (std::fflush(file_) != 0) Fail("write");
}

void OutFile::Close() {
  if (!file_) return;
  errno = 0;
  const bool flushed = std::fflush(file_) == 0;
  const int err = errno;
  const bool closed = std::fclose(std::exchange(file_, nullptr)) == 0;
  if (!flushed) Throw(path_, "write", err ? err : EIO);
  if (!closed) Throw(path_, "close", errno ? errno : EIO);
}

void WriteFile(const std::string& path, std::string_view contents) {
  OutFile f(path, OutFile::Mode::kTruncate);
  f.Write(contents);
  f.Close();
}

std::string ReadFileOrEmpty(const std::string& path) {
  std::string s;
  if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
    char buf[1 << 16];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) s.append(buf, n);
    std::fclose(f);
  }
  return s;
}

void ReplaceFile(const std::string& path, std::string_view contents) {
  const std::string tmp = path + ".tmp";
  try {
    WriteFile(tmp, contents);
  } catch (const IoError& e) {
    std::remove(tmp.c_str());
    const std::string why = e.what();  // "PATH.tmp: cannot ...": said of PATH, the file the user knows
    throw IoError(path + why.substr(tmp.size()));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    Throw(path, "replace it", err);
  }
}

}  // namespace interceptor
