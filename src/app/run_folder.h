// A run folder claimed for one writer: checked before anything flies, and locked while the run
// writes it, so that a bad --out fails at once (exit 2, the path named) and a second run into
// the same folder is refused instead of mixing its files with the first's
// (tests/app/run_folder_test.sh).
#pragma once

#include <string>

namespace interceptor {

class RunFolder {
 public:
  // Creates `dir` if need be and takes its lock (dir/.lock, flock, with the holder's pid in it).
  // Throws InputError when dir is a file, cannot be created or written, or another process
  // holds the lock. `who` names the command in the message.
  RunFolder(const std::string& dir, const std::string& who);
  ~RunFolder();  // releases the lock (the file stays: an unlocked one claims nothing)
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace interceptor
