#pragma once
/// Reads back the VTK image data that field/vti_writer.h writes (Float64 cell arrays, raw
/// appended binary, UInt64 headers, little endian): `shoal render OUT --at T` draws maps from a
/// finished run's saved fields with it. Other VTK files (compressed, base64, point data) are
/// refused with a message naming the file and what is unsupported.

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "field/vti_writer.h"

namespace shoal::field {

struct VtiImage {
  int nx = 0, ny = 0, nz = 0;  ///< cells per axis (from WholeExtent)
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();   ///< [m]
  Eigen::Vector3d spacing = Eigen::Vector3d::Zero();  ///< [m]
  std::vector<VtiCellArray> arrays;

  /// The array named `name`, or null.
  const VtiCellArray* Find(const std::string& name) const;
};

/// Reads `path`. Throws InputError naming the file for anything it cannot read.
VtiImage ReadVti(const std::filesystem::path& path);

}  // namespace shoal::field
