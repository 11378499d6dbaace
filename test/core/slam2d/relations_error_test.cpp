#include "entropy_explorer/core/slam2d/relations_error.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace entropy_explorer::slam2d {
namespace {

namespace fs = std::filesystem;

// The trajectory of trajectory_test's hand-worked case: (0,0,0), (1,0,90 deg), (1,1,180 deg) at
// 10, 11, 12 s; against it the relations below give errors 0, 0.3, 0 m and 0, 0.1, 0.05 rad.
constexpr const char* kTrajectory =
    "10.0 0 0 0 0 0 0 1\n"
    "11.0 1 0 0 0 0 0.7071067811865476 0.7071067811865476\n"
    "12.0 1 1 0 0 0 1 0\n";
constexpr const char* kRelations =
    "10.0 11.0 1 0 0 0 0 1.5707963267948966\n"
    "11.0 12.0 1 0.3 0 0 0 1.4707963267948966\n"
    "10.0 12.0 1 1 0 0 0 3.0915926535897931\n"
    "10.0 20.0 0 0 0 0 0 0\n";

class RelationsErrorTool : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/ee_relations_error_XXXXXX";
    const char* made = mkdtemp(pattern);
    ASSERT_NE(made, nullptr);
    dir_ = made;
    traj_ = Write("traj.tum", kTrajectory);
    rel_ = Write("intel.relations", kRelations);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }

  int Run(const std::vector<std::string>& args) {
    out_.str("");
    err_.str("");
    return RunRelationsError(args, out_, err_);
  }

  fs::path dir_;
  std::string traj_, rel_;
  std::ostringstream out_, err_;
};

TEST_F(RelationsErrorTool, PrintsTheReport) {
  ASSERT_EQ(Run({traj_, rel_}), 0) << err_.str();
  EXPECT_EQ(err_.str(), "");
  const std::string out = out_.str();
  EXPECT_NE(out.find("relations: 3 matched, 1 skipped (no pose within 0.1 s)"), std::string::npos)
      << out;
  EXPECT_NE(out.find("translational error: 0.1000 +- 0.1414 m (max 0.3000 m)"), std::string::npos)
      << out;
  EXPECT_NE(out.find("rotational error: 2.8648 +- 2.3391 deg (max 5.7296 deg)"), std::string::npos)
      << out;
}

TEST_F(RelationsErrorTool, MaxDtOptionAnywhere) {
  const std::string late = Write("late.relations", "10.2 11.2 1 0 0 0 0 1.5707963267948966\n");
  EXPECT_EQ(Run({traj_, late}), 5) << "0.2 s from every pose, default max dt 0.1 s";
  ASSERT_EQ(Run({"--max-dt", "0.25", traj_, late}), 0) << err_.str();
  EXPECT_NE(out_.str().find("1 matched, 0 skipped (no pose within 0.25 s)"), std::string::npos)
      << out_.str();
  EXPECT_EQ(Run({traj_, "--max-dt", "0.25", late}), 0) << err_.str();
}

TEST_F(RelationsErrorTool, BadArgumentsExit2WithUsage) {
  const std::vector<std::vector<std::string>> bad = {
      {},
      {traj_},
      {traj_, rel_, rel_},
      {traj_, rel_, "--max-dt"},
      {traj_, rel_, "--max-dt", "abc"},
      {traj_, rel_, "--max-dt", "-0.1"},
      {traj_, rel_, "--max-dt", "nan"},
      {traj_, rel_, "--max-dt", ""},
      {traj_, rel_, "--frobnicate"},
  };
  for (const auto& args : bad) {
    std::string joined;
    for (const auto& a : args) joined += "'" + a + "' ";
    SCOPED_TRACE(joined);
    EXPECT_EQ(Run(args), 2);
    EXPECT_NE(err_.str().find("usage: rosrun entropy_explorer relations_error"), std::string::npos)
        << err_.str();
    EXPECT_EQ(out_.str(), "");
  }
  Run({traj_, rel_, "--frobnicate"});
  EXPECT_NE(err_.str().find("unknown option --frobnicate"), std::string::npos) << err_.str();
  Run({traj_, rel_, "--max-dt", "-0.1"});
  EXPECT_NE(err_.str().find("--max-dt needs a finite number >= 0 (seconds), got '-0.1'"),
            std::string::npos)
      << err_.str();
}

TEST_F(RelationsErrorTool, HelpExits0OnStdout) {
  EXPECT_EQ(Run({"--help"}), 0);
  EXPECT_NE(out_.str().find("usage:"), std::string::npos);
  EXPECT_NE(out_.str().find("exit status: 0 ok, 2 bad arguments"), std::string::npos);
  EXPECT_EQ(Run({"-h"}), 0);
}

TEST_F(RelationsErrorTool, BadTrajectoryExits3NamingTheLine) {
  EXPECT_EQ(Run({(dir_ / "missing.tum").string(), rel_}), 3);
  EXPECT_NE(err_.str().find("missing.tum: cannot open"), std::string::npos) << err_.str();
  const std::string bad = Write("bad.tum", std::string(kTrajectory) + "13.0 1 1 0 0 0 1\n");
  EXPECT_EQ(Run({bad, rel_}), 3);
  EXPECT_NE(err_.str().find("bad.tum:4: expected 8 fields"), std::string::npos) << err_.str();
}

TEST_F(RelationsErrorTool, BadRelationsExit4NamingTheLine) {
  EXPECT_EQ(Run({traj_, (dir_ / "missing.relations").string()}), 4);
  EXPECT_NE(err_.str().find("missing.relations: cannot open"), std::string::npos) << err_.str();
  const std::string bad = Write("bad.relations", "10 11 1 0 0 0 0 nan\n");
  EXPECT_EQ(Run({traj_, bad}), 4);
  EXPECT_NE(err_.str().find("bad.relations:1: field 8 (yaw) is not finite"), std::string::npos)
      << err_.str();
}

TEST_F(RelationsErrorTool, NothingMatchedExits5WithBothTimeSpans) {
  // A trajectory in another clock (sim time from 0) against Unix-time relations.
  const std::string sim = Write("sim.tum", "0.0 0 0 0 0 0 0 1\n2.5 1 0 0 0 0 0 1\n");
  EXPECT_EQ(Run({sim, rel_}), 5);
  EXPECT_EQ(out_.str(), "");
  EXPECT_NE(err_.str().find("0 matched, 4 skipped"), std::string::npos) << err_.str();
  EXPECT_NE(err_.str().find("the trajectory (2 poses) spans [0.000000, 2.500000] s, the "
                            "relations span [10.000000, 20.000000] s"),
            std::string::npos)
      << err_.str();
  const std::string empty = Write("empty.relations", "# nothing\n");
  EXPECT_EQ(Run({traj_, empty}), 5);
  EXPECT_NE(err_.str().find("the relations file has no relations"), std::string::npos);
  const std::string no_poses = Write("empty.tum", "");
  EXPECT_EQ(Run({no_poses, rel_}), 5);
  EXPECT_NE(err_.str().find("the trajectory has no poses"), std::string::npos);
}

}  // namespace
}  // namespace entropy_explorer::slam2d
