// The presets of Prophesee's VGA and HD sensors: the ATIS presets' room and motions seen by more
// pixels (the field of view kept), the parameters in pixels that follow, and the event rate.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <tuple>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/native_format.hpp"
#include "io/recording.hpp"
#include "sim/simulator.hpp"
#include "sim/world.hpp"
#include "test_support.hpp"

namespace imd::sim {
namespace {

TEST(HdPresets, AreTheAtisPresetsOnLargerSensorsAndShorter) {
  const auto names = preset_names();
  for (const auto& [hd, atis, width, height, seconds] :
       {std::tuple{"train-hd-640", "train", 640, 480, 10.0}, std::tuple{"test-hd-640", "test-hand-130", 640, 480, 10.0},
        std::tuple{"train-hd-1280", "train", 1280, 720, 5.0}, std::tuple{"test-hd-1280", "test-hand-130", 1280, 720, 5.0}}) {
    EXPECT_NE(std::find(names.begin(), names.end(), hd), names.end()) << hd;
    const SimulationConfig c = preset_config(hd);
    EXPECT_NO_THROW(validate(c)) << hd;
    // Every other parameter as the ATIS preset's; of those in pixels, the ball's speeds (its
    // ball is off) in the focal length's scale.
    SimulationConfig expected = preset_config(atis);
    expected.preset = hd;
    expected.width = width;
    expected.height = height;
    expected.duration_s = seconds;
    expected.ball.speed_min_px_s = 400.0 * width / 304;
    expected.ball.speed_max_px_s = 700.0 * width / 304;
    EXPECT_EQ(to_json(c), to_json(expected)) << hd;
  }
}

TEST(HdPresets, KeepTheFieldOfViewSoTheBoxGrowsWithTheFocalLength) {
  const World atis(preset_config("test-hand-130")), hd(preset_config("test-hd-1280"));
  // A pinhole of 60° across: fx = (width / 2) / tan(30°).
  EXPECT_NEAR(atis.camera().fx, 152 / std::tan(M_PI / 6), 1e-9);
  EXPECT_NEAR(hd.camera().fx, 640 / std::tan(M_PI / 6), 1e-9);
  const double scale = 1280.0 / 304;
  int compared = 0;
  for (double t = 0.05; t < 5; t += 0.1) {
    const auto a = atis.roi(t), b = hd.roi(t);
    ASSERT_EQ(a.has_value(), b.has_value()) << t;
    if (!a) continue;
    ++compared;
    // Each edge at the same angle from the optical axis: its pixel offset from the principal
    // point times the focal lengths' ratio (each box rounded to whole pixels).
    EXPECT_NEAR(b->x_min - 640, (a->x_min - 152) * scale, scale + 1) << t;
    EXPECT_NEAR(b->x_max - 640, (a->x_max - 152) * scale, scale + 1) << t;
    if (b->y_min > 0 && b->y_max < 719) {  // 16:9 sees less height than 304 x 240: where the box is not cut
      EXPECT_NEAR(b->y_min - 360, (a->y_min - 120) * scale, scale + 1) << t;
      EXPECT_NEAR(b->y_max - 360, (a->y_max - 120) * scale, scale + 1) << t;
    }
  }
  EXPECT_GT(compared, 20);
}

TEST(HdPresets, ResizingScalesTheParametersGivenInPixels) {
  const SimulationConfig multi = resized(preset_config("test-multi"), 1280, 720);
  EXPECT_DOUBLE_EQ(multi.ball.speed_min_px_s, 400 * 1280.0 / 304);
  EXPECT_DOUBLE_EQ(multi.ball.speed_max_px_s, 700 * 1280.0 / 304);
  // test-noise's lamp lights 24 x 18 px at (24, 20) of 304 x 240: the corner keeps its place on
  // the sensor (x by 1280 / 304, y by 720 / 240), the size the focal length's scale (1280 / 304).
  const FlickerParameters hd = resized(preset_config("test-noise"), 1280, 720).pixels.flicker;
  EXPECT_EQ(std::tuple(hd.x, hd.y, hd.width, hd.height), std::tuple(101, 60, 101, 76));
  const SimulationConfig tiny = resized(preset_config("test-noise"), 32, 24);
  EXPECT_EQ(std::tuple(tiny.pixels.flicker.x, tiny.pixels.flicker.y, tiny.pixels.flicker.width, tiny.pixels.flicker.height),
            std::tuple(3, 2, 3, 2));
  EXPECT_NO_THROW(validate(tiny));
  EXPECT_FALSE(resized(preset_config("test-hand-130"), 1280, 720).pixels.flicker.active());
  // imd simulate --geometry resizes so.
  test::TempDir dir;
  const auto r = test::run_command(test::imd_binary() + " simulate --quiet --preset test-noise --duration 0.02 --geometry 1280x720 --out " +
                                   dir.file("rec"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream meta_in(dir.file("rec/meta.json"));
  const nlohmann::json flicker = nlohmann::json::parse(meta_in)["config"]["flicker"];
  EXPECT_EQ(std::tuple(flicker["x"].get<int>(), flicker["y"].get<int>(), flicker["width"].get<int>(), flicker["height"].get<int>()),
            std::tuple(101, 60, 101, 76));
}

TEST(HdPresets, TheEventRateGrowsAsThePixelCount) {
  // The same view at more pixels: each edge longer and faster in pixels by the focal length's
  // ratio, so the events per second grow as its square, the pixel count's ratio at one aspect.
  test::TempDir dir;
  const auto events_of = [&](SimulationConfig c) {
    c.duration_s = 0.1;
    return static_cast<double>(simulate(c, dir.file(c.preset)).events);
  };
  const double atis = events_of(preset_config("test-hand-130")), vga = events_of(preset_config("test-hd-640"));
  const double pixels = (640.0 * 480) / (304.0 * 240);
  EXPECT_GT(vga / atis, 0.75 * pixels) << atis << " and " << vga << " events";
  EXPECT_LT(vga / atis, 1.33 * pixels) << atis << " and " << vga << " events";
}

}  // namespace
}  // namespace imd::sim
