#pragma once
// An output written as it goes (issue 9, `monitor --csv`): a long recording
// must not sit in memory until exit. Text is buffered up to a bound and
// written to `<path>.part`; finish() renames it to `path`, so a complete file
// appears only at a clean end (DESIGN.md: no half-written output under the
// target's name), while a killed process leaves `<path>.part` with everything
// up to the last flush.
//
// Non-RT only.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace skillsynth::host {

class StreamingFile {
 public:
  /// Opens `<path>.part` (truncating). `flush_bytes`: the buffer bound.
  /// Throws std::runtime_error naming the path.
  explicit StreamingFile(std::string path, std::size_t flush_bytes = std::size_t{64} * 1024);
  StreamingFile(const StreamingFile&) = delete;
  StreamingFile& operator=(const StreamingFile&) = delete;
  /// Flushes what is buffered; leaves `<path>.part` if finish() was not called.
  ~StreamingFile();

  /// Appends; writes the buffer out once it reaches the bound.
  void append(std::string_view text);
  /// Writes the buffer out now (call it periodically, e.g. every 0.5 s).
  void flush();
  /// Flushes, syncs and renames `<path>.part` to `path`.
  void finish();

  [[nodiscard]] const std::string& partPath() const noexcept { return part_; }
  [[nodiscard]] std::uint64_t bytesWritten() const noexcept { return written_; }
  [[nodiscard]] std::size_t buffered() const noexcept { return buffer_.size(); }

 private:
  std::string path_;
  std::string part_;
  std::size_t flush_bytes_;
  int fd_ = -1;
  std::string buffer_;
  std::uint64_t written_ = 0;
};

}  // namespace skillsynth::host
