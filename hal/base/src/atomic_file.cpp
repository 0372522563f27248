#include "skillsynth/base/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

namespace skillsynth::base {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what, int err) {
  throw std::runtime_error(path + ": " + what + ": " + std::strerror(err));
}

// A temporary file name beside `path`: same directory, so rename(2) stays on
// one file system and is atomic.
std::string temporaryPattern(const std::string& path) {
  const std::filesystem::path target{path};
  const std::filesystem::path dir =
      target.has_parent_path() ? target.parent_path() : std::filesystem::path{"."};
  return (dir / ("." + target.filename().string() + ".tmp.XXXXXX")).string();
}

// Writes `content` to a new temporary file for `path`; returns its name.
std::string writeTemporary(const std::string& path, std::string_view content);

}  // namespace

void writeFileAtomically(const std::string& path, std::string_view content) {
  const std::string tmp = writeTemporary(path, content);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(path, "cannot rename the temporary file", err);
  }
}

StagedFiles::~StagedFiles() {
  for (const auto& [tmp, target] : staged_) {
    (void)::unlink(tmp.c_str());
  }
}

void StagedFiles::stage(const std::string& path, std::string_view content) {
  staged_.emplace_back(writeTemporary(path, content), path);
}

std::string StagedFiles::stagePath(const std::string& path) {
  std::string pattern = temporaryPattern(path);
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) {
    fail(path, "cannot create a temporary file", errno);
  }
  (void)::fchmod(fd, 0644);  // mkstemp's 0600 would survive gnuplot's truncation
  ::close(fd);
  staged_.emplace_back(std::string(name.data()), path);
  return staged_.back().first;
}

void StagedFiles::commit() {
  for (const auto& [tmp, target] : staged_) {
    if (std::rename(tmp.c_str(), target.c_str()) != 0) {
      fail(target, "cannot rename the temporary file", errno);
    }
  }
  staged_.clear();
}

namespace {

std::string writeTemporary(const std::string& path, std::string_view content) {
  std::string pattern = temporaryPattern(path);
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) {
    fail(path, "cannot create a temporary file beside it", errno);
  }
  std::string tmp{name.data()};
  const char* data = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) {
        continue;
      }
      const int err = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      fail(path, "cannot write", err);
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  // mkstemp creates the file 0600: keep the mode of the file being replaced, or
  // use rw-r--r-- for a new one (reading the umask would change it, racing
  // other threads).
  struct stat old {};
  const mode_t mode = ::stat(path.c_str(), &old) == 0 ? (old.st_mode & 07777) : 0644;
  (void)::fchmod(fd, mode);
  const int sync_err = ::fsync(fd) == 0 ? 0 : errno;
  const int close_err = ::close(fd) == 0 ? 0 : errno;
  if (sync_err != 0 || close_err != 0) {
    ::unlink(tmp.c_str());
    fail(path, "cannot write", sync_err != 0 ? sync_err : close_err);
  }
  return tmp;
}

}  // namespace

}  // namespace skillsynth::base
