#pragma once
// An output file that appears under its final name only when complete: bytes go to a temporary
// file beside it, which commit() renames into place; destroying an uncommitted one deletes it.

#include <cstdint>
#include <cstdio>
#include <memory>
#include <span>
#include <string>

#include "io/temporary_files.hpp"

namespace imd {

class AtomicOutput {
 public:
  explicit AtomicOutput(std::string path);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  const std::string& path() const { return path_; }
  void write(std::span<const std::byte> bytes);
  void write(const std::string& text);
  // Overwrites bytes already written (e.g. a header's event count); the end stays where it was.
  void patch(std::uint64_t offset, std::span<const std::byte> bytes);
  void commit();

 private:
  [[noreturn]] void fail(const std::string& what);
  std::string path_;
  std::unique_ptr<TemporaryPath> temp_;  // registered, so that an interruption removes it
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

// The whole of `text` as the file `path`, atomically.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace imd
