#include "xai/set_policy_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "policy/fleet_actor.h"
#include "utm/intruder_observation.h"
#include "xai/consistency.h"
#include "xai/saliency.h"

namespace utm::xai {
namespace {

constexpr int kSlots = 3;
constexpr int kActions = 4;
constexpr int kDim = kFleetOwnDim + kSlots * kFleetIntruderDim;

// Normaliser statistics of raw feature j: own feature f has mean 0.5 f - 3 and std 1 + 0.1 f;
// slot feature f (the same in every slot) has mean 0.3 f + 1 and std 0.5 + 0.2 f.
double featureMean(int j) {
  if (j < kFleetOwnDim) return 0.5 * j - 3.0;
  return 0.3 * ((j - kFleetOwnDim) % kFleetIntruderDim) + 1.0;
}
double featureStd(int j) {
  if (j < kFleetOwnDim) return 1.0 + 0.1 * j;
  return 0.5 + 0.2 * ((j - kFleetOwnDim) % kFleetIntruderDim);
}

// Index of feature f of slot k in an observation.
int slotFeature(int k, int f) { return kFleetOwnDim + k * kFleetIntruderDim + f; }

policy::Normalizer makeNormalizer() {
  constexpr double kCount = 100.0;
  std::vector<double> mean(kDim), m2(kDim);
  for (int j = 0; j < kDim; ++j) {
    mean[j] = featureMean(j);
    m2[j] = kCount * featureStd(j) * featureStd(j);
  }
  policy::Normalizer norm(kDim);
  norm.setState(kCount, mean, m2, 10.0, 1e-8, true);
  return norm;
}

// Fleet layout, K = 3, tiny widths.
SetPolicyModel makeModel(std::uint64_t seed) {
  const policy::SetNetShape shape{kFleetOwnDim, kFleetIntruderDim, kSlots, 4, 3, {6}, kActions};
  return SetPolicyModel(policy::IntruderSetNet<float>::orthogonal(shape, 1.4, 1.0, seed),
                        makeNormalizer());
}

// Raw observation within 1.5 std of the normaliser mean (far from the clip) whose slots are real
// where `valid` is set (distance feature > 0) and all zero otherwise.
std::vector<float> makeObs(std::uint64_t seed, const std::vector<bool>& valid) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::vector<float> obs(kDim, 0.0f);
  for (int j = 0; j < kFleetOwnDim; ++j) {
    obs[j] = static_cast<float>(featureMean(j) + featureStd(j) * u(rng));
  }
  for (int k = 0; k < kSlots; ++k) {
    if (!valid[k]) continue;
    for (int f = 0; f < kFleetIntruderDim; ++f) {
      const int j = slotFeature(k, f);
      const double z = f == kFiDistance ? std::abs(u(rng)) : u(rng);
      obs[j] = static_cast<float>(featureMean(j) + featureStd(j) * z);
    }
  }
  return obs;
}

bool inSlot(int j, int k) {
  const int first = slotFeature(k, 0);
  return j >= first && j < first + kFleetIntruderDim;
}

TEST(SetPolicyModelTest, GradientsMatchFiniteDifferencesInRawUnits) {
  const SetPolicyModel m = makeModel(1);
  EXPECT_EQ(m.obsDim(), kDim);
  EXPECT_EQ(m.numActions(), kActions);
  EXPECT_EQ(m.maxIntruders(), kSlots);
  const std::vector<float> obs = makeObs(2, {true, true, false});
  for (auto target : {AttributionTarget::kChosenLogit, AttributionTarget::kLogProb}) {
    for (int action : {0, 3}) {
      std::vector<double> g(kDim);
      targetGradient(m, obs, action, target, g);
      double largest = 0.0;  // in normalised units: the check is not vacuous
      for (int j = 0; j < kDim; ++j) {
        if (inSlot(j, 2)) continue;  // padded: checked in PaddedSlotsGetZeroGradient
        auto xp = obs, xm = obs;
        const float h = static_cast<float>(0.02 * featureStd(j));
        xp[j] += h;
        xm[j] -= h;
        const double fd =
            (targetValue(m, xp, action, target) - targetValue(m, xm, action, target)) /
            (xp[j] - xm[j]);
        // Compared in normalised units (times the feature's std).
        const double s = featureStd(j);
        EXPECT_NEAR(g[j] * s, fd * s, 2e-3 + 1e-2 * std::abs(fd * s))
            << j << " " << targetName(target) << " action " << action;
        largest = std::max(largest, std::abs(g[j] * s));
      }
      EXPECT_GT(largest, 0.05);
    }
  }
}

TEST(SetPolicyModelTest, PaddedSlotsGetZeroGradient) {
  const SetPolicyModel m = makeModel(3);
  const std::vector<float> obs = makeObs(4, {true, false, true});  // non-contiguous slots
  std::vector<float> logit(kDim), logp(kDim), gz(kDim);
  m.logitGradient(obs, 1, logit);
  m.logProbGradient(obs, 1, logp);
  m.normalizedLogitGradient(obs, 1, gz);
  double valid_norm = 0.0;
  for (int j = 0; j < kDim; ++j) {
    if (inSlot(j, 1)) {
      EXPECT_EQ(logit[j], 0.0f) << j;
      EXPECT_EQ(logp[j], 0.0f) << j;
      EXPECT_EQ(gz[j], 0.0f) << j;
    } else if (j >= kFleetOwnDim) {
      valid_norm += std::abs(logit[j]);
    }
  }
  EXPECT_GT(valid_norm, 0.0);
  // The padded slot's features (other than its distance, which defines the mask) are ignored.
  std::vector<float> a(kActions), b(kActions);
  m.logits(obs, a);
  auto changed = obs;
  changed[slotFeature(1, kFiRelF)] = 7.0f;
  m.logits(changed, b);
  for (int i = 0; i < kActions; ++i) EXPECT_EQ(a[i], b[i]) << i;
}

TEST(SetPolicyModelTest, LogProbOverrideEqualsDefaultImplementation) {
  const SetPolicyModel m = makeModel(5);
  const std::vector<float> obs = makeObs(6, {true, true, true});
  std::vector<float> fast(kDim), slow(kDim);
  m.logProbGradient(obs, 2, fast);
  m.PolicyModel::logProbGradient(obs, 2, slow);
  for (int j = 0; j < kDim; ++j) EXPECT_NEAR(fast[j], slow[j], 1e-5) << j;
}

TEST(SetPolicyModelTest, BatchLogitsEqualsLogitsPerRow) {
  const SetPolicyModel m = makeModel(7);
  const std::vector<std::vector<bool>> valid{
      {true, true, true}, {false, false, false}, {true, false, false}, {false, true, true}};
  std::vector<float> obs;
  for (std::size_t i = 0; i < valid.size(); ++i) {
    const auto o = makeObs(10 + i, valid[i]);
    obs.insert(obs.end(), o.begin(), o.end());
  }
  const int n = static_cast<int>(valid.size());
  std::vector<float> batch(n * kActions);
  m.batchLogits(obs, n, batch);
  for (int i = 0; i < n; ++i) {
    std::vector<float> one(kActions);
    m.logits(std::span<const float>(obs).subspan(i * kDim, kDim), one);
    for (int a = 0; a < kActions; ++a) EXPECT_NEAR(batch[i * kActions + a], one[a], 1e-6) << i;
  }
}

TEST(SetPolicyModelTest, MatchesFleetActorWithTheObservationMask) {
  const SetPolicyModel m = makeModel(8);
  policy::FleetActor actor(m.network(), m.normalizer());
  const std::vector<float> obs = makeObs(9, {true, false, true});
  Eigen::MatrixXf raw = Eigen::Map<const Eigen::MatrixXf>(obs.data(), kDim, 1);
  Eigen::MatrixXf mask(kSlots, 1);
  mask << 1.0f, 0.0f, 1.0f;
  Eigen::MatrixXf expected;
  actor.logitsBatch(raw, mask, expected);
  std::vector<float> z(kActions), att(kSlots);
  m.logits(obs, z);
  for (int a = 0; a < kActions; ++a) EXPECT_NEAR(z[a], expected(a, 0), 1e-6) << a;
  m.attention(obs, att);
  for (int k = 0; k < kSlots; ++k) EXPECT_NEAR(att[k], actor.attention()(k, 0), 1e-6) << k;
  EXPECT_EQ(att[1], 0.0f);
  EXPECT_NEAR(att[0] + att[2], 1.0f, 1e-6);
}

TEST(SetPolicyModelTest, InputScaleTurnsRawGradientIntoNormalisedSpaceGradient) {
  const SetPolicyModel m = makeModel(11);
  const std::vector<double> s = m.inputScale();
  ASSERT_EQ(s.size(), static_cast<std::size_t>(kDim));
  for (int j = 0; j < kDim; ++j) EXPECT_NEAR(s[j], featureStd(j), 1e-6) << j;
  const std::vector<float> obs = makeObs(12, {true, true, false});
  std::vector<float> raw(kDim), gz(kDim);
  m.logitGradient(obs, 0, raw);
  m.normalizedLogitGradient(obs, 0, gz);
  for (int j = 0; j < kDim; ++j) EXPECT_NEAR(raw[j] * s[j], gz[j], 1e-5) << j;
}

TEST(SetPolicyModelTest, SaliencyAndConsistencyRunOnIt) {
  const SetPolicyModel m = makeModel(13);
  std::vector<Decision> decisions;
  for (int e = 0; e < 10; ++e) {
    for (int s = 0; s < 6; ++s) {
      Decision d;
      d.episode = e;
      d.step = s;
      d.obs = makeObs(100 + e * 10 + s, {true, s % 2 == 0, s % 3 == 0});
      d.probs = actionProbabilities(m, d.obs);
      d.action = argmax(d.probs);
      decisions.push_back(std::move(d));
    }
  }
  for (auto target : {AttributionTarget::kChosenLogit, AttributionTarget::kLogProb}) {
    const AttributionMatrix sal = saliencyMatrix(m, decisions, target);
    ASSERT_EQ(sal.rows, static_cast<int>(decisions.size()));
    ASSERT_EQ(sal.cols, kDim);
    for (double v : sal.data) {
      EXPECT_TRUE(std::isfinite(v));
      EXPECT_GE(v, 0.0);
    }
    const Consistency c = attributionConsistency(sal, decisions);
    EXPECT_EQ(c.pairs.size(), 10u);
    EXPECT_TRUE(std::isfinite(c.mean)) << targetName(target);
    EXPECT_TRUE(std::isfinite(c.std)) << targetName(target);
  }
}

TEST(SetPolicyModelTest, BuildsFromASetNetworkCheckpointOnly) {
  const SetPolicyModel m = makeModel(14);
  policy::Checkpoint fleet;
  fleet.set_policy = m.network();
  fleet.normalizer = m.normalizer();
  const SetPolicyModel from(fleet);
  const std::vector<float> obs = makeObs(15, {true, true, true});
  std::vector<float> a(kActions), b(kActions);
  m.logits(obs, a);
  from.logits(obs, b);
  for (int i = 0; i < kActions; ++i) EXPECT_EQ(a[i], b[i]) << i;

  policy::Checkpoint mlp;
  mlp.policy = policy::Mlp<float>::orthogonal({kDim, 4, kActions}, 1.0, 1.0, 1);
  mlp.normalizer = m.normalizer();
  EXPECT_THROW(SetPolicyModel{mlp}, std::invalid_argument);
}

TEST(SetPolicyModelTest, RejectsWrongLayoutOutputsOrNormaliser) {
  const auto net = [](int own, int outputs) {
    return policy::IntruderSetNet<float>::orthogonal(
        {own, kFleetIntruderDim, kSlots, 4, 3, {6}, outputs}, 1.0, 1.0, 1);
  };
  EXPECT_THROW(SetPolicyModel(net(4, kActions), policy::Normalizer(4 + kSlots * kFleetIntruderDim)),
               std::invalid_argument);
  EXPECT_THROW(SetPolicyModel(net(kFleetOwnDim, 1), makeNormalizer()), std::invalid_argument);
  EXPECT_THROW(SetPolicyModel(net(kFleetOwnDim, kActions), policy::Normalizer(kDim - 1)),
               std::invalid_argument);
}

}  // namespace
}  // namespace utm::xai
