#include "renders/gl_context.h"

#include <GL/osmesa.h>
#include <fmt/format.h>

namespace crane::renders {

GlContext::GlContext(int width, int height) : buffer_(static_cast<size_t>(width) * height * 4) {
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, nullptr);
  if (!ctx) throw RenderError("OSMesa could not create a context (is libosmesa6 installed? scripts/setup.sh)");
  if (!OSMesaMakeCurrent(ctx, buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(ctx);
    throw RenderError(fmt::format("OSMesa could not make a {}x{} context current", width, height));
  }
  context_ = ctx;
}

GlContext::~GlContext() {
  if (context_) OSMesaDestroyContext(static_cast<OSMesaContext>(context_));
}

}  // namespace crane::renders
