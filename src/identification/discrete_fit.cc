#include "identification/discrete_fit.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include <Eigen/QR>
#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>

#include "identification/tf_fit.h"
#include "linear/discretize.h"

namespace hydroservo {
namespace {

// theta = (a1..a_na, b1..b_nb).
struct Coefficients {
  Eigen::VectorXd a, b;
};

Coefficients Split(const Eigen::VectorXd& theta, const DiscreteOrders& o) {
  return {theta.head(o.na), theta.segment(o.na, o.nb)};
}

// The difference equation from rest: y[k] = -sum a_i y[k-i] + sum b_j u[k-nk-j+1].
std::vector<double> Simulate(const Coefficients& c, const DiscreteOrders& o,
                             const std::vector<double>& u) {
  std::vector<double> y(u.size(), 0.0);
  for (std::size_t k = 0; k < u.size(); ++k) {
    double v = 0.0;
    for (int i = 1; i <= o.na; ++i)
      if (k >= static_cast<std::size_t>(i)) v -= c.a(i - 1) * y[k - static_cast<std::size_t>(i)];
    for (int j = 1; j <= o.nb; ++j) {
      const auto lag = static_cast<std::size_t>(o.nk + j - 1);
      if (k >= lag) v += c.b(j - 1) * u[k - lag];
    }
    y[k] = v;
  }
  return y;
}

TransferFunction Assemble(const Coefficients& c, const DiscreteOrders& o, double dt_s) {
  // Times z^m, m the longest lag: den z^m + a1 z^(m-1) + ..., num b_j z^(m - nk - j + 1).
  const int m = std::max(o.na, o.nk + o.nb - 1);
  std::vector<double> den(static_cast<std::size_t>(m) + 1, 0.0), num(den.size(), 0.0);
  den[0] = 1.0;
  for (int i = 1; i <= o.na; ++i) den[static_cast<std::size_t>(i)] = c.a(i - 1);
  for (int j = 1; j <= o.nb; ++j) num[static_cast<std::size_t>(o.nk + j - 1)] = c.b(j - 1);
  return TransferFunction(Polynomial(num), Polynomial(den), dt_s);
}

Eigen::VectorXd Arx(const std::vector<IoRecord>& records, const DiscreteOrders& o) {
  const int start = std::max(o.na, o.nk + o.nb - 1);
  Eigen::Index rows = 0;
  for (const IoRecord& r : records) rows += static_cast<Eigen::Index>(r.y.size()) - start;
  Eigen::MatrixXd phi(rows, o.na + o.nb);
  Eigen::VectorXd target(rows);
  Eigen::Index row = 0;
  for (const IoRecord& r : records)
    for (std::size_t k = static_cast<std::size_t>(start); k < r.y.size(); ++k, ++row) {
      for (int i = 1; i <= o.na; ++i) phi(row, i - 1) = -r.y[k - static_cast<std::size_t>(i)];
      for (int j = 1; j <= o.nb; ++j)
        phi(row, o.na + j - 1) = r.u[k - static_cast<std::size_t>(o.nk + j - 1)];
      target(row) = r.y[k];
    }
  return phi.colPivHouseholderQr().solve(target);
}

// Simulation residuals of every record over its spread, for the output-error fit.
struct OeFunctor {
  using Scalar = double;
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  const std::vector<IoRecord>* records;
  DiscreteOrders orders;
  int values_count;
  std::vector<double> scales;  ///< 1 / |y - mean y| per record, computed once
  int inputs() const { return orders.na + orders.nb; }
  int values() const { return values_count; }
  int operator()(const Eigen::VectorXd& theta, Eigen::VectorXd& f) const {
    Eigen::Index row = 0;
    for (std::size_t k = 0; k < records->size(); ++k) {
      const IoRecord& r = (*records)[k];
      const std::vector<double> y = Simulate(Split(theta, orders), orders, r.u);
      for (std::size_t i = 0; i < y.size(); ++i) f(row++) = (r.y[i] - y[i]) * scales[k];
    }
    if (!f.allFinite()) f.setConstant(1e6);  // a diverging trial: refused, not NaN
    return 0;
  }
};

// Refines theta in place; returns how the fit ended.
FitStatus OutputError(const std::vector<IoRecord>& records, const DiscreteOrders& o,
                      int evaluations_per_parameter, Eigen::VectorXd& theta) {
  OeFunctor functor{&records, o, 0, {}};
  for (const IoRecord& r : records) {
    functor.values_count += static_cast<int>(r.y.size());
    functor.scales.push_back(1.0 / std::sqrt(SquaredSpread(r.y)));
  }
  Eigen::NumericalDiff<OeFunctor, Eigen::Central> numeric(functor, 1e-8);
  Eigen::LevenbergMarquardt<Eigen::NumericalDiff<OeFunctor, Eigen::Central>> lm(numeric);
  lm.parameters.maxfev = evaluations_per_parameter * (functor.inputs() + 1);
  lm.parameters.xtol = 1e-14;
  lm.parameters.ftol = 1e-16;
  return FitStatusFromMinpack(lm.minimize(theta));
}

}  // namespace

DiscreteModel ParseDiscreteModel(const std::string& name) {
  if (name == "arx") return DiscreteModel::kArx;
  if (name == "oe") return DiscreteModel::kOutputError;
  throw std::invalid_argument(fmt::format("--discrete {}: unknown; allowed: arx, oe", name));
}

void DiscreteOrders::Validate() const {
  if (na < 1 || na > 20)
    throw std::invalid_argument(fmt::format("--na {}: must be a whole number from 1 to 20", na));
  if (nb < 1 || nb > 20)
    throw std::invalid_argument(fmt::format("--nb {}: must be a whole number from 1 to 20", nb));
  if (nk < 0 || nk > 1000)
    throw std::invalid_argument(fmt::format("--nk {}: must be a whole number from 0 to 1000", nk));
}

DiscreteFit FitDiscrete(const std::vector<IoRecord>& records, DiscreteModel kind,
                        const DiscreteOrders& o, int evaluations_per_parameter) {
  o.Validate();
  if (evaluations_per_parameter < 1)
    throw std::invalid_argument(
        fmt::format("the output-error fit's evaluations per parameter {} must be >= 1",
                    evaluations_per_parameter));
  if (records.empty()) throw std::invalid_argument("no records to fit");
  const double dt_s =
      records.front().t_s.size() > 1 ? records.front().t_s[1] - records.front().t_s[0] : 0.0;
  const std::size_t need = static_cast<std::size_t>(std::max(o.na, o.nk + o.nb - 1)) +
                           10 * static_cast<std::size_t>(o.na + o.nb);
  for (const IoRecord& r : records) {
    if (r.t_s.size() < need)
      throw std::invalid_argument(
          fmt::format("{}: {} samples are too few for na = {}, nb = {}, nk = {} (at least {})",
                      r.name, r.t_s.size(), o.na, o.nb, o.nk, need));
    if (!IsUniform(r) || std::abs((r.t_s[1] - r.t_s[0]) - dt_s) > 1e-6 * dt_s)
      throw std::invalid_argument(fmt::format(
          "{}: a discrete model needs every record sampled uniformly with one step ({:g} s in "
          "{})",
          r.name, dt_s, records.front().name));
  }
  Eigen::VectorXd theta = Arx(records, o);
  DiscreteFit fit;
  if (kind == DiscreteModel::kOutputError)
    fit.status = OutputError(records, o, evaluations_per_parameter, theta);
  const Coefficients c = Split(theta, o);
  fit.model = Assemble(c, o, dt_s);
  for (const IoRecord& r : records) fit.fit_percent.push_back(FitPercent(r.y, Simulate(c, o, r.u)));
  try {
    fit.continuous = D2cZoh(fit.model);
  } catch (const std::invalid_argument& e) {
    fit.no_continuous_because = e.what();
  }
  return fit;
}

}  // namespace hydroservo
