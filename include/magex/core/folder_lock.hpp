// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <string>

namespace magex {

/// An advisory lock on an output folder, so that two magex processes never write one folder:
/// DIR/.magex.lock, locked with flock(2) and holding "pid host" of its owner. The kernel drops
/// the lock when its process ends, however it ends (a SIGKILLed run's folder can be resumed);
/// a lock file left by a process that is no longer running is taken over with a warning. Not
/// copyable; released (the file removed) by the destructor.
class FolderLock {
 public:
  /// The lock file's name inside the folder.
  static constexpr const char* kFileName = ".magex.lock";

  /// Takes the lock of `dir` (which must exist). Throws InputError naming the folder and the
  /// owner ("another magex process (pid 123 on host h) is writing this folder; ...") when another
  /// process holds it, and when the lock file cannot be made.
  explicit FolderLock(const std::filesystem::path& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

/// This machine's host name (gethostname), "unknown" when it has none.
std::string host_name();

}  // namespace magex
