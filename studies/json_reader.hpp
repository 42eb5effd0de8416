// Enough JSON to read back what the studies write: sweep.json and a run's
// summary.json.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace pb::studies {

struct Json {
    enum Type { Null, Bool, Number, String, Array, Object } type = Null;
    bool b = false;
    double num = 0.0;
    std::string str;
    std::vector<Json> arr;
    std::vector<std::pair<std::string, Json>> obj;

    const Json* find(const std::string& key) const;  // nullptr if absent (or not an object)
};

// Throws std::runtime_error naming `source` and the byte on malformed text.
Json parse_json(const std::string& text, const std::string& source);

}  // namespace pb::studies
