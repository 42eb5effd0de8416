#include "gl_loader.hpp"

#include <stdexcept>
#include <string>

namespace pb::render {

void GlFunctions::load(GetProcFn get_proc) {
    if (!get_proc) throw std::runtime_error("GL loader: no get_proc function given");
    std::string missing;
#define PB_GL_LOAD(type, name)                                      \
    name = reinterpret_cast<type>(get_proc("gl" #name));            \
    if (!name) missing += (missing.empty() ? "gl" : ", gl") + std::string(#name);
    PB_GL_FUNCTION_LIST(PB_GL_LOAD)
#undef PB_GL_LOAD
    if (!missing.empty()) {
        *this = GlFunctions{};
        throw std::runtime_error("GL loader: the current context lacks " + missing +
                                 " (an OpenGL 3.3 core context is needed)");
    }
}

std::string gl_description(const GlFunctions& gl) {
    auto str = [&](GLenum e) {
        const GLubyte* s = gl.GetString(e);
        return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
    };
    return "OpenGL " + str(GL_VERSION) + " (" + str(GL_RENDERER) + ")";
}

namespace {

// A shader's or program's status flag; false: its info log, the object deleted.
template <class GetIv, class GetLog, class Delete>
bool succeeded(GLuint object, GLenum status, GetIv get_iv, GetLog get_log, Delete destroy, std::string& log) {
    GLint ok = 0;
    get_iv(object, status, &ok);
    if (ok) return true;
    char text[2048] = {};
    get_log(object, sizeof text, nullptr, text);
    destroy(object);
    log = text;
    return false;
}

GLuint compile(const GlFunctions& gl, GLenum kind, const char* src, const char* what) {
    const GLuint shader = gl.CreateShader(kind);
    gl.ShaderSource(shader, 1, &src, nullptr);
    gl.CompileShader(shader);
    std::string log;
    if (!succeeded(shader, GL_COMPILE_STATUS, gl.GetShaderiv, gl.GetShaderInfoLog, gl.DeleteShader, log))
        throw std::runtime_error(std::string(what) +
                                 (kind == GL_VERTEX_SHADER ? ": vertex" : ": fragment") +
                                 " shader does not compile: " + log);
    return shader;
}

}  // namespace

InstancedQuad make_instanced_quad(const GlFunctions& gl, const int* attribute_sizes, int attributes) {
    InstancedQuad q;
    gl.GenVertexArrays(1, &q.vao);
    gl.BindVertexArray(q.vao);
    const float corners[] = {-1, -1, 1, -1, -1, 1, 1, 1};
    gl.GenBuffers(1, &q.quad_vbo);
    gl.BindBuffer(GL_ARRAY_BUFFER, q.quad_vbo);
    gl.BufferData(GL_ARRAY_BUFFER, sizeof corners, corners, GL_STATIC_DRAW);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
    gl.GenBuffers(1, &q.instance_vbo);
    gl.BindBuffer(GL_ARRAY_BUFFER, q.instance_vbo);
    int floats = 0;
    for (int a = 0; a < attributes; ++a) floats += attribute_sizes[a];
    const GLsizei stride = floats * sizeof(float);
    std::size_t offset = 0;
    for (int a = 0; a < attributes; ++a) {
        gl.EnableVertexAttribArray(1 + a);
        gl.VertexAttribPointer(1 + a, attribute_sizes[a], GL_FLOAT, GL_FALSE, stride,
                               reinterpret_cast<const void*>(offset * sizeof(float)));
        gl.VertexAttribDivisor(1 + a, 1);
        offset += attribute_sizes[a];
    }
    return q;
}

GLuint build_program(const GlFunctions& gl, const char* vertex_src,
                     const char* fragment_src, const char* what) {
    const GLuint vs = compile(gl, GL_VERTEX_SHADER, vertex_src, what);
    GLuint fs = 0;
    try {
        fs = compile(gl, GL_FRAGMENT_SHADER, fragment_src, what);
    } catch (...) {
        gl.DeleteShader(vs);
        throw;
    }
    const GLuint program = gl.CreateProgram();
    gl.AttachShader(program, vs);
    gl.AttachShader(program, fs);
    gl.LinkProgram(program);
    gl.DetachShader(program, vs);
    gl.DetachShader(program, fs);
    gl.DeleteShader(vs);
    gl.DeleteShader(fs);
    std::string log;
    if (!succeeded(program, GL_LINK_STATUS, gl.GetProgramiv, gl.GetProgramInfoLog, gl.DeleteProgram, log))
        throw std::runtime_error(std::string(what) + ": program does not link: " + log);
    return program;
}

}  // namespace pb::render
