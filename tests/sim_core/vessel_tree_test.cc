// Vessel geometry: the built-in liver model's anatomy, its determinism, the generator, the
// JSON format round trip, and the errors a bad file meets.
#include "sim_core/anatomy/vessel_tree.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>

#include "sim_core/anatomy/porcine_liver.h"
#include "sim_core/anatomy/vessel_file.h"
#include "tests/sim_core/sim_fixtures.h"

namespace gw::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string ErrorOf(const std::string& json) {
  try {
    VesselTree tree(ParseVesselJson(json, "tree.json"));
  } catch (const VesselError& e) {
    return e.what();
  }
  return "";
}

const char* kValid = R"({
  "name": "tiny", "units": "mm",
  "branches": [
    {"name": "ivc", "parent": null, "navigable": false,
     "points": [[0, 0, 0, 5], [0, 0, 20, 5], [0, 0, 40, 5]]},
    {"name": "rhv", "parent": "ivc", "navigable": true,
     "points": [[1, 0, 30, 3], [10, 0, 40, 3], [20, 0, 50, 2]]}
  ],
  "insertion": {"branch": "ivc", "point": [0, 0, 5], "direction": [0, 0, 1]}
})";

std::string Edit(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(PorcineLiver, AnatomyFollowsTheDesignTable) {
  const VesselTree liver(PorcineLiverV1());
  EXPECT_EQ(liver.name(), "porcine_liver_v1");
  const int ivc = liver.BranchIndex("vena_cava_inferior");
  ASSERT_EQ(ivc, 0);
  EXPECT_NEAR(2 * liver.branches()[ivc].radii_mm[0], 16.0, 1e-9);  // pig IVC ~16 mm
  int hepatic = 0;
  for (const char* name : {"vena_hepatica_dextra", "vena_hepatica_intermedia",
                           "vena_hepatica_sinistra"}) {
    const int b = liver.BranchIndex(name);
    ASSERT_GE(b, 0) << name;
    ++hepatic;
    EXPECT_EQ(liver.parent_of(b), ivc);
    const auto& radii = liver.branches()[b].radii_mm;
    EXPECT_GE(2 * radii.front(), 10.0) << name;  // ostium 10-16 mm
    EXPECT_LE(2 * radii.front(), 16.0) << name;
    EXPECT_GE(2 * radii.back(), 4.0) << name;  // tapering to 4-5 mm
    EXPECT_LE(2 * radii.back(), 5.0) << name;
    const double length = liver.BranchLength(b);
    EXPECT_GE(length, 60.0) << name;
    EXPECT_LE(length, 100.0) << name;
    int side = 0;
    for (size_t c = 0; c < liver.branches().size(); ++c) {
      if (liver.parent_of(static_cast<int>(c)) != b) continue;
      ++side;
      const auto& child = liver.branches()[c];
      EXPECT_GE(2 * child.radii_mm.front(), 2.0 - 1e-9);
      EXPECT_LE(2 * child.radii_mm.front(), 6.0 + 1e-9);
      // Angle off the parent at the junction: 40-70 deg.
      const Vec3 dir = (child.points_mm[1] - child.points_mm[0]).normalized();
      const auto& pts = liver.branches()[b].points_mm;
      size_t nearest = 0;
      for (size_t k = 0; k + 1 < pts.size(); ++k) {
        if ((pts[k] - child.points_mm[0]).norm() < (pts[nearest] - child.points_mm[0]).norm()) {
          nearest = k;
        }
      }
      const Vec3 axis = (pts[nearest + 1] - pts[nearest]).normalized();
      const double angle = std::acos(std::clamp(dir.dot(axis), -1.0, 1.0)) * 180 / kPi;
      EXPECT_GE(angle, 39.0) << child.name;
      EXPECT_LE(angle, 71.0) << child.name;
    }
    EXPECT_GE(side, 3) << name;
    EXPECT_LE(side, 6) << name;
  }
  EXPECT_EQ(hepatic, 3);
  // The insertion point is in the IVC, below the trifurcation, pointing cranially.
  EXPECT_EQ(liver.segments()[liver.insertion_segment()].branch, ivc);
  EXPECT_LT(liver.insertion().point_mm.z(), 0.0);
  EXPECT_NEAR(liver.insertion().direction.z(), 1.0, 1e-12);
}

TEST(PorcineLiver, IsDeterministicAndTheGeneratorVariesIt) {
  const std::string a = VesselToJson(PorcineLiverV1());
  EXPECT_EQ(a, VesselToJson(PorcineLiverV1()));
  const std::string v1 = VesselToJson(MakeLiverSpec(SampleLiverParameters(7)));
  EXPECT_EQ(v1, VesselToJson(MakeLiverSpec(SampleLiverParameters(7))));
  EXPECT_NE(v1, VesselToJson(MakeLiverSpec(SampleLiverParameters(8))));
  for (uint64_t seed = 0; seed < 20; ++seed) {
    EXPECT_NO_THROW(VesselTree(MakeLiverSpec(SampleLiverParameters(seed)))) << "seed " << seed;
  }
}

// v2 = v1 with flared ostia: the same branches and centrelines (so the same targets), every
// radius at least v1's, widened by the full flare where a branch starts (inside its parent),
// the widening never growing along the branch, still present just beyond the parent's wall and
// gone by the end of the flare zone.
TEST(PorcineLiver, V2FlaresEveryOstiumAndKeepsV1sCentrelines) {
  const VesselTree v1(PorcineLiverV1());
  const VesselTree v2 = LoadVessel("porcine_liver_v2");
  EXPECT_EQ(v2.name(), "porcine_liver_v2");
  const LiverParameters p = LiverV2Parameters();
  ASSERT_EQ(v2.branches().size(), v1.branches().size());
  for (size_t b = 0; b < v1.branches().size(); ++b) {
    const BranchSpec& a = v1.branches()[b];
    const BranchSpec& c = v2.branches()[b];
    ASSERT_EQ(c.name, a.name);
    ASSERT_EQ(c.points_mm.size(), a.points_mm.size()) << a.name;
    for (size_t k = 0; k < a.points_mm.size(); ++k) {
      EXPECT_EQ(c.points_mm[k], a.points_mm[k]) << a.name << " point " << k;
    }
    const int parent = v1.parent_of(static_cast<int>(b));
    if (parent < 0 || !a.navigable) {  // the IVC and the traps are not flared
      EXPECT_EQ(c.radii_mm, a.radii_mm) << a.name;
      continue;
    }
    const bool vein = parent == 0;
    const double flare = vein ? p.vein_flare_mm : p.side_flare_mm;
    const double flare_length = vein ? p.vein_flare_length_mm : p.side_flare_length_mm;
    EXPECT_NEAR(c.radii_mm[0] - a.radii_mm[0], flare, 1e-12) << a.name;
    double s_mm = 0, previous_excess = flare, outside_s_mm = -1;
    bool widened_outside = false;
    for (size_t k = 0; k < a.points_mm.size(); ++k) {
      if (k > 0) s_mm += (a.points_mm[k] - a.points_mm[k - 1]).norm();
      const double excess = c.radii_mm[k] - a.radii_mm[k];
      EXPECT_GE(excess, 0.0) << a.name << " point " << k;
      EXPECT_LE(excess, previous_excess + 1e-12) << a.name << " point " << k;
      previous_excess = excess;
      double margin = -1e9;  // inside the (flared) parent's lumen?
      for (int seg = v2.first_segment(parent);
           seg < static_cast<int>(v2.segments().size()) && v2.segments()[seg].branch == parent;
           ++seg) {
        margin = std::max(margin, v2.QuerySegment(seg, a.points_mm[k]).margin_mm);
      }
      if (margin > 0 && outside_s_mm < 0) {
        EXPECT_NEAR(excess, flare, 1e-12) << a.name << " point " << k;
      }
      if (margin < 0 && outside_s_mm < 0) outside_s_mm = s_mm;
      if (margin < 0 && excess > 0) widened_outside = true;
      if (outside_s_mm >= 0 && s_mm > outside_s_mm + flare_length) {
        EXPECT_EQ(excess, 0.0) << a.name << " point " << k;
      }
    }
    EXPECT_GE(outside_s_mm, 0.0) << a.name << " never leaves its parent";
    EXPECT_TRUE(widened_outside) << a.name;
  }
}

TEST(VesselFile, RoundTripsTheBuiltInModel) {
  const VesselSpec spec = PorcineLiverV1();
  const VesselSpec back = ParseVesselJson(VesselToJson(spec), "liver.json");
  ASSERT_EQ(back.branches.size(), spec.branches.size());
  for (size_t b = 0; b < spec.branches.size(); ++b) {
    EXPECT_EQ(back.branches[b].name, spec.branches[b].name);
    EXPECT_EQ(back.branches[b].parent, spec.branches[b].parent);
    EXPECT_EQ(back.branches[b].navigable, spec.branches[b].navigable);
    ASSERT_EQ(back.branches[b].points_mm.size(), spec.branches[b].points_mm.size());
    for (size_t k = 0; k < spec.branches[b].points_mm.size(); ++k) {
      EXPECT_LT((back.branches[b].points_mm[k] - spec.branches[b].points_mm[k]).norm(), 1e-3);
    }
  }
  EXPECT_NO_THROW(VesselTree{back});
}

TEST(VesselFile, BadFilesMeetClearErrors) {
  EXPECT_EQ(ErrorOf(kValid), "");
  EXPECT_EQ(ErrorOf(Edit(kValid, "[10, 0, 40, 3]", "[10, 0, 40, -1]")),
            "tree.json:7:44: branches[1].points[1]: radius must be > 0, got -1");
  EXPECT_EQ(ErrorOf(Edit(kValid, "\"parent\": \"ivc\"", "\"parent\": \"ivx\"")),
            "branch 'rhv' names parent 'ivx', which does not exist");
  EXPECT_EQ(ErrorOf(Edit(kValid, "{\"name\": \"rhv\"", "{\"name\": \"ivc\"")),
            "duplicate branch name 'ivc'");
  EXPECT_NE(ErrorOf(Edit(kValid, "[1, 0, 30, 3]", "[30, 0, 30, 3]"))
                .find("branch 'rhv' starts"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Edit(kValid, "\"point\": [0, 0, 5]", "\"point\": [40, 0, 5]"))
                .find("insertion point lies"),
            std::string::npos);
  EXPECT_EQ(ErrorOf(Edit(kValid, "[0, 0, 20, 5]", "[0, 0, 20, NaN]")),
            "tree.json:5:42: unexpected character 'N'");
  EXPECT_EQ(ErrorOf(Edit(kValid, "\"navigable\": true", "\"navigabel\": true")),
            "tree.json:6:51: branches[1]: unknown key \"navigabel\"");
  EXPECT_EQ(ErrorOf(Edit(kValid, "[20, 0, 50, 2]]}", "[20, 0, 50, 2]]")).rfind("tree.json:8:", 0),
            0u)
      << ErrorOf(Edit(kValid, "[20, 0, 50, 2]]}", "[20, 0, 50, 2]]"));
}

// The least gap between two tubes (union-of-spheres capsules), by brute force on a grid: an
// independent check of the constructor's convex search.
double LeastGapByGrid(const Segment& p, const Segment& q) {
  double least = 1e300;
  for (int i = 0; i <= 200; ++i) {
    for (int j = 0; j <= 200; ++j) {
      const double s = i / 200.0, t = j / 200.0;
      const Vec3 ps = p.a_mm + s * (p.b_mm - p.a_mm), qt = q.a_mm + t * (q.b_mm - q.a_mm);
      least = std::min(least, (ps - qt).norm() - (p.ra_mm + s * (p.rb_mm - p.ra_mm)) -
                                  (q.ra_mm + t * (q.rb_mm - q.ra_mm)));
    }
  }
  return least;
}

TEST(VesselTree, TubesOfTwoBranchesAreNeighboursExactlyWhereTheyOverlap) {
  // A branch 15 deg off its parent overlaps it for ~35 mm; one at 80 deg for a few mm.
  for (const VesselSpec& spec :
       {testing::SideBranch(15, 8, 5), testing::SideBranch(80, 4, 2), PorcineLiverV2()}) {
    const VesselTree tree(spec);
    int linked = 0;
    const auto& segments = tree.segments();
    for (size_t a = 0; a < segments.size(); ++a) {
      for (size_t b = a + 1; b < segments.size(); ++b) {
        if (segments[a].branch == segments[b].branch) continue;
        const double centre_mm =
            (segments[a].a_mm + segments[a].b_mm - segments[b].a_mm - segments[b].b_mm).norm() / 2;
        if (centre_mm > 30) continue;  // far apart: cannot overlap in these trees
        const double gap_mm = LeastGapByGrid(segments[a], segments[b]);
        if (std::abs(gap_mm) < 1e-3) continue;  // touching: either answer is right
        const auto& n = segments[a].neighbours;
        const bool neighbours = std::find(n.begin(), n.end(), static_cast<int>(b)) != n.end();
        EXPECT_EQ(neighbours, gap_mm < 0)
            << spec.name << ": segments " << a << " and " << b << ", least gap " << gap_mm;
        linked += neighbours;
      }
    }
    EXPECT_GT(linked, 0) << spec.name;
  }
}

TEST(VesselTree, ANodeTrackedInTheParentSeesAShallowBranchsLumenAllAlongTheirOverlap) {
  // Coming up the trunk, a node stays tracked in the trunk's segments. Where the branch runs
  // inside or alongside the trunk the lumen near that node must be the whole union: the
  // trunk's wall must not stand inside the branch (a wall that does not exist, which used
  // to stop every wire in the liver's vena hepatica intermedia where it left the IVC).
  const VesselTree tree(testing::SideBranch(15, 8, 5));
  const int side = tree.BranchIndex("side");
  int outside_trunk = 0;
  for (double s_mm = 0; s_mm <= tree.BranchLength(side); s_mm += 0.5) {
    const Vec3 p = tree.PointAlong(side, s_mm) + Vec3(-2.5, 0, 0);  // towards the trunk's axis
    const LumenQuery global = tree.QueryGlobal(p);
    ASSERT_GT(global.margin_mm, 0) << s_mm;
    const int trunk_segment = tree.Track(tree.insertion_segment(), Vec3(0, 0, p.z()), 100).segment;
    ASSERT_EQ(tree.segments()[trunk_segment].branch, 0);
    if (tree.QuerySegment(trunk_segment, p).margin_mm >= global.margin_mm) continue;
    ++outside_trunk;
    const LumenQuery near = tree.QueryNear(trunk_segment, p);
    EXPECT_DOUBLE_EQ(near.margin_mm, global.margin_mm) << "s = " << s_mm << " mm";
    EXPECT_EQ(tree.segments()[near.segment].branch, side) << "s = " << s_mm << " mm";
  }
  EXPECT_GT(outside_trunk, 10);  // the branch's lumen really extends the trunk's there
}

// The points a node passes on its way from the insertion to the end of `branch`: up each
// branch of the route to where the next one starts, then into it; every 0.25 mm, `offset`
// (a fraction of the radius) off the centreline towards angle `angle_rad` around it.
std::vector<Vec3> RoutePath(const VesselTree& tree, int branch, double offset, double angle_rad) {
  std::vector<int> route;
  for (int b = branch; b >= 0; b = tree.parent_of(b)) route.insert(route.begin(), b);
  std::vector<Vec3> path;
  for (size_t i = 0; i < route.size(); ++i) {
    const int b = route[i];
    double from_mm =
        i == 0 ? (tree.insertion().point_mm - tree.branches()[b].points_mm[0]).norm() : 0.0;
    double to_mm = tree.BranchLength(b), closest_mm = 1e300;
    if (i + 1 < route.size()) {
      const Vec3& next_start = tree.branches()[route[i + 1]].points_mm[0];
      for (double s = 0; s <= tree.BranchLength(b); s += 0.25) {
        const double d = (tree.PointAlong(b, s) - next_start).norm();
        if (d < closest_mm) closest_mm = d, to_mm = s;
      }
    }
    for (double s = from_mm; s <= to_mm; s += 0.25) {
      const Vec3 c = tree.PointAlong(b, s);
      const Vec3 t = (tree.PointAlong(b, s + 0.5) - tree.PointAlong(b, s - 0.5)).normalized();
      const Vec3 u = t.unitOrthogonal(), w = t.cross(u);
      const double r = tree.QueryGlobal(c).radius_mm;
      path.push_back(c + offset * r * (std::cos(angle_rad) * u + std::sin(angle_rad) * w));
    }
  }
  return path;
}

TEST(VesselTree, AlongEveryRouteOfTheLiverANodeSeesTheWholeLumen) {
  // A node tracked from the insertion along any route must meet no wall the union of tubes
  // does not have: its QueryNear margin is the global one everywhere on the way.
  const VesselTree liver(PorcineLiverV2());
  for (size_t b = 1; b < liver.branches().size(); ++b) {
    double worst_hidden_mm = 0;
    for (int k = 0; k < 4; ++k) {
      for (double offset : {0.0, 0.5, 0.85}) {
        int segment = liver.insertion_segment();
        for (const Vec3& p : RoutePath(liver, static_cast<int>(b), offset, k * kPi / 2)) {
          const LumenQuery tracked = liver.Track(segment, p);
          segment = tracked.segment;
          worst_hidden_mm =
              std::max(worst_hidden_mm, liver.QueryGlobal(p).margin_mm - tracked.margin_mm);
        }
      }
    }
    EXPECT_LT(worst_hidden_mm, 1e-9) << liver.branches()[b].name;
  }
}

TEST(VesselTree, CandidateListsGiveQueryNearsAnswerWithinTheirRadius) {
  // Along every route of the liver (centreline, halfway and near the wall), a list built at a
  // point answers every query within its radius exactly as the near set does (same segment,
  // same margin, bit for bit), including points on the radius itself, and it holds fewer
  // tubes than the near set.
  const VesselTree liver(PorcineLiverV2());
  std::mt19937_64 rng(11);
  std::normal_distribution<double> gauss(0, 1);
  std::uniform_real_distribution<double> unit(0, 1);
  constexpr double kRadiusMm = 1.0;
  constexpr int kCapacity = 64;
  long queries = 0, listed = 0, near_set = 0;
  for (size_t b = 1; b < liver.branches().size(); ++b) {
    for (double offset : {0.0, 0.5, 0.95}) {
      int segment = liver.insertion_segment();
      for (const Vec3& centre : RoutePath(liver, static_cast<int>(b), offset, 1.0)) {
        segment = liver.Track(segment, centre).segment;
        const LumenQuery at_centre = liver.QueryNear(segment, centre);
        int list[kCapacity];
        const int count =
            liver.CandidatesNear(segment, centre, at_centre, kRadiusMm, kCapacity, list);
        ASSERT_LE(count, kCapacity);
        ASSERT_EQ(list[0], segment);
        listed += count;
        near_set += 1 + static_cast<long>(liver.segments()[segment].near.size());
        for (int k = 0; k < 6; ++k) {
          const Vec3 direction = Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
          // Uniform in the ball, and once on its surface.
          const double distance = k == 0 ? kRadiusMm : kRadiusMm * std::cbrt(unit(rng));
          const Vec3 p = centre + distance * direction;
          const LumenQuery expected = liver.QueryNear(segment, p);
          const LumenQuery got = liver.QueryCandidates(list, count, p);
          ASSERT_EQ(got.segment, expected.segment) << liver.branches()[b].name;
          ASSERT_EQ(got.margin_mm, expected.margin_mm) << liver.branches()[b].name;
          ++queries;
        }
      }
    }
  }
  EXPECT_GT(queries, 1000);
  // The point of the lists: far fewer tubes per query than the near set.
  EXPECT_LT(2 * listed, near_set) << listed << " listed against " << near_set << " near";
}

TEST(VesselTree, TrackingFollowsTopologyAndNeverJumpsToAnUnconnectedVessel) {
  const VesselTree y(testing::YBifurcation());
  const int left = y.BranchIndex("left"), right = y.BranchIndex("right");
  // Walk a point up the trunk and into the left child: the tracked segment follows.
  int segment = y.insertion_segment();
  for (double s = 0; s <= 53; s += 0.5) segment = y.Track(segment, Vec3(0, 0, -55 + s)).segment;
  for (double s = 0; s <= 60; s += 0.5) {
    const Vec3 p = Vec3(0, 0, -2) + s * Vec3(-std::sin(0.698), 0, std::cos(0.698));
    segment = y.Track(segment, p).segment;
  }
  EXPECT_EQ(y.segments()[segment].branch, left);
  // A point deep in the right child is not reachable from there in one track call.
  const Vec3 far_right = Vec3(0, 0, -2) + 60 * Vec3(std::sin(0.698), 0, std::cos(0.698));
  EXPECT_NE(y.segments()[y.Track(segment, far_right).segment].branch, right);
  EXPECT_EQ(y.segments()[y.QueryGlobal(far_right).segment].branch, right);
}

}  // namespace
}  // namespace gw::sim
