#include "io/binary_input.hpp"

#include <cerrno>
#include <cstring>
#include <sys/stat.h>

#include "io/format_error.hpp"

namespace imd {

BinaryInput::BinaryInput(std::string path)
    : path_(std::move(path)), file_(std::fopen(path_.c_str(), "rb"), &std::fclose) {
  if (!file_) throw FormatError::in_file(path_, std::string("cannot open: ") + std::strerror(errno));
  struct stat st {};
  if (fstat(fileno(file_.get()), &st) != 0 || !S_ISREG(st.st_mode))
    throw FormatError::in_file(path_, "not a regular file");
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
