#include "renders/ffmpeg_encoder.h"

#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fmt/format.h>
#include <sys/wait.h>

#include <filesystem>

#include "core/errors.h"
#include "renders/gl_context.h"

namespace crane::renders {

const char* VideoContainers() { return ".mp4, .mkv or .mov"; }

void CheckVideoExtension(const std::string& path, const std::string& option) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext != ".mp4" && ext != ".mkv" && ext != ".mov") {
    throw InputError(fmt::format("{} {}: the extension names the container: {} (H.264)", option, path,
                                 VideoContainers()));
  }
}

bool FfmpegEncoder::Available() { return std::system("command -v ffmpeg > /dev/null 2>&1") == 0; }

FfmpegEncoder::FfmpegEncoder(const std::string& path, int width, int height, double fps, bool best)
    : path_(path), tmp_(path + ".tmp" + std::filesystem::path(path).extension().string()), width_(width),
      height_(height),
      flipped_(static_cast<size_t>(width) * height * 3) {
  if (!Available()) throw RenderError("ffmpeg is not installed (apt-get install ffmpeg, or scripts/setup.sh)");
  CheckVideoExtension(path, "video");
  // ffmpeg picks the container from the temporary name's extension, the final one's; faststart is MP4's and MOV's.
  const std::string ext = std::filesystem::path(path).extension().string();
  std::signal(SIGPIPE, SIG_IGN);  // a dying ffmpeg is reported by fwrite, not by a signal
  const std::string cmd = fmt::format(
      "ffmpeg -y -loglevel error -f rawvideo -pix_fmt rgb24 -s {}x{} -r {} -i - -c:v libx264 -preset {} -crf {} "
      "-pix_fmt yuv420p{} '{}'",
      width, height, fps, best ? "slow" : "veryfast", best ? 18 : 23, ext == ".mkv" ? "" : " -movflags +faststart",
      tmp_);
  pipe_ = popen(cmd.c_str(), "w");
  if (!pipe_) throw RenderError("cannot start ffmpeg");
}

FfmpegEncoder::~FfmpegEncoder() {
  if (pipe_) {
    pclose(pipe_);
    std::remove(tmp_.c_str());
  }
}

void FfmpegEncoder::Write(const unsigned char* rgb) {
  const size_t row = static_cast<size_t>(width_) * 3;
  for (int r = 0; r < height_; ++r) std::memcpy(&flipped_[r * row], rgb + (height_ - 1 - r) * row, row);
  if (std::fwrite(flipped_.data(), 1, flipped_.size(), pipe_) != flipped_.size()) {
    throw RenderError(fmt::format("ffmpeg stopped taking frames (writing {})", path_));
  }
}

void FfmpegEncoder::Finish() {
  const int status = pclose(pipe_);
  pipe_ = nullptr;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::remove(tmp_.c_str());
    throw RenderError(fmt::format("ffmpeg failed writing {} (exit status {})", path_, status));
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    std::remove(tmp_.c_str());
    throw RenderError(fmt::format("{}: cannot write", path_));
  }
}

}  // namespace crane::renders
