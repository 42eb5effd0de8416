#include "studies/output_files.hpp"

#include "core/scene_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace pb {

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), tmp_path_(path_ + ".tmp") {
    file_ = std::fopen(tmp_path_.c_str(), "wb");
    if (!file_)
        throw std::runtime_error("cannot write " + tmp_path_ + ": " + std::strerror(errno));
}

AtomicFile::~AtomicFile() {
    if (file_) {
        std::fclose(file_);
        std::remove(tmp_path_.c_str());
    }
}

void AtomicFile::write(const std::string& text) { std::fwrite(text.data(), 1, text.size(), file_); }

long AtomicFile::flushed_size() {
    std::fflush(file_);
    return std::ftell(file_);
}

void AtomicFile::commit() {
    const bool failed = std::ferror(file_) != 0;
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    if (failed || !closed) {
        std::remove(tmp_path_.c_str());
        throw std::runtime_error("error writing " + path_);
    }
    if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0)
        throw std::runtime_error("cannot rename " + tmp_path_ + " to " + path_ + ": " + std::strerror(errno));
}

void write_file_atomic(const std::string& path, const std::string& text) {
    AtomicFile f(path);
    f.write(text);
    f.commit();
}

std::optional<std::string> read_text_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

JsonObject& JsonObject::raw(const std::string& key, const std::string& json_value) {
    fields_.emplace_back(key, json_value);
    return *this;
}

std::string JsonObject::str() const {
    std::string out = "{\n";
    for (std::size_t k = 0; k < fields_.size(); ++k) {
        // nested objects are indented one level more
        std::string value;
        for (char c : fields_[k].second) {
            value += c;
            if (c == '\n') value += "  ";
        }
        out += "  " + json_string(fields_[k].first) + ": " + value;
        out += k + 1 < fields_.size() ? ",\n" : "\n";
    }
    return out + "}";
}

}  // namespace pb
