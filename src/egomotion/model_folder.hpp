#pragma once
// A model folder's plumbing, whatever the kind: written whole under a temporary name and
// renamed over any old one, so no half-written model is ever left under the final name; and
// its model.json read and checked for the format's name.

#include <functional>
#include <string>

#include <nlohmann/json.hpp>

namespace imd {

// write(temporary) writes the files into the temporary folder; then it becomes `folder`.
void write_model_folder(const std::string& folder, const std::function<void(const std::string& temporary)>& write);
// model.json of `folder`, checked to be an imd ego-motion model; throws naming the file.
nlohmann::json read_model_json(const std::string& folder);

}  // namespace imd
