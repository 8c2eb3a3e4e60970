// firmware/hs_mul_bytes.h, the byte-product multiplies the PIC18 build takes under SDCC, on the
// host against 64-bit products: the PIC18 test checks them only where SDCC is built.

#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "hs_mul_bytes.h"

namespace hydroservo {
namespace {

std::vector<std::int16_t> Extremes16() {
  return {INT16_MIN, INT16_MIN + 1, -256, -255, -129, -128,          -1,       0,
          1,         127,           128,  255,  256,  INT16_MAX - 1, INT16_MAX};
}

TEST(FirmwareByteProducts, Sixteen16IsTheExactProduct) {
  for (std::int16_t a : Extremes16())
    for (std::int16_t b : Extremes16())
      ASSERT_EQ(hs_mul_bytes_s16_s16(a, b), std::int64_t{a} * b) << a << " * " << b;
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> any(INT16_MIN, INT16_MAX);
  for (int k = 0; k < 1'000'000; ++k) {
    const auto a = static_cast<std::int16_t>(any(rng)), b = static_cast<std::int16_t>(any(rng));
    ASSERT_EQ(hs_mul_bytes_s16_s16(a, b), std::int64_t{a} * b) << a << " * " << b;
  }
}

// Modulo 2^32, the exact product whenever it fits int32 (the velocity filter sums two terms that
// may leave int32 into one that does not).
TEST(FirmwareByteProducts, Sixteen32IsTheProductModulo2To32) {
  const auto wrapped = [](std::int16_t a, std::int32_t b) {
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(std::int64_t{a} * b));
  };
  const std::vector<std::int32_t> extremes32{
      INT32_MIN, INT32_MIN + 1, -65536, -65535, -32768, -1, 0, 1, 65535, 65536, INT32_MAX};
  for (std::int16_t a : Extremes16())
    for (std::int32_t b : extremes32)
      ASSERT_EQ(hs_mul_bytes_s16_s32(a, b), wrapped(a, b)) << a << " * " << b;
  std::mt19937 rng(6);
  std::uniform_int_distribution<int> any16(INT16_MIN, INT16_MAX);
  std::uniform_int_distribution<std::int32_t> any32(INT32_MIN, INT32_MAX);
  for (int k = 0; k < 1'000'000; ++k) {
    const auto a = static_cast<std::int16_t>(any16(rng));
    const std::int32_t b = any32(rng);
    ASSERT_EQ(hs_mul_bytes_s16_s32(a, b), wrapped(a, b)) << a << " * " << b;
  }
}

}  // namespace
}  // namespace hydroservo
