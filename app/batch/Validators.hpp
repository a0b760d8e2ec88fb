#pragma once
// Number checks for command-line options. CLI11's PositiveNumber and Range let NaN through (every
// comparison with NaN is false) and its unsigned parse reads "-1" as 2^64 - 1, so every numeric
// option of loopscope-batch is checked here: the whole text must be a finite number in range.
#include <CLI/CLI.hpp>
#include <cmath>
#include <limits>
#include <string>

namespace loopscope::app {

/// A finite number in [lo, hi] (the whole text; "nan", "inf", "", "1x" are refused).
inline CLI::Validator finiteIn(double lo, double hi, const std::string& what) {
  return CLI::Validator(
      [lo, hi, what](std::string& s) -> std::string {
        std::size_t used = 0;
        double v = NAN;
        try {
          v = std::stod(s, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != s.size() || !std::isfinite(v) || v < lo || v > hi) return "must be " + what;
        return {};
      },
      what);
}

/// A whole number in [lo, hi], digits only (no sign for unsigned options, no fraction).
inline CLI::Validator wholeIn(long long lo, long long hi, const std::string& what) {
  return CLI::Validator(
      [lo, hi, what](std::string& s) -> std::string {
        std::size_t used = 0;
        long long v = 0;
        try {
          v = std::stoll(s, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != s.size() || v < lo || v > hi) return "must be " + what;
        return {};
      },
      what);
}

inline const double kHuge = 1e12;
inline const CLI::Validator kFinitePositive =
    finiteIn(std::numeric_limits<double>::min(), kHuge, "a finite number > 0");
inline const CLI::Validator kFiniteNonNegative = finiteIn(0.0, kHuge, "a finite number >= 0");
inline const CLI::Validator kThreads = wholeIn(0, 4096, "a whole number 0..4096 (0 = all cores)");
inline const CLI::Validator kSeed = CLI::Validator(
    [](std::string& s) -> std::string {
      if (s.empty() || s.size() > 20 || s.find_first_not_of("0123456789") != std::string::npos)
        return "must be a whole number >= 0";
      try {
        (void)std::stoull(s);
      } catch (const std::exception&) {
        return "must be a whole number below 2^64";
      }
      return {};
    },
    "0..2^64-1");

}  // namespace loopscope::app
