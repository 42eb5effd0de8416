// A small OpenGL 3.3 core loader: a struct of the function pointers render/
// uses, filled from the get_proc of whatever context is current
// (OSMesaGetProcAddress off-screen, SDL_GL_GetProcAddress in the window).
// No libGL symbol is looked up, so the same code runs under either context.
//
// Pitfall: pointers belong to the context they were loaded from. Load once per
// context, after making it current; with Mesa the pointers are in practice the
// same for every context of a process, but do not rely on it.
#pragma once

#include <GL/glcorearb.h>

#include <string>

namespace pb::render {

using GetProcFn = void* (*)(const char* name);

// X(type, name): the member `name` holds gl<name>.
#define PB_GL_FUNCTION_LIST(X)                                   \
    X(PFNGLGETERRORPROC, GetError)                               \
    X(PFNGLGETSTRINGPROC, GetString)                             \
    X(PFNGLGETINTEGERVPROC, GetIntegerv)                         \
    X(PFNGLFINISHPROC, Finish)                                   \
    X(PFNGLFLUSHPROC, Flush)                                     \
    X(PFNGLVIEWPORTPROC, Viewport)                               \
    X(PFNGLSCISSORPROC, Scissor)                                 \
    X(PFNGLCLEARPROC, Clear)                                     \
    X(PFNGLCLEARCOLORPROC, ClearColor)                           \
    X(PFNGLENABLEPROC, Enable)                                   \
    X(PFNGLDISABLEPROC, Disable)                                 \
    X(PFNGLBLENDFUNCSEPARATEPROC, BlendFuncSeparate)             \
    X(PFNGLBLENDEQUATIONPROC, BlendEquation)                     \
    X(PFNGLPIXELSTOREIPROC, PixelStorei)                         \
    X(PFNGLREADPIXELSPROC, ReadPixels)                           \
    X(PFNGLGENTEXTURESPROC, GenTextures)                         \
    X(PFNGLDELETETEXTURESPROC, DeleteTextures)                   \
    X(PFNGLBINDTEXTUREPROC, BindTexture)                         \
    X(PFNGLACTIVETEXTUREPROC, ActiveTexture)                     \
    X(PFNGLTEXIMAGE2DPROC, TexImage2D)                           \
    X(PFNGLTEXPARAMETERIPROC, TexParameteri)                     \
    X(PFNGLCREATESHADERPROC, CreateShader)                       \
    X(PFNGLSHADERSOURCEPROC, ShaderSource)                       \
    X(PFNGLCOMPILESHADERPROC, CompileShader)                     \
    X(PFNGLGETSHADERIVPROC, GetShaderiv)                         \
    X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)               \
    X(PFNGLDELETESHADERPROC, DeleteShader)                       \
    X(PFNGLCREATEPROGRAMPROC, CreateProgram)                     \
    X(PFNGLATTACHSHADERPROC, AttachShader)                       \
    X(PFNGLDETACHSHADERPROC, DetachShader)                       \
    X(PFNGLLINKPROGRAMPROC, LinkProgram)                         \
    X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                       \
    X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)             \
    X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                     \
    X(PFNGLUSEPROGRAMPROC, UseProgram)                           \
    X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)           \
    X(PFNGLUNIFORM1IPROC, Uniform1i)                             \
    X(PFNGLUNIFORM1FPROC, Uniform1f)                             \
    X(PFNGLUNIFORM2FPROC, Uniform2f)                             \
    X(PFNGLUNIFORM3FPROC, Uniform3f)                             \
    X(PFNGLUNIFORM4FPROC, Uniform4f)                             \
    X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)               \
    X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                 \
    X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)           \
    X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                 \
    X(PFNGLGENBUFFERSPROC, GenBuffers)                           \
    X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                     \
    X(PFNGLBINDBUFFERPROC, BindBuffer)                           \
    X(PFNGLBUFFERDATAPROC, BufferData)                           \
    X(PFNGLBUFFERSUBDATAPROC, BufferSubData)                     \
    X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)         \
    X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray) \
    X(PFNGLDISABLEVERTEXATTRIBARRAYPROC, DisableVertexAttribArray) \
    X(PFNGLVERTEXATTRIBDIVISORPROC, VertexAttribDivisor)         \
    X(PFNGLDRAWARRAYSPROC, DrawArrays)                           \
    X(PFNGLDRAWARRAYSINSTANCEDPROC, DrawArraysInstanced)         \
    X(PFNGLDRAWELEMENTSPROC, DrawElements)                       \
    X(PFNGLDRAWELEMENTSBASEVERTEXPROC, DrawElementsBaseVertex)

struct GlFunctions {
#define PB_GL_DECLARE(type, name) type name = nullptr;
    PB_GL_FUNCTION_LIST(PB_GL_DECLARE)
#undef PB_GL_DECLARE

    // Fills every pointer from get_proc("gl<name>"). Throws std::runtime_error
    // naming the functions the context does not provide. Call with the
    // context current.
    void load(GetProcFn get_proc);
    bool loaded() const { return Clear != nullptr; }
};

// GL_VERSION and GL_RENDERER of the current context, for messages and logs.
std::string gl_description(const GlFunctions& gl);

// Compiles and links a vertex + fragment program. Throws std::runtime_error
// with the compiler log and `what` (the program's purpose) on failure.
// The vertex layout of instanced quads: a static corner strip (-1..1) as
// attribute 0, then a per-instance float stream split into attributes 1, 2,
// ... of the given sizes. Creates and binds the VAO and both buffers, leaving
// the instance buffer bound; the caller unbinds the VAO.
struct InstancedQuad {
    GLuint vao = 0, quad_vbo = 0, instance_vbo = 0;
};
InstancedQuad make_instanced_quad(const GlFunctions& gl, const int* attribute_sizes, int attributes);

GLuint build_program(const GlFunctions& gl, const char* vertex_src,
                     const char* fragment_src, const char* what);

}  // namespace pb::render
