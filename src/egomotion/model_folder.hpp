#pragma once
// A model folder's plumbing, whatever the kind: written whole under a temporary name and
// renamed over any old one, so no half-written model is ever left under the final name; its
// model.json read and checked for the format's name, version and kind, each field read as the
// type it must be; and its other files checked against the sizes and SHA-256 checksums that
// model.json's "files" records for them, so a file cut, damaged or swapped with another is
// refused by name before any of it is parsed.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/format_error.hpp"

namespace imd {

// write(temporary) writes the files into the temporary folder; then it becomes `folder`.
void write_model_folder(const std::string& folder, const std::function<void(const std::string& temporary)>& write);

// model.json of `folder`: JSON, "format" "imd ego-motion model", "version" 1 and a string
// "kind"; throws FormatError naming the file and what is wrong.
nlohmann::json read_model_json(const std::string& folder);

// The "files" record of model.json for `names` (files of `folder`): each one's size in bytes and
// SHA-256 as lowercase hex, {"NAME": {"bytes": N, "sha256": "..."}}.
nlohmann::json model_file_records(const std::string& folder, const std::vector<std::string>& names);

// Checks that model.json's "files" lists exactly `names` (the files of the model's kind besides
// model.json), that the folder holds nothing else, and that each file has the size and checksum
// recorded; throws FormatError naming the file. A model.json without "files" is refused when
// `required` (a model written before checksums were recorded: retrain it), else accepted
// unchecked (a kind whose one file is model.json, whose every field is checked as it is read).
void verify_model_files(const std::string& folder, const nlohmann::json& model_json, const std::vector<std::string>& names,
                        bool required);

// SHA-256 of a file's bytes as lowercase hex, as sha256sum prints it; throws naming the file.
std::string file_sha256(const std::string& path);

// One JSON object's fields, each read as the type it must be: a field that is missing or of
// another type throws FormatError "PATH: field NAME: expected a string, found null", NAME the
// field's full name ("targets[2].gamma").
class JsonFields {
 public:
  // `object` must outlive this; `prefix` is the object's own name in the file ("" at the top).
  JsonFields(const nlohmann::json& object, std::string path, std::string prefix = "");

  bool has(const std::string& name) const;                  // present, whatever its type
  std::string string(const std::string& name) const;        // a string
  double number(const std::string& name) const;             // a finite number
  std::uint64_t count(const std::string& name, std::uint64_t max) const;  // a whole number within 0..max
  std::vector<double> numbers(const std::string& name) const;  // an array of finite numbers
  JsonFields object(const std::string& name) const;          // an object
  std::vector<JsonFields> objects(const std::string& name) const;  // an array of objects
  const nlohmann::json& json() const { return object_; }     // the object itself
  // "PATH: field NAME: WHAT", for a field of the right type whose value is wrong.
  FormatError error(const std::string& name, const std::string& what) const;
  const std::string& path() const { return path_; }  // the file

 private:
  const nlohmann::json& at(const std::string& name) const;  // the field, or FormatError "missing"
  FormatError wrong_type(const std::string& name, const char* expected, const nlohmann::json& found) const;
  const nlohmann::json& object_;
  std::string path_, prefix_;
};

}  // namespace imd
