#pragma once
// A Boost.Odeint algebra over the first N entries of a StateVector: a stepper runs on the states
// a run integrates (the plant's and the controller's), not on all kMaxStates entries.

#include <cstddef>

#include "model/plant.h"

namespace hydroservo {

/// The entries past N are neither read nor written: a caller that needs them (the state past
/// the integrated ones) copies them itself. Each operation is odeint's own, entry by entry, so a
/// step gives the same bits on the first N entries as one over the whole array.
template <std::size_t N>
struct PrefixAlgebra {
  template <class S1, class Op>
  static void for_each1(S1& s1, Op op) {
    for (std::size_t i = 0; i < N; ++i) op(s1[i]);
  }
  template <class S1, class S2, class Op>
  static void for_each2(S1& s1, S2& s2, Op op) {
    for (std::size_t i = 0; i < N; ++i) op(s1[i], s2[i]);
  }
  template <class S1, class S2, class S3, class Op>
  static void for_each3(S1& s1, S2& s2, S3& s3, Op op) {
    for (std::size_t i = 0; i < N; ++i) op(s1[i], s2[i], s3[i]);
  }
  template <class S1, class S2, class S3, class S4, class Op>
  static void for_each4(S1& s1, S2& s2, S3& s3, S4& s4, Op op) {
    for (std::size_t i = 0; i < N; ++i) op(s1[i], s2[i], s3[i], s4[i]);
  }
  template <class S1, class S2, class S3, class S4, class S5, class Op>
  static void for_each5(S1& s1, S2& s2, S3& s3, S4& s4, S5& s5, Op op) {
    for (std::size_t i = 0; i < N; ++i) op(s1[i], s2[i], s3[i], s4[i], s5[i]);
  }
  template <class S1, class S2, class S3, class S4, class S5, class S6, class Op>
  static void for_each6(S1& s1, S2& s2, S3& s3, S4& s4, S5& s5, S6& s6, Op op) {
    for (std::size_t i = 0; i < N; ++i) op(s1[i], s2[i], s3[i], s4[i], s5[i], s6[i]);
  }
  template <class S1, class S2, class S3, class S4, class S5, class S6, class S7, class Op>
  static void for_each7(S1& s1, S2& s2, S3& s3, S4& s4, S5& s5, S6& s6, S7& s7, Op op) {
    for (std::size_t i = 0; i < N; ++i) op(s1[i], s2[i], s3[i], s4[i], s5[i], s6[i], s7[i]);
  }
  template <class S1, class S2, class S3, class S4, class S5, class S6, class S7, class S8,
            class Op>
  static void for_each8(S1& s1, S2& s2, S3& s3, S4& s4, S5& s5, S6& s6, S7& s7, S8& s8, Op op) {
    for (std::size_t i = 0; i < N; ++i) op(s1[i], s2[i], s3[i], s4[i], s5[i], s6[i], s7[i], s8[i]);
  }
};

/// An odeint stage buffer for a PrefixAlgebra stepper: zeroed at construction, so that the
/// entries past N, which the algebra never writes, hold a value when a stage state is handed to
/// the right-hand side as a StateVector.
struct ZeroedStageState : StateVector {
  ZeroedStageState() : StateVector{} {}
};

}  // namespace hydroservo
