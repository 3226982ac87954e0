#include "renders/ffmpeg_encoder.h"

#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fmt/format.h>
#include <sys/wait.h>

#include "renders/gl_context.h"

namespace crane::renders {

bool FfmpegEncoder::Available() { return std::system("command -v ffmpeg > /dev/null 2>&1") == 0; }

FfmpegEncoder::FfmpegEncoder(const std::string& path, int width, int height, double fps, bool best)
    : path_(path), tmp_(path + ".tmp.mp4"), width_(width), height_(height),
      flipped_(static_cast<size_t>(width) * height * 3) {
  if (!Available()) throw RenderError("ffmpeg is not installed (apt-get install ffmpeg, or scripts/setup.sh)");
  std::signal(SIGPIPE, SIG_IGN);  // a dying ffmpeg is reported by fwrite, not by a signal
  const std::string cmd = fmt::format(
      "ffmpeg -y -loglevel error -f rawvideo -pix_fmt rgb24 -s {}x{} -r {} -i - -c:v libx264 -preset {} -crf {} "
      "-pix_fmt yuv420p -movflags +faststart '{}'",
      width, height, fps, best ? "slow" : "veryfast", best ? 18 : 23, tmp_);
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
