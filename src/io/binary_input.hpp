#pragma once
// Buffered, offset-tracking reading of a binary file: the readers' shared plumbing, so each of
// them names the exact byte where a problem is.

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace imd {

// "a FIFO", "a folder", "a character device", ... for a stat() mode that is not a regular file's.
std::string file_kind(unsigned mode);

// Throws FormatError "PATH: not a regular file (a FIFO)" unless `path` is a regular file (or a
// link to one), without opening it: opening a FIFO would wait for a writer.
void require_regular_file(const std::string& path);

class BinaryInput {
 public:
  // Opens a regular file; anything else (a FIFO, a folder, a device) is refused at once, naming its kind.
  explicit BinaryInput(std::string path);
  BinaryInput(const BinaryInput&) = delete;
  BinaryInput& operator=(const BinaryInput&) = delete;

  const std::string& path() const { return path_; }
  std::uint64_t offset() const { return offset_; }  // of the next unread byte
  std::uint64_t size() const { return size_; }
  std::uint64_t remaining() const { return size_ - offset_; }
  double fraction_done() const { return size_ == 0 ? 1.0 : static_cast<double>(offset_) / static_cast<double>(size_); }

  // Reads up to out.size() bytes; returns how many (0 only at end of file).
  std::size_t read_some(std::span<std::byte> out);
  // Reads exactly out.size() bytes or throws FormatError naming `what` and the offset.
  void read_exact(std::span<std::byte> out, const char* what);
  void seek(std::uint64_t offset);
  // Throws FormatError at the start of a trailing partial record if what remains is not a
  // whole number of `record`-byte records (`what` names one, e.g. "a 32-bit word").
  void require_whole_records(std::size_t record, const char* what) const;
  // Reads one '\n'-terminated line (without the '\n'); false at end of file.
  bool read_line(std::string& line);
  // The next byte without consuming it; -1 at end of file.
  int peek();

 private:
  std::string path_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_;
  std::uint64_t offset_ = 0;
  std::uint64_t size_ = 0;
};

template <typename T>
T load_le(const std::byte* p) {
  T v;
  static_assert(std::endian::native == std::endian::little, "imd assumes a little-endian host");
  std::memcpy(&v, p, sizeof(T));
  return v;
}

}  // namespace imd
