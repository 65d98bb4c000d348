#include "field/vti_reader.h"

#include <fmt/format.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

#include "common/error.h"

namespace shoal::field {
namespace {

// The value of attribute `name` in the tag text `tag`, or "".
std::string Attribute(const std::string& tag, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const size_t a = tag.find(key);
  if (a == std::string::npos) return "";
  const size_t b = tag.find('"', a + key.size());
  if (b == std::string::npos) return "";
  return tag.substr(a + key.size(), b - a - key.size());
}

}  // namespace

const VtiCellArray* VtiImage::Find(const std::string& name) const {
  for (const VtiCellArray& a : arrays) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

VtiImage ReadVti(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot read the VTK file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  auto fail = [&](const std::string& what) {
    return InputError(fmt::format("{}: not a VTK image data file shoal can read: {}",
                                  path.string(), what));
  };
  const size_t head_end = text.find("<AppendedData");
  if (text.find("<VTKFile type=\"ImageData\"") == std::string::npos || head_end == std::string::npos) {
    throw fail("expected <VTKFile type=\"ImageData\"> with <AppendedData>");
  }
  const std::string head = text.substr(0, head_end);
  if (head.find("header_type=\"UInt64\"") == std::string::npos ||
      head.find("byte_order=\"LittleEndian\"") == std::string::npos ||
      head.find("compressor") != std::string::npos) {
    throw fail("needs uncompressed little-endian data with UInt64 headers");
  }
  VtiImage img;
  const size_t image = head.find("<ImageData");
  const std::string image_tag = head.substr(image, head.find('>', image) - image);
  int e[6];
  if (std::sscanf(Attribute(image_tag, "WholeExtent").c_str(), "%d %d %d %d %d %d", &e[0], &e[1],
                  &e[2], &e[3], &e[4], &e[5]) != 6) {
    throw fail("no WholeExtent");
  }
  img.nx = e[1] - e[0];
  img.ny = e[3] - e[2];
  img.nz = e[5] - e[4];
  std::istringstream o(Attribute(image_tag, "Origin")), sp(Attribute(image_tag, "Spacing"));
  o >> img.origin.x() >> img.origin.y() >> img.origin.z();
  sp >> img.spacing.x() >> img.spacing.y() >> img.spacing.z();
  if (!o || !sp) throw fail("no Origin or Spacing");
  const size_t cells = size_t(img.nx) * img.ny * img.nz;

  const size_t marker = text.find('_', text.find("encoding=\"raw\"", head_end));
  if (marker == std::string::npos) throw fail("appended data must be encoding=\"raw\"");
  const size_t data = marker + 1;
  for (size_t at = head.find("<DataArray"); at != std::string::npos;
       at = head.find("<DataArray", at + 1)) {
    const std::string tag = head.substr(at, head.find('>', at) - at);
    VtiCellArray a;
    a.name = Attribute(tag, "Name");
    a.components = std::atoi(Attribute(tag, "NumberOfComponents").c_str());
    if (a.components <= 0) a.components = 1;
    if (Attribute(tag, "type") != "Float64" || Attribute(tag, "format") != "appended") {
      throw fail("array '" + a.name + "' is not appended Float64");
    }
    const size_t offset = std::stoull(Attribute(tag, "offset"));
    uint64_t bytes = 0;
    if (data + offset + 8 > text.size()) throw fail("array '" + a.name + "' lies past the end");
    std::memcpy(&bytes, text.data() + data + offset, 8);
    if (bytes != cells * a.components * sizeof(double) || data + offset + 8 + bytes > text.size()) {
      throw fail(fmt::format("array '{}' holds {} bytes, expected {} cells x {} doubles", a.name,
                             bytes, cells, a.components));
    }
    a.values.resize(cells * a.components);
    std::memcpy(a.values.data(), text.data() + data + offset + 8, bytes);
    img.arrays.push_back(std::move(a));
  }
  return img;
}

}  // namespace shoal::field
