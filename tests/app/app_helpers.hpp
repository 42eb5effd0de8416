// Running the real particlebox binary from tests: exit code, stdout, stderr.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace pbtest {

struct CommandResult {
    int exit_code = -1;
    std::string out, err;
};

inline std::string binary() {
    const char* bin = std::getenv("PARTICLEBOX_BIN");
    return bin ? bin : "particlebox";
}

inline std::string read_text(const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

// A fresh, empty scratch directory for one test.
inline std::filesystem::path scratch_dir(const std::string& name) {
    auto dir = std::filesystem::temp_directory_path() / ("pbtest_" + std::to_string(::getpid()) + "_" + name);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

// Runs `particlebox ARGS` (ARGS already shell-quoted as needed).
inline CommandResult run_particlebox(const std::string& args, const std::string& name = "cmd") {
    const auto dir = scratch_dir("io_" + name);
    const auto out = dir / "stdout", err = dir / "stderr";
    const std::string cmd = binary() + " " + args + " >" + out.string() + " 2>" + err.string() + " </dev/null";
    const int status = std::system(cmd.c_str());
    CommandResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = read_text(out);
    r.err = read_text(err);
    std::filesystem::remove_all(dir);
    return r;
}

inline int count_lines(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

}  // namespace pbtest
