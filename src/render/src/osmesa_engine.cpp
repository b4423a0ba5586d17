#include "osmesa_engine.h"

#include <fmt/format.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <mutex>

#include "gl_context.h"
#include "vbi/core/error.h"

namespace vbi::render {
namespace {

void check_framebuffer(const GlApi& gl, const char* what) {
  const GLenum status = gl.glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw Error(fmt::format("OpenGL {} framebuffer incomplete (status 0x{:x})", what, status));
}

/// Held around every glBlitFramebuffer. Why: Mesa 22.3's llvmpipe (Debian 12) crashed now
/// and then in whole default jobs (4 of about 36 on 2 cores, none in 33 since this lock;
/// also once in bench_render), each time at the same place in libOSMesa, a read of freed memory.
/// The one core dumped had both TBB workers inside glBlitFramebuffer in the side-by-side frames,
/// one of them at the crash: two contexts blitting at once on two threads. The blits are a small
/// part of a frame (the kept background's copy and the MSAA resolve), so the threads' draws still
/// overlap. Process-wide because Mesa's screen, which all the contexts use, is.
std::mutex& blit_mutex() {
  static std::mutex m;
  return m;
}

void blit(const GlApi& gl, int width, int height, GLbitfield mask) {
  const std::lock_guard lock(blit_mutex());
  gl.glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, mask, GL_NEAREST);
}

GLint uniform(const GlApi& gl, GLuint program, const char* name) {
  return gl.glGetUniformLocation(program, name);
}
void set3(const GlApi& gl, GLuint program, const char* name, const Eigen::Vector3f& v) {
  gl.glUniform3f(uniform(gl, program, name), v.x(), v.y(), v.z());
}

class OsmesaEngine final : public Engine {
 public:
  explicit OsmesaEngine(const EngineOptions& o)
      : width_(o.width), height_(o.height), context_(16, 16), gl_(context_.gl()) {
    GLint max_samples = 1;
    gl_.glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    samples_ = std::clamp(o.msaa, 1, std::max(1, int{max_samples}));
    mesh_program_ = link_program(gl_, load_shader("mesh.vert"), load_shader("mesh.frag"));
    sky_program_ = link_program(gl_, load_shader("sky.vert"), load_shader("sky.frag"));
    overlay_program_ = link_program(gl_, load_shader("overlay.vert"), load_shader("overlay.frag"));
    create_framebuffers();
    create_buffers();
    context_.release();
  }

  ~OsmesaEngine() override {
    try {
      context_.make_current();
    } catch (...) {
      return;  // the context dies with GlContext anyway
    }
    gl_.glDeleteProgram(mesh_program_);
    gl_.glDeleteProgram(sky_program_);
    gl_.glDeleteProgram(overlay_program_);
    GLuint vaos[] = {mesh_vao_, sky_vao_, overlay_vao_};
    gl_.glDeleteVertexArrays(3, vaos);
    GLuint buffers[] = {mesh_vbo_, mesh_ebo_, overlay_vbo_};
    gl_.glDeleteBuffers(3, buffers);
    GLuint renderbuffers[] = {ms_colour_, ms_depth_, resolve_colour_, background_colour_,
                              background_depth_};
    gl_.glDeleteRenderbuffers(5, renderbuffers);
    GLuint fbos[] = {ms_fbo_, resolve_fbo_, background_fbo_};
    gl_.glDeleteFramebuffers(3, fbos);
    if (glyph_texture_ != 0) gl_.glDeleteTextures(1, &glyph_texture_);
  }

  std::string_view name() const override { return "osmesa"; }
  int width() const override { return width_; }
  int height() const override { return height_; }

  void set_glyph_texture(const GlyphTexture& texture) override {
    context_.make_current();
    if (glyph_texture_ == 0) gl_.glGenTextures(1, &glyph_texture_);
    gl_.glBindTexture(GL_TEXTURE_2D, glyph_texture_);
    gl_.glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl_.glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, texture.width, texture.height, 0, GL_RED,
                     GL_UNSIGNED_BYTE, texture.coverage.data());
    // Glyphs are drawn at their rasterised size: nearest keeps them crisp.
    gl_.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl_.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl_.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl_.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    context_.release();
  }

  void draw(const DrawList& list) override { record(list, true); }
  void submit(const DrawList& list) override { record(list, false); }

  /// The frame's commands; with `wait`, until llvmpipe has drawn them, else only until
  /// they are queued (glFlush) for its rasteriser threads, so the caller can prepare the
  /// next picture meanwhile (read_back() waits, in glReadPixels).
  void record(const DrawList& list, bool wait) {
    context_.make_current();
    const GLuint target = samples_ > 1 ? ms_fbo_ : resolve_fbo_;
    const Eigen::Matrix4f view_projection = list.projection * list.view;
    const auto& mesh = list.mesh;
    const std::size_t n = mesh.indices.size();
    const std::size_t solid = std::min(mesh.solid_begin, n);
    const std::size_t background = std::min({mesh.background_end, solid, n});
    // The 3D scene only where the overlays leave it visible (the strip is opaque).
    const bool scissor = list.scene_rows > 0 && list.scene_rows < height_;

    gl_.glDisable(GL_BLEND);
    gl_.glDisable(GL_SCISSOR_TEST);
    gl_.glDisable(GL_CULL_FACE);  // open surfaces (slab edges, water): light both sides
    gl_.glViewport(0, 0, width_, height_);
    if (n > 0) upload_mesh(list, view_projection);
    const std::size_t overlays = list.overlay.size();
    const std::size_t kept_end = std::min(list.overlay_kept_end, overlays);
    const std::size_t kept_begin = std::min(list.overlay_kept_begin, kept_end);
    // The strip's unchanging overlay goes into the kept background too (see DrawList):
    // its thousand blended rectangles cost about as much per frame as the rest of it.
    const bool keep_overlay = background > 0 && scissor && kept_end > kept_begin;
    if (overlays > 0) upload_overlay(list);
    if (background > 0) {
      // The static background (water, roads) and the sky, drawn once for this camera and
      // light and copied in since: the copy of the multisample colour and depth costs less
      // than clearing them and shading half the frame's water again.
      const std::uint64_t key =
          background_key(list, view_projection, background, keep_overlay ? kept_begin : 0,
                         keep_overlay ? kept_end : 0);
      if (background_fbo_ == 0 || key != background_key_) {
        if (background_fbo_ == 0) create_background_framebuffer();
        gl_.glBindFramebuffer(GL_FRAMEBUFFER, background_fbo_);
        clear_and_scissor(scissor, list.scene_rows);
        draw_range(0, background, false);
        draw_sky(list, view_projection);
        if (scissor) gl_.glDisable(GL_SCISSOR_TEST);
        if (keep_overlay) draw_overlay(kept_begin, kept_end);
        background_key_ = key;
      }
      gl_.glBindFramebuffer(GL_READ_FRAMEBUFFER, background_fbo_);
      gl_.glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target);
      blit(gl_, width_, height_, GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      gl_.glBindFramebuffer(GL_FRAMEBUFFER, target);
      if (scissor) {
        gl_.glEnable(GL_SCISSOR_TEST);
        gl_.glScissor(0, height_ - list.scene_rows, width_, list.scene_rows);
      }
      draw_range(background, solid, false);
      draw_range(solid, n, true);
      if (keep_overlay) {
        // The strip's rows again, over what the scene put there: llvmpipe's scissor lets
        // samples of the row just below it through at 4x MSAA, which the strip, drawn
        // after the scene, used to cover.
        const int strip = height_ - list.scene_rows;
        gl_.glDisable(GL_SCISSOR_TEST);
        gl_.glBindFramebuffer(GL_READ_FRAMEBUFFER, background_fbo_);
        gl_.glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target);
        blit(gl_, width_, strip, GL_COLOR_BUFFER_BIT);
        gl_.glBindFramebuffer(GL_FRAMEBUFFER, target);
      }
    } else {
      gl_.glBindFramebuffer(GL_FRAMEBUFFER, target);
      clear_and_scissor(scissor, list.scene_rows);
      draw_range(0, solid, false);
      draw_range(solid, n, true);
      // Sky after the geometry, where the depth buffer is still clear (see draw_sky).
      draw_sky(list, view_projection);
    }

    if (scissor) gl_.glDisable(GL_SCISSOR_TEST);

    // Overlays: text and colour bar, blended over the frame (the kept part is in it).
    if (keep_overlay) {
      draw_overlay(0, kept_begin);
      draw_overlay(kept_end, overlays);
    } else {
      draw_overlay(0, overlays);
    }

    if (samples_ > 1) {
      gl_.glBindFramebuffer(GL_READ_FRAMEBUFFER, ms_fbo_);
      gl_.glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
      blit(gl_, width_, height_, GL_COLOR_BUFFER_BIT);
    }
    if (wait)
      gl_.glFinish();
    else
      gl_.glFlush();
    const GLenum error = gl_.glGetError();
    context_.release();
    if (error != GL_NO_ERROR) throw Error(fmt::format("OpenGL error 0x{:x} while drawing", error));
  }

  void upload_overlay(const DrawList& list) {
    gl_.glBindVertexArray(overlay_vao_);
    gl_.glBindBuffer(GL_ARRAY_BUFFER, overlay_vbo_);
    gl_.glBufferData(GL_ARRAY_BUFFER,
                     static_cast<GLsizeiptr>(list.overlay.size() * sizeof(OverlayVertex)),
                     list.overlay.data(), GL_STREAM_DRAW);
  }

  /// Overlay vertices [begin, end) of the uploaded list, blended, in order.
  void draw_overlay(std::size_t begin, std::size_t end) {
    if (end <= begin) return;
    gl_.glDisable(GL_DEPTH_TEST);
    gl_.glDepthMask(GL_FALSE);
    gl_.glEnable(GL_BLEND);
    gl_.glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    gl_.glUseProgram(overlay_program_);
    gl_.glUniform2f(uniform(gl_, overlay_program_, "u_viewport_size"), static_cast<float>(width_),
                    static_cast<float>(height_));
    gl_.glActiveTexture(GL_TEXTURE0);
    gl_.glBindTexture(GL_TEXTURE_2D, glyph_texture_);
    gl_.glUniform1i(uniform(gl_, overlay_program_, "u_glyphs"), 0);
    gl_.glBindVertexArray(overlay_vao_);
    gl_.glDrawArrays(GL_TRIANGLES, static_cast<GLint>(begin), static_cast<GLsizei>(end - begin));
    gl_.glDisable(GL_BLEND);
  }

  void clear_and_scissor(bool scissor, int scene_rows) {
    gl_.glDisable(GL_SCISSOR_TEST);
    gl_.glDepthMask(GL_TRUE);
    gl_.glClearColor(0, 0, 0, 1);
    gl_.glClearDepth(1.0);
    gl_.glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    if (scissor) {
      gl_.glEnable(GL_SCISSOR_TEST);
      gl_.glScissor(0, height_ - scene_rows, width_, scene_rows);
    }
  }

  /// The mesh program's uniforms and the frame's vertices and indices.
  void upload_mesh(const DrawList& list, const Eigen::Matrix4f& view_projection) {
    const auto& light = list.lighting;
    gl_.glUseProgram(mesh_program_);
    gl_.glUniformMatrix4fv(uniform(gl_, mesh_program_, "u_view_projection"), 1, GL_FALSE,
                           view_projection.data());
    set3(gl_, mesh_program_, "u_camera_position", list.camera_position);
    set3(gl_, mesh_program_, "u_sun_direction", light.sun_direction);
    set3(gl_, mesh_program_, "u_sun_colour", light.sun_colour);
    set3(gl_, mesh_program_, "u_sky_ambient", light.sky_ambient);
    set3(gl_, mesh_program_, "u_ground_ambient", light.ground_ambient);
    // The haze colour in linear light (sRGB decoded with gamma 2.2, as the shader does).
    set3(gl_, mesh_program_, "u_haze_colour",
         light.horizon_colour.unaryExpr([](float c) { return std::pow(c, 2.2f); }));
    gl_.glUniform1f(uniform(gl_, mesh_program_, "u_fog_start"), light.fog_start);
    gl_.glUniform1f(uniform(gl_, mesh_program_, "u_fog_distance"), light.fog_distance);
    gl_.glBindVertexArray(mesh_vao_);
    gl_.glBindBuffer(GL_ARRAY_BUFFER, mesh_vbo_);
    gl_.glBufferData(GL_ARRAY_BUFFER,
                     static_cast<GLsizeiptr>(list.mesh.vertices.size() * sizeof(MeshVertex)),
                     list.mesh.vertices.data(), GL_STREAM_DRAW);
    gl_.glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, mesh_ebo_);
    gl_.glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                     static_cast<GLsizeiptr>(list.mesh.indices.size() * sizeof(std::uint32_t)),
                     list.mesh.indices.data(), GL_STREAM_DRAW);
  }

  /// Triangles [begin, end) of the uploaded mesh, depth-tested; closed solids (`cull`)
  /// without their back faces: hidden behind their own front faces, they would only cost
  /// rasterisation (about a third of the arch frame's draw at 4x MSAA, bench/render).
  void draw_range(std::size_t begin, std::size_t end, bool cull) {
    if (end <= begin) return;
    gl_.glUseProgram(mesh_program_);
    gl_.glBindVertexArray(mesh_vao_);
    gl_.glEnable(GL_DEPTH_TEST);
    gl_.glDepthFunc(GL_LESS);
    gl_.glDepthMask(GL_TRUE);
    if (cull) {
      gl_.glEnable(GL_CULL_FACE);
      gl_.glFrontFace(GL_CCW);
      gl_.glCullFace(GL_BACK);
    }
    gl_.glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(end - begin), GL_UNSIGNED_INT,
                       reinterpret_cast<const void*>(begin * sizeof(std::uint32_t)));
    if (cull) gl_.glDisable(GL_CULL_FACE);
  }

  /// Sky: a full-screen triangle at the far plane (depth 1), drawn after the geometry
  /// where the depth buffer is still clear, so llvmpipe's early depth test skips its
  /// shader under the water and the bridge (most of a wide shot). The samples it covers
  /// get the colour they got when it was drawn first, behind everything.
  void draw_sky(const DrawList& list, const Eigen::Matrix4f& view_projection) {
    const auto& light = list.lighting;
    gl_.glEnable(GL_DEPTH_TEST);
    gl_.glDepthFunc(GL_LEQUAL);
    gl_.glDepthMask(GL_FALSE);
    gl_.glUseProgram(sky_program_);
    const Eigen::Matrix4f inverse = view_projection.inverse();
    gl_.glUniformMatrix4fv(uniform(gl_, sky_program_, "u_inverse_view_projection"), 1, GL_FALSE,
                           inverse.data());
    set3(gl_, sky_program_, "u_zenith_colour", light.zenith_colour);
    set3(gl_, sky_program_, "u_horizon_colour", light.horizon_colour);
    set3(gl_, sky_program_, "u_sun_direction", light.sun_direction);
    gl_.glBindVertexArray(sky_vao_);
    gl_.glDrawArrays(GL_TRIANGLES, 0, 3);
  }

  /// Everything the background picture depends on: the camera, the light, the scissor,
  /// the background's own triangles and vertices, and the kept overlay vertices
  /// [kept_begin, kept_end) (FNV-1a, 64 bits, over their bytes).
  static std::uint64_t background_key(const DrawList& list, const Eigen::Matrix4f& vp,
                                      std::size_t background, std::size_t kept_begin,
                                      std::size_t kept_end) {
    std::uint64_t h = 14695981039346656037ull;
    auto add = [&h](const void* data, std::size_t bytes) {
      const auto* p = static_cast<const unsigned char*>(data);
      for (std::size_t k = 0; k < bytes; ++k) h = (h ^ p[k]) * 1099511628211ull;
    };
    add(vp.data(), sizeof(float) * 16);
    add(list.camera_position.data(), sizeof(float) * 3);
    const auto& l = list.lighting;
    for (const auto* v : {&l.sun_direction, &l.sun_colour, &l.sky_ambient, &l.ground_ambient,
                          &l.zenith_colour, &l.horizon_colour})
      add(v->data(), sizeof(float) * 3);
    add(&l.fog_start, sizeof(float));
    add(&l.fog_distance, sizeof(float));
    add(&list.scene_rows, sizeof(int));
    std::uint32_t last = 0;
    for (std::size_t k = 0; k < background; ++k) last = std::max(last, list.mesh.indices[k]);
    add(list.mesh.indices.data(), background * sizeof(std::uint32_t));
    add(list.mesh.vertices.data(),
        std::min<std::size_t>(last + 1, list.mesh.vertices.size()) * sizeof(MeshVertex));
    const std::uint64_t kept = kept_end - kept_begin;
    add(&kept, sizeof kept);
    add(list.overlay.data() + kept_begin, kept * sizeof(OverlayVertex));
    return h;
  }

  void create_background_framebuffer() {
    gl_.glGenFramebuffers(1, &background_fbo_);
    gl_.glGenRenderbuffers(1, &background_colour_);
    gl_.glGenRenderbuffers(1, &background_depth_);
    allocate_at_draw_samples(background_colour_, GL_RGBA8);
    allocate_at_draw_samples(background_depth_, GL_DEPTH_COMPONENT24);
    gl_.glBindFramebuffer(GL_FRAMEBUFFER, background_fbo_);
    gl_.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                  background_colour_);
    gl_.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                  background_depth_);
    check_framebuffer(gl_, "background");
  }

  Image read_back() override {
    context_.make_current();
    gl_.glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
    gl_.glPixelStorei(GL_PACK_ALIGNMENT, 1);
    Image image(width_, height_);
    gl_.glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
    // OpenGL rows run bottom to top; images top to bottom.
    const std::size_t row = static_cast<std::size_t>(width_) * 4;
    std::vector<std::uint8_t> scratch(row);
    for (int y = 0; y < height_ / 2; ++y) {
      std::uint8_t* a = image.pixel(0, y);
      std::uint8_t* b = image.pixel(0, height_ - 1 - y);
      std::memcpy(scratch.data(), a, row);
      std::memcpy(a, b, row);
      std::memcpy(b, scratch.data(), row);
    }
    context_.release();
    for (std::size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 255;
    return image;
  }

 private:
  /// Storage for a renderbuffer drawn into: multisampled at the engine's sample count (the
  /// draw and kept-background buffers must match it to be blitted into each other).
  void allocate_at_draw_samples(GLuint rb, GLenum format) {
    gl_.glBindRenderbuffer(GL_RENDERBUFFER, rb);
    if (samples_ > 1)
      gl_.glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, format, width_, height_);
    else
      gl_.glRenderbufferStorage(GL_RENDERBUFFER, format, width_, height_);
  }

  void create_framebuffers() {
    gl_.glGenFramebuffers(1, &resolve_fbo_);
    gl_.glGenRenderbuffers(1, &resolve_colour_);
    gl_.glBindRenderbuffer(GL_RENDERBUFFER, resolve_colour_);
    gl_.glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width_, height_);
    gl_.glGenRenderbuffers(1, &ms_depth_);
    allocate_at_draw_samples(ms_depth_, GL_DEPTH_COMPONENT24);
    gl_.glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
    gl_.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                  resolve_colour_);
    if (samples_ > 1) {
      check_framebuffer(gl_, "resolve");
      gl_.glGenFramebuffers(1, &ms_fbo_);
      gl_.glGenRenderbuffers(1, &ms_colour_);
      allocate_at_draw_samples(ms_colour_, GL_RGBA8);
      gl_.glBindFramebuffer(GL_FRAMEBUFFER, ms_fbo_);
      gl_.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                    ms_colour_);
      gl_.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                    ms_depth_);
      check_framebuffer(gl_, "multisample");
    } else {
      gl_.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                    ms_depth_);
      check_framebuffer(gl_, "single-sample");
    }
  }

  void create_buffers() {
    gl_.glGenVertexArrays(1, &mesh_vao_);
    gl_.glBindVertexArray(mesh_vao_);
    gl_.glGenBuffers(1, &mesh_vbo_);
    gl_.glGenBuffers(1, &mesh_ebo_);
    gl_.glBindBuffer(GL_ARRAY_BUFFER, mesh_vbo_);
    gl_.glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, mesh_ebo_);
    const auto stride = static_cast<GLsizei>(sizeof(MeshVertex));
    gl_.glEnableVertexAttribArray(0);
    gl_.glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride,
                              reinterpret_cast<const void*>(offsetof(MeshVertex, position)));
    gl_.glEnableVertexAttribArray(1);
    gl_.glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                              reinterpret_cast<const void*>(offsetof(MeshVertex, normal)));
    gl_.glEnableVertexAttribArray(2);
    gl_.glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, stride,
                              reinterpret_cast<const void*>(offsetof(MeshVertex, colour)));

    gl_.glGenVertexArrays(1, &sky_vao_);  // the sky triangle is generated from gl_VertexID

    gl_.glGenVertexArrays(1, &overlay_vao_);
    gl_.glBindVertexArray(overlay_vao_);
    gl_.glGenBuffers(1, &overlay_vbo_);
    gl_.glBindBuffer(GL_ARRAY_BUFFER, overlay_vbo_);
    const auto ostride = static_cast<GLsizei>(sizeof(OverlayVertex));
    gl_.glEnableVertexAttribArray(0);
    gl_.glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, ostride,
                              reinterpret_cast<const void*>(offsetof(OverlayVertex, x)));
    gl_.glEnableVertexAttribArray(1);
    gl_.glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, ostride,
                              reinterpret_cast<const void*>(offsetof(OverlayVertex, u)));
    gl_.glEnableVertexAttribArray(2);
    gl_.glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, ostride,
                              reinterpret_cast<const void*>(offsetof(OverlayVertex, colour)));
    gl_.glBindVertexArray(0);
  }

  int width_, height_;
  int samples_ = 1;
  GlContext context_;
  const GlApi& gl_;
  GLuint mesh_program_ = 0, sky_program_ = 0, overlay_program_ = 0;
  GLuint ms_fbo_ = 0, ms_colour_ = 0, ms_depth_ = 0, resolve_fbo_ = 0, resolve_colour_ = 0;
  GLuint mesh_vao_ = 0, mesh_vbo_ = 0, mesh_ebo_ = 0, sky_vao_ = 0, overlay_vao_ = 0,
         overlay_vbo_ = 0;
  GLuint glyph_texture_ = 0;
  GLuint background_fbo_ = 0, background_colour_ = 0, background_depth_ = 0;
  std::uint64_t background_key_ = 0;
};

}  // namespace

std::unique_ptr<Engine> make_osmesa_engine(const EngineOptions& options) {
  return std::make_unique<OsmesaEngine>(options);
}

void require_osmesa() { osmesa_api(); }

}  // namespace vbi::render
