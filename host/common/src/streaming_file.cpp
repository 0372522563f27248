#include "skillsynth/host/streaming_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace skillsynth::host {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what, int err) {
  throw std::runtime_error(path + ": " + what + ": " + std::strerror(err));
}

}  // namespace

StreamingFile::StreamingFile(std::string path, std::size_t flush_bytes)
    : path_(std::move(path)), part_(path_ + ".part"), flush_bytes_(flush_bytes) {
  fd_ = ::open(part_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    fail(part_, "cannot open", errno);
  }
  buffer_.reserve(flush_bytes_);
}

StreamingFile::~StreamingFile() {
  if (fd_ >= 0) {
    try {
      flush();
    } catch (...) {  // NOLINT(bugprone-empty-catch): a destructor must not throw
    }
    ::close(fd_);
  }
}

void StreamingFile::append(std::string_view text) {
  buffer_.append(text);
  if (buffer_.size() >= flush_bytes_) {
    flush();
  }
}

void StreamingFile::flush() {
  const char* data = buffer_.data();
  std::size_t left = buffer_.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, data, left);
    if (n < 0) {
      if (errno == EINTR) {
        continue;
      }
      fail(part_, "cannot write", errno);
    }
    data += n;
    left -= static_cast<std::size_t>(n);
    written_ += static_cast<std::uint64_t>(n);
  }
  buffer_.clear();
}

void StreamingFile::finish() {
  flush();
  const int sync_err = ::fsync(fd_) == 0 ? 0 : errno;
  const int close_err = ::close(fd_) == 0 ? 0 : errno;
  fd_ = -1;
  if (sync_err != 0 || close_err != 0) {
    fail(part_, "cannot write", sync_err != 0 ? sync_err : close_err);
  }
  if (std::rename(part_.c_str(), path_.c_str()) != 0) {
    fail(path_, "cannot rename " + part_ + " to it", errno);
  }
}

}  // namespace skillsynth::host
