// A model folder's files: the input's first byte says whether the harness reseals model.json
// ('s': its "files" record rewritten to the sizes and checksums of the files as written, so that
// mutations reach the parsers behind the checksums) or leaves it as it is (any other byte: the
// checksum check itself is fuzzed). The rest is cut at NUL bytes into model.json, inputs.range
// and the five libsvm model files, in kTargets' order; a part that is not there is a file that
// is not there. With one part, model.json alone, a flow-field model is fuzzed too.

#include <iterator>
#include <string_view>
#include <vector>

#include "egomotion/egomotion_model.hpp"
#include "egomotion/flow_predictor.hpp"
#include "egomotion/model_folder.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace imd;
  if (size == 0) return 0;
  const bool reseal = data[0] == 's';
  std::string_view rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  std::vector<std::string> names = {"model.json", "inputs.range"};
  for (const char* target : EgoMotionModel::kTargets) names.push_back(std::string(target) + ".svm");
  const std::string folder = fuzz::scratch() + "/model";
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  std::vector<std::string> written;
  for (const std::string& name : names) {
    const std::size_t end = rest.find('\0');
    const std::string_view part = rest.substr(0, end);
    std::ofstream(folder + "/" + name, std::ios::binary).write(part.data(), static_cast<std::streamsize>(part.size()));
    if (name != "model.json") written.push_back(name);
    if (end == std::string_view::npos) break;
    rest.remove_prefix(end + 1);
  }
  if (reseal) {
    std::ifstream in(folder + "/model.json", std::ios::binary);
    nlohmann::json j = nlohmann::json::parse(std::string(std::istreambuf_iterator<char>(in), {}), nullptr, false);
    if (j.is_object()) {
      j["files"] = model_file_records(folder, written);
      std::ofstream(folder + "/model.json", std::ios::binary | std::ios::trunc) << j.dump();
    }
  }
  return fuzz::expect_errors([&] { load_flow_predictor(folder); });
}
