#include "training/cross_entropy_fit.h"

#include <algorithm>
#include <random>

#include "training/adam.h"

namespace utm::training {

double greedyAgreement(const policy::Mlp<float>& net, const Eigen::MatrixXf& x,
                       const std::vector<int>& labels) {
  const Eigen::Index n = x.cols();
  policy::Mlp<float>::BatchCache cache;
  long agree = 0;
  for (Eigen::Index start = 0; start < n; start += 4096) {
    const Eigen::Index b = std::min<Eigen::Index>(4096, n - start);
    const Eigen::MatrixXf& logits = net.forwardBatch(x.middleCols(start, b), cache);
    for (Eigen::Index j = 0; j < b; ++j) {
      Eigen::Index best = 0;
      logits.col(j).maxCoeff(&best);
      agree += best == labels[start + j];
    }
  }
  return n > 0 ? static_cast<double>(agree) / static_cast<double>(n) : 0.0;
}

Eigen::MatrixXf oneHot(const std::vector<int>& labels, int actions) {
  Eigen::MatrixXf t = Eigen::MatrixXf::Zero(actions, static_cast<Eigen::Index>(labels.size()));
  for (std::size_t j = 0; j < labels.size(); ++j) t(labels[j], static_cast<Eigen::Index>(j)) = 1;
  return t;
}

void fitCrossEntropy(policy::Mlp<float>& net, const Eigen::MatrixXf& x,
                     const Eigen::MatrixXf& targets, const CrossEntropyFit& fit) {
  const Eigen::Index n = x.cols();
  const Eigen::Index dim = x.rows();
  Adam adam(net.numParams());
  std::vector<float> grad(net.numParams());
  policy::Mlp<float>::BatchCache cache;
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  for (Eigen::Index j = 0; j < n; ++j) order[j] = j;
  std::mt19937_64 gen(fit.seed);
  const auto mb = static_cast<Eigen::Index>(fit.minibatch);
  Eigen::MatrixXf batch, dlogits;
  for (int epoch = 0; epoch < fit.epochs; ++epoch) {
    for (Eigen::Index i = n - 1; i > 0; --i) {
      std::swap(order[i], order[gen() % static_cast<std::uint64_t>(i + 1)]);
    }
    for (Eigen::Index start = 0; start < n; start += mb) {
      const Eigen::Index b = std::min(mb, n - start);
      batch.resize(dim, b);
      for (Eigen::Index j = 0; j < b; ++j) batch.col(j) = x.col(order[start + j]);
      const Eigen::MatrixXf& logits = net.forwardBatch(batch, cache);
      dlogits.resize(logits.rows(), b);
      for (Eigen::Index j = 0; j < b; ++j) {
        const Eigen::VectorXf z = logits.col(j).array() - logits.col(j).maxCoeff();
        const Eigen::VectorXf p = z.array().exp() / z.array().exp().sum();
        dlogits.col(j) = p / static_cast<float>(b);
        dlogits.col(j) -= targets.col(order[start + j]) / static_cast<float>(b);
      }
      std::fill(grad.begin(), grad.end(), 0.0f);
      net.backward(cache, dlogits, grad);
      adam.step(net.params(), grad, static_cast<float>(fit.learning_rate));
    }
  }
}

}  // namespace utm::training
