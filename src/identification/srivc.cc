#include "identification/srivc.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include <Eigen/QR>

#include "identification/state_variable_filter.h"

namespace hydroservo {
namespace {

constexpr int kMaxIterations = 30;
constexpr double kConverged = 1e-9;  ///< relative change of the scaled parameters
constexpr int kStarts = 9;           ///< filter corners, log-spaced across the band

// The parameters in time scaled by w_c (s = w_c s~), where the filtered derivatives are of one
// size: A~(s~) = s~^n + a_{n-1} s~^{n-1} + ..., B~ likewise, a_k = a~_k w_c^(n-k).
struct Scaled {
  Eigen::VectorXd a;  ///< a~_0 .. a~_{n-1}
  Eigen::VectorXd b;  ///< b~_0 .. b~_m
};

TransferFunction Unscaled(const Scaled& p, double wc) {
  const auto n = p.a.size();
  std::vector<double> den(static_cast<std::size_t>(n) + 1),
      num(static_cast<std::size_t>(p.b.size()));
  den[0] = 1.0;
  for (Eigen::Index k = 0; k < n; ++k)
    den[static_cast<std::size_t>(n - k)] = p.a(k) * std::pow(wc, static_cast<double>(n - k));
  for (Eigen::Index k = 0; k < p.b.size(); ++k)
    num[static_cast<std::size_t>(p.b.size() - 1 - k)] =
        p.b(k) * std::pow(wc, static_cast<double>(n - k));
  return TransferFunction(Polynomial(num), Polynomial(den));
}

// The filter 1/F(s~): the model's denominator with its right-half-plane roots reflected and its
// integrator (and any root too slow for the record) moved to s~ = -1, so that it is stable.
Polynomial Filter(const Scaled& p, double slowest_scaled) {
  std::vector<double> c(static_cast<std::size_t>(p.a.size()) + 1);
  c[0] = 1.0;
  for (Eigen::Index k = 0; k < p.a.size(); ++k)
    c[static_cast<std::size_t>(p.a.size() - k)] = p.a(k);
  std::vector<Complex> roots = Polynomial(c).Roots();
  for (Complex& r : roots) {
    if (r.real() > 0) r = Complex(-r.real(), r.imag());
    if (std::abs(r) < slowest_scaled) r = -1.0;
  }
  return Polynomial::FromRoots(roots);
}

// The instrumental-variable normal equations, summed over every record's samples: zeta' phi,
// zeta' target and the squares of phi's columns (for their scaling). A row's target is y_f^(n),
// its regressors -y_f^(k) (k = n-1 .. the integrator's 1 or 0), u_f^(k) (k = 0..m) and, per
// record, the unit step through s^k / F (k = 0..n). A(s) y = B(s) u holds for a record that
// starts at rest and is logged without offsets; a rig's record adds a constant (the valve's null
// offset, an output offset times a_0) and its initial conditions, a polynomial in s of degree
// n - 1: the step's n + 1 columns take both up, each record its own. The instruments are the
// regressors with the current model's output, simulated from its estimated start, for y. Summed
// as the rows come: the record's rows are used once, and storing them cost more than computing
// them.
struct NormalEquations {
  Eigen::MatrixXd zeta_phi;
  Eigen::VectorXd zeta_target, phi_squares;
};

NormalEquations Accumulate(const std::vector<IoRecord>& records, const ModelStructure& m,
                           const Polynomial& filter, double dt_scaled,
                           const std::optional<TransferFunction>& auxiliary,
                           const std::vector<TransferFunction>& starts) {
  const int n = m.den_order, first = m.integrator ? 1 : 0;
  const auto model_cols = static_cast<std::size_t>((n - first) + (m.num_order + 1));
  const auto start_cols = static_cast<std::size_t>(n) + 1;
  const std::size_t cols = model_cols + start_cols * records.size();
  // A record's rows touch the model's columns and its own start's: summed over those `local`
  // columns, then placed.
  const std::size_t local = model_cols + start_cols;
  // Summed in blocks of samples, then the blocks: rounding grows with the block's and the
  // blocks' count rather than with the record's, near what a blocked matrix product gives (the
  // columns are nearly collinear on a slow record, and the solve amplifies the sums' rounding).
  constexpr std::size_t kBlock = 256;
  // zeta' phi (row-major), zeta' target, phi's squares: over all columns, and a record's own.
  std::vector<double> sums(cols * cols + 2 * cols, 0.0), own(local * local + 2 * local),
      block(own.size()), phi(local), zeta(local);
  std::vector<double> fy(static_cast<std::size_t>(n) + 1), fu(fy.size()), fx(fy.size());
  for (std::size_t ri = 0; ri < records.size(); ++ri) {
    const IoRecord& r = records[ri];
    // The input held between samples, as the output-error fit and a DAC hold it; the outputs,
    // measured and simulated, linear between them.
    FilterRecursion filter_y(dt_scaled, filter, Hold::kFirst);
    FilterRecursion filter_u(dt_scaled, filter, Hold::kZero);
    FilterRecursion filter_x(dt_scaled, filter, Hold::kFirst);
    FilterRecursion filter_step(dt_scaled, filter, Hold::kZero);
    // The instrument: the model's response to u plus its start's, the step through C(s) / A(s).
    std::optional<HeldSimulation> simulation, start;
    if (auxiliary) simulation.emplace(*auxiliary), start.emplace(starts[ri]);
    const auto simulated = [&](double u) { return simulation->Output(u) + start->Output(1.0); };
    double x = auxiliary ? simulated(r.u[0]) : r.y[0];
    own.assign(own.size(), 0.0);
    block.assign(block.size(), 0.0);
    std::size_t in_block = 0;
    const std::size_t samples = r.y.size();
    for (std::size_t i = 0; i < samples; ++i) {
      filter_y.Row(r.y[i], fy.data());
      filter_u.Row(r.u[i], fu.data());
      filter_step.Row(1.0, zeta.data() + model_cols);
      if (auxiliary) filter_x.Row(x, fx.data());
      const std::vector<double>& instrument = auxiliary ? fx : fy;
      std::size_t c = 0;
      for (int k = first; k < n; ++k, ++c) {
        phi[c] = -fy[static_cast<std::size_t>(k)];
        zeta[c] = -instrument[static_cast<std::size_t>(k)];
      }
      for (int k = 0; k <= m.num_order; ++k, ++c)
        phi[c] = zeta[c] = fu[static_cast<std::size_t>(k)];
      for (; c < local; ++c) phi[c] = zeta[c];  // the step's columns, noise-free
      const double target = fy[static_cast<std::size_t>(n)];
      for (std::size_t a = 0; a < local; ++a) {
        for (std::size_t b = 0; b < local; ++b) block[a * local + b] += zeta[a] * phi[b];
        block[local * local + a] += zeta[a] * target;
        block[local * local + local + a] += phi[a] * phi[a];
      }
      if (++in_block == kBlock || i + 1 == samples) {
        for (std::size_t j = 0; j < own.size(); ++j) own[j] += block[j];
        block.assign(block.size(), 0.0);
        in_block = 0;
      }
      if (i + 1 == samples) break;
      filter_y.Advance(r.y[i], r.y[i + 1]);
      filter_u.Advance(r.u[i], r.u[i + 1]);
      filter_step.Advance(1.0, 1.0);
      if (auxiliary) {
        const double dt_s = r.t_s[i + 1] - r.t_s[i];
        simulation->Advance(r.u[i], dt_s);
        start->Advance(1.0, dt_s);
        const double x_next = simulated(r.u[i + 1]);
        filter_x.Advance(x, x_next);
        x = x_next;
      }
    }
    const auto column = [&](std::size_t j) { return j < model_cols ? j : j + start_cols * ri; };
    for (std::size_t a = 0; a < local; ++a) {
      for (std::size_t b = 0; b < local; ++b)
        sums[column(a) * cols + column(b)] += own[a * local + b];
      sums[cols * cols + column(a)] += own[local * local + a];
      sums[cols * cols + cols + column(a)] += own[local * local + local + a];
    }
  }
  NormalEquations e{Eigen::MatrixXd(cols, cols), Eigen::VectorXd(cols), Eigen::VectorXd(cols)};
  for (std::size_t a = 0; a < cols; ++a) {
    for (std::size_t b = 0; b < cols; ++b)
      e.zeta_phi(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = sums[a * cols + b];
    e.zeta_target(static_cast<Eigen::Index>(a)) = sums[cols * cols + a];
    e.phi_squares(static_cast<Eigen::Index>(a)) = sums[cols * cols + cols + a];
  }
  return e;
}

std::optional<TransferFunction> Srivc(const std::vector<IoRecord>& records, const ModelStructure& m,
                                      double dt_s, double wc, double slowest_rad_s) {
  const int n = m.den_order, first = m.integrator ? 1 : 0;
  const Eigen::Index model_cols = (n - first) + (m.num_order + 1);
  Scaled p{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(m.num_order + 1)};
  Polynomial filter =
      Polynomial::FromRoots(std::vector<Complex>(static_cast<std::size_t>(n), -1.0));
  std::optional<TransferFunction> auxiliary;
  std::vector<TransferFunction> starts;
  Eigen::VectorXd theta_old;
  for (int it = 0; it < kMaxIterations; ++it) {
    const NormalEquations g = Accumulate(records, m, filter, wc * dt_s, auxiliary, starts);
    // Columns scaled to unit norm: the normal equations of the instruments are then balanced.
    const Eigen::VectorXd scale = g.phi_squares.cwiseSqrt().cwiseMax(1e-300).cwiseInverse();
    const Eigen::MatrixXd lhs = scale.asDiagonal() * g.zeta_phi * scale.asDiagonal();
    const Eigen::VectorXd rhs = scale.asDiagonal() * g.zeta_target;
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(lhs);
    if (qr.rank() < lhs.cols()) return std::nullopt;
    const Eigen::VectorXd solution = scale.cwiseProduct(qr.solve(rhs));
    const Eigen::VectorXd theta = solution.head(model_cols);  // the rest: the records' starts
    if (!solution.allFinite()) return std::nullopt;
    for (int k = first; k < n; ++k) p.a(k) = theta(k - first);
    for (int k = 0; k <= m.num_order; ++k) p.b(k) = theta(n - first + k);
    const TransferFunction model = Unscaled(p, wc);
    auxiliary = ReflectUnstablePoles(model, m).first;
    filter = Filter(p, slowest_rad_s / wc);
    if (it > 0 && (theta - theta_old).norm() <= kConverged * theta.norm()) break;
    theta_old = theta;
    // Each record's start C(s) = sum c_k s^k, unscaled as B is.
    starts.clear();
    for (std::size_t ri = 0; ri < records.size(); ++ri) {
      std::vector<double> c(static_cast<std::size_t>(n) + 1);
      for (int k = 0; k <= n; ++k)
        c[static_cast<std::size_t>(n - k)] =
            solution(model_cols + (n + 1) * static_cast<Eigen::Index>(ri) + k) *
            std::pow(wc, static_cast<double>(n - k));
      starts.emplace_back(Polynomial(c), auxiliary->den());
    }
  }
  return auxiliary;
}

}  // namespace

namespace {

// The records' common sample step and the band they can show: from one cycle over the longest
// record to a tenth of the sample rate. @throws when they do not share one uniform step.
struct Band {
  double dt_s, low_rad_s, high_rad_s;
};

Band RecordsBand(const std::vector<IoRecord>& records, const ModelStructure& m) {
  m.Validate();
  if (records.empty()) throw std::invalid_argument("no records to fit");
  if (records.front().t_s.size() < 2)
    throw std::invalid_argument(fmt::format("{}: fewer than two samples", records.front().name));
  const double dt_s = records.front().t_s[1] - records.front().t_s[0];
  double longest_s = 0.0;
  std::size_t samples = 0;
  for (const IoRecord& r : records) {
    if (r.t_s.size() < 2 || !IsUniform(r) || std::abs((r.t_s[1] - r.t_s[0]) - dt_s) > 1e-6 * dt_s)
      throw std::invalid_argument(fmt::format(
          "{}: the time-domain fit needs every record sampled uniformly with one step ({:g} s "
          "in {})",
          r.name, dt_s, records.front().name));
    longest_s = std::max(longest_s, r.t_s.back() - r.t_s.front());
    samples += r.t_s.size();
  }
  if (samples < 10 * static_cast<std::size_t>(m.parameters()))
    throw std::invalid_argument(
        fmt::format("{} samples are too few for {} parameters (at least 10 per parameter)", samples,
                    m.parameters()));
  return {dt_s, 2.0 * M_PI / longest_s, 0.2 * M_PI / dt_s};
}

}  // namespace

std::optional<TimeDomainFit> FitTimeDomainFrom(const std::vector<IoRecord>& records,
                                               const ModelStructure& m, double corner_rad_s) {
  const Band band = RecordsBand(records, m);
  const std::optional<TransferFunction> g =
      Srivc(records, m, band.dt_s, corner_rad_s, 0.1 * band.low_rad_s);
  if (!g) return std::nullopt;
  const double cost = SimulationCost(records, *g);
  if (!std::isfinite(cost)) return std::nullopt;
  return TimeDomainFit{*g, corner_rad_s, cost};
}

TimeDomainFit BestTimeDomainFit(const std::vector<IoRecord>& records, const ModelStructure& m,
                                const std::function<void()>& poll) {
  // The start and the input's offset are estimated, so an input that never changes is all
  // offset: any model then fits the free response, and its gain would be a number from nothing.
  const auto constant = [](const IoRecord& r) {
    const auto [lo, hi] = std::minmax_element(r.u.begin(), r.u.end());
    return lo == r.u.end() || *hi - *lo <= 1e-12 * std::max(std::abs(*hi), std::abs(*lo));
  };
  if (std::all_of(records.begin(), records.end(), constant))
    throw std::invalid_argument(fmt::format(
        "{}: the input is constant over the record, so the records do not excite the model (its "
        "offset and the start are estimated): give a record that starts before the input "
        "changes",
        records.empty() ? std::string("no record") : records.front().name));
  const Band band = RecordsBand(records, m);
  std::optional<TimeDomainFit> best;
  for (int i = 0; i < kStarts; ++i) {
    if (poll) poll();
    const double wc =
        band.low_rad_s * std::pow(band.high_rad_s / band.low_rad_s, (i + 0.5) / kStarts);
    const std::optional<TimeDomainFit> f = FitTimeDomainFrom(records, m, wc);
    if (f && (!best || f->cost < best->cost)) best = f;
  }
  if (!best)
    throw std::invalid_argument(fmt::format(
        "no time-domain estimate of {} poles and {} zeros: the records do not excite the "
        "model enough (too short, or too little input change)",
        m.den_order, m.num_order));
  return *best;
}

TransferFunction FitTimeDomain(const std::vector<IoRecord>& records, const ModelStructure& m,
                               const std::function<void()>& poll) {
  return BestTimeDomainFit(records, m, poll).model;
}

}  // namespace hydroservo
