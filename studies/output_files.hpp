// Files a run writes: each is written to "<path>.tmp" and renamed into place
// when complete, so no reader ever sees a half-written file.
#pragma once

#include "core/format.hpp"

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

namespace pb {

// A text file written atomically: lines go to path.tmp; commit() renames it.
// Destroyed without commit(), the temporary file is removed.
class AtomicFile {
public:
    explicit AtomicFile(std::string path);
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    std::FILE* handle() { return file_; }
    void write(const std::string& text);
    // Bytes written so far, all of them flushed to the temporary file.
    long flushed_size();
    void commit();  // throws std::runtime_error on an I/O error
    const std::string& path() const { return path_; }

private:
    std::string path_, tmp_path_;
    std::FILE* file_ = nullptr;
};

// Writes the whole text atomically.
void write_file_atomic(const std::string& path, const std::string& text);

// The whole file, or nothing if it cannot be read.
std::optional<std::string> read_text_file(const std::string& path);

// Minimal JSON building (numbers and strings: core/format.hpp).
class JsonObject {
public:
    JsonObject& add(const std::string& key, double v) { return raw(key, json_number(v)); }
    JsonObject& add(const std::string& key, std::optional<double> v) { return raw(key, json_number(v)); }
    JsonObject& add(const std::string& key, long long v) { return raw(key, std::to_string(v)); }
    JsonObject& add(const std::string& key, int v) { return raw(key, std::to_string(v)); }
    JsonObject& add(const std::string& key, bool v) { return raw(key, v ? "true" : "false"); }
    JsonObject& add(const std::string& key, const std::string& v) { return raw(key, json_string(v)); }
    JsonObject& add(const std::string& key, const char* v) { return raw(key, json_string(v)); }
    JsonObject& raw(const std::string& key, const std::string& json_value);
    std::string str() const;  // pretty-printed, two-space indent

private:
    std::vector<std::pair<std::string, std::string>> fields_;
};

}  // namespace pb
