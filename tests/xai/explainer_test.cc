#include "xai/explainer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/xai/test_models.h"

namespace utm::xai {
namespace {

ExplainOptions fastOptions() {
  ExplainOptions o;
  o.deletion.max_decisions = 100;
  o.deletion.random_orders = 3;
  o.permutation.max_decisions = 200;
  o.permutation.repeats = 2;
  o.ig.max_decisions = 40;
  o.partial_dependence.max_samples = 30;
  o.latency_trials = 200;
  return o;
}

TEST(ExplainerTest, RunsEveryMethodOnALinearPolicy) {
  const int d = 6;
  std::vector<double> w;
  for (int a = 0; a < 3; ++a) {
    for (int j = 0; j < d; ++j) w.push_back((a - 1.0) * (j + 1) * 0.5);
  }
  const testing::LinearModel policy(d, 3, w);
  const testing::LinearModel baseline(d, 3, std::vector<double>(3 * d, 0.0));
  const testing::TanhMlp randomised(d, 16, 3, 99);
  ExplainInput in;
  in.policy = &policy;
  in.policy_name = "linear";
  in.baseline = &baseline;
  in.randomised = {{"full", &randomised}};
  in.decisions = testing::syntheticDecisions(policy, 10, 20, 3);
  for (auto& dec : in.decisions) dec.probs.clear();  // explain() fills them
  in.scenario = 1;
  const ExplainReport r = explain(in, fastOptions());
  EXPECT_EQ(r.episodes, 10);
  EXPECT_EQ(r.decisions, 200);
  EXPECT_EQ(r.features.size(), 6u);
  EXPECT_EQ(r.action_names, (std::vector<std::string>{"a0", "a1", "a2"}));
  // Linear policy: saliency of every decision is |w_a|, ranking by index for actions 0 and 2;
  // action 1 has zero weights, so ranks are identical across splits.
  EXPECT_EQ(r.saliency.order.front(), 5);
  EXPECT_DOUBLE_EQ(r.consistency.mean, 1.0);
  EXPECT_LT(r.ig.errors.back().pooled_error, 1e-5);
  ASSERT_TRUE(r.kl.has_value());
  EXPECT_GT(r.kl->mean, 0.0);
  ASSERT_TRUE(r.randomisation.has_value());
  EXPECT_EQ(r.randomisation->stages.size(), 1u);
  EXPECT_LT(r.deletion.auc_saliency, r.deletion.auc_random);
  EXPECT_GT(r.permutation.kendall_vs_saliency, 0.5);
  EXPECT_EQ(r.partial_dependence.size(), 4u);
  EXPECT_EQ(r.partial_dependence[0].feature, 5);
  EXPECT_GE(r.transparency, 0.0);
  EXPECT_LE(r.transparency, 1.0);
  EXPECT_EQ(r.latency.trials, 200);
}

TEST(ExplainerTest, SameSeedSameReport) {
  const testing::TanhMlp policy(5, 8, 4, 1);
  ExplainInput in;
  in.policy = &policy;
  in.decisions = testing::syntheticDecisions(policy, 6, 15, 2);
  ExplainOptions o = fastOptions();
  o.seed = 4242;
  const auto a = explain(in, o);
  const auto b = explain(in, o);
  EXPECT_EQ(a.deletion.random_prob, b.deletion.random_prob);
  EXPECT_EQ(a.permutation.kl_mean, b.permutation.kl_mean);
  EXPECT_EQ(a.partial_dependence[0].pd, b.partial_dependence[0].pd);
  EXPECT_EQ(a.ig.errors.back().pooled_error, b.ig.errors.back().pooled_error);
}

TEST(ExplainerTest, RejectsInvalidInput) {
  const testing::TanhMlp policy(3, 4, 2, 1);
  ExplainInput in;
  EXPECT_THROW(explain(in), std::invalid_argument);
  in.policy = &policy;
  EXPECT_THROW(explain(in), std::invalid_argument);  // no decisions
  in.decisions = testing::syntheticDecisions(policy, 6, 3, 1);
  in.features = {{"a", "g"}, {"b", "g"}};
  EXPECT_THROW(explain(in, fastOptions()), std::invalid_argument);
  in.features.clear();
  in.action_names = {"only_one"};
  EXPECT_THROW(explain(in, fastOptions()), std::invalid_argument);
  in.action_names.clear();
  in.decisions.resize(3);  // 1 episode < 5 splits
  EXPECT_THROW(explain(in, fastOptions()), std::invalid_argument);
}

}  // namespace
}  // namespace utm::xai
