#pragma once
// Frequency response and stability margins with MATLAB's definitions (margin, allmargin).

#include <vector>

#include "linear/transfer_function.h"

namespace hydroservo {

struct BodePoint {
  double frequency_rad_s;
  double magnitude;     ///< |G(jw)|
  double magnitude_db;  ///< 20 log10 |G(jw)|
  double phase_deg;     ///< continuous in w: the sum of the angles of G's gain, zeros and poles
};

/// Log-spaced frequencies from w_min to w_max, both included.
std::vector<double> LogSpace(double w_min_rad_s, double w_max_rad_s, int points);

/// The response at each frequency; the phase is unwrapped by construction (each root's angle is
/// continuous in w), so it starts where MATLAB's bode starts: -90 deg per integrator.
std::vector<BodePoint> Bode(const TransferFunction& g, const std::vector<double>& w_rad_s);
double PhaseDeg(const TransferFunction& g, double w_rad_s);

/// A frequency range that holds every root's corner: 1e-2 of the smallest to 1e2 of the largest
/// non-zero root magnitude (up to the Nyquist frequency for a discrete system).
std::vector<double> DefaultFrequencies(const TransferFunction& g, int points = 2000);

struct Crossing {
  double frequency_rad_s;
  double margin;  ///< gain margin in dB, or phase margin in deg
};

/// Every crossing, in increasing frequency, as allmargin lists them; the gain (phase) margin is
/// read at each phase (gain) crossover. The delay margin of a gain crossover is the smallest added
/// delay that turns the phase there to -180 deg: (PM mod 360 deg) / w, in seconds.
struct Margins {
  std::vector<Crossing> gain_margins_db;    ///< at the -180 deg (mod 360) phase crossovers
  std::vector<Crossing> phase_margins_deg;  ///< at the 0 dB gain crossovers
  std::vector<double> delay_margins_s;      ///< one per gain crossover
  /// The smallest in magnitude, as margin reports it; infinite when there is no crossover.
  double gain_margin_db() const;
  double phase_crossover_rad_s() const;
  double phase_margin_deg() const;
  double gain_crossover_rad_s() const;
  double delay_margin_s() const;
};

/// Crossings are bracketed on a fine log grid of DefaultFrequencies and refined by bisection to
/// 1e-12 relative.
Margins ComputeMargins(const TransferFunction& loop);

}  // namespace hydroservo
