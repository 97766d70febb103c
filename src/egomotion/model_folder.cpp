#include "egomotion/model_folder.hpp"

#include <unistd.h>

#include <openssl/evp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "io/binary_input.hpp"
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
  if (!fs::is_directory(folder)) throw FormatError::in_file(folder, "not a model folder (imd train writes one)");
  const std::string json_path = folder + "/model.json";
  if (fs::exists(json_path)) require_regular_file(json_path);  // a FIFO would block the open
  std::ifstream in(json_path);
  if (!in) throw FormatError::in_file(json_path, "missing");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    // nlohmann's "[json.exception.parse_error.101] parse error at line 3, ...", without its tag.
    const std::string what = e.what();
    const std::size_t tag = what.rfind("] ", what.find(' '));
    throw FormatError::in_file(json_path, "not JSON: " + (tag == std::string::npos ? what : what.substr(tag + 2)));
  }
  if (!j.is_object() || !j.contains("format") || j["format"] != "imd ego-motion model")
    throw FormatError::in_file(json_path, "not an imd ego-motion model (\"format\" should be \"imd ego-motion model\")");
  const JsonFields fields(j, json_path);
  if (fields.count("version", UINT64_MAX) != 1) throw fields.error("version", "unsupported model version (expected 1)");
  fields.string("kind");
  return j;
}

nlohmann::json model_file_records(const std::string& folder, const std::vector<std::string>& names) {
  nlohmann::json records = nlohmann::json::object();
  for (const std::string& name : names) {
    const std::string path = folder + "/" + name;
    records[name] = {{"bytes", fs::file_size(path)}, {"sha256", file_sha256(path)}};
  }
  return records;
}

void verify_model_files(const std::string& folder, const nlohmann::json& model_json, const std::vector<std::string>& names,
                        bool required) {
  const JsonFields top(model_json, folder + "/model.json");
  if (!top.has("files")) {
    if (required)
      throw FormatError::in_file(top.path(), "no \"files\" with the sizes and checksums of the model's files (written by an imd "
                                             "before models recorded them): retrain it with imd train");
    return;
  }
  const JsonFields files = top.object("files");
  std::string listed;
  for (const std::string& name : names) listed += (listed.empty() ? "" : ", ") + name;
  if (listed.empty()) listed = "none";
  for (const auto& [name, record] : files.json().items())
    if (std::find(names.begin(), names.end(), name) == names.end())
      throw files.error(name, "not a file of this kind of model (its files besides model.json: " + listed + ")");
  for (const auto& e : fs::directory_iterator(folder)) {
    const std::string name = e.path().filename().string();
    if (name != "model.json" && std::find(names.begin(), names.end(), name) == names.end())
      throw FormatError::in_file(e.path().string(), "not a file of this model (model.json lists " + listed + ")");
  }
  for (const std::string& name : names) {
    const std::string path = folder + "/" + name;
    const JsonFields record = files.object(name);
    const std::uint64_t bytes = record.count("bytes", UINT64_MAX);
    const std::string sha256 = record.string("sha256");
    if (!fs::is_regular_file(path)) throw FormatError::in_file(path, "missing (model.json lists it)");
    const std::uintmax_t size = fs::file_size(path);
    if (size != bytes)
      throw FormatError::in_file(path, std::to_string(size) + " bytes, model.json says " + std::to_string(bytes) + " (cut, damaged or replaced?)");
    if (file_sha256(path) != sha256) throw FormatError::in_file(path, "checksum differs from model.json's (damaged or replaced?)");
  }
}

std::string file_sha256(const std::string& path) {
  require_regular_file(path);  // a FIFO would block the open
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FormatError::in_file(path, "cannot be read");
  const std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> context(EVP_MD_CTX_new(), EVP_MD_CTX_free);
  if (!context || EVP_DigestInit_ex(context.get(), EVP_sha256(), nullptr) != 1) throw std::runtime_error("SHA-256: OpenSSL failed");
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0)
    EVP_DigestUpdate(context.get(), buffer, static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw FormatError::in_file(path, "read error");
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  EVP_DigestFinal_ex(context.get(), digest, &length);
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < length; ++i) hex += {kHex[digest[i] >> 4], kHex[digest[i] & 15]};
  return hex;
}

JsonFields::JsonFields(const nlohmann::json& object, std::string path, std::string prefix)
    : object_(object), path_(std::move(path)), prefix_(std::move(prefix)) {}

bool JsonFields::has(const std::string& name) const { return object_.is_object() && object_.contains(name); }

const nlohmann::json& JsonFields::at(const std::string& name) const {
  if (!has(name)) throw error(name, "missing");
  return object_[name];
}

FormatError JsonFields::error(const std::string& name, const std::string& what) const {
  return FormatError::in_file(path_, "field " + prefix_ + (prefix_.empty() ? "" : ".") + name + ": " + what);
}

FormatError JsonFields::wrong_type(const std::string& name, const char* expected, const nlohmann::json& found) const {
  std::string kind = found.type_name();
  if (found.is_number_float() && !std::isfinite(found.get<double>())) kind = "an infinite number";
  return error(name, std::string("expected ") + expected + ", found " + kind);
}

std::string JsonFields::string(const std::string& name) const {
  const nlohmann::json& v = at(name);
  if (!v.is_string()) throw wrong_type(name, "a string", v);
  return v.get<std::string>();
}

double JsonFields::number(const std::string& name) const {
  const nlohmann::json& v = at(name);
  if (!v.is_number() || !std::isfinite(v.get<double>())) throw wrong_type(name, "a finite number", v);
  return v.get<double>();
}

std::uint64_t JsonFields::count(const std::string& name, std::uint64_t max) const {
  const nlohmann::json& v = at(name);
  if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<std::int64_t>() >= 0))
    throw wrong_type(name, "a whole number >= 0", v);
  const auto n = v.get<std::uint64_t>();
  if (n > max) throw error(name, std::to_string(n) + " is more than " + std::to_string(max));
  return n;
}

std::vector<double> JsonFields::numbers(const std::string& name) const {
  const nlohmann::json& v = at(name);
  if (!v.is_array()) throw wrong_type(name, "an array of numbers", v);
  std::vector<double> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_number() || !std::isfinite(v[i].get<double>()))
      throw wrong_type(name + "[" + std::to_string(i) + "]", "a finite number", v[i]);
    out.push_back(v[i].get<double>());
  }
  return out;
}

JsonFields JsonFields::object(const std::string& name) const {
  const nlohmann::json& v = at(name);
  if (!v.is_object()) throw wrong_type(name, "an object", v);
  return JsonFields(v, path_, prefix_ + (prefix_.empty() ? "" : ".") + name);
}

std::vector<JsonFields> JsonFields::objects(const std::string& name) const {
  const nlohmann::json& v = at(name);
  if (!v.is_array()) throw wrong_type(name, "an array of objects", v);
  std::vector<JsonFields> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string element = name + "[" + std::to_string(i) + "]";
    if (!v[i].is_object()) throw wrong_type(element, "an object", v[i]);
    out.emplace_back(v[i], path_, prefix_ + (prefix_.empty() ? "" : ".") + element);
  }
  return out;
}

}  // namespace imd
