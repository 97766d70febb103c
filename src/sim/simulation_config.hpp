#pragma once
// Every parameter of a simulation, the presets that reproduce the paper's protocol, and their
// JSON form (meta.json records it; `imd simulate --config FILE` reads it).

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/event_generator.hpp"
#include "sim/scene.hpp"
#include "sim/trajectories.hpp"

namespace imd::sim {

// How the head moves: minimum-jerk gaze shifts between targets (train), a constant-speed sweep
// (the tests), or not at all.
enum class HeadMode { point_to_point, constant_speed, still };

// What carries the camera: the iCub-like head (joints.txt) or a freely turning hand-held rig
// with a gyroscope (imu.txt).
enum class RigMode { head, gyro };

// Everything a simulated recording depends on: with the same config, the same bytes.
struct SimulationConfig {
  std::string preset = "custom";  // the preset it started from
  std::uint64_t seed = 1;         // of every random draw
  double duration_s = 10;         // simulated seconds

  int width = 304;  // the iCub's ATIS
  int height = 240;               // pixels
  double fov_deg = 60;            // horizontal field of view

  int supersampling = 2;        // samples per pixel side
  int threads = 2;              // rendering threads
  double max_step_us = 20000;   // longest time between two rendered frames
  double max_shift_px = 0.5;    // no edge moves further than this between frames

  SceneParameters scene;                // the room
  HandObject hand{{0.0, 0.04, 0.4}};  // the box 6 cm below the eyes, 40 cm ahead
  PixelParameters pixels;               // how a pixel fires

  RigMode rig = RigMode::head;            // what carries the camera
  GyroRigParameters gyro;                // the gyro rig's motion and gyroscope
  HeadMode head_mode = HeadMode::constant_speed;  // how the head moves
  double head_speed_deg_s = 5;            // constant_speed
  std::vector<double> movement_durations_s = {0.5, 1.0, 1.5, 2.0};  // point_to_point
  double fixation_s = 0.3;                // point_to_point
  GazeTargets gaze;                     // point_to_point's targets
  HandMotion hand_motion;               // how the hand turns the box
  BallParameters ball;                  // a ball thrown across the view (object 2 when enabled)
  SliderParameters slider;              // a box sliding with the background's flow (numbered after the ball)
  ArmParameters arm;                    // a two-link arm waving (numbered after the slider)

  double encoder_rate_hz = 100;         // joints.txt's sample rate
  double encoder_resolution_deg = 0.01;   // quantisation step
  double encoder_noise_deg = 0.005;       // standard deviation
  double roi_period_us = 10000;         // roi.txt's period
  // The motion log's clock against the events': joints.txt and imu.txt are written with every
  // time this much early (log time + log_offset_us = event time, what `imd align` finds and
  // --time-offset undoes). meta.json holds it as logs/offset_us only when it is not 0, so that
  // recordings made without it keep their bytes.
  std::int64_t log_offset_us = 0;
};

// "train", "test-hand-120" ... "test-hand-150", "test-head-3", "test-head-5", "test-head-10",
// "test-noise", "test-multi", "test-arm", "train-gyro", "test-gyro", and "train-hd-640",
// "test-hd-640", "train-hd-1280", "test-hd-1280" (train and test-hand-130 on Prophesee's VGA and
// HD sensors, shorter).
SimulationConfig preset_config(const std::string& name);
std::vector<std::string> preset_names();  // as preset_config takes them

// The same scene and motions seen by a sensor of width x height pixels: the horizontal field of
// view kept, so the focal length in pixels, every object's size and image speed in pixels, and
// the event rate (about the pixel count) grow with the width. Parameters given in pixels follow:
// the ball's image speeds scale with the focal length, the flickering rectangle keeps its place
// on the sensor (its corner scaled with the width and the height) and its size in the focal
// length's scale, cut to the sensor. Throws std::invalid_argument for a size below 1.
SimulationConfig resized(SimulationConfig config, int width, int height);

// Every parameter, as meta.json and --config hold them.
nlohmann::json to_json(const SimulationConfig& config);
// Starts from `base` and applies the keys of `j`; an unknown key or a bad value throws
// std::invalid_argument naming it.
SimulationConfig apply_json(SimulationConfig base, const nlohmann::json& j);
// Throws std::invalid_argument naming the first impossible parameter.
void validate(const SimulationConfig& config);
// The config that made a simulated recording, from its meta.json; throws std::runtime_error
// naming the file when it is missing, not JSON, or not from the simulator.
SimulationConfig recording_config(const std::string& meta_json_path);

}  // namespace imd::sim
