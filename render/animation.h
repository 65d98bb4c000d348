#pragma once
/// Animations: a numbered PNG sequence and, when `ffmpeg` is on PATH, an MP4 made from it
/// (ffmpeg is optional; without it the PNGs are the result and Finish() says so).

#include <filesystem>
#include <optional>
#include <string>

#include "render/image.h"
#include "render/png_io.h"

namespace shoal::render {

/// What AnimationWriter::Finish produced.
struct AnimationResult {
  int frames = 0;                    ///< PNG frames written
  std::string frame_pattern;         ///< e.g. "out/anim_%06d.png"
  std::optional<std::filesystem::path> mp4;  ///< the video, when ffmpeg was found
  std::string message;               ///< one line for the user (what was written, or why no MP4)
};

/// The first executable file named `program` in the ':'-separated `search_path`, if any.
std::optional<std::filesystem::path> FindOnPath(const std::string& program,
                                                const std::string& search_path);

/// Writes frames as <dir>/<stem>_000001.png, ... (atomically, one by one).
class AnimationWriter {
 public:
  /// Throws InputError when the stem is empty or contains '/', or fps is not in (0, 240].
  AnimationWriter(std::filesystem::path dir, std::string stem, double fps = 25.0);

  /// Writes the next frame; returns its path. All frames must have the same size (InputError).
  std::filesystem::path AddFrame(const Image& frame, const PngMetadata& metadata = {});

  /// Finishes the sequence: runs `ffmpeg` (looked up in `search_path`, default $PATH) to make
  /// <dir>/<stem>.mp4 (H.264, yuv420p) when found. Throws InputError when no frame was added
  /// or ffmpeg fails (its exit status in the message).
  AnimationResult Finish(std::optional<std::string> search_path = std::nullopt);

 private:
  std::filesystem::path dir_;
  std::string stem_;
  double fps_;
  int frames_ = 0;
  int width_ = 0, height_ = 0;
};

}  // namespace shoal::render
