#include "common/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <random>

#include "common/error.h"

namespace shoal {

void WriteFileAtomic(const std::filesystem::path& path, std::string_view contents) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path parent = path.has_parent_path() ? path.parent_path() : fs::path(".");
  fs::create_directories(parent, ec);
  if (ec) {
    throw InputError(path.string() + ": cannot create directory '" + parent.string() +
                     "': " + ec.message());
  }
  // Temp name unique per process; same directory so that rename() is atomic.
  const fs::path tmp = parent / ("." + path.filename().string() + ".tmp." +
                                 std::to_string(static_cast<long>(::getpid())));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw InputError(path.string() + ": cannot write: " + std::strerror(errno));
  }
  const char* p = contents.data();
  size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      throw InputError(path.string() + ": write failed: " + std::strerror(err));
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  ::fsync(fd);
  ::close(fd);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw InputError(path.string() + ": cannot rename into place: " + std::strerror(err));
  }
}

namespace {

// `.NAME.tmp.` + 12 random characters, created with O_EXCL | O_NOFOLLOW (retries on a clash).
int CreateExclusiveTemp(const std::filesystem::path& path, std::filesystem::path* tmp) {
  static constexpr char kAlphabet[] =
      "0123456789abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ";
  std::random_device rd;
  const std::filesystem::path parent = path.has_parent_path() ? path.parent_path() : ".";
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::string name = "." + path.filename().string() + ".tmp.";
    uint64_t bits = (uint64_t(rd()) << 32) ^ rd();
    for (int k = 0; k < 12; ++k) {
      name += kAlphabet[bits % 62];
      bits /= 62;
      if (bits == 0) bits = (uint64_t(rd()) << 32) ^ rd();
    }
    *tmp = parent / name;
    const int fd = ::open(tmp->c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd >= 0 || errno != EEXIST) return fd;
  }
  errno = EEXIST;
  return -1;
}

constexpr size_t kBufferBytes = 1 << 20;

}  // namespace

AtomicFileWriter::AtomicFileWriter(const std::filesystem::path& path) : path_(path) {
  fd_ = CreateExclusiveTemp(path, &tmp_);
  if (fd_ < 0) throw InputError(path.string() + ": cannot write: " + std::strerror(errno));
  buffer_.reserve(kBufferBytes);
}

AtomicFileWriter::~AtomicFileWriter() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_ && !tmp_.empty()) ::unlink(tmp_.c_str());
}

void AtomicFileWriter::Write(std::string_view data) {
  buffer_.append(data);
  if (buffer_.size() >= kBufferBytes) Flush();
}

void AtomicFileWriter::Flush() {
  const char* p = buffer_.data();
  size_t left = buffer_.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path_.string() + ": write failed: " + std::strerror(errno));
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  written_ += buffer_.size();
  buffer_.clear();
}

void AtomicFileWriter::Commit() {
  if (committed_) return;
  Flush();
  ::fsync(fd_);
  ::close(fd_);
  fd_ = -1;
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    throw InputError(path_.string() + ": cannot rename into place: " + std::strerror(err));
  }
  committed_ = true;
}

}  // namespace shoal
