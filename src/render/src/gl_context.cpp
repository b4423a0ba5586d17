#include "gl_context.h"

#include <fmt/format.h>

#include "vbi/core/error.h"

namespace vbi::render {

GlContext::GlContext(int width, int height) : api_(osmesa_api()), width_(width), height_(height) {
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            0,
                            OSMESA_STENCIL_BITS,
                            0,
                            OSMESA_ACCUM_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            3,
                            0};
  context_ = api_.create_context_attribs(attributes, nullptr);
  if (context_ == nullptr)
    throw Error(
        "cannot create an OSMesa OpenGL 3.3 core context (is Mesa's libOSMesa with "
        "llvmpipe installed? Debian package libosmesa6)");
  buffer_.resize(static_cast<std::size_t>(width_) * height_ * 4);
  make_current();
}

GlContext::~GlContext() {
  if (context_ == nullptr) return;
  // Unbind first if current, so Mesa drops its references to our framebuffer.
  if (api_.get_current_context() == context_) api_.make_current(nullptr, nullptr, 0, 0, 0);
  api_.destroy_context(context_);
}

void GlContext::make_current() {
  if (!api_.make_current(context_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_))
    throw Error("OSMesaMakeCurrent failed");
}

void GlContext::release() {
  if (api_.get_current_context() == context_) api_.make_current(nullptr, nullptr, 0, 0, 0);
}

GLuint compile_shader(const GlApi& gl, const ShaderSource& source, ShaderStage stage) {
  GLuint shader =
      gl.glCreateShader(stage == ShaderStage::kVertex ? GL_VERTEX_SHADER : GL_FRAGMENT_SHADER);
  const char* text = source.text.c_str();
  gl.glShaderSource(shader, 1, &text, nullptr);
  gl.glCompileShader(shader);
  GLint ok = GL_FALSE;
  gl.glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    gl.glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
    gl.glGetShaderInfoLog(shader, static_cast<GLsizei>(log.size()), nullptr, log.data());
    log.resize(log.find('\0') == std::string::npos ? log.size() : log.find('\0'));
    gl.glDeleteShader(shader);
    throw Error(fmt::format("shader {} does not compile:\n{}", source.name,
                            format_shader_log(source.name, log)));
  }
  return shader;
}

GLuint link_program(const GlApi& gl, const ShaderSource& vertex, const ShaderSource& fragment) {
  GLuint vs = compile_shader(gl, vertex, ShaderStage::kVertex);
  GLuint fs = 0;
  try {
    fs = compile_shader(gl, fragment, ShaderStage::kFragment);
  } catch (...) {
    gl.glDeleteShader(vs);
    throw;
  }
  GLuint program = gl.glCreateProgram();
  gl.glAttachShader(program, vs);
  gl.glAttachShader(program, fs);
  gl.glLinkProgram(program);
  gl.glDeleteShader(vs);
  gl.glDeleteShader(fs);
  GLint ok = GL_FALSE;
  gl.glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    gl.glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
    gl.glGetProgramInfoLog(program, static_cast<GLsizei>(log.size()), nullptr, log.data());
    log.resize(log.find('\0') == std::string::npos ? log.size() : log.find('\0'));
    gl.glDeleteProgram(program);
    // Link logs refer to either stage; name both files.
    throw Error(fmt::format("shaders {} + {} do not link:\n{}", vertex.name, fragment.name,
                            format_shader_log(vertex.name + "+" + fragment.name, log)));
  }
  return program;
}

}  // namespace vbi::render
