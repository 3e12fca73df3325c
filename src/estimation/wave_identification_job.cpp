/// @file
/// One wave identification away from the estimator's cycle (wave_identification_job.hpp).
#include "deckland/estimation/wave_identification_job.hpp"

#include <algorithm>

namespace deckland::estimation {

void WaveIdentificationJob::prepare(const WaveFrequencyIdentifier& live, double t_end,
                                    double t_due) {
  const WaveIdentifierParams& p = live.params();
  const double longest = p.directional ? std::max(p.window_s, p.directional_window_s) : p.window_s;
  // One sample period of margin: identify() takes the samples in [t_end - window, t_end].
  identifier_.copy_samples_from(live, t_end - longest - 1.0 / p.sample_rate_hz);
  t_end_ = t_end;
  t_due_ = t_due;
  result_ = WaveIdResult{};
}

}  // namespace deckland::estimation
