#pragma once
// The paper's 5-state valve-cylinder-load model (DESIGN.md section 2) as a Plant.

#include "model/end_stop.h"
#include "model/friction.h"
#include "model/parameters.h"
#include "model/plant.h"
#include "model/spool_valve.h"

namespace hydroservo {

/// x1 position (m, 0 at mid-stroke), x2 velocity (m/s), x3 load pressure P_L (Pa), x4 spool
/// position (m), x5 spool velocity (m/s).
enum LoadPressureState {
  kPosition = 0,
  kVelocity = 1,
  kLoadPressure = 2,
  kSpool = 3,
  kSpoolVelocity = 4,
};

/// The plant as a const block: parameters in, derivatives and flows out. Holds no run state.
class LoadPressurePlant final : public Plant {
 public:
  /// @throws std::invalid_argument when a parameter violates its rule.
  explicit LoadPressurePlant(const PlantParameters& parameters);

  const PlantParameters& parameters() const { return p_; }

  /// Load flow Q_L (m^3/s) of eq. 4 with the pressure drop's root regularized below
  /// transition_pressure_pa: sqrt(dp) becomes dp / (dp^2 + p_cr^2)^(1/4), which is continuous
  /// with a finite slope at dp = 0 and flows backwards when dp < 0 (as the real valve does when
  /// P_L would exceed P_s), which pulls P_L back toward [-P_s, P_s]. With the spool near centre
  /// there is little backflow, and a decelerating mass drives |P_L| past P_s by up to about
  /// v sqrt(4 beta_e m / V_t), the pressure spike a real press shows (its relief valve, not
  /// modelled here, bounds it).
  template <class T>
  T LoadFlow(const T& spool_position_m, const T& load_pressure_pa) const {
    return LoadFlow(spool_position_m, load_pressure_pa, T(p_.supply_pressure_pa));
  }
  /// The same at supply pressure supply_pa (a supply unit's p_s).
  template <class T>
  T LoadFlow(const T& spool_position_m, const T& load_pressure_pa, const T& supply_pa) const {
    using std::sqrt;
    const T drop_pa = supply_pa - (spool_position_m >= 0.0 ? load_pressure_pa : -load_pressure_pa);
    // sqrt(sqrt(dp^2 + p_cr^2)) = (dp^2 + p_cr^2)^(1/4), two square roots are cheaper than pow.
    const T root = sqrt(sqrt(drop_pa * drop_pa + p_cr2_));
    return c0_ * spool_position_m * drop_pa / root;
  }
  double FrictionForce(double velocity_m_s) const {
    return hydroservo::FrictionForce(friction_, velocity_m_s);
  }
  double EndStopForce(double position_m, double velocity_m_s) const {
    return hydroservo::EndStopForce(stops_, position_m, velocity_m_s);
  }

  static constexpr int kStateCount = 5;

  /// The right-hand side on any scalar (double, or AutoDiff for the linearization).
  template <class T>
  void Rhs(const T* x, const T& command_v, PlantMode mode, T* dxdt) const {
    RhsAtSupply(0.0, x, command_v, mode, T(p_.supply_pressure_pa), dxdt);
  }
  /// The right-hand side fed at supply pressure supply_pa; returns the flow the valve draws from
  /// its P port: the supply edge's, C_0 |x_v| r(p_s - sgn(x_v) P_L), which is sgn(x_v) Q_L (the
  /// paper's symmetric valve passes Q_L through each edge).
  template <class T>
  T RhsAtSupply(double /*t_s*/, const T* x, const T& command_v, PlantMode mode, const T& supply_pa,
                T* dxdt) const {
    const T spool_m = spool_.Opening(x[kSpool], mode);
    const T force_n = p_.piston_area_m2 * x[kLoadPressure] -
                      p_.spring_stiffness_n_per_m * x[kPosition] -
                      hydroservo::FrictionForce(friction_, x[kVelocity]) +
                      hydroservo::EndStopForce(stops_, x[kPosition], x[kVelocity]);
    const T load_flow_m3_s = LoadFlow(spool_m, x[kLoadPressure], supply_pa);
    dxdt[kPosition] = x[kVelocity];
    dxdt[kVelocity] = force_n * inv_mass_;
    dxdt[kLoadPressure] =
        pressure_gain_ * (-p_.piston_area_m2 * x[kVelocity] -
                          p_.leakage_m3_per_s_pa * x[kLoadPressure] + load_flow_m3_s);
    spool_.Derivatives(x, command_v, mode, dxdt);
    return spool_m >= 0.0 ? load_flow_m3_s : T(-load_flow_m3_s);
  }
  PowerTerms Powers(double t_s, const StateVector& x, PlantMode mode) const override {
    return PowersAtSupply(t_s, x, mode, p_.supply_pressure_pa);
  }
  /// The power terms with the P port at supply_pa (tank at 0): the valve draws p_s Q_P from P,
  /// delivers P_L Q_L to the load and throttles the rest.
  PowerTerms PowersAtSupply(double t_s, const StateVector& x, PlantMode mode,
                            double supply_pa) const;
  /// The oil's compression V_t P_L^2 / (8 beta_e) with the mass and the spring.
  StoredEnergies Stored(const StateVector& x) const override;
  /// Output `output` at supply pressure supply_pa.
  double OutputAtSupply(int output, double t_s, const StateVector& x, PlantMode mode,
                        double supply_pa) const;

  std::string_view kind() const override { return "load_pressure"; }
  std::span<const StateInfo> states() const override;
  std::span<const OutputInfo> outputs() const override;
  PlantRanges ranges() const override {
    return {p_.half_stroke_m, p_.supply_pressure_pa, p_.max_command_v, p_.max_spool_position_m};
  }
  void Derivatives(double t_s, const StateVector& x, double command_v, PlantMode mode,
                   StateVector& dxdt) const override;
  double Output(int output, double t_s, const StateVector& x, PlantMode mode) const override;
  void ShiftDerivativeForCommand(StateVector& dxdt, double old_v, double new_v,
                                 PlantMode mode) const override;
  std::span<const WitnessInfo> witnesses(PlantMode mode) const override;
  double WitnessValue(int witness, const StateVector& x, double command_v,
                      PlantMode mode) const override;
  double WitnessRate(int witness, const StateVector& x, PlantMode mode) const override;
  PlantMode Reset(int witness, StateVector& x, PlantMode mode) const override;
  PlantMode InitialMode(StateVector& x) const override;
  int kink_count() const override { return 1; }
  double KinkValue(int /*kink*/, const StateVector& x) const override {
    return EndStopContact(stops_, x[kPosition], x[kVelocity]);
  }
  const SpoolValve* spool() const override { return &spool_; }
  PlantJacobian Linearize(double t_s, const StateVector& x, double command_v) const override;
  void RemoveFrictionSmoothing(PlantJacobian& j, const StateVector& x) const override;
  void ValidateInitialState(const StateVector& x) const override;
  std::optional<StateProblem> CheckState(const StateVector& x) const override;

 private:
  PlantParameters p_;
  SpoolValve spool_;
  FrictionLaw friction_;
  EndStopLaw stops_;
  double c0_;             // Cd w / sqrt(rho)
  double pressure_gain_;  // 4 beta_e / V_t
  double inv_mass_;
  double p_cr2_;  // p_cr^2
};

}  // namespace hydroservo
