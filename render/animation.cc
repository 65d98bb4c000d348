#include "render/animation.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

#include "common/error.h"

extern char** environ;

namespace shoal::render {

std::optional<std::filesystem::path> FindOnPath(const std::string& program,
                                                const std::string& search_path) {
  size_t start = 0;
  while (start <= search_path.size()) {
    const size_t end = std::min(search_path.find(':', start), search_path.size());
    const std::string dir = search_path.substr(start, end - start);
    if (!dir.empty()) {
      const std::filesystem::path p = std::filesystem::path(dir) / program;
      if (::access(p.c_str(), X_OK) == 0 && std::filesystem::is_regular_file(p)) return p;
    }
    start = end + 1;
  }
  return std::nullopt;
}

AnimationWriter::AnimationWriter(std::filesystem::path dir, std::string stem, double fps)
    : dir_(std::move(dir)), stem_(std::move(stem)), fps_(fps) {
  if (stem_.empty() || stem_.find('/') != std::string::npos) {
    throw InputError("animation stem '" + stem_ + "': must be a non-empty file name without '/'");
  }
  if (!(fps_ > 0 && fps_ <= 240)) {
    throw InputError("animation fps = " + std::to_string(fps_) + "; must be in (0, 240]");
  }
}

std::filesystem::path AnimationWriter::AddFrame(const Image& frame, const PngMetadata& metadata) {
  if (frames_ > 0 && (frame.width != width_ || frame.height != height_)) {
    throw InputError("animation '" + stem_ + "': frame " + std::to_string(frames_ + 1) + " is " +
                     std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                     " px, earlier frames " + std::to_string(width_) + "x" +
                     std::to_string(height_));
  }
  width_ = frame.width;
  height_ = frame.height;
  char name[64];
  std::snprintf(name, sizeof(name), "_%06d.png", frames_ + 1);
  const std::filesystem::path path = dir_ / (stem_ + name);
  WritePng(path, frame, metadata);
  ++frames_;
  return path;
}

AnimationResult AnimationWriter::Finish(std::optional<std::string> search_path) {
  if (frames_ == 0) throw InputError("animation '" + stem_ + "': no frame was added");
  AnimationResult r;
  r.frames = frames_;
  r.frame_pattern = (dir_ / (stem_ + "_%06d.png")).string();
  const char* env_path = std::getenv("PATH");
  const std::string path = search_path.value_or(env_path != nullptr ? env_path : "");
  const auto ffmpeg = FindOnPath("ffmpeg", path);
  if (!ffmpeg) {
    r.message = "ffmpeg not found on PATH: wrote " + std::to_string(frames_) + " PNG frames " +
                r.frame_pattern + " but no MP4 (install the Debian package ffmpeg to get " +
                stem_ + ".mp4)";
    return r;
  }
  const std::filesystem::path mp4 = dir_ / (stem_ + ".mp4");
  const std::filesystem::path tmp = dir_ / ("." + stem_ + ".tmp.mp4");
  const std::string fps = std::to_string(fps_);
  std::vector<std::string> args = {ffmpeg->string(), "-y", "-loglevel", "error", "-framerate", fps,
                                   "-i", r.frame_pattern, "-vf",
                                   "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264",
                                   "-pix_fmt", "yuv420p", "-f", "mp4", tmp.string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, ffmpeg->c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
    throw InputError("animation: cannot start " + ffmpeg->string());
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::filesystem::remove(tmp);
    throw InputError("animation: ffmpeg failed (exit status " +
                     std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ") making " +
                     mp4.string() + " from " + r.frame_pattern);
  }
  std::filesystem::rename(tmp, mp4);
  r.mp4 = mp4;
  r.message = "wrote " + std::to_string(frames_) + " PNG frames " + r.frame_pattern + " and " +
              mp4.string();
  return r;
}

}  // namespace shoal::render
