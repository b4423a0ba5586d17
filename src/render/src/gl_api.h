#pragma once
// Private: the OSMesa and OpenGL entry points vbi calls, resolved at run time.
//
// vbi does not link libOSMesa: Mesa's off-screen driver brings libLLVM, z3 and ICU, and
// relocating them cost every `vbi` process 80-125 ms before main, whether it drew a
// frame or not. The library is opened with dlopen the first time a context is made,
// the five OSMesa functions are looked up with dlsym, and the GL functions through
// OSMesaGetProcAddress (Mesa hands out its dispatch stubs for every GL entry point).
// The headers are used for the types only: decltype(&::glClear) is the pointer type of
// a function that is declared, never linked.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
// osmesa.h brings GL/gl.h; the 3.3 core entry points come from glext.h.
#include <GL/glext.h>

namespace vbi::render {

// Every GL function the OSMesa engine uses; add a name here before calling it.
#define VBI_GL_FUNCTIONS(X)           \
  X(glActiveTexture)                  \
  X(glAttachShader)                   \
  X(glBindBuffer)                     \
  X(glBindFramebuffer)                \
  X(glBindRenderbuffer)               \
  X(glBindTexture)                    \
  X(glBindVertexArray)                \
  X(glBlendFuncSeparate)              \
  X(glBlitFramebuffer)                \
  X(glBufferData)                     \
  X(glCheckFramebufferStatus)         \
  X(glClear)                          \
  X(glClearColor)                     \
  X(glClearDepth)                     \
  X(glCompileShader)                  \
  X(glCreateProgram)                  \
  X(glCreateShader)                   \
  X(glCullFace)                       \
  X(glDeleteBuffers)                  \
  X(glDeleteFramebuffers)             \
  X(glDeleteProgram)                  \
  X(glDeleteRenderbuffers)            \
  X(glDeleteShader)                   \
  X(glDeleteTextures)                 \
  X(glDeleteVertexArrays)             \
  X(glDepthFunc)                      \
  X(glDepthMask)                      \
  X(glDisable)                        \
  X(glDrawArrays)                     \
  X(glDrawElements)                   \
  X(glEnable)                         \
  X(glEnableVertexAttribArray)        \
  X(glFinish)                         \
  X(glFlush)                          \
  X(glFramebufferRenderbuffer)        \
  X(glFrontFace)                      \
  X(glGenBuffers)                     \
  X(glGenFramebuffers)                \
  X(glGenRenderbuffers)               \
  X(glGenTextures)                    \
  X(glGenVertexArrays)                \
  X(glGetError)                       \
  X(glGetIntegerv)                    \
  X(glGetProgramInfoLog)              \
  X(glGetProgramiv)                   \
  X(glGetShaderInfoLog)               \
  X(glGetShaderiv)                    \
  X(glGetUniformLocation)             \
  X(glLinkProgram)                    \
  X(glPixelStorei)                    \
  X(glReadPixels)                     \
  X(glRenderbufferStorage)            \
  X(glRenderbufferStorageMultisample) \
  X(glScissor)                        \
  X(glShaderSource)                   \
  X(glTexImage2D)                     \
  X(glTexParameteri)                  \
  X(glUniform1f)                      \
  X(glUniform1i)                      \
  X(glUniform2f)                      \
  X(glUniform3f)                      \
  X(glUniformMatrix4fv)               \
  X(glUseProgram)                     \
  X(glVertexAttribPointer)            \
  X(glViewport)

/// The GL functions, called as gl.glClear(...); valid while a context is current.
struct GlApi {
#define VBI_GL_POINTER(name) decltype(&::name) name = nullptr;
  VBI_GL_FUNCTIONS(VBI_GL_POINTER)
#undef VBI_GL_POINTER
};

/// The OSMesa functions and the GL table, from one dlopen of the library.
struct OsmesaApi {
  decltype(&::OSMesaCreateContextAttribs) create_context_attribs = nullptr;
  decltype(&::OSMesaMakeCurrent) make_current = nullptr;
  decltype(&::OSMesaGetCurrentContext) get_current_context = nullptr;
  decltype(&::OSMesaDestroyContext) destroy_context = nullptr;
  decltype(&::OSMesaGetProcAddress) get_proc_address = nullptr;
  GlApi gl;
};

/// Loads libOSMesa.so.8 on the first call (thread-safe) and returns its entry points.
/// Throws vbi::Error naming the Debian package (libosmesa6) when it cannot be loaded or
/// lacks a function; later calls throw the same error.
const OsmesaApi& osmesa_api();

}  // namespace vbi::render
