#pragma once
/// Numbers as text that parses back to the same double: the shortest decimal that round-trips
/// (std::to_chars), so CSVs print 0.0006 rather than 0.00059999999999999995, and file names
/// carry times and cell sizes a reader can parse back exactly.

#include <string>

namespace shoal {

/// Shortest round-trip text of `v` ("nan", "inf", "-inf" for the non-finite).
std::string FormatShortest(double v);

/// Appends FormatShortest(v) to `out`.
void AppendShortest(std::string* out, double v);

}  // namespace shoal
