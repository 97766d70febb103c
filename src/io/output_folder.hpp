#pragma once
// An output folder (--out DIR of simulate, run, render, eval, align) that appears under its
// final name only when complete: the command writes into a temporary folder beside it
// (DIR.partial-XXXXXX, registered so that an interruption removes it), which commit() renames
// into place; destroying an uncommitted one (an error, a full disk) deletes it. An earlier
// folder of the same kind under DIR (one holding the command's signature file, run.json for
// imd run) or an empty one is replaced at commit: renamed away, the new one renamed in, the old
// one deleted, so that DIR is always either the old complete folder or the new one. Any other
// existing DIR is refused before the command starts, so that no folder of the user's is deleted.

#include <memory>
#include <string>

#include "io/temporary_files.hpp"

namespace imd {

class OutputFolder {
 public:
  // Makes the temporary folder beside `path` (creating `path`'s parents); `signature` is the
  // file every complete folder of this kind holds. Throws naming `path` where it exists and is
  // not an empty folder or one holding `signature`.
  OutputFolder(std::string path, std::string signature);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  // The temporary folder, where the command writes.
  const std::string& path() const { return temp_->path(); }
  // The folder's final name, for messages and summaries.
  const std::string& final_path() const { return final_; }
  // path() + "/" + name.
  std::string file(const std::string& name) const { return path() + "/" + name; }
  // Puts the folder in place under its final name, replacing an earlier one.
  void commit();

 private:
  std::string final_, signature_;
  std::unique_ptr<TemporaryPath> temp_;
  bool committed_ = false;
};

// `message` with every temporary folder's name an OutputFolder of this process made replaced by
// its final name: an error while writing "out.partial-Ab12Cd/run.json" names "out/run.json",
// the file the user asked for (the temporary is gone by the time the message is printed).
std::string with_final_names(std::string message);

}  // namespace imd
