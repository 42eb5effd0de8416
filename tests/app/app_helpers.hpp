// Running the real particlebox binary from tests: exit code, stdout, stderr.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <chrono>
#include <csignal>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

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

// Runs `particlebox ARGS --out OUT --checkpoint-every EVERY` and sends it
// SIGINT as soon as its first periodic checkpoint appears: the signal falls
// mid-run whatever the machine's speed (a fixed sleep raced fast machines).
// EVERY should be a small part of the run. Returns the exit code (130 when
// interrupted; 0 means the run ended before the signal). Stderr goes to ERR.
inline int interrupt_after_first_checkpoint(const std::string& args, const std::filesystem::path& out,
                                            double every, const std::filesystem::path& err) {
    const std::string cmd = "exec " + binary() + " " + args + " --out " + out.string() +
                            " --checkpoint-every " + std::to_string(every) + " >/dev/null 2>" + err.string() +
                            " </dev/null";
    const pid_t pid = ::fork();
    if (pid < 0) return -1;
    if (pid == 0) {
        ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
        ::_exit(127);
    }
    const auto checkpoint = out / "checkpoint.txt";
    const auto t0 = std::chrono::steady_clock::now();
    while (!std::filesystem::exists(checkpoint) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    ::kill(pid, SIGINT);
    int status = 0;
    if (::waitpid(pid, &status, 0) != pid) return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline int count_lines(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

}  // namespace pbtest
