#include "sim/simulation_config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include "io/binary_input.hpp"

namespace imd::sim {

NLOHMANN_JSON_SERIALIZE_ENUM(HeadMode, {{HeadMode::point_to_point, "point_to_point"},
                                        {HeadMode::constant_speed, "constant_speed"},
                                        {HeadMode::still, "still"}})

NLOHMANN_JSON_SERIALIZE_ENUM(RigMode, {{RigMode::head, "head"}, {RigMode::gyro, "gyro"}})

namespace {

using nlohmann::json;

// Lists every field once, under its JSON pointer, for both directions of the conversion.
template <typename Config, typename Visitor>
void visit_fields(Config& c, Visitor&& v) {
  v("/preset", c.preset);
  v("/seed", c.seed);
  v("/duration_s", c.duration_s);
  v("/sensor/width", c.width);
  v("/sensor/height", c.height);
  v("/sensor/fov_deg", c.fov_deg);
  v("/render/supersampling", c.supersampling);
  v("/render/threads", c.threads);
  v("/render/max_step_us", c.max_step_us);
  v("/render/max_shift_px", c.max_shift_px);
  v("/scene/wall_distance_m", c.scene.wall_distance);
  v("/scene/posters", c.scene.posters);
  v("/scene/shelf_boxes", c.scene.shelf_boxes);
  v("/scene/table", c.scene.table);
  v("/scene/texture_size", c.scene.texture_size);
  v("/hand/pivot_m", c.hand.pivot);
  v("/hand/box_size_m", c.hand.size);
  v("/hand/box_offset_m", c.hand.offset);
  v("/hand/speed_deg_s", c.hand_motion.speed_deg_s);
  v("/hand/amplitude_deg", c.hand_motion.amplitude_deg);
  v("/hand/pause_min_s", c.hand_motion.pause_min_s);
  v("/hand/pause_max_s", c.hand_motion.pause_max_s);
  v("/ball/enabled", c.ball.enabled);
  v("/ball/radius_m", c.ball.radius_m);
  v("/ball/depth_min_m", c.ball.depth_min_m);
  v("/ball/depth_max_m", c.ball.depth_max_m);
  v("/ball/speed_min_px_s", c.ball.speed_min_px_s);
  v("/ball/speed_max_px_s", c.ball.speed_max_px_s);
  v("/ball/gap_min_s", c.ball.gap_min_s);
  v("/ball/gap_max_s", c.ball.gap_max_s);
  v("/ball/apex_min_deg", c.ball.apex_min_deg);
  v("/ball/apex_max_deg", c.ball.apex_max_deg);
  v("/ball/spin_max_deg_s", c.ball.spin_max_deg_s);
  v("/ball/gravity_m_s2", c.ball.gravity_m_s2);
  v("/slider/enabled", c.slider.enabled);
  v("/slider/position_m", c.slider.position);
  v("/slider/size_m", c.slider.size);
  v("/slider/flow_factor", c.slider.flow_factor);
  v("/slider/range_deg", c.slider.range_deg);
  v("/slider/move_min_s", c.slider.move_min_s);
  v("/slider/move_max_s", c.slider.move_max_s);
  v("/slider/pause_min_s", c.slider.pause_min_s);
  v("/slider/pause_max_s", c.slider.pause_max_s);
  v("/arm/enabled", c.arm.enabled);
  v("/arm/shoulder_m", c.arm.shoulder);
  v("/arm/upper_length_m", c.arm.upper_length_m);
  v("/arm/fore_length_m", c.arm.fore_length_m);
  v("/arm/width_m", c.arm.width_m);
  v("/arm/thickness_m", c.arm.thickness_m);
  v("/arm/shoulder_deg", c.arm.shoulder_deg);
  v("/arm/elbow_deg", c.arm.elbow_deg);
  v("/arm/amplitude_deg", c.arm.amplitude_deg);
  v("/arm/frequency_hz", c.arm.frequency_hz);
  v("/arm/move_min_s", c.arm.move_min_s);
  v("/arm/move_max_s", c.arm.move_max_s);
  v("/arm/pause_min_s", c.arm.pause_min_s);
  v("/arm/pause_max_s", c.arm.pause_max_s);
  v("/pixels/contrast_on", c.pixels.contrast_on);
  v("/pixels/contrast_off", c.pixels.contrast_off);
  v("/pixels/contrast_sigma", c.pixels.contrast_sigma);
  v("/pixels/refractory_us", c.pixels.refractory_us);
  v("/pixels/noise_rate_hz", c.pixels.noise_rate_hz);
  v("/pixels/hot_pixel_fraction", c.pixels.hot_pixel_fraction);
  v("/pixels/hot_rate_min_hz", c.pixels.hot_rate_min_hz);
  v("/pixels/hot_rate_max_hz", c.pixels.hot_rate_max_hz);
  v("/flicker/frequency_hz", c.pixels.flicker.frequency_hz);
  v("/flicker/depth", c.pixels.flicker.depth);
  v("/flicker/x", c.pixels.flicker.x);
  v("/flicker/y", c.pixels.flicker.y);
  v("/flicker/width", c.pixels.flicker.width);
  v("/flicker/height", c.pixels.flicker.height);
  v("/rig/mode", c.rig);
  v("/gyro/max_rate_deg_s", c.gyro.max_rate_deg_s);
  v("/gyro/rate_hz", c.gyro.rate_hz);
  v("/gyro/noise_deg_s", c.gyro.noise_deg_s);
  v("/gyro/bias_max_deg_s", c.gyro.bias_max_deg_s);
  v("/head/mode", c.head_mode);
  v("/head/speed_deg_s", c.head_speed_deg_s);
  v("/head/movement_durations_s", c.movement_durations_s);
  v("/head/fixation_s", c.fixation_s);
  v("/head/pan_range_deg", c.gaze.pan_range);
  v("/head/tilt_range_deg", c.gaze.tilt_range);
  v("/head/neck_share", c.gaze.neck_share);
  v("/head/vergence_deg", c.gaze.vergence);
  v("/encoders/rate_hz", c.encoder_rate_hz);
  v("/encoders/resolution_deg", c.encoder_resolution_deg);
  v("/encoders/noise_deg", c.encoder_noise_deg);
  v("/roi_period_us", c.roi_period_us);
}

json value_to_json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
template <typename T>
json value_to_json(const T& v) {
  return json(v);
}

void value_from_json(const json& j, Eigen::Vector3d& v) {
  const auto a = j.get<std::vector<double>>();
  if (a.size() != 3) throw std::invalid_argument("expected 3 numbers");
  v = {a[0], a[1], a[2]};
}
void value_from_json(const json& j, HeadMode& m) {
  if (!j.is_string() || (j != "point_to_point" && j != "constant_speed" && j != "still"))
    throw std::invalid_argument("expected \"point_to_point\", \"constant_speed\" or \"still\"");
  m = j.get<HeadMode>();
}
void value_from_json(const json& j, RigMode& m) {
  if (!j.is_string() || (j != "head" && j != "gyro")) throw std::invalid_argument("expected \"head\" or \"gyro\"");
  m = j.get<RigMode>();
}
template <typename T>
void value_from_json(const json& j, T& v) {
  v = j.get<T>();
}

}  // namespace

nlohmann::json to_json(const SimulationConfig& config) {
  json j = json::object();
  visit_fields(config, [&](const char* pointer, const auto& value) { j[json::json_pointer(pointer)] = value_to_json(value); });
  if (config.log_offset_us != 0) j["logs"]["offset_us"] = config.log_offset_us;
  return j;
}

SimulationConfig apply_json(SimulationConfig c, const nlohmann::json& j) {
  if (!j.is_object()) throw std::invalid_argument("a simulation config is a JSON object");
  std::set<std::string> known;
  visit_fields(c, [&](const char* pointer, auto& value) {
    known.insert(pointer);
    const json::json_pointer p(pointer);
    if (!j.contains(p)) return;
    try {
      value_from_json(j.at(p), value);
    } catch (const std::exception& e) {
      throw std::invalid_argument(std::string("config ") + pointer + ": " + e.what());
    }
  });
  // Outside visit_fields: to_json writes it only when set (see the header).
  if (j.contains("logs") && j["logs"].contains("offset_us")) {
    const json& offset = j["logs"]["offset_us"];
    // An integer only: a float's conversion could overflow.
    if (!offset.is_number_integer() || (offset.is_number_unsigned() && offset.get<std::uint64_t>() > 3600ULL * 1000000))
      throw std::invalid_argument("config /logs/offset_us: expected whole microseconds within an hour");
    c.log_offset_us = offset.get<std::int64_t>();
  }
  known.insert("/logs/offset_us");
  const json flat = j.flatten();
  for (const auto& [key, value] : flat.items()) {
    bool found = false;
    for (const std::string& k : known) found = found || key == k || key.rfind(k + "/", 0) == 0;
    if (!found) throw std::invalid_argument("config " + key + ": unknown parameter");
  }
  return c;
}

void validate(const SimulationConfig& c) {
  const auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("impossible simulation parameter: ") + what);
  };
  require(c.duration_s > 0 && c.duration_s <= 24 * 3600, "duration_s must be within (0, 86400]");
  require(c.width > 0 && c.width <= 4096 && c.height > 0 && c.height <= 4096, "sensor size must be within 1..4096");
  require(c.fov_deg > 1 && c.fov_deg < 170, "sensor fov_deg must be within (1, 170)");
  require(c.supersampling >= 1 && c.supersampling <= 8, "render supersampling must be within 1..8");
  require(c.threads >= 1 && c.threads <= 64, "render threads must be within 1..64");
  require(c.max_step_us >= 10 && c.max_step_us <= 100000, "render max_step_us must be within 10..100000");
  require(c.max_shift_px > 0 && c.max_shift_px <= 5, "render max_shift_px must be within (0, 5]");
  require(c.scene.texture_size >= 16 && c.scene.texture_size <= 4096, "scene texture_size must be within 16..4096");
  require(c.scene.posters >= 0 && c.scene.shelf_boxes >= 0, "scene counts must not be negative");
  require(c.scene.wall_distance > 0.5, "scene wall_distance_m must exceed 0.5");
  require((c.hand.size.array() > 0).all(), "hand box_size_m must be positive");
  require(c.hand_motion.speed_deg_s >= 0 && c.hand_motion.amplitude_deg > 0 && c.hand_motion.pause_min_s >= 0 &&
              c.hand_motion.pause_max_s >= c.hand_motion.pause_min_s,
          "hand motion: speed >= 0, amplitude > 0, 0 <= pause_min_s <= pause_max_s");
  const BallParameters& b = c.ball;
  require(!b.enabled || (b.radius_m > 0 && b.radius_m <= 0.5 && b.depth_min_m >= 0.2 && b.depth_max_m >= b.depth_min_m &&
                         b.speed_min_px_s > 0 && b.speed_max_px_s >= b.speed_min_px_s && b.speed_max_px_s <= 10000 &&
                         b.gap_min_s >= 0 && b.gap_max_s >= b.gap_min_s && b.gravity_m_s2 > 0 && b.gravity_m_s2 <= 100 &&
                         b.spin_max_deg_s >= 0 && b.apex_min_deg >= -60 && b.apex_max_deg >= b.apex_min_deg && b.apex_max_deg <= 60),
          "ball: radius_m within (0, 0.5], 0.2 <= depth_min_m <= depth_max_m, 0 < speed_min_px_s <= speed_max_px_s <= 10000, "
          "0 <= gap_min_s <= gap_max_s, gravity_m_s2 within (0, 100], spin_max_deg_s >= 0, -60 <= apex_min_deg <= apex_max_deg <= 60");
  const SliderParameters& sl = c.slider;
  require(!sl.enabled || ((sl.size.array() > 0).all() && sl.position.z() > 0.2 && sl.flow_factor >= -5 && sl.flow_factor <= 5 &&
                          sl.flow_factor != 1 && sl.range_deg > 0 && sl.range_deg <= 90 && sl.move_min_s > 0 &&
                          sl.move_max_s >= sl.move_min_s && sl.pause_min_s > 0 && sl.pause_max_s >= sl.pause_min_s),
          "slider: size_m positive, position_m more than 0.2 m ahead, flow_factor within [-5, 5] and not 1, range_deg within "
          "(0, 90], 0 < move_min_s <= move_max_s, 0 < pause_min_s <= pause_max_s");
  const ArmParameters& a = c.arm;
  require(!a.enabled || (a.upper_length_m > 0 && a.fore_length_m > 0 && a.width_m > 0 && a.thickness_m > 0 && a.shoulder.z() > 0.2 &&
                         a.amplitude_deg >= 0 && a.amplitude_deg <= 180 && a.frequency_hz > 0 && a.frequency_hz <= 10 &&
                         a.move_min_s > 0 && a.move_max_s >= a.move_min_s && a.pause_min_s > 0 && a.pause_max_s >= a.pause_min_s),
          "arm: lengths, width and thickness positive, shoulder_m more than 0.2 m ahead, amplitude_deg within [0, 180], "
          "frequency_hz within (0, 10], 0 < move_min_s <= move_max_s, 0 < pause_min_s <= pause_max_s");
  require(c.pixels.contrast_on > 0 && c.pixels.contrast_off > 0 && c.pixels.contrast_sigma >= 0 &&
              c.pixels.refractory_us >= 0 && c.pixels.noise_rate_hz >= 0,
          "pixels: contrasts > 0, sigma, refractory and noise >= 0");
  require(c.pixels.contrast_sigma <= std::min(c.pixels.contrast_on, c.pixels.contrast_off) && c.pixels.noise_rate_hz <= 1000,
          "pixels: contrast_sigma at most the smaller contrast, noise_rate_hz at most 1000");
  require(c.pixels.hot_pixel_fraction >= 0 && c.pixels.hot_pixel_fraction <= 0.1 && c.pixels.hot_rate_min_hz >= 0 &&
              c.pixels.hot_rate_max_hz >= c.pixels.hot_rate_min_hz && c.pixels.hot_rate_max_hz <= 100000,
          "pixels: hot_pixel_fraction within [0, 0.1], 0 <= hot_rate_min_hz <= hot_rate_max_hz <= 100000");
  const FlickerParameters& f = c.pixels.flicker;
  require(f.depth >= 0 && f.depth < 1 && f.frequency_hz > 0 && f.frequency_hz <= 10000,
          "flicker: depth within [0, 1), frequency_hz within (0, 10000]");
  require(f.x >= 0 && f.y >= 0 && f.width >= 0 && f.height >= 0 && f.x + f.width <= c.width && f.y + f.height <= c.height,
          "flicker: the rectangle x, y, width, height must lie on the sensor");
  require(c.head_mode != HeadMode::constant_speed || c.head_speed_deg_s > 0, "head speed_deg_s must be positive");
  require(c.head_mode != HeadMode::point_to_point || !c.movement_durations_s.empty(), "head movement_durations_s is empty");
  for (const double d : c.movement_durations_s) require(d > 0, "head movement_durations_s must be positive");
  require(c.fixation_s >= 0 && c.gaze.pan_range >= 0 && c.gaze.tilt_range >= 0 && c.gaze.neck_share >= 0 && c.gaze.neck_share <= 1,
          "head: fixation and ranges >= 0, neck_share within [0, 1]");
  require(c.encoder_rate_hz > 0 && c.encoder_resolution_deg >= 0 && c.encoder_noise_deg >= 0,
          "encoders: rate > 0, resolution and noise >= 0");
  require(c.roi_period_us >= 100, "roi_period_us must be at least 100");
  require(c.log_offset_us >= -3600LL * 1000000 && c.log_offset_us <= 3600LL * 1000000, "logs offset_us must be within an hour");
  require(c.gyro.max_rate_deg_s >= 0 && c.gyro.max_rate_deg_s <= 1000 && c.gyro.rate_hz >= 10 && c.gyro.rate_hz <= 10000 &&
              c.gyro.noise_deg_s >= 0 && c.gyro.bias_max_deg_s >= 0,
          "gyro: max_rate_deg_s within [0, 1000], rate_hz within [10, 10000], noise and bias >= 0");
}

std::vector<std::string> preset_names() {
  return {"train",       "test-hand-120", "test-hand-130", "test-hand-140", "test-hand-150",
          "test-head-3", "test-head-5",   "test-head-10",  "test-noise",    "test-multi",
          "test-arm",    "train-gyro",    "test-gyro",     "train-hd-640",  "test-hd-640",
          "train-hd-1280", "test-hd-1280"};
}

SimulationConfig resized(SimulationConfig c, int width, int height) {
  if (c.width <= 0 || c.height <= 0 || width <= 0 || height <= 0)  // before the scales divide by them
    throw std::invalid_argument("impossible simulation parameter: sensor size must be within 1..4096");
  const double width_scale = static_cast<double>(width) / c.width, height_scale = static_cast<double>(height) / c.height;
  // fx = (width / 2) / tan(fov / 2): the focal length scales as the width.
  c.ball.speed_min_px_s = c.ball.speed_min_px_s * width / c.width;
  c.ball.speed_max_px_s = c.ball.speed_max_px_s * width / c.width;
  FlickerParameters& f = c.pixels.flicker;
  if (f.width > 0 && f.height > 0) {
    f.x = std::min(static_cast<int>(std::lround(f.x * width_scale)), width - 1);
    f.y = std::min(static_cast<int>(std::lround(f.y * height_scale)), height - 1);
    f.width = std::clamp(static_cast<int>(std::lround(f.width * width_scale)), 1, width - f.x);
    f.height = std::clamp(static_cast<int>(std::lround(f.height * width_scale)), 1, height - f.y);
  }
  c.width = width;
  c.height = height;
  return c;
}

SimulationConfig preset_config(const std::string& name) {
  const auto names = preset_names();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown preset \"" + name + "\" (presets: " + list + ")");
  }
  if (name.rfind("train-hd-", 0) == 0 || name.rfind("test-hd-", 0) == 0) {
    // The room and motions of train and test-hand-130 on Prophesee's VGA (640 x 480) and HD
    // (1280 x 720: Gen4, IMX636) sensors. The event rate grows with the pixel count, and so do the
    // files and the time to simulate them: 10 s and 5 s instead of the paper's 60 s and 20 s.
    const bool vga = name.ends_with("-640"), train = name.rfind("train-", 0) == 0;
    SimulationConfig c = resized(preset_config(train ? "train" : "test-hand-130"), vga ? 640 : 1280, vga ? 480 : 720);
    c.preset = name;
    c.duration_s = vga ? 10 : 5;
    return c;
  }
  SimulationConfig c;
  c.preset = name;
  if (name == "train") {
    // Static scene; gaze targets over a rectangle, several movement durations (the paper's protocol).
    c.duration_s = 60;
    c.head_mode = HeadMode::point_to_point;
    c.hand_motion.speed_deg_s = 0;
    return c;
  }
  const auto number_after = [&](const std::string& prefix) { return std::stod(name.substr(prefix.size())); };
  if (name == "test-noise") {
    // test-hand-130 with a poorer sensor: 2 Hz of background activity per pixel, 0.05 % hot
    // pixels at 100-1000 Hz, and a 24 x 18 px rectangle (upper left) under a 100 Hz lamp (20 % depth).
    c.duration_s = 20;
    c.head_mode = HeadMode::constant_speed;
    c.head_speed_deg_s = 5;
    c.hand_motion.speed_deg_s = 130;
    c.pixels.noise_rate_hz = 2;
    c.pixels.hot_pixel_fraction = 0.0005;
    c.pixels.hot_rate_min_hz = 100;
    c.pixels.hot_rate_max_hz = 1000;
    c.pixels.flicker = {100, 0.2, 24, 20, 24, 18};
    return c;
  }
  if (name == "train-gyro" || name == "test-gyro") {
    // A hand-held camera turning freely at up to 60 °/s, a gyroscope instead of encoders: the
    // room alone (train-gyro) or with the box turning at 130 °/s (test-gyro).
    c.duration_s = 10;
    c.rig = RigMode::gyro;
    c.hand_motion.speed_deg_s = name == "test-gyro" ? 130 : 0;
    return c;
  }
  if (name == "test-arm") {
    // test-hand-130 with a two-link arm waving at the upper right (object 2).
    c.duration_s = 20;
    c.head_mode = HeadMode::constant_speed;
    c.head_speed_deg_s = 5;
    c.hand_motion.speed_deg_s = 130;
    c.arm.enabled = true;
    return c;
  }
  if (name == "test-multi") {
    // Three movers: the box turning at 130 °/s (1), a ball thrown across the view at 400-700 px/s
    // (2), a box sliding with the background's flow at twice its speed (3); the head at 5 °/s.
    c.duration_s = 20;
    c.head_mode = HeadMode::constant_speed;
    c.head_speed_deg_s = 5;
    c.hand_motion.speed_deg_s = 130;
    c.ball.enabled = true;
    c.slider.enabled = true;
    return c;
  }
  if (name.rfind("test-hand-", 0) == 0) {
    // Head moving randomly at one fixed speed, the hand turning the box at N °/s.
    c.duration_s = 20;
    c.head_mode = HeadMode::constant_speed;
    c.head_speed_deg_s = 5;
    c.hand_motion.speed_deg_s = number_after("test-hand-");
  } else {
    // The hand at one fixed speed, the head at N °/s.
    c.duration_s = 20;
    c.head_mode = HeadMode::constant_speed;
    c.head_speed_deg_s = number_after("test-head-");
    c.hand_motion.speed_deg_s = 130;
  }
  return c;
}

SimulationConfig recording_config(const std::string& path) {
  if (std::filesystem::exists(path)) require_regular_file(path);  // a FIFO would block the open
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open (a simulated recording has a meta.json)");
  nlohmann::json meta;
  try {
    meta = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": not JSON: " + e.what());
  }
  if (!meta.is_object() || !meta.contains("config"))
    throw std::runtime_error(path + ": no \"config\" object: not a recording made by imd simulate");
  try {
    SimulationConfig c = apply_json(SimulationConfig{}, meta["config"]);
    validate(c);
    return c;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": config: " + e.what());
  }
}

}  // namespace imd::sim
