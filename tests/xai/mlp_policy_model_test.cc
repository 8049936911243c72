#include "xai/mlp_policy_model.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "tests/xai/test_models.h"
#include "xai/explainer.h"
#include "xai/randomisation_check.h"
#include "xai/saliency.h"

namespace utm::xai {
namespace {

// A small paper-shaped network (6 -> 16 -> 8 -> 4) behind a normaliser with non-trivial
// statistics (feature j has mean j and std 1 + j).
MlpPolicyModel makeModel(std::uint64_t seed) {
  auto net = policy::Mlp<float>::orthogonal({6, 16, 8, 4}, std::sqrt(2.0), 1.0, seed);
  policy::Normalizer norm(6);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    std::vector<float> x(6);
    for (int j = 0; j < 6; ++j) x[j] = static_cast<float>(j + (1.0 + j) * n(rng));
    norm.update(x);
  }
  norm.freeze();
  return MlpPolicyModel(net, norm);
}

TEST(MlpPolicyModelTest, GradientsMatchFiniteDifferencesInRawUnits) {
  const MlpPolicyModel m = makeModel(1);
  EXPECT_EQ(m.obsDim(), 6);
  EXPECT_EQ(m.numActions(), 4);
  const std::vector<float> obs{0.3f, 1.5f, 1.0f, 4.0f, 2.0f, 6.5f};
  for (auto target : {AttributionTarget::kChosenLogit, AttributionTarget::kLogProb}) {
    std::vector<double> g(6);
    targetGradient(m, obs, 2, target, g);
    for (int j = 0; j < 6; ++j) {
      auto xp = obs, xm = obs;
      const float h = 0.02f * (1.0f + j);
      xp[j] += h;
      xm[j] -= h;
      const double fd =
          (targetValue(m, xp, 2, target) - targetValue(m, xm, 2, target)) / (xp[j] - xm[j]);
      EXPECT_NEAR(g[j], fd, 2e-3 + 1e-2 * std::abs(fd)) << j << " " << targetName(target);
    }
  }
}

TEST(MlpPolicyModelTest, LogProbOverrideEqualsDefaultImplementation) {
  const MlpPolicyModel m = makeModel(2);
  const std::vector<float> obs{1.0f, 0.0f, 2.0f, 3.0f, 5.0f, 4.0f};
  std::vector<float> fast(6), slow(6);
  m.logProbGradient(obs, 1, fast);
  m.PolicyModel::logProbGradient(obs, 1, slow);
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(fast[j], slow[j], 1e-5);
}

TEST(MlpPolicyModelTest, CascadingRandomisationReplacesLayersTopDown) {
  const MlpPolicyModel m = makeModel(3);
  const auto stages = cascadingRandomisation(m, 99);
  ASSERT_EQ(stages.size(), 3u);
  EXPECT_EQ(stages[0].name, "cascade:2");
  EXPECT_EQ(stages[2].name, "cascade:0");
  const auto& net = m.network();
  // Stage 0 keeps layers 0 and 1, replaces layer 2; the last stage replaces every layer.
  EXPECT_TRUE(stages[0].model.network().weight(0).isApprox(net.weight(0)));
  EXPECT_TRUE(stages[0].model.network().weight(1).isApprox(net.weight(1)));
  EXPECT_FALSE(stages[0].model.network().weight(2).isApprox(net.weight(2)));
  for (int l = 0; l < 3; ++l) {
    EXPECT_FALSE(stages[2].model.network().weight(l).isApprox(net.weight(l))) << l;
  }
  // Same seed, same copies.
  const auto again = cascadingRandomisation(m, 99);
  EXPECT_TRUE(again[2].model.network().weight(0).isApprox(stages[2].model.network().weight(0)));
  // The hook plugs straight into the randomisation check.
  const auto decisions = testing::syntheticDecisions(m, 5, 20, 1);
  std::vector<NamedModel> named;
  for (const auto& s : stages) named.push_back({s.name, &s.model});
  const auto r = randomisationCheck(m, named, decisions, AttributionTarget::kChosenLogit);
  ASSERT_EQ(r.stages.size(), 3u);
  for (const auto& s : r.stages) EXPECT_LT(s.spearman, 0.999) << s.name;
  EXPECT_FALSE(stages[0].full);
  EXPECT_TRUE(stages[2].full);
}

TEST(MlpPolicyModelTest, InputScaleTurnsRawGradientIntoNormalisedSpaceGradient) {
  const MlpPolicyModel m = makeModel(4);
  const std::vector<double> s = m.inputScale();
  ASSERT_EQ(s.size(), 6u);
  // makeModel's feature j has std 1 + j; the scale is the normaliser's fitted std.
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(s[j], 1.0 + j, 0.15 * (1.0 + j)) << j;
  const std::vector<float> obs{0.3f, 1.5f, 1.0f, 4.0f, 2.0f, 6.5f};
  std::vector<double> raw(6);
  saliency(m, obs, 1, AttributionTarget::kChosenLogit, raw);
  // d logit / d z straight from the network at the normalised input.
  std::vector<float> z(6), gz(6), w(4, 0.0f);
  w[1] = 1.0f;
  m.normalizer().normalize(obs, z);
  policy::Mlp<float>::Workspace ws;
  m.network().inputGradient(z, w, gz, ws);
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(raw[j] * s[j], std::abs(gz[j]), 1e-5) << j;
}

TEST(MlpPolicyModelTest, FullRandomisationsAreDistinctFullCopies) {
  const MlpPolicyModel m = makeModel(5);
  const auto copies = fullRandomisations(m, 7, 3);
  ASSERT_EQ(copies.size(), 3u);
  EXPECT_EQ(copies[0].name, "full:1");
  EXPECT_EQ(copies[2].name, "full:3");
  for (const auto& c : copies) {
    EXPECT_TRUE(c.full);
    EXPECT_EQ(c.model.network().sizes(), m.network().sizes());
    EXPECT_FALSE(c.model.network().weight(0).isApprox(m.network().weight(0)));
  }
  EXPECT_FALSE(copies[0].model.network().weight(0).isApprox(copies[1].model.network().weight(0)));
  EXPECT_TRUE(fullRandomisations(m, 7, 1)[0].model.network().weight(1).isApprox(
      copies[0].model.network().weight(1)));
  EXPECT_TRUE(fullRandomisations(m, 7, 0).empty());
}

TEST(MlpPolicyModelTest, RejectsMismatchedNormaliser) {
  auto net = policy::Mlp<float>::orthogonal({3, 4, 2}, 1.0, 1.0, 1);
  EXPECT_THROW(MlpPolicyModel(net, policy::Normalizer(4)), std::invalid_argument);
  auto one = policy::Mlp<float>::orthogonal({3, 4, 1}, 1.0, 1.0, 1);
  EXPECT_THROW(MlpPolicyModel(one, policy::Normalizer(3)), std::invalid_argument);
}

}  // namespace
}  // namespace utm::xai

namespace utm::xai {
namespace {

// Scale figures for the report (not run by default; takes ~1 min):
//   utm_xai_tests --gtest_also_run_disabled_tests --gtest_filter='*PaperSizedPipeline*'
// A paper-sized 36 -> 256 -> 128 -> 6 network (orthogonal init, untrained) behind a normaliser
// fitted on 200 synthetic episodes x 300 steps with feature scales from 0.5 to 20.
TEST(MlpPolicyModelTest, DISABLED_PaperSizedPipeline) {
  const int d = 36, episodes = 200, steps = 300;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Decision> decisions;
  policy::Normalizer norm(d);
  for (int e = 0; e < episodes; ++e) {
    for (int s = 0; s < steps; ++s) {
      Decision dec;
      dec.episode = e;
      dec.step = s;
      dec.obs.resize(d);
      for (int j = 0; j < d; ++j) dec.obs[j] = static_cast<float>((0.5 + j * 0.55) * n(rng));
      dec.adversary_distance = 60.0 * (1.0 - static_cast<double>(s) / steps);
      norm.update(dec.obs);
      decisions.push_back(std::move(dec));
    }
  }
  norm.freeze();
  const MlpPolicyModel model(
      policy::Mlp<float>::orthogonal(policy::paperSizes(d, 6), std::sqrt(2.0), 0.01, 7), norm);
  const MlpPolicyModel baseline(
      policy::Mlp<float>::orthogonal(policy::paperSizes(d, 6), std::sqrt(2.0), 0.01, 8), norm);
  for (auto& dec : decisions) {
    dec.probs = actionProbabilities(model, dec.obs);
    dec.action = argmax(dec.probs);
  }
  const auto stages = cascadingRandomisation(model, 99);
  ExplainInput in;
  in.policy = &model;
  in.baseline = &baseline;
  for (const auto& s : stages) in.randomised.push_back({s.name, &s.model});
  in.decisions = decisions;
  const auto t0 = std::chrono::steady_clock::now();
  const ExplainReport r = explain(in);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("decisions %d, explain() %.1f s\n", r.decisions, secs);
  std::printf("latency mean %.2f us std %.2f us rate %.0f Hz\n", r.latency.mean_us,
              r.latency.std_us, r.latency.decision_rate_hz);
  std::printf("consistency %.4f +- %.4f, transparency %.3f, confident %.3f\n", r.consistency.mean,
              r.consistency.std, r.transparency, r.confident_ratio);
  for (const auto& e : r.ig.errors) {
    std::printf("IG %d steps pooled error %.2e\n", e.steps, e.pooled_error);
  }
  for (const auto& s : r.randomisation->stages) {
    std::printf("randomisation %s spearman %.3f per-decision %.3f\n", s.name.c_str(), s.spearman,
                s.mean_per_decision);
  }
  std::printf("deletion AUC saliency %.3f random %.3f; permutation kendall %.3f\n",
              r.deletion.auc_saliency, r.deletion.auc_random, r.permutation.kendall_vs_saliency);
  EXPECT_LT(r.ig.errors.back().pooled_error, 0.05);
}

}  // namespace
}  // namespace utm::xai
