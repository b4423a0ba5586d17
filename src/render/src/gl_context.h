#pragma once
// Private: an OSMesa core-profile context and shader compilation helpers.
#include <vector>

#include "gl_api.h"
#include "vbi/render/shader.h"

namespace vbi::render {

/// An off-screen OpenGL 3.3 core context (Mesa llvmpipe). Rendering goes to FBOs;
/// the context's own buffer is a tiny placeholder.
class GlContext {
 public:
  /// Loads libOSMesa on first use; throws vbi::Error naming the package if it is missing.
  GlContext(int width, int height);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;
  /// Makes this context current on the calling thread (several may coexist).
  void make_current();
  /// Unbinds this context from the calling thread if it is current there. Engines call it
  /// after each operation, so that no thread keeps a context that another thread may later
  /// destroy (Mesa would then touch the freed context on that thread's next bind).
  void release();
  /// The GL functions; call them while this context is current.
  const GlApi& gl() const { return api_.gl; }

 private:
  const OsmesaApi& api_;
  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> buffer_;
  int width_, height_;
};

/// Compiles one stage; throws vbi::Error with "file:line: message" lines.
GLuint compile_shader(const GlApi& gl, const ShaderSource& source, ShaderStage stage);
/// Links a program; throws vbi::Error naming both files on failure.
GLuint link_program(const GlApi& gl, const ShaderSource& vertex, const ShaderSource& fragment);

}  // namespace vbi::render
