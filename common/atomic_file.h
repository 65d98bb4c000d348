#pragma once
/// Atomic output files: write to a temporary file in the same directory, flush, then rename
/// over the target, so that an interrupted run never leaves a half-written file that looks
/// complete.

#include <filesystem>
#include <string>
#include <string_view>

namespace shoal {

/// Writes `contents` to `path` atomically (temp file + fsync + rename). Creates missing parent
/// directories. Throws InputError naming the path when it cannot be written.
void WriteFileAtomic(const std::filesystem::path& path, std::string_view contents);

/// A file written in pieces (a CSV streamed during a run) that appears under its name only when
/// committed: the data go to a temporary file created exclusively (O_EXCL | O_NOFOLLOW, an
/// unpredictable name `.NAME.tmp.XXXXXX` in the target folder, so a link planted there is never
/// followed); Commit() flushes, fsyncs and renames it into place. Destroyed uncommitted, it
/// removes its temporary file.
class AtomicFileWriter {
 public:
  /// Creates the temporary file. Throws InputError naming `path` when it cannot.
  explicit AtomicFileWriter(const std::filesystem::path& path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  /// Appends `data` (buffered). Throws InputError naming the path when a write fails.
  void Write(std::string_view data);
  /// Writes what is buffered, fsyncs and renames the file into place. Throws InputError.
  void Commit();
  /// Bytes written so far.
  size_t size() const { return written_ + buffer_.size(); }
  bool committed() const { return committed_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  void Flush();
  std::filesystem::path path_, tmp_;
  int fd_ = -1;
  std::string buffer_;
  size_t written_ = 0;
  bool committed_ = false;
};

}  // namespace shoal
