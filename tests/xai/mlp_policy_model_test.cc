#include "xai/mlp_policy_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/xai/test_models.h"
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
}

TEST(MlpPolicyModelTest, RejectsMismatchedNormaliser) {
  auto net = policy::Mlp<float>::orthogonal({3, 4, 2}, 1.0, 1.0, 1);
  EXPECT_THROW(MlpPolicyModel(net, policy::Normalizer(4)), std::invalid_argument);
  auto one = policy::Mlp<float>::orthogonal({3, 4, 1}, 1.0, 1.0, 1);
  EXPECT_THROW(MlpPolicyModel(one, policy::Normalizer(3)), std::invalid_argument);
}

}  // namespace
}  // namespace utm::xai
