// PPO, top to bottom: config validation, construction, the train() loop (collect whole
// episodes -> callbacks -> normaliser update -> update()), episode collection, the update (GAE
// with truncation bootstrap, minibatch epochs, clipped loss, gradient clipping, Adam), the loss
// and its gradients, then checkpoint/resume glue.
#include "training/ppo.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>

#include "policy/categorical.h"
#include "training/gae.h"
#include "utm/rng.h"

namespace utm::training {
namespace {

constexpr std::uint64_t kActionStream = 0xa5c7'10de'5eed'0001ull;
constexpr std::uint64_t kPolicyInitStream = 1001;
constexpr std::uint64_t kValueInitStream = 1002;
constexpr std::uint64_t kShuffleStream = 1003;

double uniform01(std::mt19937_64& gen) { return static_cast<double>(gen() >> 11) * 0x1.0p-53; }

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("PpoConfig: " + what);
}

double l2Norm(std::span<const float> v) {
  double s = 0.0;
  for (float x : v) s += static_cast<double>(x) * x;
  return std::sqrt(s);
}

void scale(std::span<float> v, double factor) {
  const auto f = static_cast<float>(factor);
  for (float& x : v) x *= f;
}

}  // namespace

void PpoConfig::validate() const {
  const auto str = [](double v) { return std::to_string(v); };
  require(clip_eps > 0.0 && clip_eps < 1.0, "clip_eps must be in (0, 1), got " + str(clip_eps));
  require(gamma >= 0.0 && gamma <= 1.0, "gamma must be in [0, 1], got " + str(gamma));
  require(entropy_coef >= 0.0, "entropy_coef must be >= 0, got " + str(entropy_coef));
  require(max_grad_norm >= 0.0, "max_grad_norm must be >= 0, got " + str(max_grad_norm));
  require(learning_rate > 0.0, "learning_rate must be > 0, got " + str(learning_rate));
  require(episodes_per_update >= 1,
          "episodes_per_update must be >= 1, got " + std::to_string(episodes_per_update));
  require(gae_lambda >= 0.0 && gae_lambda <= 1.0,
          "gae_lambda must be in [0, 1], got " + str(gae_lambda));
  require(update_epochs >= 1, "update_epochs must be >= 1, got " + std::to_string(update_epochs));
  require(minibatch_size >= 1,
          "minibatch_size must be >= 1, got " + std::to_string(minibatch_size));
  require(value_coef >= 0.0, "value_coef must be >= 0, got " + str(value_coef));
  require(value_clip_eps > 0.0, "value_clip_eps must be > 0, got " + str(value_clip_eps));
  require(target_kl >= 0.0, "target_kl must be >= 0, got " + str(target_kl));
  require(reward_scale > 0.0, "reward_scale must be > 0, got " + str(reward_scale));
  require(obs_clip > 0.0, "obs_clip must be > 0, got " + str(obs_clip));
  require(max_episode_steps >= 0,
          "max_episode_steps must be >= 0, got " + std::to_string(max_episode_steps));
  require(adam_eps > 0.0, "adam_eps must be > 0, got " + str(adam_eps));
  require(num_threads >= 1, "num_threads must be >= 1, got " + std::to_string(num_threads));
  require(update_threads == 1 || update_threads == 2,
          "update_threads must be 1 or 2, got " + std::to_string(update_threads));
  for (int h : hidden) require(h >= 1, "hidden widths must be >= 1, got " + std::to_string(h));
}

PpoTrainer::PpoTrainer(std::vector<Env*> envs, PpoConfig config)
    : envs_(std::move(envs)), config_(std::move(config)) {
  config_.validate();
  if (envs_.empty()) throw std::invalid_argument("PpoTrainer: no environments");
  for (const Env* env : envs_) {
    if (env == nullptr) throw std::invalid_argument("PpoTrainer: null environment");
  }
  obs_dim_ = envs_[0]->obsDim();
  num_actions_ = envs_[0]->numActions();
  if (obs_dim_ < 1 || num_actions_ < 1) {
    throw std::invalid_argument("PpoTrainer: env has obsDim " + std::to_string(obs_dim_) +
                                " and numActions " + std::to_string(num_actions_));
  }
  for (const Env* env : envs_) {
    if (env->obsDim() != obs_dim_ || env->numActions() != num_actions_) {
      throw std::invalid_argument("PpoTrainer: environments disagree on obsDim/numActions");
    }
  }
  std::vector<int> policy_sizes{obs_dim_};
  policy_sizes.insert(policy_sizes.end(), config_.hidden.begin(), config_.hidden.end());
  std::vector<int> value_sizes = policy_sizes;
  policy_sizes.push_back(num_actions_);
  value_sizes.push_back(1);
  // CleanRL's init: orthogonal, gain sqrt(2) for hidden layers, 0.01 policy head, 1 value head.
  const double hidden_gain = std::sqrt(2.0);
  auto policy_net = policy::Mlp<float>::orthogonal(
      policy_sizes, hidden_gain, 0.01, utm::deriveSeed(config_.seed, kPolicyInitStream));
  auto value_net = policy::Mlp<float>::orthogonal(value_sizes, hidden_gain, 1.0,
                                                  utm::deriveSeed(config_.seed, kValueInitStream));
  setNetworks(std::move(policy_net), std::move(value_net),
              policy::Normalizer(obs_dim_, config_.obs_clip));
  rng_.seed(utm::deriveSeed(config_.seed, kShuffleStream));
  workers_.resize(
      static_cast<std::size_t>(std::min<int>(config_.num_threads, static_cast<int>(envs_.size()))));
}

void PpoTrainer::setNetworks(policy::Mlp<float> policy_net, policy::Mlp<float> value_net,
                             policy::Normalizer normalizer) {
  if (policy_net.inputDim() != obs_dim_ || policy_net.outputDim() != num_actions_) {
    throw std::invalid_argument("PpoTrainer: policy net is " +
                                std::to_string(policy_net.inputDim()) + " -> " +
                                std::to_string(policy_net.outputDim()) + ", envs need " +
                                std::to_string(obs_dim_) + " -> " + std::to_string(num_actions_));
  }
  if (value_net.inputDim() != obs_dim_ || value_net.outputDim() != 1) {
    throw std::invalid_argument("PpoTrainer: value net is " + std::to_string(value_net.inputDim()) +
                                " -> " + std::to_string(value_net.outputDim()) + ", need " +
                                std::to_string(obs_dim_) + " -> 1");
  }
  if (normalizer.dim() != obs_dim_) {
    throw std::invalid_argument("PpoTrainer: normalizer has " + std::to_string(normalizer.dim()) +
                                " features, envs have " + std::to_string(obs_dim_));
  }
  policy_ = std::move(policy_net);
  value_ = std::move(value_net);
  normalizer_ = std::move(normalizer);
  normalizer_.setFrozen(!config_.normalize_observations);
  const AdamConfig adam{0.9f, 0.999f, static_cast<float>(config_.adam_eps)};
  policy_adam_ = Adam(policy_.numParams(), adam);
  value_adam_ = Adam(value_.numParams(), adam);
}

// ---------------------------------------------------------------------------------------------
// The training loop.
// ---------------------------------------------------------------------------------------------
void PpoTrainer::train(std::uint64_t episodes, const EpisodeCallback& on_episode,
                       const UpdateCallback& on_update) {
  while (episodes > 0) {
    const int count = static_cast<int>(
        std::min<std::uint64_t>(episodes, static_cast<std::uint64_t>(config_.episodes_per_update)));
    // 1. Roll out `count` whole episodes with the current (fixed) policy and normaliser.
    collect(episodes_done_, count);
    // 2. Report them in episode order.
    if (on_episode) {
      for (int j = 0; j < count; ++j) on_episode(episodes_[j].stats);
    }
    // 3. Fold their raw observations into the normaliser (episode order: deterministic).
    if (!normalizer_.frozen()) {
      for (int j = 0; j < count; ++j) {
        const EpisodeBuffer& ep = episodes_[j];
        for (std::size_t off = 0; off < ep.raw_obs.size(); off += obs_dim_) {
          normalizer_.update({ep.raw_obs.data() + off, static_cast<std::size_t>(obs_dim_)});
        }
      }
    }
    // 4. PPO update on the batch.
    const UpdateStats stats = update(count);
    episodes_done_ += static_cast<std::uint64_t>(count);
    episodes -= static_cast<std::uint64_t>(count);
    if (on_update) on_update(stats);
  }
}

// Episode j of the batch runs on env (j mod K); env e belongs to worker thread (e mod T), so
// every env is used by one thread, in episode order.
void PpoTrainer::collect(std::uint64_t first_episode, int count) {
  if (episodes_.size() < static_cast<std::size_t>(count)) episodes_.resize(count);
  const int num_envs = static_cast<int>(envs_.size());
  const int num_workers = static_cast<int>(workers_.size());
  const auto work = [&](int t) {
    for (int j = 0; j < count; ++j) {
      const int e = j % num_envs;
      if (e % num_workers != t) continue;
      runEpisode(workers_[t], *envs_[e], first_episode + j, episodes_[j]);
      episodes_[j].stats.env_index = e;
    }
  };
  if (num_workers == 1) {
    work(0);
    return;
  }
  std::vector<std::exception_ptr> errors(num_workers);
  std::vector<std::thread> threads;
  for (int t = 0; t < num_workers; ++t) {
    threads.emplace_back([&, t] {
      try {
        work(t);
      } catch (...) {
        errors[t] = std::current_exception();
      }
    });
  }
  for (auto& th : threads) th.join();
  for (auto& err : errors) {
    if (err) std::rethrow_exception(err);
  }
}

void PpoTrainer::runEpisode(Worker& w, Env& env, std::uint64_t episode, EpisodeBuffer& buf) const {
  const auto d = static_cast<std::size_t>(obs_dim_);
  w.raw.assign(d, 0.0f);
  w.norm.assign(d, 0.0f);
  w.logits.assign(static_cast<std::size_t>(num_actions_), 0.0f);
  buf.obs.clear();
  buf.raw_obs.clear();
  buf.actions.clear();
  buf.log_probs.clear();
  buf.rewards.clear();
  std::mt19937_64 action_rng(utm::deriveSeed(config_.seed ^ kActionStream, episode));
  env.reset(utm::deriveSeed(config_.seed, episode), w.raw);
  double episode_return = 0.0;
  int length = 0;
  StepResult result;
  const auto reward_scale = static_cast<float>(config_.reward_scale);
  while (true) {
    normalizer_.normalize(w.raw, w.norm);
    buf.raw_obs.insert(buf.raw_obs.end(), w.raw.begin(), w.raw.end());
    buf.obs.insert(buf.obs.end(), w.norm.begin(), w.norm.end());
    policy_.forward(w.norm, w.logits, w.ws);
    const int action = policy::sample<float>(w.logits, uniform01(action_rng));
    buf.actions.push_back(action);
    buf.log_probs.push_back(policy::logProb<float>(w.logits, action));
    result = env.step(action, w.raw);
    ++length;
    episode_return += result.reward;
    buf.rewards.push_back(result.reward * reward_scale);
    if (!result.terminated && config_.max_episode_steps > 0 &&
        length >= config_.max_episode_steps) {
      result.truncated = true;
    }
    if (result.terminated || result.truncated) break;
  }
  normalizer_.normalize(w.raw, w.norm);
  buf.final_obs = w.norm;
  buf.stats.episode = episode;
  buf.stats.episode_return = episode_return;
  buf.stats.length = length;
  buf.stats.terminated = result.terminated;
  buf.stats.truncated = !result.terminated && result.truncated;
  buf.stats.info = env.episodeInfo();
}

// ---------------------------------------------------------------------------------------------
// The PPO update.
// ---------------------------------------------------------------------------------------------
UpdateStats PpoTrainer::update(int count) {
  const auto t0 = std::chrono::steady_clock::now();
  Batch& b = batch_;
  const auto d = static_cast<std::size_t>(obs_dim_);

  // Assemble the batch: episodes back to back.
  int n = 0;
  for (int j = 0; j < count; ++j) n += episodes_[j].stats.length;
  b.obs.resize(obs_dim_, n);
  b.final_obs.resize(obs_dim_, count);
  b.actions.resize(n);
  b.log_probs.resize(n);
  b.rewards.resize(n);
  for (int j = 0, off = 0; j < count; ++j) {
    const EpisodeBuffer& ep = episodes_[j];
    const int len = ep.stats.length;
    std::copy(ep.obs.begin(), ep.obs.end(), b.obs.data() + static_cast<std::size_t>(off) * d);
    std::copy(ep.final_obs.begin(), ep.final_obs.end(), b.final_obs.col(j).data());
    std::copy(ep.actions.begin(), ep.actions.end(), b.actions.begin() + off);
    std::copy(ep.log_probs.begin(), ep.log_probs.end(), b.log_probs.begin() + off);
    std::copy(ep.rewards.begin(), ep.rewards.end(), b.rewards.begin() + off);
    off += len;
  }

  // Values of every state and of the final states (for truncation bootstrap).
  {
    const Eigen::MatrixXf& v = value_.forwardBatch(b.obs, b.value_cache);
    b.values.assign(v.data(), v.data() + n);
    const Eigen::MatrixXf& fv = value_.forwardBatch(b.final_obs, b.value_cache);
    b.final_values.assign(fv.data(), fv.data() + count);
  }

  // GAE(lambda) per episode (training/gae.h). A terminated episode's successor value is 0; a
  // truncated one bootstraps from V(final observation).
  b.advantages.resize(n);
  b.returns.resize(n);
  for (int j = 0, off = 0; j < count; ++j) {
    const EpisodeStats& st = episodes_[j].stats;
    const auto first = static_cast<std::size_t>(off);
    const auto len = static_cast<std::size_t>(st.length);
    computeGae(std::span(b.rewards).subspan(first, len), std::span(b.values).subspan(first, len),
               st.terminated ? 0.0f : b.final_values[j], config_.gamma, config_.gae_lambda,
               std::span(b.advantages).subspan(first, len),
               std::span(b.returns).subspan(first, len));
    off += st.length;
  }

  UpdateStats stats;
  stats.update = updates_done_;
  stats.samples = n;
  {
    double mr = 0, mres = 0;
    for (int i = 0; i < n; ++i) {
      mr += b.returns[i];
      mres += b.returns[i] - b.values[i];
    }
    mr /= n;
    mres /= n;
    double vr = 0, vres = 0;
    for (int i = 0; i < n; ++i) {
      vr += (b.returns[i] - mr) * (b.returns[i] - mr);
      const double res = b.returns[i] - b.values[i] - mres;
      vres += res * res;
    }
    stats.explained_variance = vr > 0 ? 1.0 - vres / vr : 0.0;
  }

  // Minibatch epochs.
  const PpoLossCoefs coefs{config_.clip_eps, config_.value_coef, config_.entropy_coef,
                           config_.clip_value_loss, config_.value_clip_eps};
  const int num_mb = std::max(1, n / config_.minibatch_size);
  const auto lr = static_cast<float>(config_.learning_rate);
  // The two nets share nothing, so their passes can run on two threads (same results).
  const auto bothNets = [this](const auto& policy_part, const auto& value_part) {
    if (config_.update_threads >= 2) {
      std::thread helper(value_part);
      policy_part();
      helper.join();
    } else {
      policy_part();
      value_part();
    }
  };
  b.index.resize(n);
  std::iota(b.index.begin(), b.index.end(), 0);
  b.policy_grad.assign(policy_.numParams(), 0.0f);
  b.value_grad.assign(value_.numParams(), 0.0f);
  for (int epoch = 0; epoch < config_.update_epochs; ++epoch) {
    // Fisher-Yates shuffle with our own index draw (std::shuffle is not portable).
    for (int i = n - 1; i > 0; --i) {
      std::swap(b.index[i], b.index[static_cast<int>(rng_() % static_cast<std::uint64_t>(i + 1))]);
    }
    double epoch_kl = 0.0;
    for (int m = 0; m < num_mb; ++m) {
      const int begin = static_cast<int>(static_cast<long long>(n) * m / num_mb);
      const int end = static_cast<int>(static_cast<long long>(n) * (m + 1) / num_mb);
      const int bs = end - begin;
      // Gather.
      b.mb_obs.resize(obs_dim_, bs);
      b.mb_actions.resize(bs);
      b.mb_log_probs.resize(bs);
      b.mb_advantages.resize(bs);
      b.mb_returns.resize(bs);
      b.mb_values.resize(bs);
      for (int k = 0; k < bs; ++k) {
        const int i = b.index[begin + k];
        b.mb_obs.col(k) = b.obs.col(i);
        b.mb_actions[k] = b.actions[i];
        b.mb_log_probs[k] = b.log_probs[i];
        b.mb_advantages[k] = b.advantages[i];
        b.mb_returns[k] = b.returns[i];
        b.mb_values[k] = b.values[i];
      }
      if (config_.normalize_advantages && bs > 1) {
        double mean = 0.0, var = 0.0;
        for (float a : b.mb_advantages) mean += a;
        mean /= bs;
        for (float a : b.mb_advantages) var += (a - mean) * (a - mean);
        const double inv = 1.0 / (std::sqrt(var / (bs - 1)) + 1e-8);
        for (float& a : b.mb_advantages) a = static_cast<float>((a - mean) * inv);
      }
      // Forward both nets (policy here, value on the helper thread if update_threads == 2),
      // loss gradients at the outputs, backward both nets the same way.
      bothNets([&] { policy_.forwardBatch(b.mb_obs, b.policy_cache); },
               [&] { value_.forwardBatch(b.mb_obs, b.value_cache); });
      const PpoLossTerms terms = ppoLoss<float>(
          b.policy_cache.act.back(), b.value_cache.act.back(), b.mb_actions, b.mb_log_probs,
          b.mb_advantages, b.mb_returns, b.mb_values, coefs, &b.grad_logits, &b.grad_values);
      bothNets(
          [&] {
            std::fill(b.policy_grad.begin(), b.policy_grad.end(), 0.0f);
            policy_.backward(b.policy_cache, b.grad_logits, b.policy_grad);
          },
          [&] {
            std::fill(b.value_grad.begin(), b.value_grad.end(), 0.0f);
            value_.backward(b.value_cache, b.grad_values, b.value_grad);
          });
      // Gradient-norm clipping.
      const double pn = l2Norm(b.policy_grad);
      const double vn = l2Norm(b.value_grad);
      const double max_norm = config_.max_grad_norm;
      if (max_norm > 0.0) {
        if (config_.clip_grad_per_network) {
          if (pn > max_norm) scale(b.policy_grad, max_norm / (pn + 1e-6));
          if (vn > max_norm) scale(b.value_grad, max_norm / (vn + 1e-6));
        } else {
          const double total = std::sqrt(pn * pn + vn * vn);
          if (total > max_norm) {
            scale(b.policy_grad, max_norm / (total + 1e-6));
            scale(b.value_grad, max_norm / (total + 1e-6));
          }
        }
      }
      policy_adam_.step(policy_.params(), b.policy_grad, lr);
      value_adam_.step(value_.params(), b.value_grad, lr);

      stats.policy_loss += terms.policy_loss;
      stats.value_loss += terms.value_loss;
      stats.entropy += terms.entropy;
      stats.approx_kl += terms.approx_kl;
      stats.clip_fraction += terms.clip_fraction;
      stats.policy_grad_norm += pn;
      stats.value_grad_norm += vn;
      stats.minibatches += 1;
      epoch_kl += terms.approx_kl;
    }
    if (config_.target_kl > 0.0 && epoch_kl / num_mb > config_.target_kl) break;
  }
  const double k = std::max(1, stats.minibatches);
  stats.policy_loss /= k;
  stats.value_loss /= k;
  stats.entropy /= k;
  stats.approx_kl /= k;
  stats.clip_fraction /= k;
  stats.policy_grad_norm /= k;
  stats.value_grad_norm /= k;
  ++updates_done_;
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return stats;
}

// ---------------------------------------------------------------------------------------------
// The loss. Per sample i (B samples, action a, advantage A, ratio r = exp(logp_a - logp_old)):
//   policy  = -min(r A, clip(r, 1-eps, 1+eps) A)
//   value   = 0.5 (V - R)^2          or 0.5 max((V - R)^2, (V_old + clip(V - V_old) - R)^2)
//   entropy = -sum_j p_j log p_j
//   total   = mean(policy) + value_coef mean(value) - entropy_coef mean(entropy)
// Gradients: d policy/d logp_a = -r A where the unclipped term is the minimum, else 0;
// d logp_a/d z_j = [j == a] - p_j; d entropy/d z_j = -p_j (log p_j + H).
// ---------------------------------------------------------------------------------------------
template <typename Scalar>
PpoLossTerms ppoLoss(const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& logits,
                     const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& values,
                     std::span<const int> actions, std::span<const Scalar> old_log_probs,
                     std::span<const Scalar> advantages, std::span<const Scalar> returns,
                     std::span<const Scalar> old_values, const PpoLossCoefs& coefs,
                     Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>* grad_logits,
                     Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>* grad_values) {
  const Eigen::Index num_actions = logits.rows();
  const Eigen::Index bs = logits.cols();
  const Scalar inv_b = Scalar(1) / static_cast<Scalar>(bs);
  const auto eps = static_cast<Scalar>(coefs.clip_eps);
  const auto veps = static_cast<Scalar>(coefs.value_clip_eps);
  const auto c_v = static_cast<Scalar>(coefs.value_coef);
  const auto c_e = static_cast<Scalar>(coefs.entropy_coef);
  if (grad_logits != nullptr) grad_logits->resize(num_actions, bs);
  if (grad_values != nullptr) grad_values->resize(1, bs);
  PpoLossTerms t;
  for (Eigen::Index i = 0; i < bs; ++i) {
    // Stable log-softmax of column i.
    const Scalar* z = logits.col(i).data();
    Scalar zmax = z[0];
    for (Eigen::Index j = 1; j < num_actions; ++j) zmax = std::max(zmax, z[j]);
    Scalar sum = 0;
    for (Eigen::Index j = 0; j < num_actions; ++j) sum += std::exp(z[j] - zmax);
    const Scalar lse = zmax + std::log(sum);
    Scalar h = 0;
    for (Eigen::Index j = 0; j < num_actions; ++j) {
      const Scalar lp = z[j] - lse;
      h -= std::exp(lp) * lp;
    }
    const int a = actions[i];
    const Scalar logp_a = z[a] - lse;
    const Scalar log_ratio = logp_a - old_log_probs[i];
    const Scalar ratio = std::exp(log_ratio);
    const Scalar adv = advantages[i];
    const Scalar surr1 = ratio * adv;
    const Scalar surr2 = std::clamp(ratio, Scalar(1) - eps, Scalar(1) + eps) * adv;
    const bool unclipped_active = surr1 <= surr2;
    t.policy_loss += -static_cast<double>(std::min(surr1, surr2));
    t.entropy += static_cast<double>(h);
    t.approx_kl += static_cast<double>((ratio - Scalar(1)) - log_ratio);
    t.clip_fraction += std::abs(static_cast<double>(ratio) - 1.0) > coefs.clip_eps ? 1.0 : 0.0;

    const Scalar v = values(0, i);
    const Scalar err = v - returns[i];
    Scalar dv = err;
    Scalar vloss = Scalar(0.5) * err * err;
    if (coefs.clip_value_loss) {
      const Scalar dvo = v - old_values[i];
      const Scalar vclip = old_values[i] + std::clamp(dvo, -veps, veps);
      const Scalar errc = vclip - returns[i];
      const Scalar vlossc = Scalar(0.5) * errc * errc;
      if (vlossc > vloss) {
        vloss = vlossc;
        dv = (dvo > -veps && dvo < veps) ? errc : Scalar(0);
      }
    }
    t.value_loss += static_cast<double>(vloss);

    if (grad_logits != nullptr) {
      const Scalar dlogp = unclipped_active ? -ratio * adv : Scalar(0);
      Scalar* g = grad_logits->col(i).data();
      for (Eigen::Index j = 0; j < num_actions; ++j) {
        const Scalar lp = z[j] - lse;
        const Scalar p = std::exp(lp);
        const Scalar indicator = (j == a) ? Scalar(1) : Scalar(0);
        g[j] = inv_b * (dlogp * (indicator - p) + c_e * p * (lp + h));
      }
    }
    if (grad_values != nullptr) (*grad_values)(0, i) = inv_b * c_v * dv;
  }
  const double b = static_cast<double>(bs);
  t.policy_loss /= b;
  t.value_loss /= b;
  t.entropy /= b;
  t.approx_kl /= b;
  t.clip_fraction /= b;
  t.total = t.policy_loss + coefs.value_coef * t.value_loss - coefs.entropy_coef * t.entropy;
  return t;
}

template PpoLossTerms ppoLoss<float>(const Eigen::MatrixXf&, const Eigen::MatrixXf&,
                                     std::span<const int>, std::span<const float>,
                                     std::span<const float>, std::span<const float>,
                                     std::span<const float>, const PpoLossCoefs&, Eigen::MatrixXf*,
                                     Eigen::MatrixXf*);
template PpoLossTerms ppoLoss<double>(const Eigen::MatrixXd&, const Eigen::MatrixXd&,
                                      std::span<const int>, std::span<const double>,
                                      std::span<const double>, std::span<const double>,
                                      std::span<const double>, const PpoLossCoefs&,
                                      Eigen::MatrixXd*, Eigen::MatrixXd*);

// ---------------------------------------------------------------------------------------------
// Checkpoint / resume / evaluation glue.
// ---------------------------------------------------------------------------------------------
policy::ResumeState PpoTrainer::resumeState() const {
  policy::ResumeState s;
  s.policy_adam = policy_adam_.state();
  s.value_adam = value_adam_.state();
  std::ostringstream rng;
  rng << rng_;
  s.rng_state = rng.str();
  s.updates = updates_done_;
  return s;
}

void PpoTrainer::restoreResumeState(const policy::ResumeState& state, std::uint64_t episodes_done) {
  policy_adam_.setState(state.policy_adam);
  value_adam_.setState(state.value_adam);
  std::istringstream in(state.rng_state);
  std::mt19937_64 rng;
  in >> rng;
  if (in.fail()) throw std::invalid_argument("PpoTrainer: unreadable RNG state in resume data");
  rng_ = rng;
  updates_done_ = state.updates;
  episodes_done_ = episodes_done;
}

void PpoTrainer::exportTo(policy::Checkpoint& ckpt) const {
  ckpt.policy = policy_;
  ckpt.value = value_;
  ckpt.normalizer = normalizer_;
  ckpt.resume = resumeState();
  ckpt.provenance.episodes_trained = episodes_done_;
}

void PpoTrainer::importFrom(const policy::Checkpoint& ckpt, bool resume) {
  setNetworks(ckpt.policy, ckpt.value, ckpt.normalizer);
  if (resume && ckpt.resume) restoreResumeState(*ckpt.resume, ckpt.provenance.episodes_trained);
}

policy::Actor PpoTrainer::actor() const {
  policy::Normalizer frozen = normalizer_;
  frozen.freeze();
  return policy::Actor(policy_, std::move(frozen));
}

int PpoTrainer::act(std::span<const float> raw_obs, bool greedy, std::mt19937_64& rng) const {
  std::vector<float> norm(static_cast<std::size_t>(obs_dim_));
  std::vector<float> logits(static_cast<std::size_t>(num_actions_));
  policy::Mlp<float>::Workspace ws;
  normalizer_.normalize(raw_obs, norm);
  policy_.forward(norm, logits, ws);
  return greedy ? policy::argmax<float>(logits) : policy::sample<float>(logits, uniform01(rng));
}

void PpoTrainer::setLearningRate(double lr) {
  if (!(lr > 0.0)) {
    throw std::invalid_argument("PpoTrainer: learning rate must be > 0, got " + std::to_string(lr));
  }
  config_.learning_rate = lr;
}

}  // namespace utm::training
