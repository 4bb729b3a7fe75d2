#include "app/run_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>

#include "core/error.h"

namespace interceptor {

RunFolder::RunFolder(const std::string& dir, const std::string& who) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError(who + ": --out " + dir + " is a file, not a folder");
  fs::create_directories(dir, ec);
  if (ec) throw InputError(who + ": --out " + dir + ": cannot create the folder: " + ec.message());
  const std::string lock = dir + "/.lock";
  fd_ = open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(who + ": --out " + dir + ": cannot write in the folder: " + std::strerror(errno));
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char holder[32] = {};
    const ssize_t n = pread(fd_, holder, sizeof holder - 1, 0);
    close(fd_);
    fd_ = -1;
    throw InputError(who + ": --out " + dir + " is being written by another run" +
                     (n > 0 ? std::string(" (pid ") + std::string(holder, static_cast<std::size_t>(n)) + ")" : "") +
                     ": give each run a folder of its own");
  }
  const std::string pid = std::to_string(getpid());
  if (ftruncate(fd_, 0) != 0 || pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    close(fd_);
    fd_ = -1;
    throw InputError(who + ": --out " + dir + ": cannot write in the folder: " + std::strerror(errno));
  }
}

RunFolder::~RunFolder() {
  if (fd_ >= 0) close(fd_);  // closing releases the flock
}

}  // namespace interceptor
