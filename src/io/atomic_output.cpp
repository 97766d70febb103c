#include "io/atomic_output.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <sys/stat.h>
#include <unistd.h>

#include "io/format_error.hpp"

namespace imd {

AtomicOutput::AtomicOutput(std::string path) : path_(std::move(path)) {
  int fd = -1;
  temp_ = std::make_unique<TemporaryPath>([&] {
    std::string pattern = path_ + ".partial-XXXXXX";
    fd = mkstemp(pattern.data());
    if (fd < 0) throw FormatError::in_file(path_, std::string("cannot create: ") + std::strerror(errno));
    return pattern;
  });
  // mkstemp creates the file 0600; give it the permissions an ordinary open would (0666 & ~umask).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  file_ = fdopen(fd, "wb");
  if (!file_) {
    ::close(fd);
    std::remove(temp_->path().c_str());
    throw FormatError::in_file(path_, std::string("cannot open for writing: ") + std::strerror(errno));
  }
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
}

AtomicOutput::~AtomicOutput() {
  if (file_) std::fclose(file_);
  if (!committed_) std::remove(temp_->path().c_str());
}

void AtomicOutput::fail(const std::string& what) {
  throw FormatError::in_file(path_, what + ": " + std::strerror(errno));
}

void AtomicOutput::write(std::span<const std::byte> bytes) {
  if (bytes.empty()) return;  // an empty span may carry a null pointer, which fwrite must not get
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) fail("write failed");
}

void AtomicOutput::write(const std::string& text) {
  write(std::as_bytes(std::span(text.data(), text.size())));
}

void AtomicOutput::patch(std::uint64_t offset, std::span<const std::byte> bytes) {
  const long end = std::ftell(file_);
  if (end < 0 || std::fseek(file_, static_cast<long>(offset), SEEK_SET) != 0) fail("seek failed");
  write(bytes);
  if (std::fseek(file_, end, SEEK_SET) != 0) fail("seek failed");
}

void AtomicOutput::commit() {
  if (std::fflush(file_) != 0 || fsync(fileno(file_)) != 0) fail("flush failed");
  const int rc = std::fclose(file_);
  file_ = nullptr;
  if (rc != 0) fail("close failed");
  temp_->commit([&] {
    if (std::rename(temp_->path().c_str(), path_.c_str()) != 0) fail("cannot rename into place");
  });
  committed_ = true;
}

void write_file_atomically(const std::string& path, const std::string& text) {
  AtomicOutput out(path);
  out.write(text);
  out.commit();
}

}  // namespace imd
