#pragma once
/// Non-throwing validation for every oscillators spec/option type with a
/// `Validate(std::string_view where)` method (NetworkSpec, BifurcationSpec, ClockSpec,
/// ClockedNetworkSpec, ClockedDeviceSpec, DeviceSpec, K1Compensation, DacMapping, PeriodOptions,
/// LyapunovOptions, SyncOptions, MirrorDetectorOptions, SecondIterateOptions,
/// K1CalibrationOptions). Validate throws shoal::InputError
/// "<where>.<field> = <value>; must be <allowed range>".

#include <string>
#include <string_view>

#include "common/error.h"

namespace shoal::osc {

/// True when `spec.Validate(where)` does not throw; otherwise false and the message in *why.
template <typename Spec>
bool IsValid(const Spec& spec, std::string* why = nullptr, std::string_view where = "spec") {
  try {
    spec.Validate(where);
    return true;
  } catch (const InputError& e) {
    if (why != nullptr) *why = e.what();
    return false;
  }
}

}  // namespace shoal::osc
