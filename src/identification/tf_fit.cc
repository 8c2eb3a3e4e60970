#include "identification/tf_fit.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <Eigen/Dense>
#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>

#include "linear/balance.h"
#include "linear/state_space.h"
#include "linear/time_response.h"

namespace hydroservo {
namespace {

using Complex = std::complex<double>;

// The model from its free coefficients: numerator b_m..b_0, then the non-integrating
// denominator's a_{n'-1}..a_0 (monic, n' = den_order - integrator).
TransferFunction Assemble(const Eigen::VectorXd& c, const ModelStructure& m) {
  std::vector<double> num(static_cast<std::size_t>(m.num_order) + 1);
  for (int i = 0; i <= m.num_order; ++i) num[static_cast<std::size_t>(i)] = c(i);
  const int n = m.den_order - (m.integrator ? 1 : 0);
  std::vector<double> den{1.0};
  for (int i = 0; i < n; ++i) den.push_back(c(m.num_order + 1 + i));
  if (m.integrator) den.push_back(0.0);
  return TransferFunction(Polynomial(num), Polynomial(den));
}

Eigen::VectorXd Disassemble(const TransferFunction& g, const ModelStructure& m) {
  const TransferFunction n = g.Normalized();
  Eigen::VectorXd c(m.parameters());
  for (int i = 0; i <= m.num_order; ++i) c(i) = n.num().coefficient(m.num_order - i);
  const int shift = m.integrator ? 1 : 0;
  const int nd = m.den_order - shift;
  for (int i = 0; i < nd; ++i) c(m.num_order + 1 + i) = n.den().coefficient(m.den_order - 1 - i);
  return c;
}

// Row-major copies of a hold's matrices, for the per-sample recursions: at a few states Eigen's
// dynamic-size products cost more in dispatch than in arithmetic, and a record has 1e5 samples.
void CopyRowMajor(const ZeroOrderHold& h, std::vector<double>& phi, std::vector<double>& gamma) {
  const auto n = static_cast<std::size_t>(h.phi.rows());
  phi.resize(n * n);
  gamma.resize(n);
  for (std::size_t r = 0; r < n; ++r) {
    gamma[r] = h.gamma(static_cast<Eigen::Index>(r), 0);
    for (std::size_t c = 0; c < n; ++c)
      phi[r * n + c] = h.phi(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
  }
}

}  // namespace

void ModelStructure::Validate() const {
  if (den_order < 1 || den_order > kMaxDenominatorOrder)
    throw std::invalid_argument(fmt::format("the denominator order {} must be in [1, {}]",
                                            den_order, kMaxDenominatorOrder));
  if (num_order < 0 || num_order > den_order - 1)
    throw std::invalid_argument(
        fmt::format("the numerator order (zeros) {} must be in [0, {}]: strictly proper for "
                    "the denominator order {}",
                    num_order, den_order - 1, den_order));
}

void CheckFrequencyPointCount(std::size_t points, const ModelStructure& m) {
  m.Validate();
  const int unknowns = m.parameters();
  if (2 * static_cast<int>(points) < unknowns)
    throw TooFewFrequencies(
        fmt::format("{} frequency points cannot fix {} coefficients: give at least {} frequencies",
                    points, unknowns, (unknowns + 1) / 2));
}

TransferFunction FitFrequencyResponse(const std::vector<FrfPoint>& points, const ModelStructure& m,
                                      int iterations) {
  CheckFrequencyPointCount(points.size(), m);
  const int n = m.den_order - (m.integrator ? 1 : 0);  // free denominator degree
  const int unknowns = m.num_order + 1 + n;
  double log_sum = 0.0;
  for (const FrfPoint& p : points) log_sum += std::log(p.frequency_rad_s);
  const double ws = std::exp(log_sum / static_cast<double>(points.size()));
  // H = G (j w) when the integrator is known: the rest of the model is B / A.
  std::vector<Complex> h, s;
  for (const FrfPoint& p : points) {
    const Complex jw(0.0, p.frequency_rad_s / ws);
    s.push_back(jw);
    h.push_back(m.integrator ? p.response * Complex(0.0, p.frequency_rad_s) : p.response);
  }
  Eigen::VectorXd weight = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < h.size(); ++i)
    weight(static_cast<Eigen::Index>(i)) = 1.0 / std::abs(h[i]);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(unknowns);
  for (int it = 0; it < std::max(1, iterations); ++it) {
    // Rows: w (sum_k a_k s^k H - sum_k b_k s^k) = -w s^n H, real and imaginary parts.
    Eigen::MatrixXd a(2 * h.size(), unknowns);
    Eigen::VectorXd rhs(2 * h.size());
    for (std::size_t i = 0; i < h.size(); ++i) {
      const double w = weight(static_cast<Eigen::Index>(i));
      const auto r = static_cast<Eigen::Index>(2 * i);
      for (int k = 0; k <= m.num_order; ++k) {
        const Complex v = -std::pow(s[i], m.num_order - k) * w;
        a(r, k) = v.real();
        a(r + 1, k) = v.imag();
      }
      for (int k = 0; k < n; ++k) {
        const Complex v = std::pow(s[i], n - 1 - k) * h[i] * w;
        a(r, m.num_order + 1 + k) = v.real();
        a(r + 1, m.num_order + 1 + k) = v.imag();
      }
      const Complex b = -std::pow(s[i], n) * h[i] * w;
      rhs(r) = b.real();
      rhs(r + 1) = b.imag();
    }
    const Eigen::VectorXd next = a.colPivHouseholderQr().solve(rhs);
    const bool settled = it > 0 && (next - x).norm() <= 1e-13 * next.norm();
    x = next;
    // Sanathanan-Koerner: divide by the last denominator so the linear problem approaches the
    // relative output error.
    for (std::size_t i = 0; i < h.size(); ++i) {
      Complex den = std::pow(s[i], n);
      for (int k = 0; k < n; ++k) den += x(m.num_order + 1 + k) * std::pow(s[i], n - 1 - k);
      weight(static_cast<Eigen::Index>(i)) = 1.0 / (std::abs(h[i]) * std::abs(den));
    }
    if (settled) break;
  }
  // Undo the frequency scaling: s = ws s~, so a coefficient of s~^k carries ws^(n - k).
  Eigen::VectorXd c(unknowns);
  for (int k = 0; k <= m.num_order; ++k) c(k) = x(k) * std::pow(ws, n - (m.num_order - k));
  for (int k = 0; k < n; ++k) c(m.num_order + 1 + k) = x(m.num_order + 1 + k) * std::pow(ws, k + 1);
  return Assemble(c, m);
}

std::pair<TransferFunction, int> ReflectUnstablePoles(const TransferFunction& g,
                                                      const ModelStructure& m) {
  const TransferFunction n = g.Normalized();
  std::vector<double> free = n.den().coefficients();
  if (m.integrator) free.pop_back();  // den = s A(s): A's coefficients
  std::vector<Complex> roots = Polynomial(free).Roots();
  int reflected = 0;
  for (Complex& r : roots)
    if (r.real() > 0.0) r = -std::conj(r), ++reflected;
  if (reflected == 0) return {n, 0};
  Polynomial den = Polynomial::FromRoots(roots);
  if (m.integrator) den = den * Polynomial({1.0, 0.0});
  return {TransferFunction(n.num(), den), reflected};
}

HeldSimulation::HeldSimulation(const TransferFunction& g) : s_(Balanced(ToStateSpace(g))) {
  const auto n = static_cast<std::size_t>(s_.order());
  c_.resize(n);
  for (std::size_t i = 0; i < n; ++i) c_[i] = s_.c(0, static_cast<Eigen::Index>(i));
  x_.assign(n, 0.0);
  next_.resize(n);
}

double HeldSimulation::Output(double u) const {
  double v = 0.0;
  for (std::size_t i = 0; i < x_.size(); ++i) v += c_[i] * x_[i];
  return v + s_.d(0, 0) * u;
}

void HeldSimulation::Advance(double u, double dt_s) {
  const std::size_t n = x_.size();
  if (n == 0) return;
  if (std::abs(dt_s - dt_cached_s_) > 1e-9 * dt_s) {  // uniform records discretize once
    CopyRowMajor(Discretize(s_, dt_s), phi_, gamma_);
    dt_cached_s_ = dt_s;
  }
  for (std::size_t r = 0; r < n; ++r) {
    double v = 0.0;
    for (std::size_t c = 0; c < n; ++c) v += phi_[r * n + c] * x_[c];
    next_[r] = v + gamma_[r] * u;
  }
  x_.swap(next_);
}

std::vector<double> SimulateRecord(const TransferFunction& g, const IoRecord& r) {
  HeldSimulation sim(g);
  std::vector<double> y(r.t_s.size());
  for (std::size_t k = 0; k < r.t_s.size(); ++k) {
    y[k] = sim.Output(r.u[k]);
    if (k + 1 < r.t_s.size()) sim.Advance(r.u[k], r.t_s[k + 1] - r.t_s[k]);
  }
  return y;
}

namespace {

// The model's forced output for the record's input, and the basis of what the linear start
// parameters add to it: column 0 the response to a unit input offset, columns 1..n the free
// responses from the unit initial states.
struct Responses {
  Eigen::VectorXd forced;
  Eigen::MatrixXd basis;
};

// Into `out`, whose storage a caller simulating many trial models reuses: on a long record
// fresh pages cost more than the recursion.
void SimulateResponses(const TransferFunction& g, const IoRecord& r, Responses& out) {
  const StateSpace s = Balanced(ToStateSpace(g));
  const Eigen::Index n = s.order(), samples = static_cast<Eigen::Index>(r.t_s.size());
  const auto states = static_cast<std::size_t>(n);
  out.forced.resize(samples);
  out.basis.resize(samples, n + 1);
  std::vector<double> c(states), x_u(states, 0.0), x_1(states, 0.0), next(states);
  for (std::size_t i = 0; i < states; ++i) c[i] = s.c(0, static_cast<Eigen::Index>(i));
  // Free responses: on a uniform grid C Phi^k as a row (n^2 a step), else the state transition
  // matrix itself.
  const bool uniform = IsUniform(r);
  std::vector<double> row = c, next_row(states);
  Eigen::MatrixXd transition = Eigen::MatrixXd::Identity(n, n);
  double dt_cached = -1.0;
  ZeroOrderHold hold;
  std::vector<double> phi, gamma;  // the hold's, row-major
  const double d = s.d(0, 0);
  const auto dot = [states](const std::vector<double>& a, const std::vector<double>& b) {
    double v = 0.0;
    for (std::size_t i = 0; i < states; ++i) v += a[i] * b[i];
    return v;
  };
  // x <- Phi x + gamma input, through `next`.
  const auto advance = [&](std::vector<double>& x, double input) {
    for (std::size_t i = 0; i < states; ++i) {
      double v = gamma[i] * input;
      for (std::size_t j = 0; j < states; ++j) v += phi[i * states + j] * x[j];
      next[i] = v;
    }
    x.swap(next);
  };
  for (Eigen::Index k = 0; k < samples; ++k) {
    const auto i = static_cast<std::size_t>(k);
    out.forced(k) = dot(c, x_u) + d * r.u[i];
    out.basis(k, 0) = dot(c, x_1) + d;
    if (uniform) {
      for (std::size_t j = 0; j < states; ++j)
        out.basis(k, static_cast<Eigen::Index>(j) + 1) = row[j];
    } else if (n > 0) {
      out.basis.row(k).tail(n).noalias() = s.c * transition;
    }
    if (k + 1 == samples || n == 0) continue;
    const double dt = r.t_s[i + 1] - r.t_s[i];
    if (std::abs(dt - dt_cached) > 1e-9 * dt) {
      hold = Discretize(s, dt);
      CopyRowMajor(hold, phi, gamma);
      dt_cached = dt;
    }
    advance(x_u, r.u[i]);
    advance(x_1, 1.0);
    if (uniform) {
      for (std::size_t j = 0; j < states; ++j) {
        double v = 0.0;
        for (std::size_t m = 0; m < states; ++m) v += row[m] * phi[m * states + j];
        next_row[j] = v;
      }
      row.swap(next_row);
    } else {
      transition = hold.phi * transition;
    }
  }
}

}  // namespace

namespace {

// What SimulateFromEstimatedStart allocates, kept across the trial models of a fit.
struct StartWork {
  Responses resp;
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod;
  Eigen::VectorXd residual, scaled_theta;
};

void EstimateStart(const TransferFunction& g, const IoRecord& r, StartWork& w,
                   EstimatedStart& out) {
  SimulateResponses(g, r, w.resp);
  const Eigen::Map<const Eigen::VectorXd> y(r.y.data(), static_cast<Eigen::Index>(r.y.size()));
  out.input_offset = out.initial_output = 0.0;
  out.y.resize(r.y.size());
  Eigen::Map<Eigen::VectorXd> fitted(out.y.data(), static_cast<Eigen::Index>(out.y.size()));
  if (!w.resp.forced.allFinite() || !w.resp.basis.allFinite()) {  // a diverging model
    fitted = w.resp.forced;
    return;
  }
  // Columns scaled to unit norm, so the rank decision sees their shapes, not their units; an
  // integrating model's constant free response and an offset are one direction. Scaled in place:
  // a copy of the basis cost more than the decomposition on a long record.
  Eigen::MatrixXd& basis = w.resp.basis;
  Eigen::VectorXd scale(basis.cols());
  for (Eigen::Index c = 0; c < basis.cols(); ++c) {
    const double norm = basis.col(c).norm();
    scale(c) = norm > 0.0 ? 1.0 / norm : 1.0;
    basis.col(c) *= scale(c);
  }
  // The threshold before the decomposition: the rank it sets decides the decomposition's shape.
  w.cod.setThreshold(1e-10);
  w.cod.compute(basis);
  w.residual = y - w.resp.forced;
  w.scaled_theta = w.cod.solve(w.residual);
  fitted = w.resp.forced + basis * w.scaled_theta;
  out.input_offset = w.scaled_theta(0) * scale(0);
  out.initial_output = fitted(0);
}

}  // namespace

EstimatedStart SimulateFromEstimatedStart(const TransferFunction& g, const IoRecord& r) {
  StartWork w;
  EstimatedStart out;
  EstimateStart(g, r, w, out);
  return out;
}

double SquaredSpread(const std::vector<double>& y) {
  double mean = 0.0;
  for (double v : y) mean += v;
  mean /= static_cast<double>(y.size());
  double spread = 0.0;
  for (double v : y) spread += (v - mean) * (v - mean);
  return spread;
}

double FitPercent(const std::vector<double>& y, const std::vector<double>& y_model) {
  double err = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) err += (y[i] - y_model[i]) * (y[i] - y_model[i]);
  return 100.0 * (1.0 - std::sqrt(err / SquaredSpread(y)));
}

double SimulationCost(const std::vector<IoRecord>& records, const TransferFunction& g) {
  double cost = 0.0;
  for (const IoRecord& r : records) {
    const std::vector<double> y = SimulateFromEstimatedStart(g, r).y;
    const double fit = 1.0 - FitPercent(r.y, y) / 100.0;  // |y - y_model| / |y - mean(y)|
    cost += fit * fit;
  }
  return cost;
}

namespace {

// Residuals of the coefficients c = c0 (1 + theta): each record's error over its output spread.
struct OutputErrorFunctor {
  using Scalar = double;
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };

  const std::vector<IoRecord>* records;
  const ModelStructure* m;
  Eigen::VectorXd c0;
  int values_count;
  // Each record's buffers, reused by every trial model (the solver's calls are const).
  mutable std::vector<StartWork> work;
  mutable EstimatedStart start;
  const std::function<void()>* poll;

  int inputs() const { return static_cast<int>(c0.size()); }
  int values() const { return values_count; }

  int operator()(const Eigen::VectorXd& theta, Eigen::VectorXd& f) const {
    if (*poll) (*poll)();
    // Stability enforced, as MATLAB's tfest does: a trial model's unstable poles are reflected
    // (continuous across the imaginary axis, so the numerical Jacobian stays sound), and the fit
    // searches the stable models only.
    const TransferFunction g =
        ReflectUnstablePoles(Assemble(c0.array() * (1.0 + theta.array()), *m), *m).first;
    Eigen::Index row = 0;
    work.resize(records->size());
    for (std::size_t k = 0; k < records->size(); ++k) {
      const IoRecord& r = (*records)[k];
      EstimateStart(g, r, work[k], start);
      const std::vector<double>& y = start.y;
      const double scale = 1.0 / std::sqrt(SquaredSpread(r.y));
      for (std::size_t i = 0; i < y.size(); ++i) f(row++) = (r.y[i] - y[i]) * scale;
    }
    // A diverging trial model: a large finite cost, so the step is refused rather than NaN
    // poisoning the solver.
    if (!f.allFinite()) f.setConstant(1e6);
    return 0;
  }
};

}  // namespace

OutputErrorResult FitOutputError(const std::vector<IoRecord>& records,
                                 const TransferFunction& initial, const ModelStructure& m,
                                 int evaluations_per_parameter, const std::function<void()>& poll) {
  m.Validate();
  if (evaluations_per_parameter < 1)
    throw std::invalid_argument(
        fmt::format("the output-error fit's evaluations per parameter {} must be >= 1",
                    evaluations_per_parameter));
  OutputErrorFunctor functor;
  functor.records = &records;
  functor.m = &m;
  functor.poll = &poll;
  functor.c0 = Disassemble(initial, m);
  for (Eigen::Index i = 0; i < functor.c0.size(); ++i)
    if (functor.c0(i) == 0.0) functor.c0(i) = 1e-6;  // a relative step needs a scale
  functor.values_count = 0;
  for (const IoRecord& r : records) functor.values_count += static_cast<int>(r.y.size());
  using Jacobian = Eigen::NumericalDiff<OutputErrorFunctor, Eigen::Central>;
  Jacobian numeric(functor, 1e-10);  // steps of 1e-5 of each coefficient
  Eigen::LevenbergMarquardt<Jacobian> lm(numeric);
  lm.parameters.maxfev = evaluations_per_parameter * (functor.inputs() + 1);
  lm.parameters.xtol = 1e-14;
  lm.parameters.ftol = 1e-16;
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(functor.inputs());
  const FitStatus status = FitStatusFromMinpack(lm.minimize(theta));
  const TransferFunction model =
      ReflectUnstablePoles(Assemble(functor.c0.array() * (1.0 + theta.array()), m), m).first;
  return {model, static_cast<int>(lm.iter), SimulationCost(records, model), status};
}

}  // namespace hydroservo
