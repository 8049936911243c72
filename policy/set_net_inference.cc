#include "policy/set_net_inference.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace utm::policy {
namespace {

[[noreturn]] void badSize(const std::string& what, long rows, long cols, long want_rows,
                          long want_cols) {
  throw std::invalid_argument("setNetInfer: " + what + " is " + std::to_string(rows) + "x" +
                              std::to_string(cols) + ", expected " + std::to_string(want_rows) +
                              "x" + std::to_string(want_cols));
}

/// Grows `m` to at least rows x cols without shrinking its storage (resize would reallocate
/// when the column count changes between calls).
void reserve(Eigen::MatrixXf& m, Eigen::Index rows, Eigen::Index cols) {
  if (m.rows() != rows || m.cols() < cols) m.resize(rows, std::max(cols, m.cols()));
}

void tanhInPlace(float* data, Eigen::Index n) {
  Eigen::Map<Eigen::ArrayXf> a(data, n);
  a = a.tanh();
}

}  // namespace

void setNetInfer(const IntruderSetNet<float>& net, const Eigen::Ref<const Eigen::MatrixXf>& in,
                 const Eigen::Ref<const Eigen::MatrixXf>& mask, Eigen::Ref<Eigen::MatrixXf> logits,
                 Eigen::Ref<Eigen::MatrixXf> attention, SetNetWorkspace& ws, DenseKernel kernel) {
  const SetNetShape& shape = net.shape();
  const int own = shape.own_dim;
  const int idim = shape.intruder_dim;
  const int k_max = shape.max_intruders;
  const int embed = shape.embed;
  const int hidden = shape.attention_hidden;
  const Eigen::Index batch = in.cols();
  if (net.outputDim() == 0) throw std::invalid_argument("setNetInfer: empty network");
  if (in.rows() != net.inputDim() || batch < 1) {
    badSize("input", in.rows(), in.cols(), net.inputDim(), std::max<Eigen::Index>(batch, 1));
  }
  if (mask.rows() != k_max || mask.cols() != batch) {
    badSize("mask", mask.rows(), mask.cols(), k_max, batch);
  }
  if (logits.rows() != net.outputDim() || logits.cols() != batch) {
    badSize("logits", logits.rows(), logits.cols(), net.outputDim(), batch);
  }
  if (attention.rows() != k_max || attention.cols() != batch) {
    badSize("attention", attention.rows(), attention.cols(), k_max, batch);
  }

  // Own features, and the valid slots gathered sample by sample.
  reserve(ws.own, own, batch);
  ws.owner.clear();
  ws.slot_index.clear();
  for (Eigen::Index b = 0; b < batch; ++b) {
    ws.own.col(b) = in.col(b).head(own);
    for (int k = 0; k < k_max; ++k) {
      if (mask(k, b) > 0.5f) {
        ws.owner.push_back(static_cast<int>(b));
        ws.slot_index.push_back(k);
      }
    }
  }
  const auto valid = static_cast<Eigen::Index>(ws.owner.size());
  reserve(ws.slots, idim, valid);
  for (Eigen::Index v = 0; v < valid; ++v) {
    ws.slots.col(v) = in.col(ws.owner[v]).segment(own + ws.slot_index[v] * idim, idim);
  }

  const Mlp<float>& enc = net.encoder();
  const Mlp<float>& att = net.attentionNet();
  const Mlp<float>& trunk = net.trunk();
  reserve(ws.embed, embed, valid);
  reserve(ws.score, 1, valid);
  if (valid > 0) {
    // Encoder e = tanh(phi(x)), phi = {I, E, E}: both layers end in tanh.
    reserve(ws.hidden, embed, valid);
    denseAffineTanh(enc.weight(0).data(), enc.bias(0).data(), embed, idim, ws.slots.data(),
                    static_cast<int>(valid), ws.hidden.data(), kernel);
    denseAffineTanh(enc.weight(1).data(), enc.bias(1).data(), embed, embed, ws.hidden.data(),
                    static_cast<int>(valid), ws.embed.data(), kernel);

    // Scorer's first layer split: columns [0, E) of its weight act on e, [E, E + O) on own.
    const auto w_att = att.weight(0);
    reserve(ws.own_score, hidden, batch);
    denseAffine(w_att.data() + static_cast<Eigen::Index>(hidden) * embed, att.bias(0).data(),
                hidden, own, ws.own.data(), static_cast<int>(batch), ws.own_score.data(), kernel);
    if (ws.zero_bias.size() != hidden) ws.zero_bias = Eigen::VectorXf::Zero(hidden);
    reserve(ws.score_hidden, hidden, valid);
    denseAffine(w_att.data(), ws.zero_bias.data(), hidden, embed, ws.embed.data(),
                static_cast<int>(valid), ws.score_hidden.data(), kernel);
    for (Eigen::Index v = 0; v < valid; ++v) {
      ws.score_hidden.col(v) += ws.own_score.col(ws.owner[v]);
    }
    tanhInPlace(ws.score_hidden.data(), hidden * valid);
    denseAffine(att.weight(1).data(), att.bias(1).data(), 1, hidden, ws.score_hidden.data(),
                static_cast<int>(valid), ws.score.data(), kernel);
  }

  // Masked softmax per sample (its valid slots are contiguous, in slot order) and pooling.
  reserve(ws.trunk_in, own + embed, batch);
  attention.setZero();
  Eigen::Index v = 0;
  for (Eigen::Index b = 0; b < batch; ++b) {
    ws.trunk_in.col(b).head(own) = ws.own.col(b);
    auto pooled = ws.trunk_in.col(b).tail(embed);
    pooled.setZero();
    const Eigen::Index first = v;
    float top = -std::numeric_limits<float>::infinity();
    for (; v < valid && ws.owner[v] == b; ++v) top = std::max(top, ws.score(0, v));
    float sum = 0.0f;
    for (Eigen::Index j = first; j < v; ++j) {
      const float w = std::exp(ws.score(0, j) - top);
      attention(ws.slot_index[j], b) = w;
      sum += w;
    }
    if (sum <= 0.0f) continue;
    attention.col(b) /= sum;
    for (Eigen::Index j = first; j < v; ++j) {
      pooled += attention(ws.slot_index[j], b) * ws.embed.col(j);
    }
  }

  // Trunk: tanh hidden layers, affine output.
  const Eigen::MatrixXf* x = &ws.trunk_in;
  const int layers = trunk.numLayers();
  for (int l = 0; l < layers; ++l) {
    Eigen::MatrixXf& y = (l % 2 == 0) ? ws.ping : ws.pong;
    const int rows = trunk.sizes()[l + 1];
    reserve(y, rows, batch);
    if (l + 1 < layers) {
      denseAffineTanh(trunk.weight(l).data(), trunk.bias(l).data(), rows, trunk.sizes()[l],
                      x->data(), static_cast<int>(batch), y.data(), kernel);
    } else {
      denseAffine(trunk.weight(l).data(), trunk.bias(l).data(), rows, trunk.sizes()[l], x->data(),
                  static_cast<int>(batch), y.data(), kernel);
    }
    x = &y;
  }
  logits = x->leftCols(batch);
}

}  // namespace utm::policy
