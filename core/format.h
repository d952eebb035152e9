#pragma once
// Number formatting, the one home (C locale, printf semantics, so text is the same everywhere).
#include <cstdint>
#include <string>

namespace lagr::core {

/// `v` for messages: up to 15 significant digits, "1000000" rather than "1e+06" (ostream %g).
std::string FormatNumber(double v);
/// printf("%.*f", decimals, v): fixed-point with exactly `decimals` decimals.
std::string Fixed(double v, int decimals);
/// printf("%.*g", digits, v) with -0 printed as 0.
std::string General(double v, int digits);
/// printf("%.17g", v): round-trips a double exactly.
std::string Full(double v);
/// 16 lowercase hex digits of a 64-bit value (hashes in markers and cache keys).
std::string Hex64(uint64_t v);
/// `v` rounded half away from zero to `decimals` decimals, nudged by 1e-9 relative so a value
/// printed as ...5 rounds as a person rounding the printed number would.
double RoundTo(double v, int decimals);
/// Fixed(RoundTo(v, decimals), decimals): the thesis's table rounding.
std::string Rounded(double v, int decimals);

}  // namespace lagr::core
