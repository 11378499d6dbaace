#include "entropy_explorer/core/slam2d/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "entropy_explorer/core/slam2d/se2.h"

namespace entropy_explorer::slam2d {
namespace {

namespace fs = std::filesystem;

constexpr double kDeg = 180.0 / M_PI;

class TrajectoryFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/ee_trajectory_XXXXXX";
    const char* made = mkdtemp(pattern);
    ASSERT_NE(made, nullptr);
    dir_ = made;
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }

  static std::string ReadAll(const std::string& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

  // ReadTum's error for `text`, or "" when it reads.
  std::string TumError(const std::string& text) const {
    std::vector<StampedPose2> poses;
    std::string error;
    const std::string path = Write("bad.tum", text);
    return ReadTum(path, &poses, &error) ? "" : error;
  }

  std::string RelationsError(const std::string& text) const {
    std::vector<Relation> relations;
    std::string error;
    const std::string path = Write("bad.relations", text);
    return ReadRelations(path, &relations, &error) ? "" : error;
  }

  fs::path dir_;
};

// ---- TUM ------------------------------------------------------------------------------------

TEST_F(TrajectoryFiles, TumLineLayout) {
  const std::string path = (dir_ / "one.tum").string();
  std::string error;
  ASSERT_TRUE(WriteTum(path, {{1100000000.123456, Pose2{1.5, -2.25, M_PI / 2}}}, &error)) << error;
  EXPECT_EQ(ReadAll(path),
            "1100000000.123456 1.500000000 -2.250000000 0 0 0 0.707106781 0.707106781\n");
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

TEST_F(TrajectoryFiles, TumRoundTripKeepsMicrosecondsAndYawNearPi) {
  const double base = 1.1e9;
  const std::vector<StampedPose2> written = {
      {base + 0.000001, Pose2{0.0, 0.0, 0.0}},
      {base + 0.000002, Pose2{12.3456789, -0.000001, 1.0}},
      {base + 0.5, Pose2{-7.25, 3.5, -2.5}},
      {base + 1.999999, Pose2{1.0, 2.0, M_PI - 1e-7}},
      {base + 2.0, Pose2{1.0, 2.0, -M_PI + 1e-7}},
      {base + 2.000001, Pose2{1.0, 2.0, -M_PI}},
      {base + 3.0, Pose2{1.0, 2.0, 3.0 * M_PI / 4}},
  };
  const std::string path = (dir_ / "round.tum").string();
  std::string error;
  ASSERT_TRUE(WriteTum(path, written, &error)) << error;
  std::vector<StampedPose2> read;
  ASSERT_TRUE(ReadTum(path, &read, &error)) << error;
  ASSERT_EQ(read.size(), written.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    SCOPED_TRACE(i);
    // Whole microseconds survive exactly: the nearest double of the 6-decimal text is the
    // original double (its rounding error at 1.1e9 s is 1.2e-7 s, below half a microsecond).
    EXPECT_EQ(read[i].stamp_s, written[i].stamp_s);
    EXPECT_NEAR(read[i].pose.x, written[i].pose.x, 1e-9);
    EXPECT_NEAR(read[i].pose.y, written[i].pose.y, 1e-9);
    EXPECT_NEAR(NormalizeAngle(read[i].pose.yaw - written[i].pose.yaw), 0.0, 1e-8);
    EXPECT_GE(read[i].pose.yaw, -M_PI);
    EXPECT_LT(read[i].pose.yaw, M_PI);
  }
  // Near +-pi the sign is kept (no flip to the other side of the cut beyond 1e-8).
  EXPECT_GT(read[3].pose.yaw, 3.0);
  EXPECT_LT(read[4].pose.yaw, -3.0);
}

TEST_F(TrajectoryFiles, ReadTumProjectsTheQuaternionOntoThePlane) {
  // Yaw 0.5 then roll 0.1 (q = qz(0.5) * qx(0.1)), scaled by 2: the heading is still 0.5.
  const double cy = std::cos(0.25), sy = std::sin(0.25), cr = std::cos(0.05), sr = std::sin(0.05);
  std::ostringstream text;
  text.precision(17);
  text << "# stamp x y z qx qy qz qw\n\n"
       << "5.0 1 2 0.7 " << 2 * cy * sr << " " << 2 * sy * sr << " " << 2 * sy * cr << " "
       << 2 * cy * cr << "\n";
  std::vector<StampedPose2> poses;
  std::string error;
  ASSERT_TRUE(ReadTum(Write("tilted.tum", text.str()), &poses, &error)) << error;
  ASSERT_EQ(poses.size(), 1u);
  EXPECT_DOUBLE_EQ(poses[0].stamp_s, 5.0);
  EXPECT_DOUBLE_EQ(poses[0].pose.x, 1.0);
  EXPECT_DOUBLE_EQ(poses[0].pose.y, 2.0);
  EXPECT_NEAR(poses[0].pose.yaw, 0.5, 1e-12);
}

TEST_F(TrajectoryFiles, ReadTumNamesTheBadLine) {
  const std::string good = "# header\n\n1 0 0 0 0 0 0 1\n";  // the bad line is line 4
  const auto expect = [&](const std::string& bad_line, const std::string& what) {
    const std::string error = TumError(good + bad_line + "\n");
    EXPECT_NE(error.find("bad.tum:4: "), std::string::npos) << error;
    EXPECT_NE(error.find(what), std::string::npos) << error;
  };
  expect("2 0 0 0 0 0 1", "expected 8 fields (stamp x y z qx qy qz qw), got 7");
  expect("2 0 0 0 0 0 0 1 9", "got 9");
  expect("2 0 abc 0 0 0 0 1", "field 3 (y) is not a number: 'abc'");
  expect("2 0 0 0 0 0 0 1.0x", "field 8 (qw) is not a number: '1.0x'");
  expect("2 nan 0 0 0 0 0 1", "field 2 (x) is not finite: 'nan'");
  expect("inf 0 0 0 0 0 0 1", "field 1 (stamp) is not finite: 'inf'");
  expect("2 0 0 0 0 0 0 0", "quaternion (qx qy qz qw) is zero");
  expect("0.5 0 0 0 0 0 0 1", "stamp 0.500000 is before the previous pose's 1.000000");
  EXPECT_EQ(TumError(good + "1 0 0 0 0 0 0 1\n"), "") << "equal stamps are in order";
}

TEST_F(TrajectoryFiles, ReadTumMissingFileOrDirectory) {
  std::vector<StampedPose2> poses;
  std::string error;
  const std::string missing = (dir_ / "missing.tum").string();
  EXPECT_FALSE(ReadTum(missing, &poses, &error));
  EXPECT_NE(error.find(missing + ": cannot open"), std::string::npos) << error;
  EXPECT_FALSE(ReadTum(dir_.string(), &poses, &error));
  EXPECT_NE(error.find("is a directory"), std::string::npos) << error;
}

TEST_F(TrajectoryFiles, WriteTumUnwritablePathOrNonFinitePose) {
  std::string error;
  const std::string unwritable = (dir_ / "no_such_dir" / "out.tum").string();
  EXPECT_FALSE(WriteTum(unwritable, {{1.0, Pose2{}}}, &error));
  EXPECT_NE(error.find("no_such_dir/out.tum"), std::string::npos) << error;
  EXPECT_FALSE(WriteTum("", {{1.0, Pose2{}}}, &error));
  EXPECT_NE(error, "");

  const std::string path = (dir_ / "nan.tum").string();
  EXPECT_FALSE(WriteTum(path, {{1.0, Pose2{}}, {2.0, Pose2{0.0, NAN, 0.0}}}, &error));
  EXPECT_NE(error.find(path + ": pose at index 1 (stamp 2.000000) is not finite"),
            std::string::npos)
      << error;
  EXPECT_FALSE(fs::exists(path));
}

// ---- Relations file ------------------------------------------------------------------------

TEST_F(TrajectoryFiles, ReadRelationsReadsThePlanarPart) {
  std::vector<Relation> relations;
  std::string error;
  // The second line is one of intel.relations' six with time2 < time1 (the robot backing up).
  const std::string path = Write("r.relations",
                                 "976052905.167303 976052911.885496 -0.056990 -0.128430 0.000000 "
                                 "0.000000 0.000000 -1.682210\n"
                                 "# comment\n"
                                 "976054947.745480 976054947.433811 0.337090 0.000960 0.0 0.0 0.0 "
                                 "0.048090\n"
                                 "1 2 0 0 0.3 0.1 0.2 4.0\n");
  ASSERT_TRUE(ReadRelations(path, &relations, &error)) << error;
  ASSERT_EQ(relations.size(), 3u);
  EXPECT_DOUBLE_EQ(relations[0].t1_s, 976052905.167303);
  EXPECT_DOUBLE_EQ(relations[0].t2_s, 976052911.885496);
  EXPECT_DOUBLE_EQ(relations[0].delta.x, -0.056990);
  EXPECT_DOUBLE_EQ(relations[0].delta.y, -0.128430);
  EXPECT_DOUBLE_EQ(relations[0].delta.yaw, -1.682210);
  EXPECT_GT(relations[1].t1_s, relations[1].t2_s);
  EXPECT_NEAR(relations[2].delta.yaw, 4.0 - 2 * M_PI, 1e-12);  // wrapped into [-pi, pi)
}

TEST_F(TrajectoryFiles, ReadRelationsNamesTheBadLine) {
  const std::string good = "1 2 0 0 0 0 0 0\n\n";  // the bad line is line 3
  const auto expect = [&](const std::string& bad_line, const std::string& what) {
    const std::string error = RelationsError(good + bad_line + "\n");
    EXPECT_NE(error.find("bad.relations:3: "), std::string::npos) << error;
    EXPECT_NE(error.find(what), std::string::npos) << error;
  };
  expect("1 2 0 0 0 0 0", "expected 8 fields (time1 time2 x y z roll pitch yaw), got 7");
  expect("1 2 0 0 0 0 0 0 0", "got 9");
  expect("1 2 0 0 0 0 0 x", "field 8 (yaw) is not a number: 'x'");
  expect("1 2 0 0 0 0 0 ,5", "field 8 (yaw) is not a number: ',5'");
  expect("1 2 NaN 0 0 0 0 0", "field 3 (x) is not finite: 'NaN'");
  expect("1 -inf 0 0 0 0 0 0", "field 2 (time2) is not finite: '-inf'");
  expect("1 2 0 0 0 1e999 0 0", "field 6 (roll) is not finite: '1e999'");
}

TEST_F(TrajectoryFiles, ReadRelationsMissingFile) {
  std::vector<Relation> relations;
  std::string error;
  const std::string missing = (dir_ / "missing.relations").string();
  EXPECT_FALSE(ReadRelations(missing, &relations, &error));
  EXPECT_NE(error.find(missing + ": cannot open"), std::string::npos) << error;
}

// ---- Nearest pose and the metric ------------------------------------------------------------

TEST(NearestPose, PicksTheNearerNeighbourWithinMaxDt) {
  const std::vector<StampedPose2> t = {
      {10.0, Pose2{0, 0, 0}}, {11.0, Pose2{1, 0, 0}}, {11.5, Pose2{2, 0, 0}}};
  EXPECT_EQ(NearestPose(t, 10.0, 0.0), &t[0]);
  EXPECT_EQ(NearestPose(t, 11.25, 0.25), &t[1]);  // a tie: the earlier one
  EXPECT_EQ(NearestPose(t, 10.5, 0.25), nullptr);
  EXPECT_EQ(NearestPose(t, 11.3, 0.25), &t[2]);
  EXPECT_EQ(NearestPose(t, 11.2, 0.25), &t[1]);
  EXPECT_EQ(NearestPose(t, 9.75, 0.25), &t[0]);  // before the first, exactly max_dt away
  EXPECT_EQ(NearestPose(t, 9.74, 0.25), nullptr);
  EXPECT_EQ(NearestPose(t, 11.75, 0.25), &t[2]);  // after the last
  EXPECT_EQ(NearestPose(t, 11.76, 0.25), nullptr);
  EXPECT_EQ(NearestPose({}, 10.0, 1.0), nullptr);
}

TEST(RelativePoseError, TranslationIsTheDifferenceOfTranslationsAndRotationWraps) {
  // Reference 1 m ahead turned by +179 deg; the estimate 0.3 m to its side, turned -179 deg:
  // 2 deg apart across the cut, not 358.
  const Pose2 reference{1.0, 0.0, 179.0 / kDeg};
  const Pose2 estimated{1.0, 0.3, -179.0 / kDeg};
  const RelationError e = RelativePoseError(reference, estimated);
  EXPECT_NEAR(e.trans_m, 0.3, 1e-12);
  EXPECT_NEAR(e.rot_rad * kDeg, 2.0, 1e-9);
  const RelationError zero = RelativePoseError(estimated, estimated);
  EXPECT_NEAR(zero.trans_m, 0.0, 1e-12);
  EXPECT_NEAR(zero.rot_rad, 0.0, 1e-12);
}

// Three poses 1 s apart: (0,0,0), (1,0,90 deg), (1,1,180 deg). The relative poses are
// 10->11 (1, 0, 90 deg), 11->12 (1, 0, 90 deg) (the step (0, 1) seen along +y) and
// 10->12 (1, 1, 180 deg).
std::vector<StampedPose2> ThreePoses() {
  return {{10.0, Pose2{0, 0, 0}}, {11.0, Pose2{1, 0, M_PI / 2}}, {12.0, Pose2{1, 1, M_PI}}};
}

TEST(EvaluateRelations, KnownErrorsByHand) {
  const std::vector<Relation> relations = {
      {10.0, 11.0, Pose2{1.0, 0.0, M_PI / 2}},        // exact: 0 m, 0 deg
      {11.0, 12.0, Pose2{1.0, 0.3, M_PI / 2 - 0.1}},  // 0.3 m, 0.1 rad
      {10.0, 12.0, Pose2{1.0, 1.0, M_PI - 0.05}},     // 0 m, 0.05 rad across the cut
      {10.0, 20.0, Pose2{}},                          // no pose near t2: skipped
      {5.0, 11.0, Pose2{}},                           // no pose near t1: skipped
  };
  const RelationsErrorReport r = EvaluateRelations(ThreePoses(), relations, 0.1);
  EXPECT_EQ(r.matched, 3u);
  EXPECT_EQ(r.skipped, 2u);
  // Translational errors 0, 0.3, 0: mean 0.1, population std sqrt((0.01 + 0.04 + 0.01) / 3)
  // = sqrt(0.02) (the sample std would be sqrt(0.03)).
  EXPECT_NEAR(r.trans_mean_m, 0.1, 1e-12);
  EXPECT_NEAR(r.trans_std_m, std::sqrt(0.02), 1e-12);
  EXPECT_NEAR(r.trans_max_m, 0.3, 1e-12);
  // Rotational errors 0, 0.1, 0.05 rad: mean 0.05 rad, population std 0.05 sqrt(2/3) rad.
  EXPECT_NEAR(r.rot_mean_deg, 0.05 * kDeg, 1e-9);
  EXPECT_NEAR(r.rot_std_deg, 0.05 * std::sqrt(2.0 / 3.0) * kDeg, 1e-9);
  EXPECT_NEAR(r.rot_max_deg, 0.1 * kDeg, 1e-9);
}

TEST(EvaluateRelations, TimesMatchTheNearestPoseWithinMaxDt) {
  // 10.06 and 11.96 are nearest 10 and 12; with max_dt 0.05 both are too far.
  const std::vector<Relation> relations = {{10.06, 11.96, Pose2{1.0, 1.0, M_PI}}};
  const RelationsErrorReport near = EvaluateRelations(ThreePoses(), relations, 0.1);
  EXPECT_EQ(near.matched, 1u);
  EXPECT_NEAR(near.trans_max_m, 0.0, 1e-12);
  EXPECT_NEAR(near.rot_max_deg, 0.0, 1e-9);
  const RelationsErrorReport strict = EvaluateRelations(ThreePoses(), relations, 0.05);
  EXPECT_EQ(strict.matched, 0u);
  EXPECT_EQ(strict.skipped, 1u);
  EXPECT_EQ(strict.trans_mean_m, 0.0);
}

TEST(EvaluateRelations, ReversedRelationAndUnsortedTrajectory) {
  // time2 < time1: the pose at 10 in the frame of the pose at 11, inv((1, 0, 90 deg)) =
  // (0, 1, -90 deg); off by 0.2 m in x.
  const std::vector<Relation> relations = {{11.0, 10.0, Pose2{0.2, 1.0, -M_PI / 2}}};
  std::vector<StampedPose2> shuffled = ThreePoses();
  std::swap(shuffled[0], shuffled[2]);
  for (const auto& trajectory : {ThreePoses(), shuffled}) {
    const RelationsErrorReport r = EvaluateRelations(trajectory, relations);
    EXPECT_EQ(r.matched, 1u);
    EXPECT_NEAR(r.trans_mean_m, 0.2, 1e-12);
    EXPECT_NEAR(r.rot_mean_deg, 0.0, 1e-9);
    EXPECT_EQ(r.trans_std_m, 0.0);
  }
}

TEST(EvaluateRelations, EmptyInputsMatchNothing) {
  const RelationsErrorReport none = EvaluateRelations({}, {{1.0, 2.0, Pose2{}}});
  EXPECT_EQ(none.matched, 0u);
  EXPECT_EQ(none.skipped, 1u);
  const RelationsErrorReport no_relations = EvaluateRelations(ThreePoses(), {});
  EXPECT_EQ(no_relations.matched, 0u);
  EXPECT_EQ(no_relations.skipped, 0u);
}

}  // namespace
}  // namespace entropy_explorer::slam2d
