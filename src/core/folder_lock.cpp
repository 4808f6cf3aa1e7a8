// SPDX-License-Identifier: MIT
#include "magex/core/folder_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "magex/core/error.hpp"
#include "magex/core/log.hpp"

namespace magex {
namespace {

std::string read_all(int fd) {
  std::string text;
  char buffer[256];
  if (::lseek(fd, 0, SEEK_SET) < 0)
    return text;
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof(buffer));
    if (n <= 0)
      break;
    text.append(buffer, static_cast<std::size_t>(n));
  }
  while (!text.empty() && (text.back() == '\n' || text.back() == ' '))
    text.pop_back();
  return text;
}

}  // namespace

std::string host_name() {
  char buffer[256] = {};
  if (::gethostname(buffer, sizeof(buffer) - 1) != 0 || buffer[0] == '\0')
    return "unknown";
  return buffer;
}

FolderLock::FolderLock(const std::filesystem::path& dir) : path_(dir / kFileName) {
  const std::string me = std::to_string(::getpid()) + " " + host_name();
  // Retried when the file was removed (by its owner's release) between our open and our lock.
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
      throw InputError(dir.string(), std::string("cannot make the lock file ") + kFileName + " (" +
                                         std::strerror(errno) + "), expected a writable folder");
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      std::string owner = read_all(fd);
      ::close(fd);
      if (err != EWOULDBLOCK) {
        throw InputError(dir.string(),
                         std::string("cannot lock ") + kFileName + " (" + std::strerror(err) + ")");
      }
      const auto space = owner.find(' ');
      const std::string pid = owner.substr(0, space);
      const std::string host = space == std::string::npos ? "?" : owner.substr(space + 1);
      throw InputError(dir.string(),
                       "another magex process (pid " + (pid.empty() ? "?" : pid) + " on host " +
                           host +
                           ") is writing this folder; wait for it to end or give another "
                           "--out");
    }
    struct stat held {
    }, named{};
    if (::fstat(fd, &held) != 0 || ::stat(path_.c_str(), &named) != 0 ||
        held.st_ino != named.st_ino || held.st_dev != named.st_dev) {
      ::close(fd);  // we locked a file its owner has just removed: take the new one
      continue;
    }
    const std::string before = read_all(fd);
    if (!before.empty() && before != me) {
      log_warning(path_.string() + ": taking over the lock of process " + before +
                  ", which is no longer running");
    }
    if (::ftruncate(fd, 0) != 0 || ::lseek(fd, 0, SEEK_SET) < 0 ||
        ::write(fd, (me + "\n").data(), me.size() + 1) != static_cast<ssize_t>(me.size() + 1)) {
      ::close(fd);
      throw InputError(path_.string(),
                       std::string("cannot write the lock file (") + std::strerror(errno) + ")");
    }
    fd_ = fd;
    return;
  }
  throw InputError(path_.string(),
                   "the lock file keeps being replaced; another magex process "
                   "is taking and releasing it");
}

FolderLock::~FolderLock() {
  if (fd_ < 0)
    return;
  ::unlink(path_.c_str());  // before unlocking, so that a waiter re-opens the new file
  ::close(fd_);
}

}  // namespace magex
