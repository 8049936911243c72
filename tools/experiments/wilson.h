// Wilson score interval of a binomial rate (Wilson 1927): the 95 % interval every robust-protocol
// rate is reported with. Unlike the normal approximation it stays inside [0, 1] and is not
// degenerate at 0 or n successes.
#pragma once

namespace utm::experiments {

/// A rate and its interval, fractions in [0, 1].
struct RateInterval {
  double rate = 0.0;
  double lo = 0.0;
  double hi = 0.0;
};

/// Rate successes / trials with its Wilson interval for normal quantile `z` (1.96: 95 %).
/// trials >= 0 (0 gives {0, 0, 1}); 0 <= successes <= trials.
RateInterval wilsonInterval(long successes, long trials, double z = 1.959963984540054);

}  // namespace utm::experiments
