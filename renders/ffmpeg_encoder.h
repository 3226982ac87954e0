// Raw RGB frames piped to the ffmpeg program, encoded as H.264 in yuv420p, in
// the container the file's extension names (VideoContainers). The file is
// written under a temporary name and renamed by Finish, so a failed or
// interrupted render leaves no broken video.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace crane::renders {

// The extensions a video may have, each a container H.264 goes into: ".mp4, .mkv or .mov".
const char* VideoContainers();
// Throws InputError naming `option` (--video), the value and VideoContainers unless `path` ends in one.
void CheckVideoExtension(const std::string& path, const std::string& option);

class FfmpegEncoder {
 public:
  // Throws RenderError if ffmpeg is not on PATH or will not start.
  FfmpegEncoder(const std::string& path, int width, int height, double fps, bool best);
  ~FfmpegEncoder();  // without Finish: stops ffmpeg and removes the temporary file

  // One frame as MuJoCo reads it back (bottom row first), width*height*3 bytes.
  void Write(const unsigned char* rgb_bottom_up);
  void Finish();

  static bool Available();

 private:
  std::string path_, tmp_;
  int width_, height_;
  std::FILE* pipe_ = nullptr;
  std::vector<unsigned char> flipped_;
};

}  // namespace crane::renders
