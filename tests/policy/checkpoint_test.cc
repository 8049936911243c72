#include "policy/checkpoint.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "policy/checkpoint.pb.h"

namespace utm::policy {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class CheckpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("utm_ckpt_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A moment buffer in the params() layout: `value` in every weight/bias, 0 in the padding.
  static std::vector<float> shapedConstant(const Mlp<float>& net, float value) {
    Mlp<float> tmp(net.sizes());
    for (int l = 0; l < tmp.numLayers(); ++l) {
      tmp.weight(l).setConstant(value);
      tmp.bias(l).setConstant(value);
    }
    return {tmp.params().begin(), tmp.params().end()};
  }

  static Checkpoint sample() {
    Checkpoint c;
    c.role = PolicyRole::kAdversary;
    c.policy = Mlp<float>::orthogonal({18, 256, 128, 6}, std::sqrt(2.0), 0.01, 1);
    c.value = Mlp<float>::orthogonal({18, 256, 128, 1}, std::sqrt(2.0), 1.0, 2);
    c.policy.bias(0)(3) = 0.125f;
    c.normalizer = Normalizer(18);
    for (int k = 0; k < 5; ++k) {
      std::vector<float> x(18);
      for (int i = 0; i < 18; ++i) x[i] = static_cast<float>(k * i) - 3.0f;
      c.normalizer.update(x);
    }
    c.normalizer.freeze();
    for (int i = 0; i < 18; ++i) {
      c.features.push_back({"f" + std::to_string(i), i < 6 ? "own" : "hero", "m", -30.0, 30.0});
    }
    c.provenance.command_line = "utm train --phase 2";
    c.provenance.seed = 42;
    c.provenance.git_commit = "abc123";
    c.provenance.episodes_trained = 1000;
    c.provenance.final_metrics = {{"collision_rate", 0.8}, {"goal_rate", 0.1}};
    c.provenance.phase = "2";
    c.provenance.created_utc = "2026-01-01T00:00:00Z";
    ResumeState r;
    r.policy_adam.step = 7;
    r.policy_adam.m = shapedConstant(c.policy, 0.5f);
    r.policy_adam.v = shapedConstant(c.policy, 0.25f);
    r.value_adam.step = 7;
    r.value_adam.m = shapedConstant(c.value, 0.0f);
    r.value_adam.v = shapedConstant(c.value, 1.0f);
    r.rng_state = "1 2 3";
    r.updates = 100;
    c.resume = r;
    return c;
  }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  static std::string readAll(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }
  static void writeAll(const std::string& p, const std::string& bytes) {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out << bytes;
  }

  fs::path dir_;
};

TEST_F(CheckpointTest, RoundTripsAHeroShieldAndRejectsOneOnAnAdversary) {
  Checkpoint c = sample();
  c.shield =
      EvasionShieldParams{{.depth = 4, .safety_margin_m = 3.0, .separation_weight = 0.25}, 1.5};
  EXPECT_THROW(serializeCheckpoint(c), std::invalid_argument);  // an Adversary
  c.role = PolicyRole::kHero;
  saveCheckpoint(path("s.ckpt"), c);
  const Checkpoint d = loadCheckpoint(path("s.ckpt"));
  ASSERT_TRUE(d.shield.has_value());
  EXPECT_EQ(d.shield->search.depth, 4);
  EXPECT_EQ(d.shield->search.safety_margin_m, 3.0);
  EXPECT_EQ(d.shield->search.separation_weight, 0.25);
  EXPECT_EQ(d.shield->slack, 1.5);
  c.shield->slack = -1.0;
  EXPECT_THROW(serializeCheckpoint(c), std::invalid_argument);
  EXPECT_FALSE(loadCheckpoint(path("s.ckpt")).shield->slack < 0);
  Checkpoint plain = sample();
  plain.role = PolicyRole::kHero;
  saveCheckpoint(path("p.ckpt"), plain);
  EXPECT_FALSE(loadCheckpoint(path("p.ckpt")).shield.has_value());
}

TEST_F(CheckpointTest, RoundTripsAPredictiveShieldAloneOnAHero) {
  Checkpoint c = sample();
  c.predictive_shield = PredictiveShieldParams{.pursuit_leads_s = {0.25, 2.0},
                                               .opponent_checkpoints = {},
                                               .macro_steps = 7,
                                               .min_fit = 0.75,
                                               .fit_window = 12,
                                               .belief_sharpness = 1.5};
  EXPECT_THROW(serializeCheckpoint(c), std::invalid_argument);  // an Adversary
  c.role = PolicyRole::kHero;
  saveCheckpoint(path("ps.ckpt"), c);
  const Checkpoint d = loadCheckpoint(path("ps.ckpt"));
  ASSERT_TRUE(d.predictive_shield.has_value());
  EXPECT_EQ(d.predictive_shield->pursuit_leads_s, (std::vector<double>{0.25, 2.0}));
  EXPECT_EQ(d.predictive_shield->macro_steps, 7);
  EXPECT_EQ(d.predictive_shield->min_fit, 0.75);
  EXPECT_EQ(d.predictive_shield->fit_window, 12);
  EXPECT_EQ(d.predictive_shield->belief_sharpness, 1.5);
  EXPECT_TRUE(d.predictive_shield->opponent_checkpoints.empty());
  EXPECT_FALSE(d.shield.has_value());
  // A learned opponent model (an Adversary checkpoint's bytes) rides along, byte for byte.
  Checkpoint adversary = sample();
  Checkpoint with_model = c;
  with_model.predictive_shield->opponent_checkpoints = {serializeCheckpoint(adversary)};
  const Checkpoint e = parseCheckpoint(serializeCheckpoint(with_model));
  ASSERT_TRUE(e.predictive_shield.has_value());
  EXPECT_EQ(e.predictive_shield->opponent_checkpoints,
            with_model.predictive_shield->opponent_checkpoints);
  with_model.predictive_shield->opponent_checkpoints = {serializeCheckpoint(c)};  // a Hero
  EXPECT_THROW(serializeCheckpoint(with_model), std::invalid_argument);
  Checkpoint both = c;
  both.shield = EvasionShieldParams{};
  EXPECT_THROW(serializeCheckpoint(both), std::invalid_argument);
  c.predictive_shield->pursuit_leads_s.clear();
  EXPECT_THROW(serializeCheckpoint(c), std::invalid_argument);
  c.predictive_shield->pursuit_leads_s = {0.5};
  c.predictive_shield->macro_steps = 0;
  EXPECT_THROW(serializeCheckpoint(c), std::invalid_argument);
  c.predictive_shield->macro_steps = 10;
  c.predictive_shield->min_fit = 2.0;
  EXPECT_THROW(serializeCheckpoint(c), std::invalid_argument);
}

TEST_F(CheckpointTest, RoundTripPreservesEverything) {
  const Checkpoint c = sample();
  saveCheckpoint(path("a.ckpt"), c);
  const Checkpoint d = loadCheckpoint(path("a.ckpt"));
  EXPECT_EQ(d.role, PolicyRole::kAdversary);
  EXPECT_EQ(d.obsDim(), 18);
  EXPECT_EQ(d.actDim(), 6);
  ASSERT_EQ(d.policy.sizes(), c.policy.sizes());
  for (int l = 0; l < 3; ++l) {
    EXPECT_EQ(d.policy.weight(l), c.policy.weight(l));
    EXPECT_EQ(d.policy.bias(l), c.policy.bias(l));
    EXPECT_EQ(d.value.weight(l), c.value.weight(l));
  }
  EXPECT_EQ(d.normalizer.mean(), c.normalizer.mean());
  EXPECT_EQ(d.normalizer.m2(), c.normalizer.m2());
  EXPECT_EQ(d.normalizer.count(), 5.0);
  EXPECT_TRUE(d.normalizer.frozen());
  ASSERT_EQ(d.features.size(), 18u);
  EXPECT_EQ(d.features[7].name, "f7");
  EXPECT_EQ(d.features[7].group, "hero");
  EXPECT_EQ(d.features[7].hi, 30.0);
  EXPECT_EQ(d.provenance.command_line, "utm train --phase 2");
  EXPECT_EQ(d.provenance.seed, 42u);
  EXPECT_EQ(d.provenance.git_commit, "abc123");
  EXPECT_EQ(d.provenance.episodes_trained, 1000u);
  EXPECT_EQ(d.provenance.final_metrics.at("collision_rate"), 0.8);
  EXPECT_EQ(d.provenance.phase, "2");
  EXPECT_EQ(d.provenance.created_utc, "2026-01-01T00:00:00Z");
  ASSERT_TRUE(d.resume.has_value());
  EXPECT_EQ(d.resume->policy_adam.step, 7u);
  EXPECT_TRUE(d.resume->policy_adam.m == c.resume->policy_adam.m);
  EXPECT_TRUE(d.resume->value_adam.v == c.resume->value_adam.v);
  EXPECT_EQ(d.resume->rng_state, "1 2 3");
  EXPECT_EQ(d.resume->updates, 100u);
  // Deterministic bytes.
  EXPECT_TRUE(serializeCheckpoint(c) == serializeCheckpoint(d));
}

TEST_F(CheckpointTest, WithoutResumeStateOrFeatures) {
  Checkpoint c = sample();
  c.resume.reset();
  c.features.clear();
  c.role = PolicyRole::kHero;
  saveCheckpoint(path("b.ckpt"), c);
  const Checkpoint d = loadCheckpoint(path("b.ckpt"));
  EXPECT_FALSE(d.resume.has_value());
  EXPECT_TRUE(d.features.empty());
  EXPECT_EQ(d.role, PolicyRole::kHero);
  EXPECT_FALSE(d.provenance.created_utc.empty());
}

TEST_F(CheckpointTest, AtomicWriteLeavesOnlyTheTarget) {
  saveCheckpoint(path("p.ckpt"), sample());
  Checkpoint c2 = sample();
  c2.provenance.episodes_trained = 2000;
  saveCheckpoint(path("p.ckpt"), c2);  // overwrite
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    ++files;
    EXPECT_EQ(entry.path().filename(), "p.ckpt");
  }
  EXPECT_EQ(files, 1);
  EXPECT_EQ(loadCheckpoint(path("p.ckpt")).provenance.episodes_trained, 2000u);
}

TEST_F(CheckpointTest, FailedSaveKeepsOldFileAndNoTemp) {
  saveCheckpoint(path("k.ckpt"), sample());
  Checkpoint bad = sample();
  bad.policy.weight(1)(0, 0) = NAN;
  EXPECT_THROW(saveCheckpoint(path("k.ckpt"), bad), std::invalid_argument);
  EXPECT_THROW(saveCheckpoint((dir_ / "missing_dir" / "x.ckpt").string(), sample()),
               std::runtime_error);
  EXPECT_EQ(loadCheckpoint(path("k.ckpt")).provenance.episodes_trained, 1000u);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

TEST_F(CheckpointTest, MissingFileNamesThePath) {
  try {
    loadCheckpoint(path("nope.ckpt"));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("nope.ckpt"));
    EXPECT_THAT(e.what(), HasSubstr("cannot open"));
  }
}

TEST_F(CheckpointTest, CorruptedByteIsAChecksumError) {
  saveCheckpoint(path("c.ckpt"), sample());
  std::string bytes = readAll(path("c.ckpt"));
  bytes[bytes.size() / 2] ^= 0x20;  // inside the packed weights of the big layer
  writeAll(path("c.ckpt"), bytes);
  try {
    loadCheckpoint(path("c.ckpt"));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("c.ckpt"));
    EXPECT_THAT(e.what(), HasSubstr("checksum mismatch"));
  }
}

TEST_F(CheckpointTest, TruncatedFileIsAnError) {
  saveCheckpoint(path("t.ckpt"), sample());
  const std::string bytes = readAll(path("t.ckpt"));
  for (std::size_t keep : {bytes.size() - 1, bytes.size() / 2, std::size_t{10}, std::size_t{0}}) {
    writeAll(path("t.ckpt"), bytes.substr(0, keep));
    try {
      loadCheckpoint(path("t.ckpt"));
      FAIL() << keep;
    } catch (const std::runtime_error& e) {
      EXPECT_THAT(e.what(), HasSubstr("t.ckpt"));
      EXPECT_THAT(e.what(), ::testing::AnyOf(HasSubstr("truncated"), HasSubstr("empty")));
    }
  }
}

TEST_F(CheckpointTest, NotACheckpoint) {
  writeAll(path("x.ckpt"), "hello, this is plain text and not a protobuf");
  EXPECT_THROW(loadCheckpoint(path("x.ckpt")), std::runtime_error);
}

// Re-wraps a modified payload with a valid checksum, so only content validation can catch it.
std::string rewrap(const Payload& payload) {
  CheckpointFile file;
  file.set_magic("utm.policy.checkpoint");
  file.set_format_version(1);
  payload.SerializeToString(file.mutable_payload());
  file.set_checksum(fnv1a64(file.payload()));
  return file.SerializeAsString();
}

Payload payloadOf(const std::string& bytes) {
  CheckpointFile file;
  EXPECT_TRUE(file.ParseFromString(bytes));
  Payload p;
  EXPECT_TRUE(p.ParseFromString(file.payload()));
  return p;
}

TEST_F(CheckpointTest, WrongShapeIsAnError) {
  const std::string good = serializeCheckpoint(sample());
  {
    Payload p = payloadOf(good);
    p.mutable_policy()->mutable_layers(1)->mutable_weights()->RemoveLast();
    try {
      parseCheckpoint(rewrap(p), "shape.ckpt");
      FAIL();
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr("shape.ckpt"));
      EXPECT_THAT(e.what(), HasSubstr("policy network layer 1 is 128x256"));
    }
  }
  {
    Payload p = payloadOf(good);
    p.mutable_value()->mutable_layers(0)->mutable_biases()->Add(1.0f);
    EXPECT_THROW(parseCheckpoint(rewrap(p), "b"), std::invalid_argument);
  }
  {
    // Dimension chain broken: layer 2 claims 64 inputs.
    Payload p = payloadOf(good);
    auto* layer = p.mutable_policy()->mutable_layers(2);
    layer->set_cols(64);
    layer->mutable_weights()->Truncate(6 * 64);
    try {
      parseCheckpoint(rewrap(p), "chain");
      FAIL();
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr("previous layer outputs 128"));
    }
  }
  {
    Payload p = payloadOf(good);
    p.set_obs_dim(36);
    EXPECT_THROW(parseCheckpoint(rewrap(p), "obs"), std::invalid_argument);
  }
  {
    Payload p = payloadOf(good);
    p.mutable_normalizer()->mutable_mean()->RemoveLast();
    EXPECT_THROW(parseCheckpoint(rewrap(p), "norm"), std::invalid_argument);
  }
  {
    Payload p = payloadOf(good);
    p.mutable_policy()->mutable_layers(0)->set_weights(5, INFINITY);
    try {
      parseCheckpoint(rewrap(p), "nan");
      FAIL();
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr("non-finite"));
    }
  }
  // The unmodified payload passes.
  EXPECT_NO_THROW(parseCheckpoint(rewrap(payloadOf(good)), "ok"));
}

TEST_F(CheckpointTest, LayoutAndRoundsRoundTrip) {
  Checkpoint c = sample();
  EXPECT_EQ(loadCheckpoint((saveCheckpoint(path("p.ckpt"), c), path("p.ckpt"))).layout,
            ObservationLayout::kPaper);
  c.layout = ObservationLayout::kEgo;
  c.provenance.rounds = {"round 0: hero", "round 1: adversary"};
  saveCheckpoint(path("e.ckpt"), c);
  const Checkpoint d = loadCheckpoint(path("e.ckpt"));
  EXPECT_EQ(d.layout, ObservationLayout::kEgo);
  EXPECT_EQ(d.provenance.rounds, c.provenance.rounds);
}

// A fleet checkpoint: set-network policy and value over own 5 + 3 slots x 4.
Checkpoint setSample() {
  Checkpoint c;
  c.role = PolicyRole::kHero;
  c.layout = ObservationLayout::kEgo;
  c.set_policy = IntruderSetNet<float>::orthogonal({5, 4, 3, 8, 6, {16, 8}, 6}, 1.4, 0.01, 3);
  c.set_value = IntruderSetNet<float>::orthogonal({5, 4, 3, 6, 4, {12}, 1}, 1.4, 1.0, 4);
  c.set_policy->params()[1] = 0.375f;
  c.normalizer = Normalizer(17);
  c.normalizer.update(std::vector<float>(17, 2.0f));
  c.provenance.phase = "fleet";
  c.provenance.created_utc = "2026-01-01T00:00:00Z";
  ResumeState r;
  r.policy_adam = {9, std::vector<float>(c.set_policy->numParams(), 0.5f),
                   std::vector<float>(c.set_policy->numParams(), 0.25f)};
  r.value_adam = {9, std::vector<float>(c.set_value->numParams(), 0.125f),
                  std::vector<float>(c.set_value->numParams(), 2.0f)};
  r.rng_state = "4 5 6";
  c.resume = r;
  return c;
}

TEST_F(CheckpointTest, SetNetworkRoundTrip) {
  const Checkpoint c = setSample();
  EXPECT_TRUE(c.isSetNetwork());
  EXPECT_FALSE(sample().isSetNetwork());
  saveCheckpoint(path("fleet.ckpt"), c);
  const Checkpoint d = loadCheckpoint(path("fleet.ckpt"));
  ASSERT_TRUE(d.isSetNetwork());
  EXPECT_EQ(d.policy.numLayers(), 0);
  EXPECT_EQ(d.obsDim(), 17);
  EXPECT_EQ(d.actDim(), 6);
  EXPECT_EQ(d.layout, ObservationLayout::kEgo);
  ASSERT_EQ(d.set_policy->shape(), c.set_policy->shape());
  ASSERT_EQ(d.set_value->shape(), c.set_value->shape());
  EXPECT_TRUE(std::equal(d.set_policy->params().begin(), d.set_policy->params().end(),
                         c.set_policy->params().begin()));
  EXPECT_TRUE(std::equal(d.set_value->params().begin(), d.set_value->params().end(),
                         c.set_value->params().begin()));
  Eigen::MatrixXf in = Eigen::MatrixXf::Random(17, 4);
  Eigen::MatrixXf mask(3, 4);
  mask << 1, 0, 1, 0, 1, 1, 0, 0, 0, 1, 1, 0;
  IntruderSetNet<float>::BatchCache a, b;
  EXPECT_EQ(d.set_policy->forwardBatch(in, mask, a), c.set_policy->forwardBatch(in, mask, b));
  ASSERT_TRUE(d.resume.has_value());
  EXPECT_EQ(d.resume->policy_adam.step, 9u);
  EXPECT_TRUE(d.resume->policy_adam.m == c.resume->policy_adam.m);
  EXPECT_TRUE(d.resume->value_adam.v == c.resume->value_adam.v);
  EXPECT_EQ(d.resume->rng_state, "4 5 6");
  EXPECT_TRUE(serializeCheckpoint(c) == serializeCheckpoint(d));
}

TEST_F(CheckpointTest, InconsistentSetNetworksAreRejected) {
  const auto expectInvalid = [](const Checkpoint& c, const std::string& what) {
    try {
      validateCheckpoint(c);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr(what));
    }
  };
  Checkpoint c = setSample();
  c.set_value.reset();
  expectInvalid(c, "has no set_value network");
  c = setSample();
  c.policy = sample().policy;
  expectInvalid(c, "holds both MLP and set networks");
  c = setSample();
  c.set_value = IntruderSetNet<float>({5, 4, 3, 6, 4, {12}, 2});
  expectInvalid(c, "set value network outputs 2 values");
  c = setSample();
  c.set_value = IntruderSetNet<float>({5, 4, 4, 6, 4, {12}, 1});
  expectInvalid(c, "set value network reads own 5 + 4 x 4, set policy reads own 5 + 3 x 4");
  c = setSample();
  c.normalizer = Normalizer(16);
  expectInvalid(c, "normalizer has 16 features, obs_dim is 17");
  c = setSample();
  c.resume->value_adam.m.pop_back();
  expectInvalid(c, "value Adam moments have");
  c = setSample();
  c.set_policy->params()[3] = NAN;
  expectInvalid(c, "set policy contains a non-finite number");
}

TEST_F(CheckpointTest, CorruptedSetNetworkPayloadsAreRejected) {
  const std::string good = serializeCheckpoint(setSample());
  EXPECT_NO_THROW(parseCheckpoint(rewrap(payloadOf(good)), "ok"));
  const auto expectInvalid = [](const Payload& p, const std::string& what) {
    try {
      parseCheckpoint(rewrap(p), "fleet.ckpt");
      ADD_FAILURE() << "accepted: " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr("fleet.ckpt"));
      EXPECT_THAT(e.what(), HasSubstr(what));
    }
  };
  Payload p = payloadOf(good);
  p.clear_set_policy();
  expectInvalid(p, "has no set_policy network");
  p = payloadOf(good);
  *p.mutable_policy() = payloadOf(serializeCheckpoint(sample())).policy();
  expectInvalid(p, "holds both MLP and set networks");
  p = payloadOf(good);
  p.mutable_set_policy()->set_own_dim(6);
  expectInvalid(p, "set policy attention has sizes {13, 6, 1}, expected {14, hidden, 1}");
  p = payloadOf(good);
  p.mutable_set_value()->set_intruder_dim(5);
  expectInvalid(p, "set value encoder has sizes {4, 6, 6}, expected {5, embed, embed}");
  p = payloadOf(good);
  p.mutable_set_policy()->set_max_intruders(0);
  expectInvalid(p, "set policy has own_dim 5, intruder_dim 4, max_intruders 0");
  p = payloadOf(good);
  p.mutable_set_policy()->mutable_trunk()->mutable_layers(0)->set_weights(2, INFINITY);
  expectInvalid(p, "set policy trunk layer 0 contains a non-finite number");
  p = payloadOf(good);
  p.set_obs_dim(18);
  expectInvalid(p, "policy input 17 != obs_dim 18");
  p = payloadOf(good);
  p.mutable_resume()->mutable_policy_adam()->mutable_flat_second_moment()->RemoveLast();
  expectInvalid(p, "policy Adam flat moments have");
}

TEST_F(CheckpointTest, RequireMlpPolicyNamesSetNetworks) {
  EXPECT_NO_THROW(requireMlpPolicy(sample(), "hero.ckpt"));
  try {
    requireMlpPolicy(setSample(), "fleet.ckpt");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "fleet.ckpt is a set-network (fleet) policy; this command needs an MLP policy");
  }
}

}  // namespace
}  // namespace utm::policy
