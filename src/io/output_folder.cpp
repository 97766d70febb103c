#include "io/output_folder.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <system_error>
#include <utility>
#include <vector>

namespace imd {

namespace fs = std::filesystem;

namespace {

// Every temporary name made so far with its final one, for with_final_names: kept after the
// folder is gone, since the message is printed after the stack has unwound.
struct Renames {
  std::mutex mutex;
  std::vector<std::pair<std::string, std::string>> names;
};

Renames& renames() {
  static Renames* r = new Renames;  // never destroyed, as an error may be printed at any time
  return *r;
}

// Throws unless `path` is absent, an empty folder or a folder holding `signature`.
void check_replaceable(const std::string& path, const std::string& signature) {
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(path, ec);
  if (!fs::exists(status)) return;
  if (fs::is_symlink(status))  // the new folder would replace the link, not what it points to
    throw std::runtime_error(path + ": is a symbolic link; give --out the folder it points to");
  if (!fs::is_directory(status))
    throw std::runtime_error(path + ": exists and is not a folder; give --out a folder's name");
  if (fs::is_empty(path, ec) || fs::is_regular_file(fs::path(path) / signature, ec)) return;
  throw std::runtime_error(path + ": exists and is not an earlier output of this command (it has no " + signature +
                           "); give --out a new folder, or remove this one");
}

// A new empty folder named `stem` + a unique suffix, with the permissions an ordinary mkdir
// gives (mkdtemp makes it 0700).
std::string make_unique_folder(const std::string& stem, const std::string& for_path) {
  std::string pattern = stem + "XXXXXX";
  if (!mkdtemp(pattern.data()))
    throw std::runtime_error(for_path + ": cannot make a folder beside it: " + std::strerror(errno));
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::chmod(pattern.c_str(), 0777 & ~mask);
  return pattern;
}

}  // namespace

OutputFolder::OutputFolder(std::string path, std::string signature) : final_(std::move(path)), signature_(std::move(signature)) {
  while (final_.size() > 1 && final_.back() == '/') final_.pop_back();  // "out/" is the folder out
  check_replaceable(final_, signature_);
  const fs::path parent = fs::path(final_).parent_path();
  if (!parent.empty()) {
    std::error_code ec;
    fs::create_directories(parent, ec);
    if (ec) throw std::runtime_error(parent.string() + ": cannot make the folder: " + ec.message());
  }
  temp_ = std::make_unique<TemporaryPath>([&] { return make_unique_folder(final_ + ".partial-", final_); });
  const std::lock_guard lock(renames().mutex);
  renames().names.emplace_back(temp_->path(), final_);
}

OutputFolder::~OutputFolder() {
  if (committed_) return;
  std::error_code ignored;
  fs::remove_all(temp_->path(), ignored);
}

void OutputFolder::commit() {
  temp_->commit([&] {
    check_replaceable(final_, signature_);  // nothing else moved in while the command ran
    std::string old;
    if (fs::exists(fs::symlink_status(final_))) {
      old = make_unique_folder(final_ + ".old-", final_);
      if (std::rename(final_.c_str(), old.c_str()) != 0) {
        const int error = errno;
        ::rmdir(old.c_str());
        throw std::runtime_error(final_ + ": cannot move the earlier folder aside: " + std::strerror(error));
      }
    }
    if (std::rename(temp_->path().c_str(), final_.c_str()) != 0) {
      const int error = errno;
      if (!old.empty()) std::rename(old.c_str(), final_.c_str());
      throw std::runtime_error(final_ + ": cannot rename into place: " + std::strerror(error));
    }
    // Inside the commit, so that an interruption (which waits for it) never leaves the old one.
    std::error_code ignored;
    if (!old.empty()) fs::remove_all(old, ignored);
  });
  committed_ = true;
}

std::string with_final_names(std::string message) {
  const std::lock_guard lock(renames().mutex);
  for (const auto& [temporary, final_name] : renames().names) {
    for (std::size_t at = message.find(temporary); at != std::string::npos; at = message.find(temporary, at + final_name.size()))
      message.replace(at, temporary.size(), final_name);
  }
  return message;
}

}  // namespace imd
