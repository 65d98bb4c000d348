#pragma once
/// One value a sweep assigns to a scene key: an integer, a real number, a boolean or a string
/// (the TOML scalar types a scene key can hold).

#include <cstdint>
#include <string>
#include <variant>

namespace shoal::batch {

/// A swept value. Reals are kept as `double`, integers as `int64_t` (TOML integers).
using SweepValue = std::variant<int64_t, double, bool, std::string>;

/// Text of `value` for results.csv and progress lines: integers in decimal, reals in the
/// shortest form that parses back to the same double (std::to_chars), booleans as
/// true/false, strings as they are (CSV quoting is the table writer's job).
std::string FormatSweepValue(const SweepValue& value);

/// Shortest round-trip text of a double ("0.1", "1e-05", "3"); the same bits always give the
/// same text, so results.csv is reproducible byte for byte.
std::string FormatReal(double value);

}  // namespace shoal::batch
