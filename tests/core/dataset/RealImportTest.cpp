// From real scans nobody here made to a study, through `loopscope-batch dataset`: the six
// Stanford bunny scans with their bun.conf poses, the Open3D pair aligned without a dataset,
// and a scan shifted to UTM-sized coordinates giving the same errors as unshifted.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "loopscope/core/geometry/Se3.hpp"
#include "loopscope/core/io/CloudIO.hpp"
#include "support/BatchRunner.hpp"
#include "support/TempDir.hpp"
#include "support/TestData.hpp"

namespace loopscope::test {
namespace {

std::vector<std::map<std::string, std::string>> readCsv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& s) {
    std::vector<std::string> cells;
    std::stringstream ss(s);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    return cells;
  };
  while (std::getline(in, line)) {
    if (header.empty()) {
      header = split(line);
      continue;
    }
    const auto cells = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

TEST(RealImport, BunnyScansWithConfPosesToAStudy) {
  LOOPSCOPE_REQUIRE_REAL_DATA();
  TempDir tmp;
  const std::string scans = realData("stanford_bunny_raw/");
  {
    std::ofstream csv(tmp.file("pairs.csv"));
    csv << "source,target,section\n";
    for (const auto& [s, t] : std::vector<std::pair<const char*, const char*>>{{"bun045", "bun000"},
                                                                               {"bun090", "bun045"},
                                                                               {"bun180", "bun090"},
                                                                               {"bun270", "bun180"},
                                                                               {"bun315", "bun270"},
                                                                               {"bun315", "bun000"}})
      csv << scans << s << ".ply," << scans << t << ".ply,bunny\n";
  }
  const std::string ds = tmp.file("bunny");
  auto imp = runBatch("dataset", "import " + ds + " --pairs " + tmp.file("pairs.csv") + " --trajectory " + scans +
                                     "bun.conf --trajectory-format conf --trajectory-is-truth --voxel 0.002");
  ASSERT_EQ(imp.rc, 0) << imp.out;
  EXPECT_NE(imp.out.find("imported 6 loop closures and 6 submaps"), std::string::npos) << imp.out;
  auto check = runBatch("dataset", "check " + ds);
  ASSERT_EQ(check.rc, 0) << check.out;
  EXPECT_NE(check.out.find("0 errors, 0 warnings"), std::string::npos) << check.out;

  // No navigation (the priors are identity, 34..90 degrees off), so no gate against the prior:
  // 10 inliers decide (docs/import.md).
  std::ofstream(tmp.file("study.json")) << R"({
    "profile": "scaled", "detectors": ["ISS", "Curvature3D"], "descriptors": ["FPFH", "SHOT"],
    "coarse": {"method": "teaser"},
    "success": {"minInliers": 10, "maxRotationVsPriorDeg": 0, "maxTranslationVsPriorM": 0},
    "featuresRunFine": true, "fine": {"method": "icp", "maxIterations": 50},
    "pipeline": {"enabled": true, "detector": "ISS", "descriptor": "FPFH"},
    "repeatability": {"enabled": false}})";
  auto study = runBatch("study", ds + " --out " + tmp.file("results") + " --config " + tmp.file("study.json"));
  ASSERT_TRUE(study.rc == 0 || study.rc == 3) << study.out;
  const auto rows = readCsv(tmp.file("results/features.csv"));
  ASSERT_EQ(rows.size(), 24u);
  int successes = 0;
  for (const auto& r : rows) {
    if (r.at("success") != "1") continue;
    ++successes;
    EXPECT_LT(std::stod(r.at("fine_rot_vs_truth_deg")), 2.0)
        << r.at("lc_id") << " " << r.at("detector") << "+" << r.at("descriptor");
    EXPECT_LT(std::stod(r.at("fine_trans_vs_truth_m")), 0.005) << r.at("lc_id") << " " << r.at("detector");
  }
  EXPECT_GE(successes, 10) << "of 24";
}

TEST(RealImport, Open3dPairAlignsWithoutADataset) {
  LOOPSCOPE_REQUIRE_REAL_DATA();
  // The two clouds share a frame, so the truth is identity (README).
  auto r = runBatch("align", realData("open3d_rgb_pair/cloud_bin_0.pcd") + " " +
                                 realData("open3d_rgb_pair/cloud_bin_1.pcd") +
                                 " --detector ISS --descriptor FPFH --truth '1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1' --json");
  ASSERT_EQ(r.rc, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  EXPECT_LT(j["error"]["fine_vs_truth"]["rotation_deg"].get<double>(), 2.0) << r.out;
  EXPECT_LT(j["error"]["fine_vs_truth"]["translation_m"].get<double>(), 0.05) << r.out;
  auto bad = runBatch("align", realData("open3d_rgb_pair/cloud_bin_0.pcd") + " " + realData("nope.pcd") +
                                   " --detector ISS --descriptor FPFH");
  EXPECT_EQ(bad.rc, 1);
  EXPECT_NE(bad.out.find("nope.pcd: file not found"), std::string::npos) << bad.out;
  auto lcWithFiles =
      runBatch("align", realData("open3d_rgb_pair/cloud_bin_0.pcd") + " " +
                            realData("open3d_rgb_pair/cloud_bin_1.pcd") + " --lc lc1 --detector ISS --descriptor FPFH");
  EXPECT_EQ(lcWithFiles.rc, 2) << lcWithFiles.out;
  EXPECT_NE(lcWithFiles.out.find("--lc names a loop closure of a dataset"), std::string::npos) << lcWithFiles.out;
  auto badPose = runBatch("align", realData("open3d_rgb_pair/cloud_bin_0.pcd") + " " +
                                       realData("open3d_rgb_pair/cloud_bin_1.pcd") +
                                       " --detector ISS --descriptor FPFH --prior '1 0 0 nan 0 1 0 0 0 0 1 0 0 0 0 1'");
  EXPECT_EQ(badPose.rc, 1);
  EXPECT_NE(badPose.out.find("--prior: the pose has a non-finite value"), std::string::npos) << badPose.out;
}

TEST(RealImport, ScanShiftedToUtmGivesTheSameErrors) {
  LOOPSCOPE_REQUIRE_REAL_DATA();
  TempDir tmp;
  const Eigen::Vector3d v(5e5, 6e6, -30.0);
  for (const char* name : {"bun0", "bun4"}) {
    auto c = core::loadCloud(realData(std::string("pcl_bunny_small/") + name + ".pcd"));
    ASSERT_TRUE(c.isOk());
    std::ofstream near(tmp.file(std::string(name) + ".xyz")), far(tmp.file(std::string(name) + "_utm.xyz"));
    char line[160];
    for (const auto& p : c->points) {
      const Eigen::Vector3d q = p.cast<double>();
      std::snprintf(line, sizeof line, "%.6f %.6f %.6f\n", q.x(), q.y(), q.z());
      near << line;
      std::snprintf(line, sizeof line, "%.6f %.6f %.6f\n", q.x() + v.x(), q.y() + v.y(), q.z() + v.z());
      far << line;
    }
  }
  // The truth in each frame: a shift of both clouds by v conjugates it.
  // Exactly orthonormal first: about a point 6e6 m away, a rotation off by 1e-8 (the README's
  // 8 digits) moves the frame by 6 cm.
  Eigen::Isometry3d T = bunnyTruth000from045();
  T.linear() = core::projectToSO3(T.linear());
  Eigen::Isometry3d S = Eigen::Isometry3d::Identity();
  S.translation() = v;
  auto text = [](const Eigen::Isometry3d& X) {
    std::string s;
    char b[32];
    for (int i = 0; i < 16; ++i) {
      std::snprintf(b, sizeof b, "%.17g", X.matrix()(i / 4, i % 4));
      s += (i ? " " : "") + std::string(b);
    }
    return s;
  };
  std::map<std::string, nlohmann::json> results;
  for (const std::string tag : {"near", "utm"}) {
    const std::string suffix = tag == "near" ? "" : "_utm";
    std::ofstream(tmp.file(tag + ".csv")) << "source,target,truth\nbun4" << suffix << ".xyz,bun0" << suffix << ".xyz,"
                                          << text(tag == "near" ? T : S * T * S.inverse()) << "\n";
    auto imp = runBatch("dataset", "import " + tmp.file(tag) + " --pairs " + tmp.file(tag + ".csv"));
    ASSERT_EQ(imp.rc, 0) << imp.out;
    if (tag == "utm") {
      EXPECT_NE(imp.out.find("stored shifted by"), std::string::npos) << imp.out;
    }
    auto r = runBatch("align", tmp.file(tag) + " --detector Harris3D --descriptor FPFH --min-inliers 4 --json");
    ASSERT_EQ(r.rc, 0) << r.out;
    results[tag] = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  }
  for (const char* stage : {"coarse_vs_truth", "fine_vs_truth"}) {
    const auto& a = results["near"]["error"][stage];
    const auto& b = results["utm"]["error"][stage];
    ASSERT_TRUE(a.is_object() && b.is_object()) << stage;
    EXPECT_NEAR(a["translation_m"].get<double>(), b["translation_m"].get<double>(), 1e-3) << stage;
    EXPECT_NEAR(a["rotation_deg"].get<double>(), b["rotation_deg"].get<double>(), 0.05) << stage;
  }
  EXPECT_LT(results["utm"]["error"]["fine_vs_truth"]["rotation_deg"].get<double>(), 2.0);
  // The UTM result is also given in the files' own frames.
  EXPECT_TRUE(results["utm"].contains("T_target_source_original_frames"));

  // match on the two far files: the correspondence coordinates are in the files' frame.
  auto m = runBatch("match", tmp.file("bun4_utm.xyz") + " " + tmp.file("bun0_utm.xyz") +
                                 " --detector Curvature3D --descriptor FPFH --out " + tmp.file("m.csv"));
  ASSERT_EQ(m.rc, 0) << m.out;
  std::ifstream csv(tmp.file("m.csv"));
  std::string bound, header, row;
  std::getline(csv, bound);  // # noise_bound_m=...
  std::getline(csv, header);
  ASSERT_TRUE(std::getline(csv, row)) << "no correspondences";
  std::vector<double> cells;
  std::stringstream ss(row);
  for (std::string c; std::getline(ss, c, ',');) cells.push_back(std::stod(c));
  ASSERT_EQ(cells.size(), 9u);
  EXPECT_NEAR(cells[3], v.x(), 1.0);  // source_x
  EXPECT_NEAR(cells[7], v.y(), 1.0);  // target_y

  auto info = runBatch("info", tmp.file("bun0_utm.xyz"));
  EXPECT_EQ(info.rc, 0);
  EXPECT_NE(info.out.find("warning     coordinates reach"), std::string::npos) << info.out;
}

}  // namespace
}  // namespace loopscope::test
