// Optional PyTorch eager anchor of the Table II benchmark (`utm bench`): the same policy
// network, normaliser and recorded observations, exported to JSON and timed by
// tools/torch_anchor.py in PyTorch eager mode with the same method as policy::Actor::greedy
// (batch-1 greedy decisions, warm-up untimed, each trial timed individually, observations
// cycled). PyTorch is never a build dependency (Debian's python3-torch serves); without it the
// anchor reports itself unavailable and the benchmark goes on.
#pragma once

#include <string>
#include <vector>

#include "policy/actor.h"
#include "xai/latency.h"

namespace utm::experiments {

struct TorchAnchorResult {
  bool available = false;     ///< false: no interpreter, no torch, or a failing script
  std::string note;           ///< "torch <version>, <n> thread(s)", or why it is unavailable
  xai::Latency single;        ///< PyTorch batch-1 greedy decisions [us], rate [Hz]
  int compared = 0;           ///< observations whose logits were compared (all of them)
  int agreeing = 0;           ///< of those, where PyTorch's argmax equals Actor::greedy
  double max_logit_diff = 0;  ///< max |PyTorch logit - Actor logit| over all of them
};

/// Interpreter for the anchor: $UTM_PYTHON if set, else /usr/bin/python3 if it exists (where
/// Debian's python3-torch lives), else python3 on PATH.
std::string torchAnchorPython();

/// Times `actor`'s network in PyTorch on `observations` (non-empty, obsDim() floats each) with
/// `warmup` >= 0 untimed and `trials` >= 2 timed decisions by running `python script`
/// (tools/torch_anchor.py). Never throws for a missing interpreter, torch or script: the result
/// is then unavailable with the reason in `note`.
TorchAnchorResult runTorchAnchor(policy::Actor& actor,
                                 const std::vector<std::vector<float>>& observations, int warmup,
                                 int trials, const std::string& script,
                                 const std::string& python = torchAnchorPython());

}  // namespace utm::experiments
