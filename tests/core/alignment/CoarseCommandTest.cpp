// `loopscope-batch coarse CORR.csv` (issue 17): the solver on correspondences from any tool, in
// both CSV forms, and the reader's refusals.
#include <gtest/gtest.h>

#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "loopscope/core/alignment/CorrespondenceCsv.hpp"
#include "loopscope/core/geometry/Se3.hpp"
#include "support/BatchRunner.hpp"
#include "support/SyntheticAlignment.hpp"
#include "support/TempDir.hpp"

using namespace loopscope;

namespace {

std::string plainCsv(const core::Correspondences& c, bool header) {
  std::ostringstream os;
  os << std::setprecision(12);
  if (header) os << "sx,sy,sz,tx,ty,tz\n";
  for (std::size_t i = 0; i < c.size(); ++i)
    os << c.src[i].x() << "," << c.src[i].y() << "," << c.src[i].z() << "," << c.tgt[i].x() << "," << c.tgt[i].y()
       << "," << c.tgt[i].z() << "\n";
  return os.str();
}

/// As `match --out X.csv` writes it (columns in its order, with indices and distances).
std::string matchCsv(const core::Correspondences& c) {
  std::ostringstream os;
  os << std::setprecision(12)
     << "source_index,target_index,descriptor_distance,source_x,source_y,source_z,target_x,target_y,target_z\n";
  for (std::size_t i = 0; i < c.size(); ++i)
    os << i << "," << i << "," << 0.1 << "," << c.src[i].x() << "," << c.src[i].y() << "," << c.src[i].z() << ","
       << c.tgt[i].x() << "," << c.tgt[i].y() << "," << c.tgt[i].z() << "\n";
  return os.str();
}

TEST(CorrespondenceCsv, BothFormsReadTheSamePoints) {
  const auto set = test::makeCorrespondences(50, 0.5, 0.05, 3);
  for (const std::string& text : {plainCsv(set.corr, false), plainCsv(set.corr, true), matchCsv(set.corr)}) {
    auto c = core::parseCorrespondencesCsv(text, "x.csv");
    ASSERT_TRUE(c.isOk()) << c.status().message();
    ASSERT_EQ(c->size(), 50u);
    EXPECT_TRUE(c->src[7].isApprox(set.corr.src[7], 1e-9));
    EXPECT_TRUE(c->tgt[49].isApprox(set.corr.tgt[49], 1e-9));
  }
  auto withDistance = core::parseCorrespondencesCsv(matchCsv(set.corr), "x.csv");
  EXPECT_EQ(withDistance->descriptorDistance.size(), 50u);
  auto spaced = core::parseCorrespondencesCsv("# from my matcher\n1 2 3 4 5 6\n1\t2\t3\t4\t5\t6\t0.5\n", "s.txt");
  ASSERT_FALSE(spaced.isOk());  // 6 then 7 columns: the first row fixes the form
  auto tabs = core::parseCorrespondencesCsv("# from my matcher\n1 2 3 4 5 6\n1\t2\t3\t4\t5\t6\n", "s.txt");
  ASSERT_TRUE(tabs.isOk()) << tabs.status().message();
  EXPECT_EQ(tabs->size(), 2u);
}

TEST(CorrespondenceCsv, BadRowsNameTheFileAndLine) {
  const auto refused = [](const std::string& text, const std::string& words) {
    auto c = core::parseCorrespondencesCsv(text, "m.csv");
    ASSERT_FALSE(c.isOk()) << text;
    EXPECT_NE(c.status().message().find(words), std::string::npos) << c.status().message();
    EXPECT_EQ(c.status().message().rfind("m.csv", 0), 0u) << c.status().message();
  };
  refused("1,2,3,4,5,6\n1,2,nan,4,5,6\n", "line 2: 'nan' is not a finite number");
  refused("1,2,3,4,5\n", "line 1: expected 6 numbers");
  refused("1,2,3,4,5,6\n1,2,3,4,5\n", "line 2: has 5 values where the rows before have 6");
  refused("a,b,c\n1,2,3\n", "a header must name source_x");
  refused("1,,3,4,5,6\n", "line 1");
  refused("# only a comment\n", "no correspondences");
}

TEST(CoarseCommand, FindsTheTrueInliersAndPoseFromAFile) {
  test::TempDir tmp;
  const auto set = test::makeCorrespondences(200, 0.8, 0.05, 11, 5.0);
  const std::string csv = tmp.file("corr.csv");
  std::ofstream(csv) << matchCsv(set.corr);
  const auto r = test::runBatch("coarse", csv + " --noise-bound 0.05 --json --repeat 3");
  ASSERT_EQ(r.rc, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["correspondences"], 200);
  EXPECT_EQ(j["runs"], 3);
  std::vector<int> truth;
  for (std::size_t i = 0; i < set.isInlier.size(); ++i)
    if (set.isInlier[i]) truth.push_back(static_cast<int>(i));
  EXPECT_EQ(j["final_inliers"].get<std::vector<int>>(), truth);
  Eigen::Matrix4d M;
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) M(i, k) = j["T_target_source"][i][k];
  const auto e = core::poseError(Eigen::Isometry3d(M), set.T_target_source);
  EXPECT_LT(e.rotationDeg, 1.0);
  EXPECT_LT(e.translationM, 0.05);

  // The plain form and the text output.
  std::ofstream(csv, std::ios::trunc) << plainCsv(set.corr, false);
  const auto text = test::runBatch("coarse", csv + " --noise-bound 0.05");
  ASSERT_EQ(text.rc, 0) << text.out;
  EXPECT_NE(text.out.find("final " + std::to_string(truth.size())), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("clique"), std::string::npos);

  // Too few inliers is a result (exit 3), a bad file an error naming it (exit 1).
  const auto strict = test::runBatch("coarse", csv + " --noise-bound 0.05 --min-inliers 1000");
  EXPECT_EQ(strict.rc, 3) << strict.out;
  std::ofstream(tmp.file("bad.csv")) << "1,2,3,4,5,x\n";
  const auto bad = test::runBatch("coarse", tmp.file("bad.csv"));
  EXPECT_EQ(bad.rc, 1);
  EXPECT_NE(bad.out.find("bad.csv: line 1"), std::string::npos) << bad.out;
}

TEST(CorrespondenceCsv, ReadsTheNoiseBoundLineMatchWrites) {
  const auto set = test::makeCorrespondences(20, 0.5, 0.05, 5);
  core::CorrespondenceCsvNotes notes;
  const std::string line = core::noiseBoundCsvComment(0.0958022);
  EXPECT_EQ(line.rfind("# noise_bound_m=0.0958022 ", 0), 0u) << line;
  auto c = core::parseCorrespondencesCsv(line + matchCsv(set.corr), "m.csv", &notes);
  ASSERT_TRUE(c.isOk()) << c.status().message();
  EXPECT_EQ(c->size(), 20u);
  ASSERT_TRUE(notes.noiseBoundM.has_value());
  EXPECT_DOUBLE_EQ(*notes.noiseBoundM, 0.0958022);
  // Other comments say nothing; "#noise_bound_m = B" with blanks is read too.
  core::CorrespondenceCsvNotes none;
  ASSERT_TRUE(core::parseCorrespondencesCsv("# noise bound 0.2\n" + matchCsv(set.corr), "m.csv", &none).isOk());
  EXPECT_FALSE(none.noiseBoundM.has_value());
  core::CorrespondenceCsvNotes spaced;
  ASSERT_TRUE(
      core::parseCorrespondencesCsv("#noise_bound_m = 0.2\n" + plainCsv(set.corr, false), "m.csv", &spaced).isOk());
  EXPECT_DOUBLE_EQ(spaced.noiseBoundM.value_or(0.0), 0.2);
  // A bound that is not a positive number is refused with the file and line.
  for (const std::string bad : {"# noise_bound_m=abc\n", "# noise_bound_m=-1\n", "# noise_bound_m=0\n",
                                "# noise_bound_m=nan\n", "# noise_bound_m 0.1\n"}) {
    auto r = core::parseCorrespondencesCsv("1,2,3,4,5,6\n" + bad, "m.csv");
    ASSERT_FALSE(r.isOk()) << bad;
    EXPECT_NE(r.status().message().find("m.csv: line 2: # noise_bound_m= needs a finite number > 0"), std::string::npos)
        << r.status().message();
  }
}

TEST(CoarseCommand, TakesTheFilesNoiseBoundUnlessOneIsGiven) {
  test::TempDir tmp;
  // Inliers up to 0.2 m off: the 5 cm default keeps only some of them, the file's 0.2 m all.
  const auto set = test::makeCorrespondences(200, 0.7, 0.2, 13, 20.0);
  std::vector<int> truth;
  for (std::size_t i = 0; i < set.isInlier.size(); ++i)
    if (set.isInlier[i]) truth.push_back(static_cast<int>(i));
  const std::string withLine = tmp.file("with.csv"), plain = tmp.file("plain.csv");
  std::ofstream(withLine) << core::noiseBoundCsvComment(0.2) << matchCsv(set.corr);
  std::ofstream(plain) << matchCsv(set.corr);
  const auto json = [](const std::string& args) {
    const auto r = test::runBatch("coarse", args + " --json");
    EXPECT_TRUE(r.rc == 0 || r.rc == 3) << r.out;
    return nlohmann::json::parse(r.out);
  };
  const auto fromFile = json(withLine);
  EXPECT_DOUBLE_EQ(fromFile["noise_bound_m"].get<double>(), 0.2);
  EXPECT_EQ(fromFile["noise_bound_from"], "the file");
  EXPECT_EQ(fromFile["final_inliers"].get<std::vector<int>>(), truth);
  const auto given = json(withLine + " --noise-bound 0.05");
  EXPECT_DOUBLE_EQ(given["noise_bound_m"].get<double>(), 0.05);
  EXPECT_EQ(given["noise_bound_from"], "--noise-bound");
  const auto byDefault = json(plain);
  EXPECT_DOUBLE_EQ(byDefault["noise_bound_m"].get<double>(), 0.05);
  EXPECT_EQ(byDefault["noise_bound_from"], "the default");
  EXPECT_EQ(byDefault["final_inliers"], given["final_inliers"]);
  EXPECT_LT(given["final_inliers"].size(), truth.size());
  const auto text = test::runBatch("coarse", withLine);
  EXPECT_NE(text.out.find("noise bound 0.2 m (the file)"), std::string::npos) << text.out;
}

}  // namespace
