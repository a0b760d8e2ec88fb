// The one description of the coarse and fine settings: names, ranges and method names are the
// same for the GUI panel, `--set` and the study config.
#include <gtest/gtest.h>

#include "loopscope/core/alignment/AlignmentParameters.hpp"
#include "loopscope/core/pipeline/AlignmentOverrides.hpp"
#include "loopscope/core/pipeline/AlignmentPipeline.hpp"
#include "loopscope/core/study/StudyConfig.hpp"

using namespace loopscope::core;

TEST(AlignmentParameters, MethodNamesRoundTripAndUnknownNamesListTheValidOnes) {
  for (auto m : {CoarseMethod::Teaser, CoarseMethod::Ransac}) EXPECT_EQ(*coarseMethodFromString(toString(m)), m);
  for (auto m : {FineMethod::RobustPointToPlane, FineMethod::Gicp}) EXPECT_EQ(*fineMethodFromString(toString(m)), m);
  auto bad = coarseMethodFromString("magic");
  ASSERT_FALSE(bad.isOk());
  EXPECT_NE(bad.status().message().find("teaser, ransac"), std::string::npos);
  EXPECT_FALSE(fineMethodFromString("ndt").isOk());
}

TEST(AlignmentParameters, EveryDescribedParameterIsSettableByNameAndRangeChecked) {
  for (const std::string group : {"coarse", "fine", "success"}) {
    const auto params = group == "coarse" ? describeParameters(CoarseSettings{})
                        : group == "fine" ? describeParameters(FineSettings{})
                                          : describeParameters(SuccessCriterion{});
    ASSERT_GE(params.size(), group == "success" ? 3u : 7u) << group;
    for (const auto& p : params) {
      EXPECT_FALSE(p.description.empty()) << p.name;
      EXPECT_LE(p.min, p.value) << group << "." << p.name << ": the default is inside its range";
      EXPECT_GE(p.max, p.value) << group << "." << p.name;
      AlignmentOverrides o;
      EXPECT_TRUE(o.set(group, p.name, p.max).isOk()) << p.name;
      auto tooBig = o.set(group, p.name, p.max * 2 + 1);
      EXPECT_FALSE(tooBig.isOk()) << group << "." << p.name;
      // The study config takes the same name in its "coarse" / "fine" object.
      const std::string json =
          std::string("{\"") + group + "\": {\"" + p.name + "\": " + std::to_string(p.value) + "}}";
      EXPECT_TRUE(study::StudyConfig::fromJson(json).isOk()) << json;
    }
  }
  AlignmentOverrides o;
  auto unknown = o.set("coarse", "noiseBound", 0.1);
  ASSERT_FALSE(unknown.isOk());
  EXPECT_NE(unknown.message().find("noiseBoundM"), std::string::npos) << unknown.message();
  EXPECT_FALSE(o.set("coarse", "noiseBoundM", std::nan("")).isOk());
  EXPECT_FALSE(o.set("coarse", "noiseBoundM", -1).isOk());
  EXPECT_FALSE(o.set("teaser", "noiseBoundM", 0.1).isOk());
}

TEST(AlignmentParameters, ResolutionDefaultsFirstThenWhatTheUserSet) {
  PipelineSettings s;
  applyResolutionDefaults(s, 0.05);
  EXPECT_DOUBLE_EQ(s.coarse.noiseBoundM, kNoiseBoundResolutions * 0.05);
  EXPECT_DOUBLE_EQ(s.fine.maxCorrespondenceDistanceM, 0.5);
  AlignmentOverrides o;
  ASSERT_TRUE(o.set("coarse", "noiseBoundM", 0.07).isOk());
  ASSERT_TRUE(o.set("fine", "maxIterations", 9).isOk());
  o.fineMethod = FineMethod::Gicp;
  o.applyTo(s);
  EXPECT_DOUBLE_EQ(s.coarse.noiseBoundM, 0.07);
  EXPECT_EQ(s.fine.maxIterations, 9);
  EXPECT_EQ(s.fine.method, FineMethod::Gicp);
  auto back = AlignmentOverrides::fromJson(o.toJson(), "test");
  ASSERT_TRUE(back.isOk()) << back.status().message();
  EXPECT_EQ(back->toJson(), o.toJson());
  EXPECT_FALSE(AlignmentOverrides::fromJson(R"({"coarse": {"noiseBoundM": "big"}})", "f.json").isOk());
  auto extra = AlignmentOverrides::fromJson(R"({"icp": {}})", "f.json");
  ASSERT_FALSE(extra.isOk());
  EXPECT_NE(extra.status().message().find("f.json"), std::string::npos);
}

TEST(AlignmentParameters, TheStudyJudgesSuccessAgainstThePriorUnlessItsConfigSaysOtherwise) {
  auto criterionOf = [](const std::string& json) {
    auto c = study::StudyConfig::fromJson(json);
    EXPECT_TRUE(c.isOk()) << json;
    PipelineSettings p;
    c->alignment.applyTo(p);
    return p.success;
  };
  // No "success" object: 5 inliers within 5 deg / 2 m of the navigation prior.
  for (const SuccessCriterion& s : {criterionOf("{}"), [] {
                                      PipelineSettings d;
                                      study::StudyConfig::defaults().alignment.applyTo(d);
                                      return d.success;
                                    }()}) {
    EXPECT_EQ(s.minInliers, 5u);
    EXPECT_DOUBLE_EQ(s.maxRotationVsPriorDeg, 5.0);
    EXPECT_DOUBLE_EQ(s.maxTranslationVsPriorM, 2.0);
    EXPECT_TRUE(s.accepts(5, PoseError{4.0, 1.9}));
    EXPECT_FALSE(s.accepts(5, PoseError{0.1, 2.5})) << "2.5 m from the prior";
    EXPECT_FALSE(s.accepts(4, PoseError{0.0, 0.0}));
  }
  // A config that sets only the inliers keeps the gate; 0 switches the gate off.
  const auto tenInliers = criterionOf(R"({"success": {"minInliers": 10}})");
  EXPECT_EQ(tenInliers.minInliers, 10u);
  EXPECT_DOUBLE_EQ(tenInliers.maxTranslationVsPriorM, 2.0);
  const auto noGate = criterionOf(R"({"success": {"maxRotationVsPriorDeg": 0, "maxTranslationVsPriorM": 0}})");
  EXPECT_TRUE(noGate.accepts(5, PoseError{90.0, 50.0}));
  EXPECT_FALSE(study::StudyConfig::fromJson(R"({"success": 5})").isOk());
}
