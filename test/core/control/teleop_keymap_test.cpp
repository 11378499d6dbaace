#include "entropy_explorer/core/control/teleop_keymap.h"

#include <gtest/gtest.h>

#include <cmath>

namespace entropy_explorer::control {
namespace {

TEST(TeleopKeymap, DecodesLettersAndArrowEscapes) {
  EXPECT_EQ(TeleopKeymap::Decode("w"), TeleopKey::kUp);
  EXPECT_EQ(TeleopKeymap::Decode("\x1b[A"), TeleopKey::kUp);
  EXPECT_EQ(TeleopKeymap::Decode("\x1b[B"), TeleopKey::kDown);
  EXPECT_EQ(TeleopKeymap::Decode("\x1b[C"), TeleopKey::kRight);
  EXPECT_EQ(TeleopKeymap::Decode("\x1b[D"), TeleopKey::kLeft);
  EXPECT_EQ(TeleopKeymap::Decode("e"), TeleopKey::kUpRight);
  EXPECT_EQ(TeleopKeymap::Decode(" "), TeleopKey::kStop);
  EXPECT_EQ(TeleopKeymap::Decode("+"), TeleopKey::kFaster);
  EXPECT_EQ(TeleopKeymap::Decode("\x03"), TeleopKey::kQuit);
  EXPECT_EQ(TeleopKeymap::Decode("p"), TeleopKey::kUnknown);
  EXPECT_EQ(TeleopKeymap::Decode(""), TeleopKey::kNone);
}

TEST(TeleopKeymap, DirectionTimesSpeedUntilTheKeyTimesOut) {
  TeleopConfig c;
  c.speed_mps = 0.5;
  c.key_timeout_s = 0.6;
  TeleopKeymap keys(c);
  keys.Press(TeleopKey::kRight, 10.0);
  EXPECT_TRUE(keys.Command(10.5).isApprox(Vec2(0.5, 0.0)));
  EXPECT_TRUE(keys.Command(10.7).isZero()) << "released key must stop the robot";
  keys.Press(TeleopKey::kUpLeft, 11.0);
  const Vec2 u = keys.Command(11.0);
  EXPECT_NEAR(u.norm(), 0.5, 1e-12) << "diagonals keep the speed";
  EXPECT_LT(u.x(), 0.0);
  EXPECT_GT(u.y(), 0.0);
  keys.Press(TeleopKey::kStop, 11.1);
  EXPECT_TRUE(keys.Command(11.1).isZero());
}

TEST(TeleopKeymap, SpeedKeysAreBoundedAndKeepTheMotion) {
  TeleopConfig c;
  c.speed_mps = 0.9;
  c.max_speed_mps = 1.0;
  TeleopKeymap keys(c);
  keys.Press(TeleopKey::kUp, 0.0);
  for (int i = 0; i < 10; ++i) keys.Press(TeleopKey::kFaster, 0.0);
  EXPECT_DOUBLE_EQ(keys.speed_mps(), 1.0);
  EXPECT_TRUE(keys.Command(0.1).isApprox(Vec2(0.0, 1.0)));
  keys.Press(TeleopKey::kSlower, 0.2);
  EXPECT_NEAR(keys.speed_mps(), 1.0 / 1.1, 1e-12);
}

TEST(TeleopKeymap, QuitStops) {
  TeleopKeymap keys(TeleopConfig{});
  keys.Press(TeleopKey::kUp, 0.0);
  keys.Press(TeleopKey::kQuit, 0.1);
  EXPECT_TRUE(keys.quit());
  EXPECT_TRUE(keys.Command(0.1).isZero());
}

TEST(TeleopConfig, BadValuesAreNamed) {
  TeleopConfig c;
  c.speed_mps = 2.0;
  c.max_speed_mps = 1.0;
  c.speed_step = 1.0;
  c.key_timeout_s = -1.0;
  const auto e = c.Validate();
  ASSERT_EQ(e.size(), 3u);
  EXPECT_NE(e[0].find("speed_mps"), std::string::npos);
  EXPECT_NE(e[1].find("speed_step"), std::string::npos);
  EXPECT_NE(e[2].find("key_timeout_s"), std::string::npos);
  EXPECT_THROW(TeleopKeymap{c}, std::invalid_argument);
}

}  // namespace
}  // namespace entropy_explorer::control
