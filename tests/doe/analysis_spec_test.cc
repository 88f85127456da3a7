// The `analysis:` section of a scenario: the defaults are the thesis' choices and valid, every
// key is read, unknown keys and bad values are errors naming file:line:column and the key, and
// the canonical description changes with every key.
#include <string>

#include <gtest/gtest.h>

#include "doe/analysis_spec.h"
#include "doe/scenario.h"
#include "doe/yaml_reader.h"

namespace vodoe::doe {
namespace {

const std::string kFactors =
    "factors:\n"
    "  - {name: height, unit: m, levels: [1, 2]}\n"
    "  - {name: tav, unit: rad/s, levels: [0.2, 0.6]}\n";

AnalysisSpec Load(const std::string& analysis) {
  return LoadScenarioText(kFactors + analysis, "user.yaml").analysis;
}

std::string ErrorOf(const std::string& analysis) {
  try {
    Load(analysis);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(AnalysisSpec, DefaultsAreTheThesisChoicesAndValid) {
  const AnalysisSpec a;
  EXPECT_NO_THROW(a.Validate());
  EXPECT_EQ(a.noise_model, estimation::NoiseModelKind::kNKGM);
  EXPECT_EQ(a.taus, estimation::TauGrid::kOctave);
  EXPECT_EQ(a.estimator, estimation::AllanEstimator::kOverlapping);
  EXPECT_EQ(a.ident.method, estimation::SubspaceMethod::kPoMoesp);
  EXPECT_EQ(a.ident.order, 3);
  EXPECT_EQ(a.ident.block_rows, 10);
  EXPECT_FALSE(a.ident.feedthrough);
  EXPECT_EQ(a.anova.model, AnovaModelChoice::kAuto);
  EXPECT_EQ(a.anova.sstype, 3);
  EXPECT_EQ(a.anova.alpha, 0.05);
  EXPECT_EQ(DescribeAnalysis(a),
            "noise_model=nkgm taus=octave estimator=overlapping ident.method=po-moesp ident.order=3 "
            "ident.block_rows=10 ident.feedthrough=false anova.model=auto anova.sstype=3 anova.alpha=0.05");
}

TEST(AnalysisSpec, AbsentSectionAndTheEmbeddedThesisSectionGiveTheDefaults) {
  EXPECT_EQ(DescribeAnalysis(Load("")), DescribeAnalysis(AnalysisSpec{}));
  EXPECT_EQ(DescribeAnalysis(LoadEmbeddedScenario("thesis").analysis), DescribeAnalysis(AnalysisSpec{}));
}

TEST(AnalysisSpec, EveryKeyIsRead) {
  const AnalysisSpec a = Load(
      "analysis:\n"
      "  noise_model: nkgmr\n"
      "  taus: decade\n"
      "  estimator: non_overlapping\n"
      "  ident: {method: moesp, order: auto, block_rows: 12, feedthrough: true}\n"
      "  anova: {model: full, sstype: 2, alpha: 0.01}\n");
  EXPECT_EQ(a.noise_model, estimation::NoiseModelKind::kNKGMR);
  EXPECT_EQ(a.taus, estimation::TauGrid::kDecade);
  EXPECT_EQ(a.estimator, estimation::AllanEstimator::kNonOverlapping);
  EXPECT_EQ(a.ident.method, estimation::SubspaceMethod::kMoesp);
  EXPECT_EQ(a.ident.order, 0);
  EXPECT_EQ(a.ident.block_rows, 12);
  EXPECT_TRUE(a.ident.feedthrough);
  EXPECT_EQ(a.anova.model, AnovaModelChoice::kFull);
  EXPECT_EQ(a.anova.sstype, 2);
  EXPECT_EQ(a.anova.alpha, 0.01);
  EXPECT_EQ(DescribeAnalysis(a),
            "noise_model=nkgmr taus=decade estimator=non_overlapping ident.method=moesp ident.order=0 "
            "ident.block_rows=12 ident.feedthrough=true anova.model=full anova.sstype=2 anova.alpha=0.01");
  EXPECT_EQ(Load("analysis: {taus: all, noise_model: nk, anova: {model: 2way}, ident: {order: 0}}\n").taus,
            estimation::TauGrid::kAll);
  EXPECT_EQ(Load("analysis: {anova: {model: main}}\n").anova.model, AnovaModelChoice::kMain);
  EXPECT_EQ(Load("analysis: {ident: {order: 0}}\n").ident.order, 0);
  EXPECT_EQ(Load("analysis: {ident: {order: 5}}\n").ident.order, 5);
}

TEST(AnalysisSpec, DescriptionDiffersWhenAnyKeyDiffers) {
  const std::string base = DescribeAnalysis(AnalysisSpec{});
  for (const char* changed : {"analysis: {noise_model: nk}\n", "analysis: {taus: all}\n",
                              "analysis: {estimator: non_overlapping}\n", "analysis: {ident: {method: moesp}}\n",
                              "analysis: {ident: {order: 4}}\n", "analysis: {ident: {block_rows: 11}}\n",
                              "analysis: {ident: {feedthrough: true}}\n", "analysis: {anova: {model: main}}\n",
                              "analysis: {anova: {sstype: 1}}\n", "analysis: {anova: {alpha: 0.050000001}}\n",
                              "analysis: {anova: {test: permutation}}\n", "analysis: {anova: {test: tobit}}\n",
                              "analysis: {anova: {weights: fit_se}}\n"}) {
    EXPECT_NE(DescribeAnalysis(Load(changed)), base) << changed;
  }
}

TEST(AnalysisSpecErrors, UnknownKeysNameFileLineColumnAndKey) {
  std::string e = ErrorOf("analysis:\n  noise_model: nkgm\n  tau: octave\n");
  EXPECT_NE(e.find("user.yaml:6:3: analysis: unknown key 'tau'"), std::string::npos) << e;
  e = ErrorOf("analysis:\n  ident:\n    method: po-moesp\n    rows: 10\n");
  EXPECT_NE(e.find("user.yaml:7:5: analysis.ident: unknown key 'rows'"), std::string::npos) << e;
  e = ErrorOf("analysis:\n  anova:\n    type: 3\n");
  EXPECT_NE(e.find("user.yaml:6:5: analysis.anova: unknown key 'type'"), std::string::npos) << e;
}

TEST(AnalysisSpecErrors, BadValuesNameTheKeyTheValueAndTheChoices) {
  struct Case {
    const char* text;
    const char* where;
    const char* what;
  };
  const Case cases[] = {
      {"analysis:\n  noise_model: nkg\n", "user.yaml:5:16: analysis.noise_model", "expected nk, nkgm, nkgmr or auto, found 'nkg'"},
      {"analysis:\n  taus: weekly\n", "user.yaml:5:9: analysis.taus", "found 'weekly'"},
      {"analysis:\n  estimator: modified\n", "user.yaml:5:14: analysis.estimator", "modified Allan variance"},
      {"analysis:\n  estimator: oadev\n", "analysis.estimator", "expected overlapping or non_overlapping"},
      {"analysis:\n  ident:\n    method: n4sid\n", "user.yaml:6:13: analysis.ident.method", "found 'n4sid'"},
      {"analysis:\n  ident:\n    order: three\n", "user.yaml:6:12: analysis.ident.order", "or auto, found 'three'"},
      {"analysis:\n  ident:\n    order: -1\n", "analysis.ident.order", "found -1"},
      {"analysis:\n  ident:\n    order: 10\n", "user.yaml:6:12: analysis.ident.order", "smaller than the block rows (10)"},
      {"analysis:\n  ident: {order: 6, block_rows: 5}\n", "analysis.ident.order", "smaller than the block rows (5)"},
      {"analysis:\n  ident:\n    block_rows: 1\n", "user.yaml:6:17: analysis.ident.block_rows", "must be 2 or more"},
      {"analysis:\n  ident:\n    feedthrough: maybe\n", "analysis.ident.feedthrough", "true or false"},
      {"analysis:\n  anova:\n    model: 3way\n", "user.yaml:6:12: analysis.anova.model", "found '3way'"},
      {"analysis:\n  anova:\n    sstype: 4\n", "user.yaml:6:13: analysis.anova.sstype", "expected 1, 2 or 3"},
      {"analysis:\n  anova:\n    alpha: 0\n", "user.yaml:6:12: analysis.anova.alpha", "strictly between 0 and 1"},
      {"analysis:\n  anova:\n    alpha: 1.5\n", "analysis.anova.alpha", "strictly between 0 and 1"},
      {"analysis:\n  anova:\n    alpha: .nan\n", "analysis.anova.alpha", "strictly between 0 and 1"},
      {"analysis: [nkgm]\n", "user.yaml:4:11: analysis", "expected a mapping"},
      {"analysis:\n  anova:\n    test: wilcoxon\n", "user.yaml:6:11: analysis.anova.test",
       "expected f, permutation, tobit or wild, found 'wilcoxon'"},
      {"analysis:\n  anova:\n    weights: se\n", "user.yaml:6:14: analysis.anova.weights", "expected none or fit_se"},
      {"analysis:\n  anova:\n    permutations: 9\n", "user.yaml:6:19: analysis.anova.permutations",
       "expected 19 to 1000000 permutations"},
      {"analysis:\n  anova: {test: permutation, sstype: 1}\n", "analysis.anova.test", "set sstype: 3, found sstype 1"},
      {"analysis:\n  anova: {test: tobit, transform: log}\n", "analysis.anova.test", "set transform: none"},
      {"analysis:\n  anova: {test: permutation, weights: fit_se}\n", "analysis.anova.weights",
       "use test: f with it, found test permutation"},
      {"analysis:\n  anova: {weights: fit_se, transform: boxcox}\n", "analysis.anova.weights", "set transform: none"},
      {"analysis:\n  anova:\n    test: tobit\n    scale: cells\n", "user.yaml:7:12: analysis.anova.scale",
       "expected common, main or a list of factors such as [tav], found 'cells'"},
      {"analysis:\n  anova: {test: tobit, scale: []}\n", "analysis.anova.scale", "found an empty list"},
      {"analysis:\n  anova: {test: tobit, scale: [wind]}\n", "analysis.anova.scale",
       "'wind' is not a factor of the scenario; its factors are"},
      {"analysis:\n  anova: {scale: main}\n", "analysis.anova.scale", "the scale model is that of test tobit; found test f"},
      {"analysis:\n  anova:\n    test: tobit\n    bootstrap: 5\n", "user.yaml:7:16: analysis.anova.bootstrap",
       "expected 0 (the F-scale reference) or 19 to 100000 bootstrap draws"},
      {"analysis:\n  anova: {test: permutation, bootstrap: 99}\n", "analysis.anova.bootstrap",
       "the reference distribution of test tobit or wild; found test permutation"},
      {"analysis:\n  anova:\n    test: wild\n    hc: hc1\n", "user.yaml:7:9: analysis.anova.hc", "expected hc2 or hc3, found 'hc1'"},
      {"analysis:\n  anova: {test: wild, auxiliary: mammen}\n", "analysis.anova.auxiliary",
       "expected rademacher or webb, found 'mammen'"},
      {"analysis:\n  anova: {test: permutation, hc: hc3}\n", "analysis.anova.hc",
       "the sandwich covariance is that of test wild; found test permutation"},
      {"analysis:\n  anova: {auxiliary: webb}\n", "analysis.anova.auxiliary",
       "the multipliers' distribution is that of test wild; found test f"},
      {"analysis:\n  anova: {test: wild, bootstrap: 0}\n", "analysis.anova.bootstrap",
       "the wild bootstrap needs 19 to 100000 draws"},
      {"analysis:\n  anova: {test: wild, weights: fit_se}\n", "analysis.anova.weights",
       "use test: f with it, found test wild"},
      {"analysis:\n  anova: {test: wild, sstype: 2}\n", "analysis.anova.test", "set sstype: 3, found sstype 2"},
  };
  for (const Case& c : cases) {
    const std::string e = ErrorOf(c.text);
    EXPECT_NE(e.find(c.where), std::string::npos) << c.text << " -> " << e;
    EXPECT_NE(e.find(c.what), std::string::npos) << c.text << " -> " << e;
  }
}

TEST(AnalysisSpecErrors, ValidateNamesTheKeyAndTheRule) {
  AnalysisSpec a;
  a.ident.order = 12;
  try {
    a.Validate();
    FAIL() << "an order above the block rows was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("analysis.ident.order: the order 12 must be smaller than the block rows (10)"),
              std::string::npos)
        << e.what();
  }
  a = AnalysisSpec{};
  a.anova.alpha = 1.0;
  EXPECT_THROW(a.Validate(), std::invalid_argument);
}

TEST(AnalysisSpec, TestPermutationsAndWeightsAreReadAndDescribed) {
  const AnalysisSpec p = Load("analysis: {anova: {test: permutation, permutations: 199}}\n");
  EXPECT_EQ(p.anova.test, AnovaTest::kPermutation);
  EXPECT_EQ(p.anova.permutations, 199);
  EXPECT_NE(DescribeAnalysis(p).find(" anova.test=permutation anova.permutations=199"), std::string::npos);
  const AnalysisSpec t = Load("analysis: {anova: {test: tobit}}\n");
  EXPECT_EQ(t.anova.test, AnovaTest::kTobit);
  EXPECT_NE(DescribeAnalysis(t).find(" anova.test=tobit"), std::string::npos);
  EXPECT_EQ(DescribeAnalysis(t).find("permutations"), std::string::npos);
  // The defaults of tobit: the main-effect scale model and 199 bootstrap draws; the other forms.
  EXPECT_EQ(t.anova.scale, TobitScale::kMain);
  EXPECT_EQ(t.anova.bootstrap, 199);
  EXPECT_NE(DescribeAnalysis(t).find(" anova.test=tobit anova.scale=main anova.bootstrap=199"), std::string::npos);
  const AnalysisSpec c = Load("analysis: {anova: {test: tobit, scale: common, bootstrap: 0}}\n");
  EXPECT_EQ(c.anova.scale, TobitScale::kCommon);
  EXPECT_EQ(c.anova.bootstrap, 0);
  const AnalysisSpec l = Load("analysis: {anova: {test: tobit, scale: [tav, height], bootstrap: 99}}\n");
  EXPECT_EQ(l.anova.scale, TobitScale::kFactors);
  EXPECT_EQ(l.anova.scale_factors, (std::vector<std::string>{"tav", "height"}));
  EXPECT_NE(DescribeAnalysis(l).find(" anova.scale=tav,height anova.bootstrap=99"), std::string::npos);
  EXPECT_EQ(DescribeAnalysis(p).find("scale"), std::string::npos);  // only tobit names them
  const AnalysisSpec w = Load("analysis: {anova: {weights: fit_se}}\n");
  EXPECT_EQ(w.anova.weights, AnovaWeights::kFitSe);
  EXPECT_NE(DescribeAnalysis(w).find(" anova.weights=fit_se"), std::string::npos);
  EXPECT_EQ(Load("analysis: {anova: {test: f, weights: none}}\n").anova.test, AnovaTest::kF);
}

TEST(AnalysisSpec, TheWildTestsKeysAreReadAndDescribed) {
  const AnalysisSpec d = Load("analysis: {anova: {test: wild}}\n");
  EXPECT_EQ(d.anova.test, AnovaTest::kWild);
  EXPECT_EQ(d.anova.hc, estimation::HcType::kHC3);
  EXPECT_EQ(d.anova.auxiliary, WildAuxiliary::kRademacher);
  EXPECT_EQ(d.anova.bootstrap, 999);  // the wild default, not tobit's 199
  EXPECT_NE(DescribeAnalysis(d).find(" anova.test=wild anova.hc=hc3 anova.auxiliary=rademacher anova.bootstrap=999"),
            std::string::npos)
      << DescribeAnalysis(d);
  const AnalysisSpec w = Load("analysis: {anova: {test: wild, hc: hc2, auxiliary: webb, bootstrap: 199}}\n");
  EXPECT_EQ(w.anova.hc, estimation::HcType::kHC2);
  EXPECT_EQ(w.anova.auxiliary, WildAuxiliary::kWebb);
  EXPECT_EQ(w.anova.bootstrap, 199);
  EXPECT_NE(DescribeAnalysis(w).find(" anova.hc=hc2 anova.auxiliary=webb anova.bootstrap=199"), std::string::npos);
  EXPECT_EQ(DescribeAnalysis(Load("analysis: {anova: {test: tobit}}\n")).find("anova.hc"), std::string::npos);
}

}  // namespace
}  // namespace vodoe::doe

namespace vodoe::doe {
namespace {

TEST(AnalysisSpecIdentVariants, MethodsAndInputsListsWithThePrimaryFirst) {
  const AnalysisSpec a = Load("analysis:\n  ident: {methods: [moesp, po-moesp], inputs: [true_position, vo_position]}\n");
  ASSERT_EQ(a.ident.methods.size(), 2u);
  EXPECT_EQ(a.ident.method, estimation::SubspaceMethod::kMoesp);
  EXPECT_EQ(a.ident.methods[1].name, "po-moesp");
  ASSERT_EQ(a.ident.inputs.size(), 2u);
  EXPECT_EQ(a.ident.inputs[0], IdentInput::kTruePosition);
  EXPECT_NE(DescribeAnalysis(a).find(" ident.methods=moesp,po-moesp ident.inputs=true_position,vo_position"),
            std::string::npos)
      << DescribeAnalysis(a);
  // The one-method shorthand keeps the description every earlier journal stored.
  const AnalysisSpec one = Load("analysis:\n  ident: {method: moesp}\n");
  EXPECT_EQ(one.ident.methods, std::vector<IdentMethodSpec>{IdentMethodSpec{.name = "moesp"}});
  EXPECT_EQ(DescribeAnalysis(one).find("ident.methods"), std::string::npos);
  EXPECT_EQ(DescribeAnalysis(AnalysisSpec{}).find("ident.inputs"), std::string::npos);
}

TEST(AnalysisSpecIdentVariants, BadListsAreNamedErrors) {
  EXPECT_NE(ErrorOf("analysis:\n  ident: {method: moesp, methods: [moesp]}\n")
                .find("give method (one) or methods (a list), not both"),
            std::string::npos);
  // A bare name that is neither built in nor registered (an external method is a mapping with a command).
  EXPECT_NE(ErrorOf("analysis:\n  ident: {methods: [n4sid]}\n")
                .find("expected moesp, po-moesp, indirect-po-moesp, a registered C++ method or a mapping {name, "
                      "command, order, timeout} of an external method, found 'n4sid'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("analysis:\n  ident: {inputs: [gps]}\n").find("expected vo_position or true_position, found 'gps'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("analysis:\n  ident: {methods: [moesp, moesp]}\n").find("lists moesp twice"), std::string::npos)
      << ErrorOf("analysis:\n  ident: {methods: [moesp, moesp]}\n");
  EXPECT_NE(ErrorOf("analysis:\n  ident: {inputs: []}\n").find("must list at least one of vo_position, true_position"),
            std::string::npos)
      << ErrorOf("analysis:\n  ident: {inputs: []}\n");
}

}  // namespace
}  // namespace vodoe::doe
