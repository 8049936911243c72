#include "training/ppo.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "policy/categorical.h"
#include "tests/training/probe_envs.h"

namespace utm::training {
namespace {

using policy::Mlp;

// Probe-env config: the paper's PPO with bigger batches and a larger step size so each probe
// is learned in about a second (the nets keep the paper's 256-128 shape).
PpoConfig probeConfig() {
  PpoConfig c;
  c.episodes_per_update = 64;
  c.minibatch_size = 64;
  c.update_epochs = 4;
  c.learning_rate = 1e-3;
  c.seed = 5;
  return c;
}

float valueOf(const PpoTrainer& t, float obs) {
  std::vector<float> raw{obs}, norm(1), out(1);
  t.normalizer().normalize(raw, norm);
  Mlp<float>::Workspace ws;
  t.valueNet().forward(norm, out, ws);
  return out[0];
}

float probOf(const PpoTrainer& t, float obs, int action) {
  policy::Actor actor = t.actor();
  std::vector<float> raw{obs}, probs(2);
  actor.probabilities(raw, probs);
  return probs[action];
}

TEST(PpoConfigTest, ValidatesFields) {
  PpoConfig c;
  EXPECT_NO_THROW(c.validate());
  c.clip_eps = 0.0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = PpoConfig{};
  c.episodes_per_update = 0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = PpoConfig{};
  c.gamma = 1.5;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  probes::ConstantRewardEnv env;
  c = PpoConfig{};
  c.learning_rate = -1;
  EXPECT_THROW(PpoTrainer({&env}, c), std::invalid_argument);
  EXPECT_THROW(PpoTrainer({}, PpoConfig{}), std::invalid_argument);
}

TEST(PpoConfigTest, PaperDefaults) {
  const PpoConfig c;
  EXPECT_EQ(c.clip_eps, 0.2);
  EXPECT_EQ(c.gamma, 0.99);
  EXPECT_EQ(c.entropy_coef, 0.05);
  EXPECT_EQ(c.max_grad_norm, 0.5);
  EXPECT_EQ(c.learning_rate, 3e-4);
  EXPECT_EQ(c.episodes_per_update, 10);
  EXPECT_EQ(c.hidden, (std::vector<int>{256, 128}));
}

// --- Probe 1: constant reward -> value 1. ---
TEST(PpoProbeTest, Probe1ConstantRewardValueLearnsOne) {
  probes::ConstantRewardEnv env;
  PpoTrainer t({&env}, probeConfig());
  t.train(3000);
  EXPECT_NEAR(valueOf(t, 0.0f), 1.0f, 0.05f);
}

// --- Probe 2: reward = observation -> V(obs) = obs. ---
TEST(PpoProbeTest, Probe2ObservationDependentValue) {
  probes::ObsRewardEnv env;
  PpoTrainer t({&env}, probeConfig());
  t.train(3000);
  EXPECT_NEAR(valueOf(t, 1.0f), 1.0f, 0.1f);
  EXPECT_NEAR(valueOf(t, -1.0f), -1.0f, 0.1f);
}

// --- Probe 3: two steps, reward at the end -> V(first) = gamma, V(second) = 1. ---
TEST(PpoProbeTest, Probe3TwoStepDiscounting) {
  probes::TwoStepEnv env;
  PpoConfig c = probeConfig();
  c.gamma = 0.5;  // makes gamma clearly distinguishable from 1
  PpoTrainer t({&env}, c);
  t.train(3000);
  EXPECT_NEAR(valueOf(t, 1.0f), 1.0f, 0.05f);
  EXPECT_NEAR(valueOf(t, 0.0f), 0.5f, 0.05f);
}

// --- Probe 4: action-dependent reward -> the policy picks the good action. ---
TEST(PpoProbeTest, Probe4ActionDependentReward) {
  probes::ActionRewardEnv env;
  PpoTrainer t({&env}, probeConfig());
  int outcomes = 0;
  t.train(2000, [&](const EpisodeStats& s) { outcomes += s.info.outcome; });
  EXPECT_EQ(outcomes, 2000);  // episodeInfo() reaches the callback
  EXPECT_GT(probOf(t, 0.0f, 0), 0.95f);
  std::mt19937_64 rng(1);
  EXPECT_EQ(t.act(std::vector<float>{0.0f}, true, rng), 0);
}

// --- Probe 5: observation- and action-dependent reward -> the mapping. ---
TEST(PpoProbeTest, Probe5ObservationAndActionDependentReward) {
  probes::ObsActionRewardEnv env;
  PpoTrainer t({&env}, probeConfig());
  int correct_last = 0;
  t.train(4000, [&](const EpisodeStats& s) {
    if (s.episode >= 3500) correct_last += s.info.outcome;
  });
  EXPECT_GT(probOf(t, 1.0f, 0), 0.95f);
  EXPECT_GT(probOf(t, -1.0f, 1), 0.95f);
  EXPECT_GT(correct_last, 450);  // of 500 sampled (not greedy) episodes
  EXPECT_NEAR(valueOf(t, 1.0f), 1.0f, 0.2f);
}

// --- Time-limit truncation bootstraps; termination does not. ---
TEST(PpoProbeTest, TruncationBootstrapsTerminationDoesNot) {
  PpoConfig c = probeConfig();
  c.gamma = 0.9;
  probes::TimeLimitEnv truncated(5, true), terminated(5, false);
  PpoTrainer tt({&truncated}, c), tm({&terminated}, c);
  tt.train(2000);
  tm.train(2000);
  // Infinite-horizon value 1 / (1 - 0.9) = 10 when cut by a time limit; with constant obs the
  // terminated episode's states average sum_{k<5..1} 0.9^k ~ 3.1.
  EXPECT_GT(valueOf(tt, 0.5f), 8.0f);
  EXPECT_LT(valueOf(tm, 0.5f), 4.5f);
  EXPECT_GT(valueOf(tm, 0.5f), 2.0f);
}

TEST(PpoTrainerTest, TrainerSideStepLimitTruncates) {
  probes::TimeLimitEnv endless(1 << 30, true);
  PpoConfig c;
  c.max_episode_steps = 7;
  PpoTrainer t({&endless}, c);
  std::vector<EpisodeStats> seen;
  std::vector<UpdateStats> updates;
  t.train(
      25, [&](const EpisodeStats& s) { seen.push_back(s); },
      [&](const UpdateStats& u) { updates.push_back(u); });
  ASSERT_EQ(seen.size(), 25u);
  for (std::size_t i = 0; i < seen.size(); ++i) {
    EXPECT_EQ(seen[i].episode, i);
    EXPECT_EQ(seen[i].length, 7);
    EXPECT_TRUE(seen[i].truncated);
    EXPECT_FALSE(seen[i].terminated);
    EXPECT_DOUBLE_EQ(seen[i].episode_return, 7.0);
  }
  ASSERT_EQ(updates.size(), 3u);  // 10 + 10 + final partial 5
  EXPECT_EQ(updates[0].samples, 70);
  EXPECT_EQ(updates[2].samples, 35);
  EXPECT_EQ(t.episodesDone(), 25u);
  EXPECT_EQ(t.updatesDone(), 3u);
}

// --- Determinism: same seed -> identical weights, for any env/thread count. ---
std::vector<float> trainedWeights(int num_envs, int threads, std::uint64_t seed,
                                  int update_threads = 2) {
  std::vector<probes::ObsActionRewardEnv> envs(num_envs);
  std::vector<Env*> ptrs;
  for (auto& e : envs) ptrs.push_back(&e);
  PpoConfig c = probeConfig();
  c.num_threads = threads;
  c.update_threads = update_threads;
  c.seed = seed;
  PpoTrainer t(ptrs, c);
  t.train(300);
  std::vector<float> w(t.policyNet().params().begin(), t.policyNet().params().end());
  w.insert(w.end(), t.valueNet().params().begin(), t.valueNet().params().end());
  w.insert(w.end(), t.normalizer().mean().begin(), t.normalizer().mean().end());
  return w;
}

TEST(PpoTrainerTest, DeterministicForASeed) {
  const auto a = trainedWeights(1, 1, 9);
  const auto b = trainedWeights(1, 1, 9);
  const auto c = trainedWeights(3, 2, 9);
  const auto d = trainedWeights(1, 1, 10);
  const auto e = trainedWeights(1, 1, 9, 1);
  EXPECT_TRUE(a == b);
  EXPECT_TRUE(a == c);
  EXPECT_TRUE(a == e);
  EXPECT_FALSE(a == d);
}

// --- Exact resume through a checkpoint. ---
TEST(PpoTrainerTest, ResumeFromCheckpointContinuesBitForBit) {
  probes::ObsActionRewardEnv env;
  PpoConfig c = probeConfig();
  PpoTrainer straight({&env}, c);
  straight.train(640);

  PpoTrainer first({&env}, c);
  first.train(320);
  policy::Checkpoint ckpt;
  first.exportTo(ckpt);
  const std::string bytes = policy::serializeCheckpoint(ckpt);
  const policy::Checkpoint loaded = policy::parseCheckpoint(bytes);

  // Same config (episode seeds derive from config.seed); the fresh init is overwritten.
  PpoTrainer resumed({&env}, c);
  resumed.importFrom(loaded, true);
  EXPECT_EQ(resumed.episodesDone(), 320u);
  resumed.train(320);
  const auto pa = straight.policyNet().params();
  const auto pb = resumed.policyNet().params();
  EXPECT_TRUE(std::equal(pa.begin(), pa.end(), pb.begin(), pb.end()));
  const auto va = straight.valueNet().params();
  const auto vb = resumed.valueNet().params();
  EXPECT_TRUE(std::equal(va.begin(), va.end(), vb.begin(), vb.end()));
}

// --- PPO loss: values and double-precision finite-difference gradients. ---
struct LossFixture {
  Mlp<double> policy, value;
  Eigen::MatrixXd obs;
  std::vector<int> actions;
  std::vector<double> old_logp, adv, ret, old_v;
  PpoLossCoefs coefs;

  explicit LossFixture(bool clip_value) {
    const int obs_dim = 7, b = 12;
    policy = Mlp<double>::orthogonal({obs_dim, 16, 12, 6}, std::sqrt(2.0), 1.0, 3);
    value = Mlp<double>::orthogonal({obs_dim, 16, 12, 1}, std::sqrt(2.0), 1.0, 4);
    std::mt19937_64 gen(77);
    auto u = [&] { return static_cast<double>(gen() >> 11) * 0x1.0p-53; };
    obs.resize(obs_dim, b);
    for (int j = 0; j < b; ++j)
      for (int i = 0; i < obs_dim; ++i) obs(i, j) = 2 * u() - 1;
    for (int l = 0; l < policy.numLayers(); ++l)
      for (int k = 0; k < policy.bias(l).size(); ++k) policy.bias(l)(k) = 0.2 * (u() - 0.5);
    Mlp<double>::BatchCache cache;
    const Eigen::MatrixXd logits = policy.forwardBatch(obs, cache);
    const Eigen::MatrixXd v = value.forwardBatch(obs, cache);
    for (int j = 0; j < b; ++j) {
      actions.push_back(static_cast<int>(gen() % 6));
      const double lp = policy::logProb<double>({logits.col(j).data(), 6}, actions.back());
      old_logp.push_back(lp + 0.6 * (u() - 0.5));  // ratios on both sides of the clip range
      adv.push_back(2 * u() - 1);
      ret.push_back(2 * u() - 1);
      old_v.push_back(v(0, j) + 0.6 * (u() - 0.5));
    }
    coefs.clip_value_loss = clip_value;
  }

  double loss() const {
    Mlp<double>::BatchCache pc, vc;
    const Eigen::MatrixXd logits = policy.forwardBatch(obs, pc);
    const Eigen::MatrixXd v = value.forwardBatch(obs, vc);
    return ppoLoss<double>(logits, v, actions, old_logp, adv, ret, old_v, coefs, nullptr, nullptr)
        .total;
  }
};

void checkLossGradient(bool clip_value) {
  LossFixture f(clip_value);
  Mlp<double>::BatchCache pc, vc;
  const Eigen::MatrixXd logits = f.policy.forwardBatch(f.obs, pc);
  const Eigen::MatrixXd v = f.value.forwardBatch(f.obs, vc);
  Eigen::MatrixXd gl, gv;
  const PpoLossTerms terms =
      ppoLoss<double>(logits, v, f.actions, f.old_logp, f.adv, f.ret, f.old_v, f.coefs, &gl, &gv);
  EXPECT_GT(terms.clip_fraction, 0.0);  // the fixture exercises the clipped branch
  EXPECT_LT(terms.clip_fraction, 1.0);
  std::vector<double> gp(f.policy.numParams(), 0.0), gvp(f.value.numParams(), 0.0);
  f.policy.backward(pc, gl, gp);
  f.value.backward(vc, gv, gvp);
  const double h = 1e-6;
  for (int net = 0; net < 2; ++net) {
    Mlp<double>& m = net == 0 ? f.policy : f.value;
    const std::vector<double>& g = net == 0 ? gp : gvp;
    for (std::size_t p = 0; p < m.numParams(); ++p) {
      const double saved = m.params()[p];
      m.params()[p] = saved + h;
      const double up = f.loss();
      m.params()[p] = saved - h;
      const double down = f.loss();
      m.params()[p] = saved;
      const double fd = (up - down) / (2 * h);
      ASSERT_NEAR(g[p], fd, 1e-7 + 1e-5 * std::abs(fd)) << "net " << net << " param " << p;
    }
  }
}

TEST(PpoLossTest, GradientMatchesFiniteDifferences) { checkLossGradient(false); }
TEST(PpoLossTest, GradientWithValueClippingMatchesFiniteDifferences) { checkLossGradient(true); }

TEST(PpoLossTest, KnownValues) {
  // Two samples, two actions, equal logits (p = 0.5), ratio 1.
  Eigen::MatrixXd logits = Eigen::MatrixXd::Zero(2, 2);
  Eigen::MatrixXd values(1, 2);
  values << 1.0, 0.0;
  const std::vector<int> actions{0, 1};
  const std::vector<double> old_logp{std::log(0.5), std::log(0.5)};
  const std::vector<double> adv{1.0, -3.0};
  const std::vector<double> ret{2.0, 0.0};
  const std::vector<double> old_v{1.0, 0.0};
  PpoLossCoefs coefs;
  const PpoLossTerms t =
      ppoLoss<double>(logits, values, actions, old_logp, adv, ret, old_v, coefs, nullptr, nullptr);
  EXPECT_NEAR(t.policy_loss, -(1.0 - 3.0) / 2, 1e-12);
  EXPECT_NEAR(t.value_loss, 0.5 * (1.0 + 0.0) / 2, 1e-12);
  EXPECT_NEAR(t.entropy, std::log(2.0), 1e-12);
  EXPECT_NEAR(t.approx_kl, 0.0, 1e-12);
  EXPECT_NEAR(t.clip_fraction, 0.0, 1e-12);
  EXPECT_NEAR(t.total, 1.0 + 0.5 * 0.25 - 0.05 * std::log(2.0), 1e-12);
  // Ratio 2 with positive advantage is clipped at 1.2; with negative it is not.
  const std::vector<double> low_old{std::log(0.25), std::log(0.25)};
  const std::vector<double> adv2{1.0, -1.0};
  const PpoLossTerms c =
      ppoLoss<double>(logits, values, actions, low_old, adv2, ret, old_v, coefs, nullptr, nullptr);
  EXPECT_NEAR(c.policy_loss, (-1.2 + 2.0) / 2, 1e-12);
  EXPECT_NEAR(c.clip_fraction, 1.0, 1e-12);
}

TEST(AdamTest, FirstStepIsLearningRateTimesSign) {
  Adam adam(3);
  std::vector<float> p{1.0f, 1.0f, 1.0f};
  const std::vector<float> g{0.5f, -2.0f, 0.0f};
  adam.step(p, g, 0.1f);
  EXPECT_NEAR(p[0], 0.9f, 1e-4f);
  EXPECT_NEAR(p[1], 1.1f, 1e-4f);
  EXPECT_FLOAT_EQ(p[2], 1.0f);
  EXPECT_EQ(adam.state().step, 1u);
  EXPECT_THROW(adam.setState({}), std::invalid_argument);
}

TEST(AdamTest, MinimisesAQuadratic) {
  Adam adam(2);
  std::vector<float> p{3.0f, -2.0f};
  for (int i = 0; i < 2000; ++i) {
    const std::vector<float> g{2 * (p[0] - 1), 2 * (p[1] + 1)};
    adam.step(p, g, 0.01f);
  }
  EXPECT_NEAR(p[0], 1.0f, 1e-2f);
  EXPECT_NEAR(p[1], -1.0f, 1e-2f);
}

}  // namespace
}  // namespace utm::training
