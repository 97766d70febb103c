#include "egomotion/model_folder.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "io/temporary_files.hpp"

namespace imd {

namespace fs = std::filesystem;

void write_model_folder(const std::string& folder, const std::function<void(const std::string&)>& write) {
  const fs::path final_path(folder);
  if (final_path.has_parent_path()) fs::create_directories(final_path.parent_path());
  TemporaryPath registered([&] {
    std::string pattern = folder + ".partial-XXXXXX";
    if (!mkdtemp(pattern.data())) throw std::runtime_error(folder + ": cannot make a temporary folder beside it");
    return pattern;
  });
  const std::string& temporary = registered.path();
  try {
    write(temporary);
    fs::permissions(temporary, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec | fs::perms::others_read |
                                   fs::perms::others_exec);
    registered.commit([&] {
      if (fs::exists(final_path)) fs::remove_all(final_path);
      fs::rename(temporary, final_path);
    });
  } catch (...) {
    fs::remove_all(temporary);
    throw;
  }
}

nlohmann::json read_model_json(const std::string& folder) {
  if (!fs::is_directory(folder)) throw std::runtime_error(folder + ": not a model folder (imd train writes one)");
  const std::string json_path = folder + "/model.json";
  std::ifstream in(json_path);
  if (!in) throw std::runtime_error(json_path + ": missing");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(json_path + ": not JSON: " + e.what());
  }
  if (!j.is_object() || j.value("format", "") != "imd ego-motion model")
    throw std::runtime_error(json_path + ": not an imd ego-motion model (\"format\" should be \"imd ego-motion model\")");
  return j;
}

}  // namespace imd
