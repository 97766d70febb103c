#include "io/binary_input.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "io/format_error.hpp"

namespace imd {

std::string file_kind(unsigned mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a plain file";
}

void require_regular_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw FormatError::in_file(path, std::string("cannot open: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw FormatError::in_file(path, "not a regular file (" + file_kind(st.st_mode) + ")");
}

BinaryInput::BinaryInput(std::string path) : path_(std::move(path)), file_(nullptr, &std::fclose) {
  // Non-blocking, so that opening a FIFO returns at once (a blocking open waits for a writer):
  // the kind is checked on the open file itself, then reading blocks as usual.
  const int fd = ::open(path_.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw FormatError::in_file(path_, std::string("cannot open: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    const std::string kind = file_kind(st.st_mode);
    ::close(fd);
    throw FormatError::in_file(path_, "not a regular file (" + kind + ")");
  }
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  file_.reset(::fdopen(fd, "rb"));
  if (!file_) {
    ::close(fd);
    throw FormatError::in_file(path_, std::string("cannot open: ") + std::strerror(errno));
  }
  size_ = static_cast<std::uint64_t>(st.st_size);
  std::setvbuf(file_.get(), nullptr, _IOFBF, 1 << 20);
}

std::size_t BinaryInput::read_some(std::span<std::byte> out) {
  const std::size_t n = std::fread(out.data(), 1, out.size(), file_.get());
  if (n < out.size() && std::ferror(file_.get()))
    throw FormatError::at_byte(path_, offset_ + n, std::string("read error: ") + std::strerror(errno));
  offset_ += n;
  return n;
}

void BinaryInput::read_exact(std::span<std::byte> out, const char* what) {
  const std::uint64_t start = offset_;
  if (read_some(out) != out.size())
    throw FormatError::at_byte(path_, start,
                               std::string("file ends inside ") + what + " (expected " +
                                   std::to_string(out.size()) + " bytes, " +
                                   std::to_string(size_ - start) + " left)");
}

void BinaryInput::seek(std::uint64_t offset) {
  if (offset > size_ || std::fseek(file_.get(), static_cast<long>(offset), SEEK_SET) != 0)
    throw FormatError::at_byte(path_, offset, "cannot seek (file has " + std::to_string(size_) + " bytes)");
  offset_ = offset;
}

void BinaryInput::require_whole_records(std::size_t record, const char* what) const {
  if (remaining() % record != 0)
    throw FormatError::at_byte(path_, size_ - remaining() % record, std::string("file ends inside ") + what + " (truncated?)");
}

bool BinaryInput::read_line(std::string& line) {
  line.clear();
  int c;
  while ((c = std::fgetc(file_.get())) != EOF) {
    ++offset_;
    if (c == '\n') return true;
    line.push_back(static_cast<char>(c));
  }
  return !line.empty();
}

int BinaryInput::peek() {
  const int c = std::fgetc(file_.get());
  if (c != EOF) std::ungetc(c, file_.get());
  return c;
}

}  // namespace imd
