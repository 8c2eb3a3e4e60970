// The closed loop with the firmware's ELF on the emulated ATmega328P (processor in the loop)
// against the same firmware compiled for the host (software in the loop): the default 1 s
// scenario with firmware = true, both runs interleaved in one process so that machine noise hits
// both alike. Prints the median wall time of each, the ratio of the medians, the median of the
// paired ratios PIL / SIL, and the emulated processor's cycles per sample.
//
//   hydroservo_bench_pil [repeats]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "io/scenario_file.h"
#include "simulation/simulator.h"

namespace {

using namespace hydroservo;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Wall seconds of one run, signals recorded as `simulate` records them.
double Time(const Scenario& s, SimulationResult& r) {
  const auto start = std::chrono::steady_clock::now();
  r = Simulate(s);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 7;
  if (repeats < 1) {
    std::fprintf(stderr, "usage: hydroservo_bench_pil [repeats >= 1]\n");
    return 2;
  }
  const Scenario sil = ParseScenario("[controller]\nfirmware = true\ntarget = \"host\"\n", "sil");
  const Scenario pil =
      ParseScenario("[controller]\nfirmware = true\ntarget = \"atmega328p\"\n", "pil");
  std::vector<double> sil_s, pil_s, ratios;
  SimulationResult r;
  Time(sil, r);  // warm-up: page faults and caches
  Time(pil, r);
  for (int i = 0; i < repeats; ++i) {
    sil_s.push_back(Time(sil, r));
    pil_s.push_back(Time(pil, r));
    ratios.push_back(pil_s.back() / sil_s.back());
  }
  const ProcessorLoad& p = *r.processor;
  std::printf("default scenario (1 s, 1 kHz PD, firmware = true), %d repeats, medians:\n", repeats);
  std::printf("  SIL (host build)          %9.3f ms\n", 1e3 * Median(sil_s));
  std::printf("  PIL (ATmega328P, simavr)  %9.3f ms  (%.2f x real time)\n", 1e3 * Median(pil_s),
              pil.duration_s / Median(pil_s));
  std::printf(
      "  PIL / SIL                 %9.1f (ratio of medians), %.1f (median of paired ratios)\n",
      Median(pil_s) / Median(sil_s), Median(ratios));
  std::printf(
      "  emulated: %ld samples, %lld to %lld cycles per sample of %lld (CPU load %.2f %%)\n",
      p.samples, static_cast<long long>(p.min_cycles), static_cast<long long>(p.max_cycles),
      static_cast<long long>(p.period_cycles), 100.0 * p.max_load());
  return 0;
}
