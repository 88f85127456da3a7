// Tests of the report sections of the studies: the identified-models-against-truth section says
// when the truth is unknown, and otherwise tabulates every variant with the finding naming the
// closest; the transform section shows the rates under each transform side by side.
#include "results/report_studies.h"

#include <gtest/gtest.h>

#include "results/synthetic_campaign.h"

namespace vodoe::results {
namespace {

doe::CampaignResults Campaign(int campaigns) {
  return testing::MakeCampaign(testing::TwoLevelDesign({"height", "yf", "light"}), campaigns,
                               [](doe::FlightResult& f, const doe::DesignRun& run) {
                                 for (int a = 0; a < doe::kAxes; ++a) {
                                   f.noise[a].truth_known = true;
                                   f.noise[a].truth.n = 1e-3 * (1 + run.levels[0].level_index);
                                   f.noise[a].fit.n = f.noise[a].truth.n * (1.0 + 0.05 * ((f.run * 7 + f.campaign * 3 + a) % 5));
                                   f.noise[a].fit.k = 0.01 * (1 + (f.run + f.campaign) % 3);
                                 }
                                 for (const char* input : {"vo_position", "true_position"}) {
                                   doe::IdentVariant v;
                                   v.method = "po-moesp";
                                   v.input = input;
                                   v.ident.ok = true;
                                   v.truth_known = true;
                                   v.eig_abs = {0.99, 0.9};
                                   v.eig_abs_true = {0.995, 0.95};
                                   v.rel_h2_error = v.input == "vo_position" ? 2.0 : 0.5;
                                   v.rel_h2_noise_error = 0.3;
                                   v.rel_freq_error = 1.0;
                                   f.ident_variants.push_back(v);
                                 }
                               });
}

TEST(IdentificationTruthSection, SaysWhenTheTruthIsUnknown) {
  doe::CampaignResults r = Campaign(1);
  for (auto& f : r.flights) f.ident_variants.clear();
  EXPECT_NE(IdentificationTruthSection(r).find("No flight has a known state-space truth"), std::string::npos);
}

TEST(IdentificationTruthSection, TabulatesEveryVariantAndNamesTheClosest) {
  const std::string html = IdentificationTruthSection(Campaign(2));
  EXPECT_NE(html.find("<td class=\"text\">po-moesp</td><td class=\"text\">true_position</td><td class=\"text\">rel_h2_error</td><td>16</td>"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("Closest to the true input channel: po-moesp with u = true_position (mean relative H2 error 0.5)"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("4 times as large"), std::string::npos);
  EXPECT_NE(html.find("eig_abs_2"), std::string::npos);
  EXPECT_NE(html.find("<th>error 5 %</th><th>25 %</th><th>median</th><th>75 %</th><th>95 %</th>"), std::string::npos) << html;
  EXPECT_NE(html.find("No model was dropped"), std::string::npos) << html;
}

TEST(IdentificationTruthSection, CountsTheModelsDroppedPerCell) {
  doe::CampaignResults r = Campaign(2);
  for (doe::FlightResult& f : r.flights) f.state_space_truth.alone = true;
  // One failed identification in the flight of the first run of campaign 0 (design point of that run).
  doe::IdentVariant& v = r.flights[0].ident_variants[0];
  v.ident.ok = false;
  v.truth_known = false;
  const std::string cell = std::to_string(r.flights[0].design_point);
  const std::string html = IdentificationTruthSection(r);
  EXPECT_NE(html.find("Models dropped per design cell"), std::string::npos) << html;
  EXPECT_NE(html.find("<td class=\"text\">po-moesp</td><td class=\"text\">vo_position</td><td>" + cell +
                      "</td><td>1</td><td>0</td><td>1</td>"),
            std::string::npos)
      << html;
}

TEST(TransformSection, RatesUnderEachTransformSideBySide) {
  doe::CampaignResults r = Campaign(3);
  testing::AddAnova(r);
  EXPECT_NE(TransformSection(r, 0.05).find("hold no ANOVAs under the transforms"), std::string::npos);
  r.anova_transforms = {{.transform = "none", .anova = r.anova}, {.transform = "log", .anova = r.anova}};
  const std::string html = TransformSection(r, 0.05);
  EXPECT_NE(html.find("<th>none</th><th>log</th><th>Box–Cox λ</th>"), std::string::npos) << html;
  EXPECT_NE(html.find("<td class=\"text\">N_x</td><td class=\"text\">height</td>"), std::string::npos) << html;
  EXPECT_NE(html.find("none: mean |type-I error − α|"), std::string::npos) << html;
}

}  // namespace
}  // namespace vodoe::results
