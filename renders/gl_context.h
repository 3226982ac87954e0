// The one seam to the GL context: an OSMesa off-screen context, created and
// torn down here, every call checked. Everything else renders through
// MuJoCo's mjr_ functions on whatever context is current.
#pragma once

#include <memory>
#include <stdexcept>
#include <vector>

namespace crane::renders {

// Rendering cannot start or failed (no OSMesa, no ffmpeg, a GL error).
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class GlContext {
 public:
  // A current OSMesa context with a width x height RGBA window buffer (the
  // render itself goes to MuJoCo's offscreen framebuffer).
  GlContext(int width, int height);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

 private:
  void* context_ = nullptr;
  std::vector<unsigned char> buffer_;
};

}  // namespace crane::renders
