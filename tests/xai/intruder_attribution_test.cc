#include "xai/intruder_attribution.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "utm/intruder_observation.h"

namespace utm::xai {
namespace {

constexpr int kSlots = 3;
constexpr int kDim = kFleetOwnDim + kSlots * kFleetIntruderDim;

int slotFeature(int k, int f) { return kFleetOwnDim + k * kFleetIntruderDim + f; }

// Hand-built net (identity normaliser, so z = x): every slot is encoded by one feature,
// e_k = tanh(tanh(x_k[kFiTcpa])); attention scores s_k = 10 tanh(2 e_k) concentrate the weight on
// the slot with the largest kFiTcpa; logits are (pooled, -pooled).
SetPolicyModel handBuiltModel() {
  policy::IntruderSetNet<float> net({kFleetOwnDim, kFleetIntruderDim, kSlots, 1, 1, {}, 2});
  const auto p = net.params();
  float* enc = net.encoderIn(p).data();
  net.encoder().weightIn(enc, 0)(0, kFiTcpa) = 1.0f;
  net.encoder().weightIn(enc, 1)(0, 0) = 1.0f;
  float* att = net.attentionIn(p).data();
  net.attentionNet().weightIn(att, 0)(0, 0) = 2.0f;
  net.attentionNet().weightIn(att, 1)(0, 0) = 10.0f;
  float* trunk = net.trunkIn(p).data();
  net.trunk().weightIn(trunk, 0)(0, kFleetOwnDim) = 1.0f;
  net.trunk().weightIn(trunk, 0)(1, kFleetOwnDim) = -1.0f;
  return SetPolicyModel(std::move(net), policy::Normalizer(kDim));
}

// Random net behind a normaliser whose statistics depend on the feature but are shared by the
// slots (so the policy is permutation-invariant in the raw slots too).
SetPolicyModel randomModel(std::uint64_t seed) {
  std::vector<double> mean(kDim), m2(kDim);
  for (int j = 0; j < kDim; ++j) {
    const int f = j < kFleetOwnDim ? j : (j - kFleetOwnDim) % kFleetIntruderDim;
    mean[j] = 0.2 * f;
    m2[j] = 50.0 * (1.0 + 0.1 * f) * (1.0 + 0.1 * f);
  }
  policy::Normalizer norm(kDim);
  norm.setState(50.0, mean, m2, 10.0, 1e-8, true);
  const policy::SetNetShape shape{kFleetOwnDim, kFleetIntruderDim, kSlots, 4, 3, {6}, 4};
  return SetPolicyModel(policy::IntruderSetNet<float>::orthogonal(shape, 1.4, 1.0, seed), norm);
}

// Gaussian own block and real slots (distance > 0) where `valid` is set, zero padding elsewhere.
Decision makeDecision(std::uint64_t seed, const std::vector<bool>& valid) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Decision d;
  d.obs.assign(kDim, 0.0f);
  for (int j = 0; j < kFleetOwnDim; ++j) d.obs[j] = static_cast<float>(n(rng));
  for (int k = 0; k < kSlots; ++k) {
    if (!valid[k]) continue;
    for (int f = 0; f < kFleetIntruderDim; ++f)
      d.obs[slotFeature(k, f)] = static_cast<float>(n(rng));
    d.obs[slotFeature(k, kFiDistance)] = static_cast<float>(1.0 + std::abs(n(rng)));
  }
  return d;
}

TEST(IntruderAttributionTest, DominantSlotDrivesAttentionAndGradient) {
  const SetPolicyModel m = handBuiltModel();
  Decision d = makeDecision(1, {true, true, true});
  d.obs[slotFeature(0, kFiTcpa)] = 0.0f;
  d.obs[slotFeature(1, kFiTcpa)] = -0.5f;
  d.obs[slotFeature(2, kFiTcpa)] = 1.0f;  // the dominant slot
  const std::vector<Decision> decisions{d};
  const auto r = intruderAttributions(m, decisions);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].action, 0);  // pooled ~ e_2 > 0
  EXPECT_EQ(r[0].valid_slots, 3);
  EXPECT_EQ(r[0].max_attention_slot, 2);
  EXPECT_EQ(r[0].max_gradient_slot, 2);
  EXPECT_GT(r[0].attention[2], 0.99);
  EXPECT_GT(r[0].gradient[2], 0.9);
  const auto s = summariseIntruderAttributions(r);
  EXPECT_EQ(s.decisions, 1);
  EXPECT_EQ(s.decisions_with_intruders, 1);
  EXPECT_DOUBLE_EQ(s.mean_valid_slots, 3.0);
  EXPECT_LT(s.mean_attention_slot0, 0.01);
  EXPECT_DOUBLE_EQ(s.top_attention_is_slot0, 0.0);
  EXPECT_DOUBLE_EQ(s.gradient_agrees_with_attention, 1.0);
}

TEST(IntruderAttributionTest, PerDecisionValuesAndSummaryAreInRange) {
  const SetPolicyModel m = randomModel(2);
  std::vector<Decision> decisions;
  for (int i = 0; i < 40; ++i) {
    decisions.push_back(makeDecision(10 + i, {i % 4 != 0, i % 4 == 1, i % 3 == 0}));
  }
  const auto r = intruderAttributions(m, decisions);
  ASSERT_EQ(r.size(), decisions.size());
  int with = 0;
  double slots = 0.0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    ASSERT_EQ(r[i].attention.size(), static_cast<std::size_t>(kSlots));
    ASSERT_EQ(r[i].gradient.size(), static_cast<std::size_t>(kSlots));
    EXPECT_EQ(r[i].action, greedyAction(m, decisions[i].obs));
    std::vector<float> mask(kSlots);
    intruderMaskOf(decisions[i].obs, mask);
    double att = 0.0, grad = 0.0;
    int valid = 0;
    for (int k = 0; k < kSlots; ++k) {
      EXPECT_GE(r[i].attention[k], 0.0);
      EXPECT_LE(r[i].attention[k], 1.0);
      EXPECT_GE(r[i].gradient[k], 0.0);
      EXPECT_LE(r[i].gradient[k], 1.0);
      if (mask[k] > 0.5f) {
        ++valid;
      } else {
        EXPECT_EQ(r[i].attention[k], 0.0) << i << " " << k;
        EXPECT_EQ(r[i].gradient[k], 0.0) << i << " " << k;
      }
      att += r[i].attention[k];
      grad += r[i].gradient[k];
    }
    EXPECT_EQ(r[i].valid_slots, valid) << i;
    slots += valid;
    if (valid == 0) {
      EXPECT_EQ(r[i].max_attention_slot, -1);
      EXPECT_EQ(r[i].max_gradient_slot, -1);
      EXPECT_EQ(att, 0.0);
      continue;
    }
    ++with;
    EXPECT_NEAR(att, 1.0, 1e-6) << i;
    EXPECT_NEAR(grad, 1.0, 1e-9) << i;
    EXPECT_GT(mask[r[i].max_attention_slot], 0.5f) << i;
    EXPECT_GT(mask[r[i].max_gradient_slot], 0.5f) << i;
  }
  const auto s = summariseIntruderAttributions(r);
  EXPECT_EQ(s.decisions, 40);
  EXPECT_EQ(s.decisions_with_intruders, with);
  EXPECT_LT(with, 40);  // some decisions have no intruder
  EXPECT_DOUBLE_EQ(s.mean_valid_slots, slots / 40.0);
  for (double v :
       {s.mean_attention_slot0, s.top_attention_is_slot0, s.gradient_agrees_with_attention}) {
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 1.0);
  }
}

TEST(IntruderAttributionTest, PermutingValidSlotsPermutesTheAttribution) {
  const SetPolicyModel m = randomModel(3);
  const Decision d = makeDecision(4, {true, true, true});
  // Slot k of the permuted observation is slot perm[k] of the original.
  const int perm[kSlots] = {2, 0, 1};
  Decision p = d;
  for (int k = 0; k < kSlots; ++k) {
    for (int f = 0; f < kFleetIntruderDim; ++f) {
      p.obs[slotFeature(k, f)] = d.obs[slotFeature(perm[k], f)];
    }
  }
  const std::vector<Decision> decisions{d, p};
  const auto r = intruderAttributions(m, decisions);
  EXPECT_EQ(r[0].action, r[1].action);
  for (int k = 0; k < kSlots; ++k) {
    EXPECT_NEAR(r[1].attention[k], r[0].attention[perm[k]], 1e-5) << k;
    EXPECT_NEAR(r[1].gradient[k], r[0].gradient[perm[k]], 1e-4) << k;
  }
  EXPECT_EQ(perm[r[1].max_attention_slot], r[0].max_attention_slot);
  EXPECT_EQ(perm[r[1].max_gradient_slot], r[0].max_gradient_slot);
}

TEST(IntruderAttributionTest, SummaryOfHandWrittenAttributions) {
  IntruderAttribution none;
  none.attention.assign(kSlots, 0.0);
  none.gradient.assign(kSlots, 0.0);
  IntruderAttribution a = none;  // two intruders, both explanations name slot 0
  a.valid_slots = 2;
  a.attention = {0.7, 0.3, 0.0};
  a.max_attention_slot = a.max_gradient_slot = 0;
  IntruderAttribution b = none;  // three intruders, attention slot 1, gradient slot 2
  b.valid_slots = 3;
  b.attention = {0.1, 0.6, 0.3};
  b.max_attention_slot = 1;
  b.max_gradient_slot = 2;
  const std::vector<IntruderAttribution> all{none, a, b};
  const auto s = summariseIntruderAttributions(all);
  EXPECT_EQ(s.decisions, 3);
  EXPECT_EQ(s.decisions_with_intruders, 2);
  EXPECT_DOUBLE_EQ(s.mean_valid_slots, 5.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.mean_attention_slot0, 0.4);
  EXPECT_DOUBLE_EQ(s.top_attention_is_slot0, 0.5);
  EXPECT_DOUBLE_EQ(s.gradient_agrees_with_attention, 0.5);

  const auto empty = summariseIntruderAttributions({});
  EXPECT_EQ(empty.decisions, 0);
  EXPECT_TRUE(std::isnan(empty.mean_valid_slots));
  EXPECT_TRUE(std::isnan(empty.mean_attention_slot0));
  const std::vector<IntruderAttribution> only_none{none};
  const auto no_intruders = summariseIntruderAttributions(only_none);
  EXPECT_DOUBLE_EQ(no_intruders.mean_valid_slots, 0.0);
  EXPECT_TRUE(std::isnan(no_intruders.top_attention_is_slot0));
}

TEST(IntruderAttributionTest, RejectsAnObservationOfTheWrongSize) {
  const SetPolicyModel m = randomModel(5);
  std::vector<Decision> decisions(1);
  decisions[0].obs.assign(kDim - 1, 1.0f);
  EXPECT_THROW(intruderAttributions(m, decisions), std::invalid_argument);
}

}  // namespace
}  // namespace utm::xai
