#include "studies/sweep.hpp"

#include "studies/json_reader.hpp"
#include "studies/output_files.hpp"

#include "core/format.hpp"
#include "core/scene_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace pb::studies {

namespace fs = std::filesystem;

std::vector<std::string> Axis::keys() const {
    std::vector<std::string> out;
    std::size_t b = 0;
    for (std::size_t e; (e = key.find('+', b)) != std::string::npos; b = e + 1) out.push_back(key.substr(b, e - b));
    out.push_back(key.substr(b));
    return out;
}

namespace {

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t");
    if (b == std::string::npos) return "";
    return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

}  // namespace

bool number_from_text(const std::string& s, double& v) {
    if (s.empty()) return false;
    char* end = nullptr;
    v = std::strtod(s.c_str(), &end);
    return end == s.c_str() + s.size() && std::isfinite(v);
}

namespace {

bool is_integer_text(const std::string& s) {
    std::size_t i = (s[0] == '-' || s[0] == '+') ? 1 : 0;
    if (i >= s.size()) return false;
    for (; i < s.size(); ++i)
        if (s[i] < '0' || s[i] > '9') return false;
    return true;
}

}  // namespace

// Commas at bracket depth 0 separate values ("forces.gravity=[0,0],[0,-0.00981]").
std::vector<std::string> split_values(const std::string& s) {
    std::vector<std::string> out;
    std::string cur;
    int depth = 0;
    char quote = 0;
    for (char c : s) {
        if (quote) {
            if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
            quote = c;
        } else if (c == '[' || c == '{') {
            ++depth;
        } else if (c == ']' || c == '}') {
            --depth;
        } else if (c == ',' && depth == 0) {
            out.push_back(trim(cur));
            cur.clear();
            continue;
        }
        cur += c;
    }
    out.push_back(trim(cur));
    return out;
}

Axis parse_axis(const std::string& spec) {
    const auto eq = spec.find('=');
    const std::string where = "--vary " + spec;
    if (eq == std::string::npos)
        throw SceneError(where + ": expected KEY=V1,V2,... or KEY=START:STOP:STEP (no '=')");
    Axis a;
    a.key = trim(spec.substr(0, eq));
    const std::string rhs = trim(spec.substr(eq + 1));
    if (a.key.empty()) throw SceneError(where + ": the key before '=' is empty");
    std::string linked;
    for (auto k : a.keys()) {
        k = trim(k);
        if (k.empty()) throw SceneError(where + ": an empty key in '" + a.key + "' (linked keys are KEY1+KEY2=...)");
        if (k == "particles.seed")
            throw SceneError(where + ": the sweep sets particles.seed itself (1..K with --seeds K)");
        if (("+" + linked + "+").find("+" + k + "+") != std::string::npos)
            throw SceneError(where + ": " + k + " is linked twice");
        linked += (linked.empty() ? "" : "+") + k;
    }
    a.key = linked;
    if (rhs.empty()) throw SceneError(where + ": " + a.key + " has an empty list of values");

    // a range START:STOP:STEP (all numbers, nothing bracketed)
    if (rhs.find(':') != std::string::npos && rhs.find_first_of("[{\"',") == std::string::npos) {
        std::vector<std::string> parts;
        std::stringstream ss(rhs);
        for (std::string p; std::getline(ss, p, ':');) parts.push_back(trim(p));
        if (rhs.back() == ':') parts.push_back("");
        double start = 0, stop = 0, step = 0;
        if (parts.size() != 3 || !number_from_text(parts[0], start) || !number_from_text(parts[1], stop) ||
            !number_from_text(parts[2], step))
            throw SceneError(where + ": a range is START:STOP:STEP with three numbers, e.g. " + a.key + "=5:35:5");
        if (!(step > 0))
            throw SceneError(where + ": the range's step must be > 0 (START:STOP:STEP, STOP included)");
        if (stop < start)
            throw SceneError(where + ": the range's stop " + parts[1] + " is below its start " + parts[0] +
                             " (START:STOP:STEP counts up, STOP included)");
        const double count = std::floor((stop - start) / step * (1 + 1e-12) + 1e-9) + 1;
        if (count > 100000) throw SceneError(where + ": the range has more than 100000 values");
        const bool ints = is_integer_text(parts[0]) && is_integer_text(parts[1]) && is_integer_text(parts[2]);
        for (long i = 0; i < long(count); ++i) {
            if (ints) {
                a.values.push_back(std::to_string(std::stoll(parts[0]) + i * std::stoll(parts[2])));
            } else {
                double v = start + double(i) * step;
                if (std::abs(v) < step * 1e-9) v = 0.0;
                a.values.push_back(format("%.12g", v));
            }
        }
        return a;
    }
    a.values = split_values(rhs);
    for (const auto& v : a.values)
        if (v.empty()) throw SceneError(where + ": " + a.key + " has an empty value in its list");
    return a;
}

namespace {

// The loader names "--set key=value" in its messages; a varied key is named
// as what the user typed.
std::string as_vary_message(std::string msg, const Sweep& sw) {
    for (const auto& a : sw.axes)
        for (const auto& key : a.keys())
            for (const auto& v : a.values) {
                const std::string set = "--set " + key + "=" + v + ":";
                if (msg.rfind(set, 0) == 0) return "--vary " + key + "=" + v + ":" + msg.substr(set.size());
            }
    return msg;
}

}  // namespace

std::size_t Sweep::combos() const {
    std::size_t n = 1;
    for (const auto& a : axes) n *= a.values.size();
    return n;
}
std::vector<std::string> Sweep::combo_values(std::size_t c) const {
    std::vector<std::string> v(axes.size());
    for (std::size_t k = axes.size(); k-- > 0;) {
        v[k] = axes[k].values[c % axes[k].values.size()];
        c /= axes[k].values.size();
    }
    return v;
}
std::vector<std::string> Sweep::combo_overrides(std::size_t c) const {
    std::vector<std::string> o = overrides;
    const auto v = combo_values(c);
    for (std::size_t k = 0; k < axes.size(); ++k)
        for (const auto& key : axes[k].keys()) o.push_back(key + "=" + v[k]);
    return o;
}
std::vector<RunSpec> Sweep::runs() const {
    const std::size_t n = combos();
    const int cw = std::max(2, int(std::to_string(n).size()));
    const int sw = std::max(2, int(std::to_string(seeds).size()));
    std::vector<RunSpec> out;
    for (std::size_t c = 0; c < n; ++c)
        for (int s = 1; s <= seeds; ++s)
            out.push_back({format("c%0*zu_s%0*d", cw, c + 1, sw, s), c, combo_values(c), s});
    return out;
}
std::vector<std::string> Sweep::run_overrides(const RunSpec& r) const {
    auto o = combo_overrides(r.combo);
    o.push_back("particles.seed=" + std::to_string(r.seed));
    return o;
}
std::string Sweep::combo_label(const std::vector<std::string>& v, std::size_t from) const {
    std::string s;
    for (std::size_t k = from; k < axes.size(); ++k) s += (k > from ? ", " : "") + axes[k].key + " = " + v[k];
    return s;
}

std::string Sweep::json() const {
    auto strings = [](const std::vector<std::string>& v) {
        std::string s = "[";
        for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + json_string(v[i]);
        return s + "]";
    };
    std::string vary = "[";
    for (std::size_t k = 0; k < axes.size(); ++k)
        vary += std::string(k ? ",\n" : "\n") + "  {\"key\": " + json_string(axes[k].key) +
                ", \"values\": " + strings(axes[k].values) + "}";
    vary += "\n]";
    std::string runs_json = "[";
    const auto rs = runs();
    for (std::size_t i = 0; i < rs.size(); ++i)
        runs_json += std::string(i ? ",\n" : "\n") + "  {\"id\": " + json_string(rs[i].id) +
                     ", \"values\": " + strings(rs[i].values) + ", \"seed\": " + std::to_string(rs[i].seed) +
                     "}";
    runs_json += "\n]";
    JsonObject o;
    o.add("particlebox_sweep", 1)
        .add("scene", scene)
        .add("scene_name", scene_name)
        .raw("overrides", strings(overrides))
        .raw("vary", vary)
        .add("seeds", seeds)
        .add("tau_threshold", tau_threshold)
        .raw("runs", runs_json);
    return o.str() + "\n";
}
Sweep sweep_from_json(const fs::path& path) {
    const auto text = read_text_file(path.string());
    if (!text) throw SceneError(path.string() + ": cannot read the sweep description (is this a sweep's --out directory?)");
    Json j;
    try {
        j = parse_json(*text, path.string());
    } catch (const std::exception& e) {
        throw SceneError(e.what());
    }
    auto bad = [&](const std::string& what) { return SceneError(path.string() + ": " + what); };
    Sweep s;
    const Json* scene = j.find("scene");
    const Json* name = j.find("scene_name");
    const Json* seeds = j.find("seeds");
    const Json* vary = j.find("vary");
    const Json* overrides = j.find("overrides");
    if (!scene || scene->type != Json::String || !seeds || seeds->type != Json::Number || !vary ||
        vary->type != Json::Array || !overrides || overrides->type != Json::Array)
        throw bad("not a sweep description: needs scene, seeds, vary and overrides");
    s.scene = scene->str;
    s.scene_name = name ? name->str : scene->str;
    s.seeds = int(seeds->num);
    for (const auto& o : overrides->arr) s.overrides.push_back(o.str);
    for (const auto& a : vary->arr) {
        const Json* key = a.find("key");
        const Json* values = a.find("values");
        if (!key || !values || values->type != Json::Array || values->arr.empty())
            throw bad("each vary entry needs a key and a list of values");
        Axis ax{key->str, {}};
        for (const auto& v : values->arr) ax.values.push_back(v.str);
        s.axes.push_back(std::move(ax));
    }
    if (const Json* t = j.find("tau_threshold"); t && t->type == Json::Number) s.tau_threshold = t->num;
    if (s.seeds < 1) throw bad("seeds must be >= 1");
    return s;
}

Sweep build_sweep(const SweepSpec& o) {
    if (o.scene.empty()) throw SceneError("sweep: SCENE is required (a .toml file or a built-in name), or --collect DIR");
    if (o.seeds < 1) throw SceneError(format("sweep --seeds %d: needs at least one seed", o.seeds));
    for (const auto& s : o.overrides)
        if (trim(s.substr(0, s.find('='))) == "particles.seed")
            throw SceneError("--set " + s + ": the sweep sets particles.seed itself (1..K with --seeds K)");
    Sweep sw;
    std::error_code ec;
    sw.scene = fs::is_regular_file(o.scene, ec) ? fs::absolute(o.scene).lexically_normal().string() : o.scene;
    sw.overrides = o.overrides;
    if (!o.tmax.empty()) sw.overrides.push_back("run.t_max=" + o.tmax);
    sw.seeds = o.seeds;
    for (const auto& v : o.vary) {
        Axis a = parse_axis(v);
        for (const auto& b : sw.axes)
            for (const auto& kb : b.keys())
                for (const auto& ka : a.keys())
                    if (ka == kb) throw SceneError("--vary " + v + ": " + ka + " is varied twice");
        sw.axes.push_back(std::move(a));
    }
    // every combination's scene, before anything runs (the scene without the
    // varied values need not be valid: e.g. drag that needs the varied density)
    for (std::size_t c = 0; c < sw.combos(); ++c) {
        auto ov = sw.combo_overrides(c);
        ov.push_back("particles.seed=1");
        try {
            const Scene s = load_scene(sw.scene, ov);
            if (c == 0) sw.scene_name = s.name, sw.tau_threshold = s.run.tau_threshold;
        } catch (const SceneError& e) {
            throw SceneError(as_vary_message(e.what(), sw));
        }
    }
    return sw;
}

namespace {

void make_dir(const fs::path& p) {
    std::error_code ec;
    fs::create_directories(p, ec);
    if (ec || !fs::is_directory(p))
        throw SceneError("--out " + p.string() + ": cannot create the directory (" + ec.message() + ")");
}

}  // namespace

// sweep.json: a new one is written; an existing one must describe the same sweep.
void claim_sweep_dir(const fs::path& dir, const Sweep& sw, bool allow_existing) {
    make_dir(dir);
    const std::string text = sw.json();
    const auto old = read_text_file((dir / "sweep.json").string());
    if (old && *old != text)
        throw SceneError((dir / "sweep.json").string() +
                         ": this directory holds another sweep (scene, --vary, --seeds, --set or --tmax differ); "
                         "choose another --out");
    if (old && !allow_existing)
        throw SceneError((dir / "sweep.json").string() +
                         ": this directory already holds this sweep; add --resume to continue it without redoing "
                         "finished runs, or choose another --out");
    make_dir(dir / "runs");
    if (!old) write_file_atomic((dir / "sweep.json").string(), text);
}

std::string csv_field(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string out = "\"";
    for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
}

}  // namespace pb::studies
