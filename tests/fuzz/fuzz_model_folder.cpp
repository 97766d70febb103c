// A model folder's files: the input is cut at its first two NUL bytes into model.json,
// inputs.range and one libsvm model file (the same for all five regressors), and the folder
// loaded. With no NUL the whole input is model.json, so a flow-field model is fuzzed too.

#include <string_view>

#include "egomotion/flow_predictor.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace imd;
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  const std::size_t first = all.find('\0'), second = first == std::string_view::npos ? first : all.find('\0', first + 1);
  const std::string_view json = all.substr(0, first);
  const std::string_view range = first == std::string_view::npos ? "" : all.substr(first + 1, second == std::string_view::npos ? std::string_view::npos : second - first - 1);
  const std::string_view svm = second == std::string_view::npos ? "" : all.substr(second + 1);
  const std::string folder = fuzz::scratch() + "/model";
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  const auto write = [&](const std::string& name, std::string_view bytes) {
    std::ofstream(folder + "/" + name, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  };
  write("model.json", json);
  if (first != std::string_view::npos) write("inputs.range", range);
  if (second != std::string_view::npos)
    for (const char* target : {"mu_vx", "mu_vy", "chol_a", "chol_b", "chol_c"}) write(std::string(target) + ".svm", svm);
  return fuzz::expect_errors([&] { load_flow_predictor(folder); });
}
