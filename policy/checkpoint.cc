#include "policy/checkpoint.h"

#include <fcntl.h>
#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "policy/checkpoint.pb.h"

namespace utm::policy {
namespace {

constexpr const char* kMagic = "utm.policy.checkpoint";
constexpr std::uint32_t kFormatVersion = 1;

[[noreturn]] void invalid(const std::string& origin, const std::string& what) {
  throw std::invalid_argument(origin + ": invalid checkpoint: " + what);
}
[[noreturn]] void corrupt(const std::string& origin, const std::string& what) {
  throw std::runtime_error(origin + ": " + what);
}

bool allFinite(std::span<const float> v) {
  for (float x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

void toProto(const Mlp<float>& net, std::span<const float> buffer, Network* out) {
  out->set_hidden_activation("tanh");
  for (int l = 0; l < net.numLayers(); ++l) {
    Layer* layer = out->add_layers();
    const auto w = net.constWeightIn(buffer.data(), l);
    const auto b = net.constBiasIn(buffer.data(), l);
    layer->set_rows(static_cast<std::uint32_t>(w.rows()));
    layer->set_cols(static_cast<std::uint32_t>(w.cols()));
    layer->mutable_weights()->Add(w.data(), w.data() + w.size());
    layer->mutable_biases()->Add(b.data(), b.data() + b.size());
  }
}

// Shapes of a Network message as layer sizes, after checking every layer is self-consistent.
std::vector<int> shapeOf(const Network& net, const std::string& origin, const std::string& name) {
  if (net.layers_size() == 0) invalid(origin, name + " has no layers");
  if (!net.hidden_activation().empty() && net.hidden_activation() != "tanh") {
    invalid(origin, name + " hidden activation '" + net.hidden_activation() +
                        "' is not supported (only tanh)");
  }
  std::vector<int> sizes;
  for (int l = 0; l < net.layers_size(); ++l) {
    const Layer& layer = net.layers(l);
    const std::string where = name + " layer " + std::to_string(l);
    if (layer.rows() == 0 || layer.cols() == 0 || layer.rows() > 100000 || layer.cols() > 100000) {
      invalid(origin, where + " has shape " + std::to_string(layer.rows()) + "x" +
                          std::to_string(layer.cols()));
    }
    const std::uint64_t expect = std::uint64_t{layer.rows()} * layer.cols();
    if (static_cast<std::uint64_t>(layer.weights_size()) != expect) {
      invalid(origin, where + " is " + std::to_string(layer.rows()) + "x" +
                          std::to_string(layer.cols()) + " (" + std::to_string(expect) +
                          " weights) but holds " + std::to_string(layer.weights_size()) +
                          " weights");
    }
    if (static_cast<std::uint32_t>(layer.biases_size()) != layer.rows()) {
      invalid(origin, where + " has " + std::to_string(layer.rows()) + " rows but " +
                          std::to_string(layer.biases_size()) + " biases");
    }
    if (l == 0) {
      sizes.push_back(static_cast<int>(layer.cols()));
    } else if (static_cast<int>(layer.cols()) != sizes.back()) {
      invalid(origin, where + " takes " + std::to_string(layer.cols()) +
                          " inputs but the previous layer outputs " + std::to_string(sizes.back()));
    }
    if (!allFinite({layer.weights().data(), static_cast<std::size_t>(layer.weights_size())}) ||
        !allFinite({layer.biases().data(), static_cast<std::size_t>(layer.biases_size())})) {
      invalid(origin, where + " contains a non-finite number");
    }
    sizes.push_back(static_cast<int>(layer.rows()));
  }
  return sizes;
}

// Copies a validated Network message with the given sizes into a buffer of net's layout.
void fromProto(const Network& msg, const Mlp<float>& net, float* buffer) {
  for (int l = 0; l < net.numLayers(); ++l) {
    const Layer& layer = msg.layers(l);
    auto w = net.weightIn(buffer, l);
    auto b = net.biasIn(buffer, l);
    std::copy(layer.weights().begin(), layer.weights().end(), w.data());
    std::copy(layer.biases().begin(), layer.biases().end(), b.data());
  }
}

Mlp<float> netFromProto(const Network& msg, const std::string& origin, const std::string& name) {
  Mlp<float> net(shapeOf(msg, origin, name));
  fromProto(msg, net, net.params().data());
  return net;
}

std::string sizesText(const std::vector<int>& sizes) {
  std::string out = "{";
  for (std::size_t i = 0; i < sizes.size(); ++i) out += (i ? ", " : "") + std::to_string(sizes[i]);
  return out + "}";
}

void setNetToProto(const IntruderSetNet<float>& net, SetNetwork* out) {
  out->set_own_dim(static_cast<std::uint32_t>(net.shape().own_dim));
  out->set_intruder_dim(static_cast<std::uint32_t>(net.shape().intruder_dim));
  out->set_max_intruders(static_cast<std::uint32_t>(net.shape().max_intruders));
  toProto(net.encoder(), net.encoder().params(), out->mutable_encoder());
  toProto(net.attentionNet(), net.attentionNet().params(), out->mutable_attention());
  toProto(net.trunk(), net.trunk().params(), out->mutable_trunk());
}

// Checks that the three parts fit together as an IntruderSetNet and copies them into one.
IntruderSetNet<float> setNetFromProto(const SetNetwork& msg, const std::string& origin,
                                      const std::string& name) {
  const std::uint64_t own = msg.own_dim();
  const std::uint64_t idim = msg.intruder_dim();
  const std::uint64_t slots = msg.max_intruders();
  if (own == 0 || idim == 0 || slots == 0 || own + slots * idim > 1000000) {
    invalid(origin, name + " has own_dim " + std::to_string(own) + ", intruder_dim " +
                        std::to_string(idim) + ", max_intruders " + std::to_string(slots) +
                        " (each must be >= 1, input dim <= 1000000)");
  }
  const std::vector<int> enc = shapeOf(msg.encoder(), origin, name + " encoder");
  const std::vector<int> att = shapeOf(msg.attention(), origin, name + " attention");
  const std::vector<int> trunk = shapeOf(msg.trunk(), origin, name + " trunk");
  if (enc.size() != 3 || enc[0] != static_cast<int>(idim) || enc[1] != enc[2]) {
    invalid(origin, name + " encoder has sizes " + sizesText(enc) + ", expected {" +
                        std::to_string(idim) + ", embed, embed}");
  }
  const int embed = enc[2];
  if (att.size() != 3 || att[0] != embed + static_cast<int>(own) || att[2] != 1) {
    invalid(origin, name + " attention has sizes " + sizesText(att) + ", expected {" +
                        std::to_string(embed + own) + ", hidden, 1}");
  }
  if (trunk[0] != embed + static_cast<int>(own)) {
    invalid(origin, name + " trunk takes " + std::to_string(trunk[0]) + " inputs, expected " +
                        std::to_string(embed + own) + " (own_dim + embed)");
  }
  SetNetShape shape{static_cast<int>(own),
                    static_cast<int>(idim),
                    static_cast<int>(slots),
                    embed,
                    att[1],
                    {trunk.begin() + 1, trunk.end() - 1},
                    trunk.back()};
  IntruderSetNet<float> net(std::move(shape));
  fromProto(msg.encoder(), net.encoder(), net.encoderIn(net.params()).data());
  fromProto(msg.attention(), net.attentionNet(), net.attentionIn(net.params()).data());
  fromProto(msg.trunk(), net.trunk(), net.trunkIn(net.params()).data());
  return net;
}

void flatAdamToProto(const AdamMoments& adam, AdamState* out) {
  out->set_step(adam.step);
  out->mutable_flat_first_moment()->Add(adam.m.begin(), adam.m.end());
  out->mutable_flat_second_moment()->Add(adam.v.begin(), adam.v.end());
}

AdamMoments flatAdamFromProto(const AdamState& msg, std::size_t num_params,
                              const std::string& origin, const std::string& name) {
  if (static_cast<std::size_t>(msg.flat_first_moment_size()) != num_params ||
      static_cast<std::size_t>(msg.flat_second_moment_size()) != num_params) {
    invalid(origin, name + " flat moments have " + std::to_string(msg.flat_first_moment_size()) +
                        "/" + std::to_string(msg.flat_second_moment_size()) +
                        " values, the set network has " + std::to_string(num_params));
  }
  AdamMoments adam;
  adam.step = msg.step();
  adam.m.assign(msg.flat_first_moment().begin(), msg.flat_first_moment().end());
  adam.v.assign(msg.flat_second_moment().begin(), msg.flat_second_moment().end());
  return adam;
}

void adamToProto(const Mlp<float>& net, const AdamMoments& adam, AdamState* out) {
  out->set_step(adam.step);
  toProto(net, adam.m, out->mutable_first_moment());
  toProto(net, adam.v, out->mutable_second_moment());
}

AdamMoments adamFromProto(const AdamState& msg, const Mlp<float>& net, const std::string& origin,
                          const std::string& name) {
  AdamMoments adam;
  adam.step = msg.step();
  for (int k = 0; k < 2; ++k) {
    const Network& moment = k == 0 ? msg.first_moment() : msg.second_moment();
    const std::string mname = name + (k == 0 ? " first moment" : " second moment");
    if (shapeOf(moment, origin, mname) != net.sizes()) {
      invalid(origin, mname + " does not match the network's shape");
    }
    std::vector<float>& dst = k == 0 ? adam.m : adam.v;
    dst.assign(net.numParams(), 0.0f);
    fromProto(moment, net, dst.data());
  }
  return adam;
}

std::string nowUtc() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string errnoText() { return std::strerror(errno); }

}  // namespace

std::uint64_t fnv1a64(std::span<const char> bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

void requireMlpPolicy(const Checkpoint& ckpt, const std::string& origin) {
  if (ckpt.isSetNetwork()) {
    throw std::invalid_argument(
        origin + " is a set-network (fleet) policy; this command needs an MLP policy");
  }
}

namespace {

// MLP pair: dims chain and value output; returns the parameter counts (policy, value).
std::pair<std::size_t, std::size_t> validateMlps(const Checkpoint& ckpt,
                                                 const std::string& origin) {
  if (ckpt.policy.numLayers() == 0) invalid(origin, "policy network is empty");
  if (ckpt.value.numLayers() == 0) invalid(origin, "value network is empty");
  if (ckpt.value.inputDim() != ckpt.obsDim()) {
    invalid(origin, "value network input " + std::to_string(ckpt.value.inputDim()) +
                        " != policy input " + std::to_string(ckpt.obsDim()));
  }
  if (ckpt.value.outputDim() != 1) {
    invalid(origin, "value network outputs " + std::to_string(ckpt.value.outputDim()) +
                        " values, expected 1");
  }
  if (!allFinite(ckpt.policy.params())) invalid(origin, "policy contains a non-finite number");
  if (!allFinite(ckpt.value.params())) invalid(origin, "value contains a non-finite number");
  return {ckpt.policy.numParams(), ckpt.value.numParams()};
}

// Set-network pair: both present, same input dims, value output 1; returns the parameter
// counts (policy, value).
std::pair<std::size_t, std::size_t> validateSetNets(const Checkpoint& ckpt,
                                                    const std::string& origin) {
  if (!ckpt.set_policy || !ckpt.set_value) {
    invalid(origin, std::string("set-network checkpoint has no ") +
                        (ckpt.set_policy ? "set_value" : "set_policy") + " network");
  }
  if (ckpt.policy.numLayers() != 0 || ckpt.value.numLayers() != 0) {
    invalid(origin, "holds both MLP and set networks (only one pair is allowed)");
  }
  const IntruderSetNet<float>& p = *ckpt.set_policy;
  const IntruderSetNet<float>& v = *ckpt.set_value;
  if (p.outputDim() == 0) invalid(origin, "set policy network is empty");
  if (v.outputDim() == 0) invalid(origin, "set value network is empty");
  const SetNetShape& ps = p.shape();
  const SetNetShape& vs = v.shape();
  if (ps.own_dim != vs.own_dim || ps.intruder_dim != vs.intruder_dim ||
      ps.max_intruders != vs.max_intruders) {
    const auto dims = [](const SetNetShape& s) {
      return "own " + std::to_string(s.own_dim) + " + " + std::to_string(s.max_intruders) + " x " +
             std::to_string(s.intruder_dim);
    };
    invalid(origin, "set value network reads " + dims(vs) + ", set policy reads " + dims(ps));
  }
  if (v.outputDim() != 1) {
    invalid(origin,
            "set value network outputs " + std::to_string(v.outputDim()) + " values, expected 1");
  }
  if (!allFinite(p.params())) invalid(origin, "set policy contains a non-finite number");
  if (!allFinite(v.params())) invalid(origin, "set value contains a non-finite number");
  return {p.numParams(), v.numParams()};
}

}  // namespace

void validateCheckpoint(const Checkpoint& ckpt) {
  const std::string origin = "checkpoint";
  const auto [policy_params, value_params] =
      ckpt.isSetNetwork() ? validateSetNets(ckpt, origin) : validateMlps(ckpt, origin);
  if (ckpt.normalizer.dim() != ckpt.obsDim()) {
    invalid(origin, "normalizer has " + std::to_string(ckpt.normalizer.dim()) +
                        " features, obs_dim is " + std::to_string(ckpt.obsDim()));
  }
  if (!ckpt.features.empty() && static_cast<int>(ckpt.features.size()) != ckpt.obsDim()) {
    invalid(origin, "feature schema has " + std::to_string(ckpt.features.size()) +
                        " entries, obs_dim is " + std::to_string(ckpt.obsDim()));
  }
  if (ckpt.shield) {
    if (ckpt.role != PolicyRole::kHero || ckpt.isSetNetwork()) {
      invalid(origin, "an evasion shield needs a Hero MLP policy");
    }
    checkShieldParams(*ckpt.shield);
  }
  if (ckpt.predictive_shield) {
    if (ckpt.role != PolicyRole::kHero || ckpt.isSetNetwork()) {
      invalid(origin, "a predictive shield needs a Hero MLP policy");
    }
    if (ckpt.shield)
      invalid(origin, "a checkpoint carries an evasion or a predictive shield, not both");
    checkPredictiveShieldParams(*ckpt.predictive_shield);
  }
  if (ckpt.resume) {
    const auto check = [&](const AdamMoments& a, std::size_t n, const char* name) {
      if (a.m.size() != n || a.v.size() != n) {
        invalid(origin, std::string(name) + " Adam moments have " + std::to_string(a.m.size()) +
                            "/" + std::to_string(a.v.size()) + " values, network has " +
                            std::to_string(n));
      }
    };
    check(ckpt.resume->policy_adam, policy_params, "policy");
    check(ckpt.resume->value_adam, value_params, "value");
  }
}

std::string serializeCheckpoint(const Checkpoint& ckpt) {
  validateCheckpoint(ckpt);
  Payload payload;
  payload.set_role(ckpt.role == PolicyRole::kHero ? ROLE_HERO : ROLE_ADVERSARY);
  payload.set_obs_dim(static_cast<std::uint32_t>(ckpt.obsDim()));
  payload.set_act_dim(static_cast<std::uint32_t>(ckpt.actDim()));
  if (ckpt.isSetNetwork()) {
    setNetToProto(*ckpt.set_policy, payload.mutable_set_policy());
    setNetToProto(*ckpt.set_value, payload.mutable_set_value());
  } else {
    toProto(ckpt.policy, ckpt.policy.params(), payload.mutable_policy());
    toProto(ckpt.value, ckpt.value.params(), payload.mutable_value());
  }
  auto* norm = payload.mutable_normalizer();
  norm->set_count(ckpt.normalizer.count());
  norm->mutable_mean()->Add(ckpt.normalizer.mean().begin(), ckpt.normalizer.mean().end());
  norm->mutable_m2()->Add(ckpt.normalizer.m2().begin(), ckpt.normalizer.m2().end());
  norm->set_clip(ckpt.normalizer.clip());
  norm->set_eps(ckpt.normalizer.eps());
  norm->set_frozen(ckpt.normalizer.frozen());
  for (const FeatureInfo& f : ckpt.features) {
    Feature* out = payload.add_features();
    out->set_name(f.name);
    out->set_group(f.group);
    out->set_unit(f.unit);
    out->set_lo(f.lo);
    out->set_hi(f.hi);
  }
  auto* prov = payload.mutable_provenance();
  prov->set_command_line(ckpt.provenance.command_line);
  prov->set_seed(ckpt.provenance.seed);
  prov->set_git_commit(ckpt.provenance.git_commit);
  prov->set_episodes_trained(ckpt.provenance.episodes_trained);
  for (const auto& [k, v] : ckpt.provenance.final_metrics) (*prov->mutable_final_metrics())[k] = v;
  prov->set_phase(ckpt.provenance.phase);
  for (const std::string& r : ckpt.provenance.rounds) prov->add_rounds(r);
  payload.set_observation_layout(std::string(layoutName(ckpt.layout)));
  if (ckpt.shield) {
    EvasionShield* shield = payload.mutable_shield();
    shield->set_depth(ckpt.shield->search.depth);
    shield->set_safety_margin_m(ckpt.shield->search.safety_margin_m);
    shield->set_separation_weight(ckpt.shield->search.separation_weight);
    shield->set_slack(ckpt.shield->slack);
  }
  if (ckpt.predictive_shield) {
    PredictiveShieldSettings* shield = payload.mutable_predictive_shield();
    for (const double lead : ckpt.predictive_shield->pursuit_leads_s)
      shield->add_pursuit_lead_s(lead);
    shield->set_macro_steps(ckpt.predictive_shield->macro_steps);
    shield->set_min_fit(ckpt.predictive_shield->min_fit);
    shield->set_fit_window(ckpt.predictive_shield->fit_window);
    shield->set_belief_sharpness(ckpt.predictive_shield->belief_sharpness);
    for (const std::string& bytes : ckpt.predictive_shield->opponent_checkpoints) {
      shield->add_opponent_checkpoint(bytes);
    }
  }
  prov->set_created_utc(ckpt.provenance.created_utc.empty() ? nowUtc()
                                                            : ckpt.provenance.created_utc);
  if (ckpt.resume) {
    auto* r = payload.mutable_resume();
    if (ckpt.isSetNetwork()) {
      flatAdamToProto(ckpt.resume->policy_adam, r->mutable_policy_adam());
      flatAdamToProto(ckpt.resume->value_adam, r->mutable_value_adam());
    } else {
      adamToProto(ckpt.policy, ckpt.resume->policy_adam, r->mutable_policy_adam());
      adamToProto(ckpt.value, ckpt.resume->value_adam, r->mutable_value_adam());
    }
    r->set_rng_state(ckpt.resume->rng_state);
    r->set_updates(ckpt.resume->updates);
  }
  CheckpointFile file;
  file.set_magic(kMagic);
  file.set_format_version(kFormatVersion);
  {
    // Deterministic (sorted map keys): the same checkpoint always gives the same bytes.
    google::protobuf::io::StringOutputStream raw(file.mutable_payload());
    google::protobuf::io::CodedOutputStream coded(&raw);
    coded.SetSerializationDeterministic(true);
    if (!payload.SerializeToCodedStream(&coded)) {
      throw std::runtime_error("checkpoint: payload serialization failed");
    }
  }
  file.set_checksum(fnv1a64(file.payload()));
  std::string out;
  if (!file.SerializeToString(&out)) throw std::runtime_error("checkpoint: serialization failed");
  return out;
}

Checkpoint parseCheckpoint(const std::string& bytes, const std::string& origin) {
  if (bytes.empty()) corrupt(origin, "checkpoint file is empty");
  CheckpointFile file;
  if (!file.ParseFromString(bytes)) {
    corrupt(origin,
            "not a readable checkpoint (protobuf parse failed: file truncated or not a "
            "checkpoint)");
  }
  if (file.magic() != kMagic) {
    corrupt(origin, "not a checkpoint (magic '" + file.magic() + "', expected '" + kMagic + "')");
  }
  if (file.format_version() != kFormatVersion) {
    corrupt(origin, "unsupported checkpoint format version " +
                        std::to_string(file.format_version()) + " (this build reads " +
                        std::to_string(kFormatVersion) + ")");
  }
  if (file.payload().empty()) corrupt(origin, "checkpoint has no payload (file truncated?)");
  const std::uint64_t sum = fnv1a64(file.payload());
  if (sum != file.checksum()) {
    std::ostringstream msg;
    msg << "checksum mismatch (stored " << std::hex << file.checksum() << ", computed " << sum
        << "): file is corrupted";
    corrupt(origin, msg.str());
  }
  Payload payload;
  if (!payload.ParseFromString(file.payload())) corrupt(origin, "payload does not parse");

  Checkpoint ckpt;
  switch (payload.role()) {
    case ROLE_HERO:
      ckpt.role = PolicyRole::kHero;
      break;
    case ROLE_ADVERSARY:
      ckpt.role = PolicyRole::kAdversary;
      break;
    default:
      invalid(origin, "role is unspecified or unknown (" + std::to_string(payload.role()) + ")");
  }
  if (payload.has_set_policy() || payload.has_set_value()) {
    if (payload.policy().layers_size() != 0 || payload.value().layers_size() != 0) {
      invalid(origin, "holds both MLP and set networks (only one pair is allowed)");
    }
    if (!payload.has_set_policy() || !payload.has_set_value()) {
      invalid(origin, std::string("set-network checkpoint has no ") +
                          (payload.has_set_policy() ? "set_value" : "set_policy") + " network");
    }
    ckpt.set_policy = setNetFromProto(payload.set_policy(), origin, "set policy");
    ckpt.set_value = setNetFromProto(payload.set_value(), origin, "set value");
  } else {
    ckpt.policy = netFromProto(payload.policy(), origin, "policy network");
    ckpt.value = netFromProto(payload.value(), origin, "value network");
  }
  if (ckpt.obsDim() != static_cast<int>(payload.obs_dim())) {
    invalid(origin, "policy input " + std::to_string(ckpt.obsDim()) + " != obs_dim " +
                        std::to_string(payload.obs_dim()));
  }
  if (ckpt.actDim() != static_cast<int>(payload.act_dim())) {
    invalid(origin, "policy output " + std::to_string(ckpt.actDim()) + " != act_dim " +
                        std::to_string(payload.act_dim()));
  }
  const auto& nm = payload.normalizer();
  if (nm.mean_size() != static_cast<int>(payload.obs_dim()) || nm.m2_size() != nm.mean_size()) {
    invalid(origin, "normalizer has " + std::to_string(nm.mean_size()) + " means and " +
                        std::to_string(nm.m2_size()) + " m2 values, obs_dim is " +
                        std::to_string(payload.obs_dim()));
  }
  try {
    ckpt.normalizer = Normalizer(static_cast<int>(payload.obs_dim()));
    ckpt.normalizer.setState(nm.count(), {nm.mean().begin(), nm.mean().end()},
                             {nm.m2().begin(), nm.m2().end()}, nm.clip(), nm.eps(), nm.frozen());
  } catch (const std::invalid_argument& e) {
    invalid(origin, e.what());
  }
  for (const Feature& f : payload.features()) {
    ckpt.features.push_back({f.name(), f.group(), f.unit(), f.lo(), f.hi()});
  }
  const auto& prov = payload.provenance();
  ckpt.provenance.command_line = prov.command_line();
  ckpt.provenance.seed = prov.seed();
  ckpt.provenance.git_commit = prov.git_commit();
  ckpt.provenance.episodes_trained = prov.episodes_trained();
  for (const auto& [k, v] : prov.final_metrics()) ckpt.provenance.final_metrics[k] = v;
  ckpt.provenance.phase = prov.phase();
  ckpt.provenance.rounds.assign(prov.rounds().begin(), prov.rounds().end());
  if (!payload.observation_layout().empty()) {
    const auto layout = parseLayout(payload.observation_layout());
    if (!layout)
      invalid(origin, "unknown observation layout '" + payload.observation_layout() + "'");
    ckpt.layout = *layout;
  }
  ckpt.provenance.created_utc = prov.created_utc();
  if (payload.has_shield()) {
    const EvasionShield& shield = payload.shield();
    ckpt.shield = EvasionShieldParams{
        {shield.depth(), shield.safety_margin_m(), shield.separation_weight()}, shield.slack()};
  }
  if (payload.has_predictive_shield()) {
    const PredictiveShieldSettings& shield = payload.predictive_shield();
    PredictiveShieldParams params;
    params.pursuit_leads_s.assign(shield.pursuit_lead_s().begin(), shield.pursuit_lead_s().end());
    params.macro_steps = shield.macro_steps();
    params.min_fit = shield.min_fit();
    if (shield.has_fit_window()) params.fit_window = shield.fit_window();
    params.belief_sharpness = shield.belief_sharpness();
    params.opponent_checkpoints.assign(shield.opponent_checkpoint().begin(),
                                       shield.opponent_checkpoint().end());
    ckpt.predictive_shield = params;
  }
  if (payload.has_resume()) {
    ResumeState r;
    if (ckpt.isSetNetwork()) {
      r.policy_adam = flatAdamFromProto(payload.resume().policy_adam(),
                                        ckpt.set_policy->numParams(), origin, "policy Adam");
      r.value_adam = flatAdamFromProto(payload.resume().value_adam(), ckpt.set_value->numParams(),
                                       origin, "value Adam");
    } else {
      r.policy_adam =
          adamFromProto(payload.resume().policy_adam(), ckpt.policy, origin, "policy Adam");
      r.value_adam = adamFromProto(payload.resume().value_adam(), ckpt.value, origin, "value Adam");
    }
    r.rng_state = payload.resume().rng_state();
    r.updates = payload.resume().updates();
    ckpt.resume = std::move(r);
  }
  try {
    validateCheckpoint(ckpt);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(origin + ": " + e.what());
  }
  return ckpt;
}

void saveCheckpoint(const std::string& path, const Checkpoint& ckpt) {
  const std::string bytes = serializeCheckpoint(ckpt);
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string tmpl = (dir / ("." + target.filename().string() + ".tmp.XXXXXX")).string();
  const int fd = mkstemp(tmpl.data());
  if (fd < 0) {
    throw std::runtime_error(path + ": cannot create temporary file in " + dir.string() + ": " +
                             errnoText());
  }
  const auto fail = [&](const std::string& what) {
    const std::string err = errnoText();
    ::close(fd);
    ::unlink(tmpl.c_str());
    throw std::runtime_error(path + ": " + what + ": " + err);
  };
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write failed");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fchmod(fd, 0644) != 0) fail("chmod failed");
  if (::fsync(fd) != 0) fail("fsync failed");
  if (::close(fd) != 0) {
    const std::string err = errnoText();
    ::unlink(tmpl.c_str());
    throw std::runtime_error(path + ": close failed: " + err);
  }
  if (std::rename(tmpl.c_str(), path.c_str()) != 0) {
    const std::string err = errnoText();
    ::unlink(tmpl.c_str());
    throw std::runtime_error(path + ": rename failed: " + err);
  }
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

Checkpoint loadCheckpoint(const std::string& path) {
  // Sizes are checked before reading: a device or a huge file fails at once.
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st)) {
    throw std::runtime_error(path + ": cannot read checkpoint: not a regular file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open checkpoint: " + errnoText());
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxCheckpointBytes) {
    throw std::runtime_error(path + ": cannot read checkpoint: " + std::to_string(size) +
                             " bytes, more than the limit of " +
                             std::to_string(kMaxCheckpointBytes));
  }
  std::string bytes;
  char buf[1 << 16];
  while (in.read(buf, sizeof(buf)) || in.gcount() > 0) {
    bytes.append(buf, static_cast<std::size_t>(in.gcount()));
    if (bytes.size() > kMaxCheckpointBytes) {
      throw std::runtime_error(path + ": cannot read checkpoint: more than " +
                               std::to_string(kMaxCheckpointBytes) + " bytes");
    }
  }
  if (in.bad()) throw std::runtime_error(path + ": read error");
  return parseCheckpoint(bytes, path);
}

}  // namespace utm::policy
