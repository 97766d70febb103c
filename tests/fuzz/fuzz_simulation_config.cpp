// A simulation's parameters as `imd simulate --config` reads them (and meta.json records them):
// the input parsed as JSON and applied over a preset.

#include <nlohmann/json.hpp>

#include "fuzz_input.hpp"
#include "sim/simulation_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace imd;
  return fuzz::expect_errors([&] {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(data, data + size);
    } catch (const nlohmann::json::exception&) {
      return;  // not JSON: --config says so
    }
    sim::SimulationConfig c = sim::apply_json(sim::preset_config("train"), j);
    sim::validate(c);
  });
}
