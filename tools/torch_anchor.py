#!/usr/bin/env python3
"""PyTorch eager anchor of `utm bench` (Table II): batch-1 greedy decisions of the same policy
network, timed the way `utm bench` times policy::Actor::greedy.

Usage: torch_anchor.py MODEL_JSON [--warmup 100] [--trials 1000] [--threads 1]

MODEL_JSON is written by `utm bench` (tools/experiments/torch_anchor.h):
  {"shift": [in], "scale": [in], "clip": c,
   "layers": [{"weight": [[in] x out], "bias": [out]}, ...],
   "observations": [[in], ...]}
A decision: x -> clamp((x - shift) * scale, -clip, clip) -> Linear, Tanh, ..., Linear (no tanh
after the last) -> argmax -> Python int, in eager mode under torch.inference_mode() on
`threads` intra-op threads (default 1: the C++ decision runs on one). `warmup` untimed
decisions, then `trials` decisions each timed with time.perf_counter_ns, cycling through the
observations (decision i uses observation i mod N, warm-up included).

Prints one JSON object on stdout:
  {"available": true, "torch": "1.13.1", "threads": 1, "mean_us": ..., "std_us": ... (sample),
   "min_us", "median_us", "p99_us", "max_us", "logits": [[out] per observation]}
or {"available": false, "reason": "..."} (exit code 0) when torch cannot be imported.
"""
import argparse
import json
import statistics
import sys
import time


def percentile(sorted_us, q):
    """Linear interpolation between closest ranks (as xai::percentile)."""
    pos = q * (len(sorted_us) - 1)
    lo = int(pos)
    hi = min(lo + 1, len(sorted_us) - 1)
    return sorted_us[lo] + (pos - lo) * (sorted_us[hi] - sorted_us[lo])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("model")
    ap.add_argument("--warmup", type=int, default=100)
    ap.add_argument("--trials", type=int, default=1000)
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args()
    try:
        import torch
    except ImportError as e:
        print(json.dumps({"available": False, "reason": f"cannot import torch ({e})"}))
        return 0

    with open(args.model) as f:
        m = json.load(f)
    torch.set_num_threads(args.threads)
    layers = []
    for k, layer in enumerate(m["layers"]):
        w = torch.tensor(layer["weight"], dtype=torch.float32)
        lin = torch.nn.Linear(w.shape[1], w.shape[0])
        with torch.no_grad():
            lin.weight.copy_(w)
            lin.bias.copy_(torch.tensor(layer["bias"], dtype=torch.float32))
        layers.append(lin)
        if k + 1 < len(m["layers"]):
            layers.append(torch.nn.Tanh())
    net = torch.nn.Sequential(*layers).eval()
    shift = torch.tensor(m["shift"], dtype=torch.float32)
    scale = torch.tensor(m["scale"], dtype=torch.float32)
    clip = float(m["clip"])
    obs = [torch.tensor(o, dtype=torch.float32) for o in m["observations"]]

    with torch.inference_mode():

        def decide(x):
            return int(torch.argmax(net(torch.clamp((x - shift) * scale, -clip, clip))))

        for i in range(args.warmup):
            decide(obs[i % len(obs)])
        us = []
        for i in range(args.trials):
            x = obs[(args.warmup + i) % len(obs)]
            t0 = time.perf_counter_ns()
            decide(x)
            us.append((time.perf_counter_ns() - t0) / 1000.0)
        logits = [net(torch.clamp((x - shift) * scale, -clip, clip)).tolist() for x in obs]

    s = sorted(us)
    print(json.dumps({
        "available": True,
        "torch": torch.__version__,
        "threads": torch.get_num_threads(),
        "mean_us": statistics.fmean(us),
        "std_us": statistics.stdev(us) if len(us) > 1 else 0.0,
        "min_us": s[0],
        "median_us": percentile(s, 0.5),
        "p99_us": percentile(s, 0.99),
        "max_us": s[-1],
        "logits": logits,
    }))
    return 0


if __name__ == "__main__":
    sys.exit(main())
