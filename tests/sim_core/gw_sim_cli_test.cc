// gw-sim as a user runs it: an action script in, steps.csv and a picture out; bad input meets
// an error naming the file and line.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "sim_core/anatomy/porcine_liver.h"
#include "sim_core/anatomy/vessel_tree.h"
#include "tests/support/child_process.h"

namespace {

using namespace std::chrono_literals;
namespace t = gw::testing;

std::string GwSim() { return t::ExecutableDir() + "/gw-sim"; }

TEST(GwSimCli, RunsAnActionScriptAndWritesStepsAndPicture) {
  const std::string dir = t::MakeTempDir("gw_sim_cli");
  {
    std::ofstream csv(dir + "/actions.csv");
    csv << "rotation_rad_s,translation_mm_s\n";
    for (int k = 0; k < 20; ++k) csv << (k % 2 ? 1.0 : -1.0) << "," << 8.0 << "\n";
  }
  t::ChildProcess run({GwSim(), "run", "--actions", dir + "/actions.csv", "--out", dir + "/out",
                       "--log-level", "warn"},
                      dir + "/log.txt");
  ASSERT_EQ(run.WaitExit(120s), 0) << run.Output();
  std::ifstream steps(dir + "/out/steps.csv");
  std::string header;
  std::getline(steps, header);
  EXPECT_EQ(header,
            "step,t_s,inserted_mm,rotation_rad,tip_x_mm,tip_y_mm,tip_z_mm,tip_branch,"
            "max_contact_n,entangled");
  int rows = 0;
  std::string line, last;
  while (std::getline(steps, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, 20);
  EXPECT_EQ(last.rfind("20,", 0), 0u) << last;
  const cv::Mat picture = cv::imread(dir + "/out/wire.png");
  ASSERT_FALSE(picture.empty());
  EXPECT_GT(picture.cols, 200);
  std::filesystem::remove_all(dir);
}

// Which branch a base angle leads into, by the rule of the sweep: the base turns about the axis
// pointing back to the base, so a base angle a points the angled tip at azimuth -a around the
// IVC (the vessel's z axis), and a tip pointed within 45 deg of the azimuth at which a hepatic
// vein leaves the IVC leads into that vein; pointed where no vein leaves, it stays in the IVC.
// The azimuths come from the model itself (its first segment), not from a table.
std::string BranchTheSweepRuleExpects(const gw::sim::VesselTree& vessel, int base_angle_deg) {
  const double kPi = 3.14159265358979323846;
  const double tip_azimuth = -base_angle_deg * kPi / 180.0;
  const int ivc = vessel.BranchIndex("vena_cava_inferior");
  std::string expected = "vena_cava_inferior";
  double best = kPi / 4;
  for (int b = 0; b < static_cast<int>(vessel.branches().size()); ++b) {
    const gw::sim::BranchSpec& branch = vessel.branches()[b];
    if (vessel.parent_of(b) != ivc || branch.name.rfind("vena_hepatica_", 0) != 0) continue;
    const Eigen::Vector3d d = branch.points_mm[1] - branch.points_mm[0];
    const double off = std::remainder(std::atan2(d.y(), d.x()) - tip_azimuth, 2 * kPi);
    if (std::abs(off) < best) {
      best = std::abs(off);
      expected = branch.name;
    }
  }
  return expected;
}

TEST(GwSimCli, SweepTurnsThenPushesAndNamesTheBranchEachAngleLeadsInto) {
  const std::string dir = t::MakeTempDir("gw_sim_cli");
  t::ChildProcess run({GwSim(), "sweep", "--vessel", "porcine_liver_v2", "--angle-step-deg", "90",
                       "--push-mm", "30", "--out", dir + "/out", "--log-level", "warn"},
                      dir + "/log.txt");
  ASSERT_EQ(run.WaitExit(120s), 0) << run.Output();
  const gw::sim::VesselTree liver(gw::sim::PorcineLiverV2());
  std::ifstream csv(dir + "/out/sweep.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("base_angle_deg,first_branch_entered,final_branch,final_depth_mm,", 0), 0u)
      << line;
  // The branch the tip ends in (the first one entered can differ: on porcine_liver_v2, a tip
  // rising past dextra's flared ostium brushes it from 90 deg).
  std::set<std::string> ends;
  int rows = 0;
  while (std::getline(csv, line)) {
    std::stringstream cells(line);
    std::string angle, first, final_branch;
    std::getline(cells, angle, ',');
    std::getline(cells, first, ',');
    std::getline(cells, final_branch, ',');
    EXPECT_EQ(final_branch, BranchTheSweepRuleExpects(liver, std::stoi(angle))) << line;
    ends.insert(final_branch);
    ++rows;
  }
  EXPECT_EQ(rows, 4);
  EXPECT_EQ(ends.size(), 4u) << "four angles 90 deg apart end in the IVC and each of three veins";
  EXPECT_FALSE(cv::imread(dir + "/out/sweep.png").empty());
  t::ChildProcess bad({GwSim(), "sweep", "--angle-step-deg", "0", "--out", dir + "/out"},
                      dir + "/log2.txt");
  EXPECT_EQ(bad.WaitExit(60s), 2);
  EXPECT_NE(bad.Output().find("--angle-step-deg expects an integer in 1..180, got '0'"),
            std::string::npos)
      << bad.Output();
  std::filesystem::remove_all(dir);
}

TEST(GwSimCli, ReachSteersIntoABranchAndRefusesOneThatDoesNotExist) {
  const std::string dir = t::MakeTempDir("gw_sim_cli");
  t::ChildProcess run({GwSim(), "reach", "--branch", "vena_hepatica_intermedia", "--out",
                       dir + "/out", "--log-level", "warn"},
                      dir + "/log.txt");
  ASSERT_EQ(run.WaitExit(120s), 0) << run.Output();
  std::ifstream csv(dir + "/out/reach.csv");
  std::string header, row, extra;
  std::getline(csv, header);
  EXPECT_EQ(header,
            "branch,parent,length_mm,entered,deepest_mm,reached_end,steps,max_contact_force_n");
  ASSERT_TRUE(std::getline(csv, row));
  EXPECT_FALSE(std::getline(csv, extra)) << "only the branch asked for";
  std::stringstream cells(row);
  std::vector<std::string> field(8);
  for (auto& f : field) std::getline(cells, f, ',');
  EXPECT_EQ(field[0], "vena_hepatica_intermedia");
  EXPECT_EQ(field[1], "vena_cava_inferior");
  EXPECT_EQ(field[3], "1");
  EXPECT_GT(std::stod(field[4]), 60.0) << row;  // of 70 mm
  EXPECT_EQ(field[5], "1");
  EXPECT_FALSE(cv::imread(dir + "/out/reach.png").empty());
  // Steered to its end, every target on intermedia lies within the success radius of the tip.
  // Its line reads "all (by length)  <share> %", the share after the label's spaces.
  const std::regex share_line(R"(all \(by length\)\s+([0-9.]+) %)");
  std::smatch share;
  const std::string output = run.Output();
  ASSERT_TRUE(std::regex_search(output, share, share_line)) << output;
  EXPECT_EQ(std::stod(share[1]), 100.0) << share[0];
  t::ChildProcess bad({GwSim(), "reach", "--branch", "vena_hepatica_media", "--out", dir + "/out"},
                      dir + "/log2.txt");
  EXPECT_EQ(bad.WaitExit(60s), 2);
  EXPECT_NE(bad.Output().find("--branch 'vena_hepatica_media' is not a branch of porcine_liver_v2"),
            std::string::npos)
      << bad.Output();
  std::filesystem::remove_all(dir);
}

TEST(GwSimCli, BadActionFileNamesTheLine) {
  const std::string dir = t::MakeTempDir("gw_sim_cli");
  std::ofstream(dir + "/actions.csv") << "rotation_rad_s,translation_mm_s\n0.5,1\n1.0;2\n";
  t::ChildProcess run({GwSim(), "run", "--actions", dir + "/actions.csv", "--out", dir + "/out"},
                      dir + "/log.txt");
  EXPECT_EQ(run.WaitExit(60s), 1);
  EXPECT_NE(run.Output().find(dir + "/actions.csv:3: expected two finite numbers "
                                    "'rotation_rad_s,translation_mm_s', got '1.0;2'"),
            std::string::npos)
      << run.Output();
  std::ofstream(dir + "/header.csv") << "rot,trans\n0,1\n";
  t::ChildProcess bad_header(
      {GwSim(), "run", "--actions", dir + "/header.csv", "--out", dir + "/out"}, dir + "/log2.txt");
  EXPECT_EQ(bad_header.WaitExit(60s), 1);
  EXPECT_NE(bad_header.Output().find("header.csv:1: the header must be"), std::string::npos);
  t::ChildProcess unknown({GwSim(), "run", "--wire", "no_such_wire", "--out", dir + "/out"},
                          dir + "/log3.txt");
  EXPECT_EQ(unknown.WaitExit(60s), 1);
  EXPECT_NE(unknown.Output().find("no_such_wire"), std::string::npos) << unknown.Output();
  // A bad config file is a configuration error: exit 2, as for every gwnav executable.
  std::ofstream(dir + "/bad_config.pbtxt") << "task { success_radius_mm: -1 }\n";
  t::ChildProcess bad_config(
      {GwSim(), "run", "--config", dir + "/bad_config.pbtxt", "--out", dir + "/out"},
      dir + "/log4.txt");
  EXPECT_EQ(bad_config.WaitExit(60s), 2) << bad_config.Output();
  EXPECT_NE(bad_config.Output().find("gw-sim: " + dir + "/bad_config.pbtxt:1:"), std::string::npos)
      << bad_config.Output();
  std::filesystem::remove_all(dir);
}

}  // namespace
