#include "training/fleet_ppo.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>

#include "policy/collision_guard.h"
#include "training/gae.h"
#include "training/ppo.h"
#include "utm/actions.h"
#include "utm/rng.h"
#include "utm/spatial_grid.h"

namespace utm::training {

namespace {

constexpr std::uint64_t kActionStream = 0x9a11'f1ee'7000'0001ull;
constexpr double kReturnDecay = 0.9;  // EMA of the return statistics per update

using Matrix = Eigen::MatrixXf;

double clipNorm(std::span<float> g, double max_norm) {
  double sq = 0.0;
  for (const float v : g) sq += double(v) * v;
  const double norm = std::sqrt(sq);
  if (max_norm > 0 && norm > max_norm) {
    const float s = static_cast<float>(max_norm / (norm + 1e-6));
    for (float& v : g) v *= s;
  }
  return norm;
}

/// Log-softmax of column b of `logits` into `out` (size rows).
void logSoftmax(const Matrix& logits, Eigen::Index b, std::vector<float>& out) {
  const Eigen::Index a = logits.rows();
  out.resize(static_cast<std::size_t>(a));
  const float mx = logits.col(b).maxCoeff();
  double sum = 0.0;
  for (Eigen::Index k = 0; k < a; ++k) sum += std::exp(double(logits(k, b)) - mx);
  const float lse = mx + static_cast<float>(std::log(sum));
  for (Eigen::Index k = 0; k < a; ++k) out[k] = logits(k, b) - lse;
}

// Sets the logits of column b whose move `allowed` lacks to kMaskedLogit.
void maskLogits(std::uint8_t allowed, Matrix& logits, Eigen::Index b) {
  for (Eigen::Index a = 0; a < logits.rows(); ++a) {
    if ((allowed >> a & 1u) == 0) logits(a, b) = kMaskedLogit;
  }
}

// Gives every intruder slot the statistics of all K slots pooled (per feature), so that the
// normalised input treats the slots alike: the set network is permutation-invariant, and stays
// so through the normaliser only when its statistics are the same for every slot.
void tieSlotStatistics(policy::Normalizer& n, int k) {
  if (n.count() <= 0) return;
  std::vector<double> mean = n.mean(), m2 = n.m2();
  for (int f = 0; f < kFleetIntruderDim; ++f) {
    double mu = 0.0;
    for (int s = 0; s < k; ++s) mu += mean[kFleetOwnDim + s * kFleetIntruderDim + f];
    mu /= k;
    double total = 0.0;
    for (int s = 0; s < k; ++s) {
      const int at = kFleetOwnDim + s * kFleetIntruderDim + f;
      total += m2[at] + n.count() * (mean[at] - mu) * (mean[at] - mu);
    }
    for (int s = 0; s < k; ++s) {
      const int at = kFleetOwnDim + s * kFleetIntruderDim + f;
      mean[at] = mu;
      m2[at] = total / k;
    }
  }
  n.setState(n.count(), std::move(mean), std::move(m2), n.clip(), n.eps(), n.frozen());
}

}  // namespace

void FleetPpoConfig::validate() const {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("FleetPpoConfig: " + what);
  };
  observation.validate();
  rewards.validate();
  if (embed < 1 || attention_hidden < 1) fail("embed and attention_hidden must be >= 1");
  for (const int h : trunk) {
    if (h < 1) fail("trunk widths must be >= 1");
  }
  if (!(clip_eps > 0 && clip_eps < 1)) fail("clip_eps must be in (0, 1)");
  if (!(gamma >= 0 && gamma <= 1)) fail("gamma must be in [0, 1]");
  if (!(gae_lambda >= 0 && gae_lambda <= 1)) fail("gae_lambda must be in [0, 1]");
  if (!(entropy_coef >= 0)) fail("entropy_coef must be >= 0");
  if (!(value_coef > 0)) fail("value_coef must be > 0");
  if (!(learning_rate > 0)) fail("learning_rate must be > 0");
  if (!(max_grad_norm > 0)) fail("max_grad_norm must be > 0");
  if (!(adam_eps > 0)) fail("adam_eps must be > 0");
  if (update_epochs < 1) fail("update_epochs must be >= 1");
  if (minibatch_size < 1) fail("minibatch_size must be >= 1");
  if (episode_steps < 1) fail("episode_steps must be >= 1");
  if (episodes_per_update < 1) fail("episodes_per_update must be >= 1");
  if (value_warmup_updates < 0) fail("value_warmup_updates must be >= 0");
  if (threads < 1) fail("threads must be >= 1");
  if (!(obs_clip > 0)) fail("obs_clip must be > 0");
  if (clone_stride < 1) fail("clone_stride must be >= 1");
  if (clone_epochs < 1) fail("clone_epochs must be >= 1");
  if (clone_minibatch < 1) fail("clone_minibatch must be >= 1");
  if (!(clone_learning_rate > 0)) fail("clone_learning_rate must be > 0");
}

// One collected fleet run: samples in step order; trajectories list their samples in order.
struct FleetPpoTrainer::Episode {
  std::vector<float> obs;   // normalised, D x N column-major
  std::vector<float> mask;  // K x N
  std::vector<int> actions;
  std::vector<std::uint8_t> allowed;  // CollisionGuard::allowedMoves bits per sample
  std::vector<float> log_probs;
  std::vector<float> values;  // normalised-space value predictions
  std::vector<float> rewards;
  struct Trajectory {
    std::vector<int> samples;
    bool terminal = false;
    float bootstrap = 0.0f;  // normalised-space value of the final observation (truncated)
  };
  std::vector<Trajectory> trajectories;
  policy::Normalizer raw_stats;  // Welford statistics of this run's raw observations
  FleetEpisodeStats stats;
};

// Per-worker buffers.
struct FleetPpoTrainer::Scratch {
  SpatialGrid grid;
  IntruderScratch intruders;
  Matrix raw, norm, mask, masked_logits;
  policy::IntruderSetNet<float>::BatchCache pcache, vcache;
  std::vector<float> logp;
  std::vector<std::int32_t> guard_scratch;
};

namespace {

// Observations of the drones `slots` of `sim` into w.raw / w.norm / w.mask (one column each).
template <typename ScratchT>
void observe(const Fleet& fleet, const FleetSim& sim, std::span<const std::uint8_t> coop,
             const std::vector<int>& slots, const IntruderObservationParams& params,
             const policy::Normalizer& normalizer, ScratchT& w) {
  const int d = params.dim();
  const int k = params.max_intruders;
  const auto b = static_cast<Eigen::Index>(slots.size());
  w.raw.resize(d, b);
  w.norm.resize(d, b);
  w.mask.resize(k, b);
  for (Eigen::Index c = 0; c < b; ++c) {
    const int i = slots[c];
    buildIntruderObservation(fleet.world, sim.state(), w.grid, coop, i, fleet.partner[i], params,
                             {w.raw.col(c).data(), static_cast<std::size_t>(d)},
                             {w.mask.col(c).data(), static_cast<std::size_t>(k)}, w.intruders);
    normalizer.normalize({w.raw.col(c).data(), static_cast<std::size_t>(d)},
                         {w.norm.col(c).data(), static_cast<std::size_t>(d)});
  }
}

std::vector<std::uint8_t> cooperativeMask(const Fleet& fleet) {
  std::vector<std::uint8_t> coop(static_cast<std::size_t>(fleet.size()));
  for (int i = 0; i < fleet.size(); ++i) coop[i] = fleet.kind[i] == FlightKind::kCooperative;
  return coop;
}

// Runs `work(k, worker)` for k in [0, n) on `threads` workers (each with its own scratch).
template <typename ScratchT, typename Work>
void parallelFor(int n, int threads, std::vector<ScratchT>& scratch, const Work& work) {
  std::atomic<int> next{0};
  auto run = [&](int t) {
    for (int k; (k = next.fetch_add(1)) < n;) work(k, scratch[t]);
  };
  const int nt = std::max(1, std::min(threads, n));
  std::vector<std::thread> pool;
  for (int t = 1; t < nt; ++t) pool.emplace_back(run, t);
  run(0);
  for (auto& t : pool) t.join();
}

}  // namespace

FleetPpoTrainer::FleetPpoTrainer(std::shared_ptr<const std::vector<Fleet>> fleets,
                                 FleetPpoConfig config)
    : fleets_(std::move(fleets)), config_(std::move(config)), rng_(config_.seed) {
  config_.validate();
  if (!fleets_ || fleets_->empty()) throw std::invalid_argument("FleetPpoTrainer: empty pool");
  for (const Fleet& f : *fleets_) {
    if (std::none_of(f.kind.begin(), f.kind.end(),
                     [](FlightKind k) { return k == FlightKind::kCooperative; })) {
      throw std::invalid_argument("FleetPpoTrainer: a fleet has no cooperative flight");
    }
  }
  shape_.own_dim = kFleetOwnDim;
  shape_.intruder_dim = kFleetIntruderDim;
  shape_.max_intruders = config_.observation.max_intruders;
  shape_.embed = config_.embed;
  shape_.attention_hidden = config_.attention_hidden;
  shape_.trunk = config_.trunk;
  shape_.outputs = kNumActions;
  policy_ = policy::IntruderSetNet<float>::orthogonal(shape_, std::sqrt(2.0), 0.01,
                                                      deriveSeed(config_.seed, 1));
  policy::SetNetShape vshape = shape_;
  vshape.outputs = 1;
  value_ = policy::IntruderSetNet<float>::orthogonal(vshape, std::sqrt(2.0), 1.0,
                                                     deriveSeed(config_.seed, 2));
  normalizer_ = policy::Normalizer(config_.observation.dim(), config_.obs_clip);
  const AdamConfig adam{0.9f, 0.999f, static_cast<float>(config_.adam_eps)};
  policy_adam_ = Adam(policy_.numParams(), adam);
  value_adam_ = Adam(value_.numParams(), adam);
}

void FleetPpoTrainer::collect(std::uint64_t k, Scratch& w, Episode& ep) const {
  const FleetPpoConfig& c = config_;
  const std::uint64_t seed = deriveSeed(c.seed, k);
  const int fi = static_cast<int>(seed % fleets_->size());
  const Fleet& fleet = (*fleets_)[fi];
  const int d = c.observation.dim();
  const int kk = c.observation.max_intruders;
  const std::vector<std::uint8_t> coop = cooperativeMask(fleet);
  FleetSim sim(fleet, seed);
  policy::FleetController others(fleet, policy::AvoidanceMode::kNone);
  policy::CollisionGuard guard(fleet.world, fleet.conflict);
  FleetRewardTracker tracker(fleet, c.rewards);
  std::mt19937_64 rng(deriveSeed(seed, kActionStream));
  std::uniform_real_distribution<double> uniform(0.0, 1.0);

  ep = Episode{};
  ep.raw_stats = policy::Normalizer(d, c.obs_clip);
  ep.stats.episode = k;
  ep.stats.fleet = fi;
  std::vector<int> traj_of(static_cast<std::size_t>(fleet.size()), -1);
  std::vector<int> actions(static_cast<std::size_t>(fleet.size()), 0);
  std::vector<float> rewards(static_cast<std::size_t>(fleet.size()), 0.0f);
  std::vector<std::pair<int, int>> acted;  // (slot, sample) of the last step's learners
  std::vector<int> learners;
  int los_samples = 0;
  for (int step = 0;; ++step) {
    sim.sense();
    const SimState& s = sim.state();
    if (step > 0) {
      tracker.after(sim, rewards);
      for (const auto& [slot, idx] : acted) {
        ep.rewards[idx] = rewards[slot];
        if (s.flying(slot)) continue;
        Episode::Trajectory& t = ep.trajectories[traj_of[slot]];
        t.terminal = true;
        if (s.status[slot] == AgentStatus::kLanded) ++ep.stats.goals;
        if (s.status[slot] == AgentStatus::kCrashed) ++ep.stats.crashes;
        traj_of[slot] = -1;
      }
    }
    learners.clear();
    for (int i = 0; i < fleet.size(); ++i) {
      if (coop[i] && s.flying(i)) learners.push_back(i);
    }
    if (step >= c.episode_steps || sim.done()) break;
    ep.stats.steps = step + 1;
    acted.clear();
    if (!learners.empty()) {
      w.grid.Build(s.pos, sim.activeMask(), c.observation.sensing_range_m);
      observe(fleet, sim, coop, learners, c.observation, normalizer_, w);
      w.masked_logits = policy_.forwardBatch(w.norm, w.mask, w.pcache);
      const Matrix& values = value_.forwardBatch(w.norm, w.mask, w.vcache);
      if (c.guard) guard.index(s, sim.activeMask());
      for (Eigen::Index b = 0; b < static_cast<Eigen::Index>(learners.size()); ++b) {
        const int i = learners[b];
        const std::uint8_t allowed = c.guard
                                         ? guard.allowedMoves(fleet.world, s, i, w.guard_scratch)
                                         : policy::CollisionGuard::kAllMoves;
        maskLogits(allowed, w.masked_logits, b);
        logSoftmax(w.masked_logits, b, w.logp);
        double u = uniform(rng), acc = 0.0;
        int a = kNumActions - 1;
        for (int j = 0; j < kNumActions; ++j) {
          acc += std::exp(double(w.logp[j]));
          if (u < acc) {
            a = j;
            break;
          }
        }
        const int idx = static_cast<int>(ep.actions.size());
        ep.obs.insert(ep.obs.end(), w.norm.col(b).data(), w.norm.col(b).data() + d);
        ep.mask.insert(ep.mask.end(), w.mask.col(b).data(), w.mask.col(b).data() + kk);
        ep.actions.push_back(a);
        ep.allowed.push_back(allowed);
        ep.log_probs.push_back(w.logp[a]);
        ep.values.push_back(values(0, b));
        ep.rewards.push_back(0.0f);
        if (traj_of[i] < 0) {
          traj_of[i] = static_cast<int>(ep.trajectories.size());
          ep.trajectories.emplace_back();
          ++ep.stats.learners;
        }
        ep.trajectories[traj_of[i]].samples.push_back(idx);
        ep.raw_stats.update({w.raw.col(b).data(), static_cast<std::size_t>(d)});
        for (int j = 0; j < kk; ++j) {
          if (w.mask(j, b) > 0 && w.raw(kFleetOwnDim + j * kFleetIntruderDim + kFiLoss, b) > 0) {
            ++los_samples;
            break;
          }
        }
        actions[i] = a;
        acted.emplace_back(i, idx);
      }
    }
    others.decide(sim, actions);
    for (const auto& [slot, idx] : acted) actions[slot] = ep.actions[idx];
    tracker.before(sim);
    sim.advance(actions);
  }
  // Truncated learners bootstrap from the value of their last observation.
  if (!learners.empty()) {
    const SimState& s = sim.state();
    std::vector<int> open;
    for (const int i : learners) {
      if (traj_of[i] >= 0 && s.flying(i)) open.push_back(i);
    }
    if (!open.empty()) {
      w.grid.Build(s.pos, sim.activeMask(), c.observation.sensing_range_m);
      observe(fleet, sim, coop, open, c.observation, normalizer_, w);
      const Matrix& values = value_.forwardBatch(w.norm, w.mask, w.vcache);
      for (std::size_t b = 0; b < open.size(); ++b) {
        ep.trajectories[traj_of[open[b]]].bootstrap = values(0, static_cast<Eigen::Index>(b));
      }
    }
  }
  ep.stats.samples = static_cast<int>(ep.actions.size());
  double sum = 0.0;
  for (const float r : ep.rewards) sum += r;
  ep.stats.mean_reward = ep.stats.samples > 0 ? sum / ep.stats.samples : 0.0;
  ep.stats.los_share = ep.stats.samples > 0 ? double(los_samples) / ep.stats.samples : 0.0;
  const auto guarded = std::count_if(ep.allowed.begin(), ep.allowed.end(), [](std::uint8_t a) {
    return a != policy::CollisionGuard::kAllMoves;
  });
  ep.stats.guarded_share = ep.stats.samples > 0 ? double(guarded) / ep.stats.samples : 0.0;
}

void FleetPpoTrainer::update(std::vector<Episode>& episodes, FleetUpdateStats& st,
                             bool value_only) {
  const FleetPpoConfig& c = config_;
  const int d = c.observation.dim();
  const int kk = c.observation.max_intruders;
  // Advantages and returns (real units) per trajectory.
  const double sigma_old = ret_count_ > 0 ? std::sqrt(std::max(ret_m2_, 1e-8)) : 1.0;
  const double mu_old = ret_count_ > 0 ? ret_mean_ : 0.0;
  std::size_t n = 0;
  for (const Episode& e : episodes) n += e.actions.size();
  std::vector<float> adv(n), ret(n), val(n);
  std::vector<std::pair<int, int>> where(n);  // sample -> (episode, index)
  std::size_t base = 0;
  std::vector<float> r, v, a, g;
  for (int ei = 0; ei < static_cast<int>(episodes.size()); ++ei) {
    const Episode& e = episodes[ei];
    for (const Episode::Trajectory& t : e.trajectories) {
      const std::size_t len = t.samples.size();
      r.resize(len);
      v.resize(len);
      a.resize(len);
      g.resize(len);
      for (std::size_t q = 0; q < len; ++q) {
        r[q] = e.rewards[t.samples[q]];
        v[q] = static_cast<float>(e.values[t.samples[q]] * sigma_old + mu_old);
      }
      const float boot = t.terminal ? 0.0f : static_cast<float>(t.bootstrap * sigma_old + mu_old);
      computeGae(r, v, boot, c.gamma, c.gae_lambda, a, g);
      for (std::size_t q = 0; q < len; ++q) {
        const std::size_t at = base + t.samples[q];
        adv[at] = a[q];
        ret[at] = g[q];
        val[at] = v[q];
      }
    }
    for (std::size_t q = 0; q < e.actions.size(); ++q) where[base + q] = {ei, int(q)};
    base += e.actions.size();
  }
  // Explained variance of the value before the update (real units).
  {
    double mr = 0, md = 0;
    for (std::size_t q = 0; q < n; ++q) {
      mr += ret[q];
      md += ret[q] - val[q];
    }
    mr /= std::max<std::size_t>(n, 1);
    md /= std::max<std::size_t>(n, 1);
    double vr = 0, vd = 0;
    for (std::size_t q = 0; q < n; ++q) {
      vr += (ret[q] - mr) * (ret[q] - mr);
      vd += (ret[q] - val[q] - md) * (ret[q] - val[q] - md);
    }
    st.explained_variance = vr > 0 ? 1.0 - vd / vr : 0.0;
  }
  // Return statistics: debiased EMA of the batch mean and variance (MAPPO's ValueNorm).
  {
    double m = 0, m2 = 0;
    for (const float x : ret) m += x;
    m /= std::max<std::size_t>(n, 1);
    for (const float x : ret) m2 += (x - m) * (x - m);
    m2 /= std::max<std::size_t>(n, 1);
    if (ret_count_ == 0) {
      ret_mean_ = m;
      ret_m2_ = m2;
    } else {
      ret_mean_ = kReturnDecay * ret_mean_ + (1 - kReturnDecay) * m;
      ret_m2_ = kReturnDecay * ret_m2_ + (1 - kReturnDecay) * m2;
    }
    ret_count_ += 1;
  }
  const double sigma = std::sqrt(std::max(ret_m2_, 1e-8));
  std::vector<float> target(n);
  for (std::size_t q = 0; q < n; ++q) target[q] = static_cast<float>((ret[q] - ret_mean_) / sigma);

  const int nmb = std::max<int>(1, static_cast<int>(n / c.minibatch_size));
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  PpoLossCoefs coefs;
  coefs.clip_eps = c.clip_eps;
  coefs.value_coef = c.value_coef;
  coefs.entropy_coef = c.entropy_coef;
  Matrix obs, mask, gl, gv, masked_logits;
  policy::IntruderSetNet<float>::BatchCache pcache, vcache;
  std::vector<int> mb_actions;
  std::vector<std::uint8_t> mb_allowed;
  std::vector<float> mb_logp, mb_adv, mb_ret, mb_oldv;
  std::vector<float> pgrad(policy_.numParams()), vgrad(value_.numParams());
  int steps = 0;
  for (int epoch = 0; epoch < c.update_epochs; ++epoch) {
    std::shuffle(perm.begin(), perm.end(), rng_);
    for (int m = 0; m < nmb; ++m) {
      const std::size_t lo = n * m / nmb, hi = n * (m + 1) / nmb;
      const auto bsz = static_cast<Eigen::Index>(hi - lo);
      obs.resize(d, bsz);
      mask.resize(kk, bsz);
      mb_actions.resize(bsz);
      mb_allowed.resize(bsz);
      mb_logp.resize(bsz);
      mb_adv.resize(bsz);
      mb_ret.resize(bsz);
      mb_oldv.resize(bsz);
      double am = 0, as = 0;
      for (Eigen::Index b = 0; b < bsz; ++b) {
        const int q = perm[lo + b];
        const auto [ei, idx] = where[q];
        const Episode& e = episodes[ei];
        obs.col(b) = Eigen::Map<const Eigen::VectorXf>(e.obs.data() + std::size_t(idx) * d, d);
        mask.col(b) = Eigen::Map<const Eigen::VectorXf>(e.mask.data() + std::size_t(idx) * kk, kk);
        mb_actions[b] = e.actions[idx];
        mb_allowed[b] = e.allowed[idx];
        mb_logp[b] = e.log_probs[idx];
        mb_adv[b] = adv[q];
        mb_ret[b] = target[q];
        mb_oldv[b] = target[q];
        am += adv[q];
      }
      am /= bsz;
      for (const float x : mb_adv) as += (x - am) * (x - am);
      const double sd = std::sqrt(as / std::max<Eigen::Index>(bsz - 1, 1)) + 1e-8;
      for (float& x : mb_adv) x = static_cast<float>((x - am) / sd);
      masked_logits = policy_.forwardBatch(obs, mask, pcache);
      for (Eigen::Index b = 0; b < bsz; ++b) maskLogits(mb_allowed[b], masked_logits, b);
      const Matrix& values = value_.forwardBatch(obs, mask, vcache);
      // A masked logit is a constant: its gradient (0 from the loss) does not reach the network.
      const PpoLossTerms t = ppoLoss<float>(masked_logits, values, mb_actions, mb_logp, mb_adv,
                                            mb_ret, mb_oldv, coefs, &gl, &gv);
      if (!value_only) {
        std::fill(pgrad.begin(), pgrad.end(), 0.0f);
        policy_.backward(pcache, gl, pgrad);
        clipNorm(pgrad, c.max_grad_norm);
        policy_adam_.step(policy_.params(), pgrad, static_cast<float>(c.learning_rate));
      }
      std::fill(vgrad.begin(), vgrad.end(), 0.0f);
      value_.backward(vcache, gv, vgrad);
      clipNorm(vgrad, c.max_grad_norm);
      value_adam_.step(value_.params(), vgrad, static_cast<float>(c.learning_rate));
      st.policy_loss += t.policy_loss;
      st.value_loss += t.value_loss;
      st.entropy += t.entropy;
      st.approx_kl += t.approx_kl;
      st.clip_fraction += t.clip_fraction;
      ++steps;
    }
  }
  st.samples = static_cast<int>(n);
  st.value_only = value_only;
  if (steps > 0) {
    st.policy_loss /= steps;
    st.value_loss /= steps;
    st.entropy /= steps;
    st.approx_kl /= steps;
    st.clip_fraction /= steps;
  }
}

void FleetPpoTrainer::train(std::uint64_t updates, const EpisodeCallback& on_episode,
                            const UpdateCallback& on_update) {
  const FleetPpoConfig& c = config_;
  std::vector<Scratch> scratch(static_cast<std::size_t>(c.threads));
  std::vector<Episode> episodes(static_cast<std::size_t>(c.episodes_per_update));
  for (std::uint64_t u = 0; u < updates; ++u) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::uint64_t first = episodes_done_;
    parallelFor(c.episodes_per_update, c.threads, scratch,
                [&](int k, Scratch& w) { collect(first + k, w, episodes[k]); });
    for (Episode& e : episodes) {
      const policy::Normalizer& s = e.raw_stats;
      normalizer_.merge(s.count(), s.mean(), s.m2());
      if (on_episode) on_episode(e.stats);
    }
    tieSlotStatistics(normalizer_, c.observation.max_intruders);
    episodes_done_ += c.episodes_per_update;
    FleetUpdateStats st;
    st.update = updates_done_;
    update(episodes, st, updates_done_ < static_cast<std::uint64_t>(c.value_warmup_updates));
    ++updates_done_;
    st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (on_update) on_update(st);
  }
}

void FleetPpoTrainer::clone(policy::AvoidanceMode teacher, int episodes,
                            const CloneCallback& on_epoch) {
  const FleetPpoConfig& c = config_;
  const int d = c.observation.dim();
  const int kk = c.observation.max_intruders;
  struct Data {
    std::vector<float> raw, mask;
    std::vector<int> actions;
  };
  std::vector<Data> data(static_cast<std::size_t>(std::max(0, episodes)));
  std::vector<Scratch> scratch(static_cast<std::size_t>(c.threads));
  const policy::Normalizer identity(d, c.obs_clip);
  parallelFor(episodes, c.threads, scratch, [&](int k, Scratch& w) {
    const std::uint64_t seed = deriveSeed(c.seed ^ 0xc10e, static_cast<std::uint64_t>(k));
    const Fleet& fleet = (*fleets_)[seed % fleets_->size()];
    const Fleet flown = policy::configureFleet(fleet, teacher);
    const std::vector<std::uint8_t> coop = cooperativeMask(flown);
    FleetSim sim(flown, seed);
    policy::FleetController ctrl(flown, teacher);
    std::vector<int> actions(static_cast<std::size_t>(flown.size()), 0);
    std::vector<int> slots;
    Data& out = data[k];
    for (int step = 0; step < c.episode_steps && !sim.done(); ++step) {
      sim.sense();
      ctrl.decide(sim, actions);
      if (step % c.clone_stride == 0) {
        slots.clear();
        for (int i = 0; i < flown.size(); ++i) {
          if (coop[i] && sim.state().flying(i)) slots.push_back(i);
        }
        if (!slots.empty()) {
          w.grid.Build(sim.state().pos, sim.activeMask(), c.observation.sensing_range_m);
          observe(flown, sim, coop, slots, c.observation, identity, w);
          out.raw.insert(out.raw.end(), w.raw.data(), w.raw.data() + w.raw.size());
          out.mask.insert(out.mask.end(), w.mask.data(), w.mask.data() + w.mask.size());
          for (const int i : slots) out.actions.push_back(actions[i]);
        }
      }
      sim.advance(actions);
    }
  });
  // Normaliser from the teacher's data, in episode order.
  std::size_t n = 0;
  for (const Data& e : data) {
    for (std::size_t q = 0; q < e.actions.size(); ++q) {
      normalizer_.update({e.raw.data() + q * d, static_cast<std::size_t>(d)});
    }
    n += e.actions.size();
  }
  tieSlotStatistics(normalizer_, kk);
  if (n == 0) return;
  Matrix all(d, static_cast<Eigen::Index>(n)), masks(kk, static_cast<Eigen::Index>(n));
  std::vector<int> labels;
  labels.reserve(n);
  Eigen::Index col = 0;
  for (const Data& e : data) {
    for (std::size_t q = 0; q < e.actions.size(); ++q, ++col) {
      normalizer_.normalize({e.raw.data() + q * d, static_cast<std::size_t>(d)},
                            {all.col(col).data(), static_cast<std::size_t>(d)});
      masks.col(col) = Eigen::Map<const Eigen::VectorXf>(e.mask.data() + q * kk, kk);
      labels.push_back(e.actions[q]);
    }
  }
  const int nmb = std::max<int>(1, static_cast<int>(n / c.clone_minibatch));
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  Matrix obs, mask, grad;
  policy::IntruderSetNet<float>::BatchCache cache;
  std::vector<float> pgrad(policy_.numParams()), logp;
  for (int epoch = 0; epoch < c.clone_epochs; ++epoch) {
    std::shuffle(perm.begin(), perm.end(), rng_);
    double loss = 0.0;
    std::size_t correct = 0;
    for (int m = 0; m < nmb; ++m) {
      const std::size_t lo = n * m / nmb, hi = n * (m + 1) / nmb;
      const auto bsz = static_cast<Eigen::Index>(hi - lo);
      obs.resize(d, bsz);
      mask.resize(kk, bsz);
      for (Eigen::Index b = 0; b < bsz; ++b) {
        obs.col(b) = all.col(perm[lo + b]);
        mask.col(b) = masks.col(perm[lo + b]);
      }
      const Matrix& logits = policy_.forwardBatch(obs, mask, cache);
      grad.resize(logits.rows(), bsz);
      for (Eigen::Index b = 0; b < bsz; ++b) {
        const int y = labels[perm[lo + b]];
        logSoftmax(logits, b, logp);
        loss -= logp[y];
        Eigen::Index best = 0;
        logits.col(b).maxCoeff(&best);
        if (best == y) ++correct;
        for (Eigen::Index a = 0; a < logits.rows(); ++a) {
          grad(a, b) = (std::exp(logp[a]) - (a == y ? 1.0f : 0.0f)) / static_cast<float>(bsz);
        }
      }
      std::fill(pgrad.begin(), pgrad.end(), 0.0f);
      policy_.backward(cache, grad, pgrad);
      clipNorm(pgrad, c.max_grad_norm);
      policy_adam_.step(policy_.params(), pgrad, static_cast<float>(c.clone_learning_rate));
    }
    if (on_epoch) {
      on_epoch({epoch, static_cast<int>(n), loss / n, double(correct) / n});
    }
  }
  // PPO starts with fresh optimiser moments (the cloning loss is another objective).
  const AdamConfig adam{0.9f, 0.999f, static_cast<float>(c.adam_eps)};
  policy_adam_ = Adam(policy_.numParams(), adam);
}

void FleetPpoTrainer::exportTo(policy::Checkpoint& ckpt) const {
  ckpt.role = policy::PolicyRole::kHero;
  ckpt.policy = {};
  ckpt.value = {};
  ckpt.set_policy = policy_;
  ckpt.set_value = value_;
  ckpt.normalizer = normalizer_;
  ckpt.normalizer.freeze();
  ckpt.features.clear();
  for (const Feature& f : intruderFeatureSchema(fleets_->front().world, config_.observation)) {
    ckpt.features.push_back({f.name, f.group, f.unit, f.lo, f.hi});
  }
  ckpt.provenance.episodes_trained = episodes_done_;
}

void FleetPpoTrainer::importFrom(const policy::Checkpoint& ckpt) {
  if (!ckpt.set_policy || !ckpt.set_value) {
    throw std::invalid_argument("FleetPpoTrainer: the checkpoint holds no set-network policy");
  }
  if (ckpt.set_policy->numParams() != policy_.numParams() ||
      ckpt.set_value->numParams() != value_.numParams() ||
      ckpt.normalizer.dim() != normalizer_.dim()) {
    throw std::invalid_argument("FleetPpoTrainer: checkpoint shape does not match the config");
  }
  policy_ = *ckpt.set_policy;
  value_ = *ckpt.set_value;
  normalizer_ = ckpt.normalizer;
  normalizer_.setFrozen(false);
}

}  // namespace utm::training
