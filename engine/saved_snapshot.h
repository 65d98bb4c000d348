#pragma once
/// A field snapshot saved by `shoal run` (engine/run_output.h): fields/<stem>.vti holds the
/// arrays (field/vti_writer.h), fields/<stem>.json what a picture needs besides them: time,
/// why it was taken, whether the emitters were shown at full-scale drive, the bodies' shapes
/// and the electrodes at that time. `shoal render OUT --at T` reads both back.

#include <filesystem>
#include <string>
#include <vector>

#include "engine/run_observer.h"
#include "field/shape.h"

namespace shoal::engine {

struct SavedSnapshot {
  double time = 0.0;  ///< [s]
  std::string reason;
  bool full_scale_drive = false;
  std::vector<field::Shape> shapes;
  std::vector<ElectrodeMarker> electrodes;
  /// Devices whose unit-drive fields are stored as potential_unit_<name>, field_unit_<name>,
  /// current_density_unit_<name>.
  std::vector<std::string> unit_devices;
};

/// The JSON text of `snapshot`'s metadata.
std::string SavedSnapshotJson(const FieldSnapshot& snapshot);

/// Reads fields/<stem>.json. Throws InputError naming the file when it cannot.
SavedSnapshot ReadSavedSnapshot(const std::filesystem::path& json_path);

}  // namespace shoal::engine
