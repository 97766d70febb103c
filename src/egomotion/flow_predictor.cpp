#include "egomotion/flow_predictor.hpp"

#include <stdexcept>

#include "egomotion/egomotion_model.hpp"
#include "egomotion/flow_field_model.hpp"
#include "egomotion/model_folder.hpp"

namespace imd {

std::unique_ptr<FlowPredictor> load_flow_predictor(const std::string& folder) {
  const nlohmann::json j = read_model_json(folder);
  const std::string kind = j["kind"].get<std::string>();  // read_model_json checked it is a string
  if (kind == "svr" || kind == "svr-position") return std::make_unique<EgoMotionModel>(EgoMotionModel::load(folder));
  if (kind == "flow-field") return std::make_unique<FlowFieldModel>(FlowFieldModel::load(folder));
  throw JsonFields(j, folder + "/model.json").error("kind", "unknown model kind \"" + kind + "\" (expected svr, svr-position or flow-field)");
}

}  // namespace imd
