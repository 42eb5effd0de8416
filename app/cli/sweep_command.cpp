// particlebox sweep: a parameter grid times K seeds, run in parallel in this
// process (one std::thread per job, each run single-threaded through
// run_command), or emitted as one `particlebox run` command per line for other
// machines; then the tables (runs.csv, tau.csv) and figures (ubar.png,
// tau.png), always built from the run directories, so that `--collect` after
// emitted jobs gives the same bytes as an in-process sweep.
//
// Layout of DIR:
//   sweep.json        the description (scene, varied keys and values, seeds,
//                     overrides); written first, read by --collect and --resume
//   runs/<id>/        each run's own outputs (run_command); a run is finished
//                     iff its summary.json exists
//   runs.csv tau.csv  the tables; ubar.png tau.png the figures
#include "commands.hpp"
#include "output_files.hpp"

#include "core/parallel.hpp"
#include "core/scene_file.hpp"

#ifdef PARTICLEBOX_HAVE_RENDER
#include "render/offscreen_renderer.hpp"
#endif

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>
#include <vector>

namespace pb {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------- JSON in
// Enough JSON to read back sweep.json and a run's summary.json.
struct Json {
    enum Type { Null, Bool, Number, String, Array, Object } type = Null;
    bool b = false;
    double num = 0.0;
    std::string str;
    std::vector<Json> arr;
    std::vector<std::pair<std::string, Json>> obj;

    const Json* find(const std::string& key) const {
        for (const auto& [k, v] : obj)
            if (k == key) return &v;
        return nullptr;
    }
};

class JsonReader {
public:
    JsonReader(const std::string& text, std::string source) : s_(text), source_(std::move(source)) {}
    Json parse() {
        Json v = value();
        ws();
        if (i_ != s_.size()) fail("unexpected text after the value");
        return v;
    }

private:
    const std::string& s_;
    std::string source_;
    std::size_t i_ = 0;

    [[noreturn]] void fail(const std::string& what) {
        throw std::runtime_error(source_ + ": not valid JSON at byte " + std::to_string(i_) + ": " + what);
    }
    void ws() {
        while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\t' || s_[i_] == '\r')) ++i_;
    }
    bool eat(char c) {
        ws();
        if (i_ < s_.size() && s_[i_] == c) return ++i_, true;
        return false;
    }
    void expect(char c) {
        if (!eat(c)) fail(std::string("expected '") + c + "'");
    }
    std::string string_body() {
        expect('"');
        std::string out;
        while (i_ < s_.size() && s_[i_] != '"') {
            char c = s_[i_++];
            if (c != '\\') {
                out += c;
                continue;
            }
            if (i_ >= s_.size()) fail("unfinished escape");
            c = s_[i_++];
            switch (c) {
                case 'n': out += '\n'; break;
                case 't': out += '\t'; break;
                case 'r': out += '\r'; break;
                case 'b': out += '\b'; break;
                case 'f': out += '\f'; break;
                case 'u': {
                    if (i_ + 4 > s_.size()) fail("short \\u escape");
                    const unsigned cp = std::stoul(s_.substr(i_, 4), nullptr, 16);
                    i_ += 4;
                    if (cp < 0x80) out += char(cp);
                    else if (cp < 0x800) out += char(0xC0 | (cp >> 6)), out += char(0x80 | (cp & 0x3F));
                    else out += char(0xE0 | (cp >> 12)), out += char(0x80 | ((cp >> 6) & 0x3F)), out += char(0x80 | (cp & 0x3F));
                    break;
                }
                default: out += c;
            }
        }
        if (i_ >= s_.size()) fail("unfinished string");
        ++i_;
        return out;
    }
    Json value() {
        ws();
        if (i_ >= s_.size()) fail("unexpected end");
        Json v;
        const char c = s_[i_];
        if (c == '{') {
            ++i_;
            v.type = Json::Object;
            if (eat('}')) return v;
            do {
                ws();
                std::string k = string_body();
                expect(':');
                v.obj.emplace_back(std::move(k), value());
            } while (eat(','));
            expect('}');
        } else if (c == '[') {
            ++i_;
            v.type = Json::Array;
            if (eat(']')) return v;
            do v.arr.push_back(value());
            while (eat(','));
            expect(']');
        } else if (c == '"') {
            v.type = Json::String;
            v.str = string_body();
        } else if (s_.compare(i_, 4, "null") == 0) {
            i_ += 4;
        } else if (s_.compare(i_, 4, "true") == 0) {
            i_ += 4, v.type = Json::Bool, v.b = true;
        } else if (s_.compare(i_, 5, "false") == 0) {
            i_ += 5, v.type = Json::Bool;
        } else {
            const char* begin = s_.c_str() + i_;
            char* end = nullptr;
            v.num = std::strtod(begin, &end);
            if (end == begin) fail("expected a value");
            i_ += std::size_t(end - begin);
            v.type = Json::Number;
        }
        return v;
    }
};

std::optional<std::string> read_file(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    if (!f) return std::nullopt;
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

// ---------------------------------------------------------------- the sweep
struct Axis {
    std::string key;                  // "k" or linked keys "k1+k2" (all set to each value)
    std::vector<std::string> values;  // exactly as passed to --set key=value

    std::vector<std::string> keys() const {
        std::vector<std::string> out;
        std::size_t b = 0;
        for (std::size_t e; (e = key.find('+', b)) != std::string::npos; b = e + 1) out.push_back(key.substr(b, e - b));
        out.push_back(key.substr(b));
        return out;
    }
};

struct RunSpec {
    std::string id;
    std::size_t combo = 0;            // index into the grid, first key outermost
    std::vector<std::string> values;  // one per axis
    int seed = 1;
};

struct Sweep {
    std::string scene;                   // built-in name, or the scene file's absolute path
    std::string scene_name;
    std::vector<std::string> overrides;  // --set ..., then run.t_max=T from --tmax
    std::vector<Axis> axes;
    int seeds = 1;
    double tau_threshold = 0.2;

    std::size_t combos() const {
        std::size_t n = 1;
        for (const auto& a : axes) n *= a.values.size();
        return n;
    }
    // the values of combination c (first axis outermost)
    std::vector<std::string> combo_values(std::size_t c) const {
        std::vector<std::string> v(axes.size());
        for (std::size_t k = axes.size(); k-- > 0;) {
            v[k] = axes[k].values[c % axes[k].values.size()];
            c /= axes[k].values.size();
        }
        return v;
    }
    std::vector<std::string> combo_overrides(std::size_t c) const {
        std::vector<std::string> o = overrides;
        const auto v = combo_values(c);
        for (std::size_t k = 0; k < axes.size(); ++k)
            for (const auto& key : axes[k].keys()) o.push_back(key + "=" + v[k]);
        return o;
    }
    std::vector<RunSpec> runs() const {
        const std::size_t n = combos();
        const int cw = std::max(2, int(std::to_string(n).size()));
        const int sw = std::max(2, int(std::to_string(seeds).size()));
        std::vector<RunSpec> out;
        for (std::size_t c = 0; c < n; ++c)
            for (int s = 1; s <= seeds; ++s)
                out.push_back({format("c%0*zu_s%0*d", cw, c + 1, sw, s), c, combo_values(c), s});
        return out;
    }
    std::vector<std::string> run_overrides(const RunSpec& r) const {
        auto o = combo_overrides(r.combo);
        o.push_back("particles.seed=" + std::to_string(r.seed));
        return o;
    }
    std::string json() const {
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
};

Sweep sweep_from_json(const fs::path& path) {
    const auto text = read_file(path);
    if (!text) throw SceneError(path.string() + ": cannot read the sweep description (is this a sweep's --out directory?)");
    Json j;
    try {
        j = JsonReader(*text, path.string()).parse();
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

// ---------------------------------------------------------------- --vary
std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t");
    if (b == std::string::npos) return "";
    return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

bool parse_number(const std::string& s, double& v) {
    if (s.empty()) return false;
    char* end = nullptr;
    v = std::strtod(s.c_str(), &end);
    return end == s.c_str() + s.size() && std::isfinite(v);
}

bool is_integer_text(const std::string& s) {
    std::size_t i = (s[0] == '-' || s[0] == '+') ? 1 : 0;
    if (i >= s.size()) return false;
    for (; i < s.size(); ++i)
        if (s[i] < '0' || s[i] > '9') return false;
    return true;
}

// Commas at bracket depth 0 separate values ("forces.gravity=[0,0],[0,-0.00981]").
std::vector<std::string> split_list(const std::string& s) {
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

Axis parse_vary(const std::string& spec) {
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
        if (parts.size() != 3 || !parse_number(parts[0], start) || !parse_number(parts[1], stop) ||
            !parse_number(parts[2], step))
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
    a.values = split_list(rhs);
    for (const auto& v : a.values)
        if (v.empty()) throw SceneError(where + ": " + a.key + " has an empty value in its list");
    return a;
}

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

// ---------------------------------------------------------------- output helpers
std::string csv_field(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string out = "\"";
    for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
}

std::string shell_quote(const std::string& s) {
    if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=./:,@%") ==
                          std::string::npos)
        return s;
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

std::string self_executable() {
    std::error_code ec;
    const fs::path p = fs::read_symlink("/proc/self/exe", ec);
    return ec ? std::string("particlebox") : p.string();
}

std::string clock_text(double s) {
    if (!std::isfinite(s) || s < 0) return "--:--";
    const long t = long(std::lround(s));
    if (t >= 3600) return format("%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
    return format("%ld:%02ld", t / 60, t % 60);
}

std::string fmt9(double v) { return std::isfinite(v) ? format("%.9g", v) : ""; }

// ---------------------------------------------------------------- results
struct RunResultRow {
    bool complete = false;
    std::optional<double> tau;
    double t_end = kNaN, wall = kNaN;
    long long steps = 0;
};

RunResultRow read_run(const fs::path& run_dir) {
    RunResultRow r;
    const auto text = read_file(run_dir / "summary.json");
    if (!text) return r;
    Json j;
    try {
        j = JsonReader(*text, (run_dir / "summary.json").string()).parse();
    } catch (const std::exception&) {
        return r;  // unreadable: not a finished run
    }
    // run_command also writes a summary for an interrupted or failed run: "complete": false
    if (const Json* v = j.find("complete"); v && v->type == Json::Bool && !v->b) return r;
    r.complete = true;
    if (const Json* v = j.find("tau"); v && v->type == Json::Number) r.tau = v->num;
    if (const Json* v = j.find("t_end"); v && v->type == Json::Number) r.t_end = v->num;
    if (const Json* v = j.find("wall_seconds"); v && v->type == Json::Number) r.wall = v->num;
    if (const Json* v = j.find("steps"); v && v->type == Json::Number) r.steps = (long long)v->num;
    return r;
}

struct Stats {
    int runs = 0, n = 0;
    double mean = kNaN, sd = kNaN, se = kNaN, min = kNaN, max = kNaN;
    std::vector<double> taus;
};

Stats stats_of(const std::vector<RunResultRow>& rows) {
    Stats s;
    for (const auto& r : rows) {
        if (!r.complete) continue;
        ++s.runs;
        if (r.tau) s.taus.push_back(*r.tau);
    }
    s.n = int(s.taus.size());
    if (s.n == 0) return s;
    double sum = 0;
    for (double t : s.taus) sum += t;
    s.mean = sum / s.n;
    s.min = *std::min_element(s.taus.begin(), s.taus.end());
    s.max = *std::max_element(s.taus.begin(), s.taus.end());
    if (s.n >= 2) {
        double ss = 0;
        for (double t : s.taus) ss += (t - s.mean) * (t - s.mean);
        s.sd = std::sqrt(ss / (s.n - 1));
        s.se = s.sd / std::sqrt(double(s.n));
    }
    return s;
}

// t and ubar columns of a run's timeseries.csv (rows with an empty ubar skipped).
void read_ubar(const fs::path& path, std::vector<double>& t, std::vector<double>& u) {
    std::ifstream f(path);
    std::string line;
    if (!std::getline(f, line)) return;
    while (std::getline(f, line)) {
        const char* p = line.c_str();
        char* end = nullptr;
        const double tv = std::strtod(p, &end);
        if (end == p || *end != ',') continue;
        const char* q = end + 1;
        if (*q == ',' || *q == '\0') continue;
        const double uv = std::strtod(q, &end);
        if (end == q) continue;
        t.push_back(tv);
        u.push_back(uv);
    }
}

struct MeanCurve {
    std::vector<double> t, mean, lo, hi;
};

// The mean over a combination's runs at each output time, while at least half
// of them are still running (runs end at stop_at_ubar or t_max).
MeanCurve mean_ubar(const std::vector<fs::path>& timeseries) {
    std::vector<std::vector<double>> ts, us;
    for (const auto& p : timeseries) {
        std::vector<double> t, u;
        read_ubar(p, t, u);
        if (t.empty()) continue;
        ts.push_back(std::move(t));
        us.push_back(std::move(u));
    }
    MeanCurve c;
    if (ts.empty()) return c;
    std::size_t longest = 0;
    for (std::size_t k = 0; k < ts.size(); ++k)
        if (ts[k].size() > ts[longest].size()) longest = k;
    const auto& grid = ts[longest];
    const std::size_t need = (ts.size() + 1) / 2;
    for (std::size_t i = 0; i < grid.size(); ++i) {
        const double tol = 1e-6 * (1.0 + std::abs(grid[i]));
        std::vector<double> v;
        for (std::size_t k = 0; k < ts.size(); ++k)
            if (i < ts[k].size() && std::abs(ts[k][i] - grid[i]) <= tol) v.push_back(us[k][i]);
        if (v.size() < need) break;
        double sum = 0;
        for (double x : v) sum += x;
        const double m = sum / double(v.size());
        double sd = 0;
        if (v.size() >= 2) {
            for (double x : v) sd += (x - m) * (x - m);
            sd = std::sqrt(sd / double(v.size() - 1));
        }
        c.t.push_back(grid[i]);
        c.mean.push_back(m);
        c.lo.push_back(m - sd);
        c.hi.push_back(m + sd);
    }
    return c;
}

#ifdef PARTICLEBOX_HAVE_RENDER
// matplotlib's tab10, as the plots use
constexpr ImU32 kColors[] = {
    IM_COL32(31, 119, 180, 255), IM_COL32(255, 127, 14, 255), IM_COL32(44, 160, 44, 255),
    IM_COL32(214, 39, 40, 255),  IM_COL32(148, 103, 189, 255), IM_COL32(140, 86, 75, 255),
    IM_COL32(227, 119, 194, 255), IM_COL32(127, 127, 127, 255), IM_COL32(188, 189, 34, 255),
    IM_COL32(23, 190, 207, 255)};
#endif

std::string combo_label(const Sweep& sw, const std::vector<std::string>& v, std::size_t from = 0) {
    std::string s;
    for (std::size_t k = from; k < sw.axes.size(); ++k) s += (k > from ? ", " : "") + sw.axes[k].key + " = " + v[k];
    return s;
}

struct Collected {
    int runs = 0, complete = 0;
    std::vector<std::string> written;
    std::vector<std::string> table_lines;  // for the terminal
};

// Builds runs.csv, tau.csv, ubar.png and tau.png from DIR/runs/<id>/.
Collected collect(const Sweep& sw, const fs::path& dir) {
    Collected out;
    const auto specs = sw.runs();
    std::vector<RunResultRow> rows;
    for (const auto& r : specs) rows.push_back(read_run(dir / "runs" / r.id));
    out.runs = int(specs.size());

    std::string runs_csv = "run";
    for (const auto& a : sw.axes) runs_csv += "," + csv_field(a.key);
    runs_csv += ",seed,tau,t_end,steps,wall_seconds,complete\n";
    for (std::size_t i = 0; i < specs.size(); ++i) {
        const auto& r = rows[i];
        runs_csv += specs[i].id;
        for (const auto& v : specs[i].values) runs_csv += "," + csv_field(v);
        runs_csv += "," + std::to_string(specs[i].seed);
        if (r.complete) {
            out.complete++;
            runs_csv += "," + (r.tau ? fmt9(*r.tau) : std::string()) + "," + fmt9(r.t_end) + "," +
                        std::to_string(r.steps) + "," + (std::isfinite(r.wall) ? format("%.4g", r.wall) : "") + ",1\n";
        } else {
            runs_csv += ",,,,,0\n";
        }
    }
    write_file_atomic((dir / "runs.csv").string(), runs_csv);
    out.written.push_back("runs.csv");

    const std::size_t nc = sw.combos();
    std::vector<Stats> st(nc);
    std::string tau_csv;
    for (const auto& a : sw.axes) tau_csv += csv_field(a.key) + ",";
    tau_csv += "runs,n,tau_mean,tau_sd,tau_se,tau_min,tau_max,not_reached\n";
    for (std::size_t c = 0; c < nc; ++c) {
        std::vector<RunResultRow> mine;
        for (std::size_t i = 0; i < specs.size(); ++i)
            if (specs[i].combo == c) mine.push_back(rows[i]);
        st[c] = stats_of(mine);
        const Stats& s = st[c];
        for (const auto& v : sw.combo_values(c)) tau_csv += csv_field(v) + ",";
        tau_csv += format("%d,%d,", s.runs, s.n) + fmt9(s.mean) + "," + fmt9(s.sd) + "," + fmt9(s.se) + "," +
                   fmt9(s.min) + "," + fmt9(s.max) + "," + std::to_string(s.runs - s.n) + "\n";
        std::string line = combo_label(sw, sw.combo_values(c));
        if (s.n > 0)
            line += format(": tau = %.4g s", s.mean) + (s.n >= 2 ? format(" +- %.2g (sd), se %.2g", s.sd, s.se) : "") +
                    format(", n = %d of %d", s.n, s.runs);
        else
            line += s.runs ? format(": tau not reached in %d finished run%s", s.runs, s.runs > 1 ? "s" : "")
                           : std::string(": no finished runs");
        if (s.runs > s.n && s.n > 0) line += format(" (%d not reached)", s.runs - s.n);
        out.table_lines.push_back(line);
    }
    write_file_atomic((dir / "tau.csv").string(), tau_csv);
    out.written.push_back("tau.csv");

#ifdef PARTICLEBOX_HAVE_RENDER
    std::unique_ptr<render::OffscreenRenderer> renderer;
    try {
        renderer = std::make_unique<render::OffscreenRenderer>(1200, 800);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "particlebox sweep: no figures (%s)\n", e.what());
        return out;
    }
    const int pw = 1200, ph = 800;
    const std::string thr = format("Ubar = %g", sw.tau_threshold);
    {
        render::PlotSpec spec;
        spec.title = sw.scene_name + format(": mean Ubar over %d seed%s (band: +-1 sd)", sw.seeds, sw.seeds > 1 ? "s" : "");
        spec.x.label = "t (s)";
        spec.y.label = "Ubar";
        spec.y.min = 0.0;
        double t_last = 0.0;
        for (std::size_t c = 0; c < nc; ++c) {
            std::vector<fs::path> files;
            for (std::size_t i = 0; i < specs.size(); ++i)
                if (specs[i].combo == c && rows[i].complete) files.push_back(dir / "runs" / specs[i].id / "timeseries.csv");
            MeanCurve m = mean_ubar(files);
            if (!m.t.empty()) t_last = std::max(t_last, m.t.back());
            render::PlotCurve curve;
            curve.name = sw.axes.empty() ? "mean" : combo_label(sw, sw.combo_values(c));
            curve.color = kColors[c % 10];
            curve.x = m.t;
            curve.y = m.mean;
            if (sw.seeds > 1) curve.lower = m.lo, curve.upper = m.hi;
            spec.curves.push_back(std::move(curve));
        }
        if (t_last > 0.0) spec.x.min = 0.0, spec.x.max = 1.05 * t_last;
        spec.ref_lines.push_back({sw.tau_threshold, thr, 0});
        renderer->render_plot_png(spec, pw, ph, (dir / "ubar.png").string());
        out.written.push_back("ubar.png");
    }
    {
        // x: the first varied key (categories at 0..n-1 unless every value is a number);
        // one curve per combination of the other keys
        render::PlotSpec spec;
        spec.title = sw.scene_name + ": tau (mean +- 1 sd over seeds; small dots: single runs)";
        spec.y.label = "tau (s)";
        spec.y.min = 0.0;
        const std::vector<std::string> xs = sw.axes.empty() ? std::vector<std::string>{"all"} : sw.axes[0].values;
        std::vector<double> xv(xs.size());
        bool numeric = !sw.axes.empty();
        for (std::size_t i = 0; i < xs.size(); ++i) numeric = numeric && parse_number(xs[i], xv[i]);
        if (!numeric)
            for (std::size_t i = 0; i < xs.size(); ++i) xv[i] = double(i);
        const double xmin = *std::min_element(xv.begin(), xv.end()), xmax = *std::max_element(xv.begin(), xv.end());
        const bool logx = numeric && xmin > 0 && xmax / xmin >= 20.0;
        spec.x.label = sw.axes.empty() ? "" : sw.axes[0].key;
        spec.x.log = logx;
        if (!numeric) {
            spec.x_ticks.at = xv;
            spec.x_ticks.labels = xs;
            spec.x.min = -0.5;
            spec.x.max = double(xs.size()) - 0.5;
        } else if (xs.size() == 1) {
            spec.x.min = xv[0] - 1.0, spec.x.max = xv[0] + 1.0;
        } else if (logx) {
            spec.x.min = xmin / std::pow(xmax / xmin, 0.04), spec.x.max = xmax * std::pow(xmax / xmin, 0.04);
        } else {
            spec.x.min = xmin - 0.04 * (xmax - xmin), spec.x.max = xmax + 0.04 * (xmax - xmin);
        }
        {  // means spanning a factor of 100 or more: a log axis
            double lo = kNaN, hi = kNaN;
            for (const auto& x : st)
                if (x.n > 0 && x.mean > 0) lo = std::isfinite(lo) ? std::min(lo, x.min) : x.min, hi = std::isfinite(hi) ? std::max(hi, x.max) : x.max;
            if (std::isfinite(lo) && lo > 0 && hi / lo >= 100.0) spec.y.log = true, spec.y.min = NAN;
        }
        const std::size_t per_x = xs.size();
        const std::size_t groups = nc / std::max<std::size_t>(1, per_x);
        int not_reached_combos = 0;
        for (std::size_t g = 0; g < groups; ++g) {
            // a small sideways offset per group keeps the bars apart
            const double off = groups > 1 ? (double(g) - 0.5 * double(groups - 1)) * 0.1 / double(groups) : 0.0;
            auto shifted = [&](double x) {
                if (!numeric) return x + off * 2.0;
                if (logx) return x * std::pow(xmax / xmin, off * 0.15);
                return x + off * 0.3 * (xs.size() > 1 ? (xmax - xmin) / double(xs.size() - 1) : 1.0);
            };
            render::PlotCurve mean, dots;
            mean.color = kColors[g % 10];
            dots.color = (mean.color & ~IM_COL32_A_MASK) | (IM_COL32(0, 0, 0, 110) & IM_COL32_A_MASK);
            mean.point_radius = 6.0f;
            mean.line = numeric;
            dots.point_radius = 3.0f;
            dots.line = false;
            if (sw.axes.size() > 1) mean.name = combo_label(sw, sw.combo_values(g), 1);
            else mean.name = "mean +- 1 sd";
            for (std::size_t i = 0; i < per_x; ++i) {
                const std::size_t c = i * groups + g;  // first axis outermost
                const Stats& s = st[c];
                if (s.n == 0) {
                    ++not_reached_combos;
                    continue;
                }
                const double x = shifted(xv[i]);
                mean.x.push_back(x);
                mean.y.push_back(s.mean);
                mean.err_low.push_back(s.n >= 2 ? s.mean - s.sd : kNaN);
                mean.err_high.push_back(s.n >= 2 ? s.mean + s.sd : kNaN);
                for (double t : s.taus) dots.x.push_back(x), dots.y.push_back(t);
            }
            spec.curves.push_back(std::move(dots));
            spec.curves.push_back(std::move(mean));
        }
        if (not_reached_combos > 0)
            spec.title += format(" [%d combination%s without tau]", not_reached_combos, not_reached_combos > 1 ? "s" : "");
        renderer->render_plot_png(spec, pw, ph, (dir / "tau.png").string());
        out.written.push_back("tau.png");
    }
#endif
    return out;
}

// ---------------------------------------------------------------- interruption
// SIGINT and SIGTERM are blocked in every thread of the sweep and taken by one
// thread with sigwait: run_command's own handlers (which would checkpoint and
// stop a run) never fire, so the runs in progress finish normally while no new
// run starts. A second signal ends the process at once (exit 130 / 143); the
// runs it cuts short have no complete summary.json and are redone by --resume.
std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};

class SignalWatcher {
public:
    SignalWatcher() {
        sigemptyset(&set_);
        sigaddset(&set_, SIGINT);
        sigaddset(&set_, SIGTERM);
        sigaddset(&set_, SIGUSR1);  // our own "stop watching"
        g_stop = false;
        g_signal = 0;
        // a handler of ours, so that a SIGINT ignored by a non-interactive shell's `&` is delivered
        struct sigaction sa {};
        sa.sa_handler = [](int) {};
        sigemptyset(&sa.sa_mask);
        sigaction(SIGINT, &sa, &old_int_);
        sigaction(SIGTERM, &sa, &old_term_);
        pthread_sigmask(SIG_BLOCK, &set_, &old_mask_);
        thread_ = std::thread([this] {
            for (;;) {
                int sig = 0;
                if (sigwait(&set_, &sig) != 0) continue;
                if (sig == SIGUSR1) return;
                if (g_stop.exchange(true)) {
                    std::fprintf(stderr, "\nparticlebox sweep: interrupted again: stopping now\n");
                    std::_Exit(128 + sig);
                }
                g_signal = sig;
            }
        });
    }
    ~SignalWatcher() {
        pthread_kill(thread_.native_handle(), SIGUSR1);
        thread_.join();
        pthread_sigmask(SIG_SETMASK, &old_mask_, nullptr);
        sigaction(SIGINT, &old_int_, nullptr);
        sigaction(SIGTERM, &old_term_, nullptr);
    }
    SignalWatcher(const SignalWatcher&) = delete;
    SignalWatcher& operator=(const SignalWatcher&) = delete;

private:
    sigset_t set_, old_mask_;
    struct sigaction old_int_ {}, old_term_ {};
    std::thread thread_;
};

// ---------------------------------------------------------------- building the sweep
Sweep build_sweep(const SweepOptions& o) {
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
        Axis a = parse_vary(v);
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

fs::path sweep_dir(const SweepOptions& o, const Sweep& sw) {
    return o.out_dir.empty() ? fs::path("out") / ("sweep-" + sw.scene_name) : fs::path(o.out_dir);
}

void make_dir(const fs::path& p) {
    std::error_code ec;
    fs::create_directories(p, ec);
    if (ec || !fs::is_directory(p))
        throw SceneError("--out " + p.string() + ": cannot create the directory (" + ec.message() + ")");
}

// sweep.json: a new one is written; an existing one must describe the same sweep.
void claim_dir(const fs::path& dir, const Sweep& sw, bool resume, bool emit) {
    const std::string text = sw.json();
    const auto old = read_file(dir / "sweep.json");
    if (old && *old != text)
        throw SceneError((dir / "sweep.json").string() +
                         ": this directory holds another sweep (scene, --vary, --seeds, --set or --tmax differ); "
                         "choose another --out");
    if (old && !resume && !emit)
        throw SceneError((dir / "sweep.json").string() +
                         ": this directory already holds this sweep; add --resume to continue it without redoing "
                         "finished runs, or choose another --out");
    make_dir(dir / "runs");
    if (!old) write_file_atomic((dir / "sweep.json").string(), text);
}

int emit_jobs(const SweepOptions& o, const Sweep& sw) {
    const fs::path dir = fs::absolute(sweep_dir(o, sw)).lexically_normal();
    make_dir(dir);
    claim_dir(dir, sw, true, true);
    const std::string exe = self_executable();
    std::string text;
    for (const auto& r : sw.runs()) {
        std::string line = shell_quote(exe) + " run " + shell_quote(sw.scene);
        const auto ov = sw.combo_overrides(r.combo);
        for (const auto& s : ov) line += " --set " + shell_quote(s);
        line += " --seed " + std::to_string(r.seed) + " --threads 1 --out " + shell_quote((dir / "runs" / r.id).string()) +
                " --force --quiet";
        text += line + "\n";
    }
    write_file_atomic(o.emit_jobs, text);
    if (!o.quiet)
        std::printf("%zu run commands in %s; sweep description in %s\n"
                    "run them (e.g. parallel -j8 < %s, or a Slurm array with assets/slurm/sweep.sbatch), then:\n"
                    "  particlebox sweep --collect %s\n",
                    sw.runs().size(), o.emit_jobs.c_str(), (dir / "sweep.json").string().c_str(),
                    shell_quote(o.emit_jobs).c_str(), shell_quote(dir.string()).c_str());
    return 0;
}

void print_collected(const Collected& c, const fs::path& dir) {
    for (const auto& l : c.table_lines) std::printf("  %s\n", l.c_str());
    std::string files;
    for (const auto& w : c.written) files += (files.empty() ? "" : ", ") + w;
    std::printf("outputs in %s/ (%s, sweep.json, runs/<id>/)\n", dir.string().c_str(), files.c_str());
}

int run_sweep(const SweepOptions& o, const Sweep& sw) {
    const auto t0 = std::chrono::steady_clock::now();
    const fs::path dir = sweep_dir(o, sw);
    make_dir(dir);
    claim_dir(dir, sw, o.resume, false);

    const auto specs = sw.runs();
    std::vector<std::size_t> todo;
    for (std::size_t i = 0; i < specs.size(); ++i)
        if (!read_run(dir / "runs" / specs[i].id).complete) todo.push_back(i);
    const int jobs = std::max(1, std::min<int>(o.jobs > 0 ? o.jobs : hardware_threads(), int(std::max<std::size_t>(1, todo.size()))));
    if (!o.quiet) {
        std::printf("sweep %s: %zu runs (%zu combination%s x %d seed%s); %zu to do", sw.scene_name.c_str(),
                    specs.size(), sw.combos(), sw.combos() > 1 ? "s" : "", sw.seeds, sw.seeds > 1 ? "s" : "",
                    todo.size());
        if (todo.size() < specs.size()) std::printf(" (%zu finished before)", specs.size() - todo.size());
        std::printf(", %d job%s\n", jobs, jobs > 1 ? "s" : "");
        std::fflush(stdout);
    }

    SignalWatcher signals;  // before the workers: they inherit the blocked signals
    const bool tty = ::isatty(STDERR_FILENO) == 1;
    std::mutex mu;
    std::condition_variable cv;
    std::size_t next = 0, done = 0, failed = 0;
    int running = jobs;
    const std::size_t total = todo.size();

    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    auto bar = [&] {  // with mu held
        const int width = 30;
        const int filled = total ? int(width * double(done) / double(total)) : width;
        const double el = elapsed();
        const double eta = done ? el / double(done) * double(total - done) : kNaN;
        std::fprintf(stderr, "\r[%s%s] %zu/%zu runs  %s elapsed  %s left%s", std::string(filled, '#').c_str(),
                     std::string(width - filled, '.').c_str(), done, total, clock_text(el).c_str(),
                     done ? clock_text(eta).c_str() : "--:--", failed ? format("  %zu failed", failed).c_str() : "");
        std::fflush(stderr);
    };

    auto worker = [&] {
        for (;;) {
            std::size_t k;
            {
                std::lock_guard<std::mutex> lock(mu);
                if (g_stop.load() || next >= todo.size()) break;
                k = next++;
            }
            const RunSpec& r = specs[todo[k]];
            RunOptions ro;
            ro.scene = sw.scene;
            ro.overrides = sw.run_overrides(r);
            ro.out_dir = (dir / "runs" / r.id).string();
            ro.quiet = true;
            ro.threads = 1;
            ro.force = true;  // an unfinished run's directory is overwritten
            std::string error;
            const auto rs = std::chrono::steady_clock::now();
            try {
                if (run_command(ro) != 0) error = "the run failed";
            } catch (const std::exception& e) {
                error = e.what();
            }
            const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - rs).count();
            std::lock_guard<std::mutex> lock(mu);
            ++done;
            if (!error.empty()) {
                ++failed;
                std::fprintf(stderr, "%sparticlebox sweep: run %s (%s, seed %d) failed: %s\n", tty ? "\r\033[K" : "",
                             r.id.c_str(), combo_label(sw, r.values).c_str(), r.seed, error.c_str());
            }
            if (tty) {
                bar();
            } else if (error.empty()) {
                const RunResultRow res = read_run(dir / "runs" / r.id);
                std::fprintf(stderr, "sweep: %zu/%zu done: %s (%s%sseed %d) %s, %.2f s\n", done, total, r.id.c_str(),
                             combo_label(sw, r.values).c_str(), sw.axes.empty() ? "" : ", ", r.seed,
                             res.tau ? format("tau = %.5g s", *res.tau).c_str() : "tau not reached", secs);
            }
            cv.notify_all();
        }
        std::lock_guard<std::mutex> lock(mu);
        --running;
        cv.notify_all();
    };

    std::vector<std::thread> threads;
    if (!todo.empty())
        for (int j = 0; j < jobs; ++j) threads.emplace_back(worker);
    {
        std::unique_lock<std::mutex> lock(mu);
        bool told = false;
        while (running > 0 && !todo.empty()) {
            cv.wait_for(lock, std::chrono::milliseconds(250));
            if (g_stop.load() && !told) {
                told = true;
                std::fprintf(stderr, "%sparticlebox sweep: interrupted: letting the %zu running run%s finish "
                             "(Ctrl-C again to abort them)\n",
                             tty ? "\r\033[K" : "", next - done, next - done == 1 ? "" : "s");
            }
            if (tty) bar();
        }
    }
    for (auto& t : threads) t.join();
    if (tty && !todo.empty()) std::fputs("\n", stderr);

    const Collected c = collect(sw, dir);
    const bool interrupted = g_stop.load();
    if (!o.quiet) {
        std::printf("%zu of %zu runs ran now (%zu failed) in %.3g s wall with %d job%s; %d of %d runs finished\n", done,
                    total, failed, elapsed(), jobs, jobs > 1 ? "s" : "", c.complete, c.runs);
        print_collected(c, dir);
    }
    if (interrupted) {
        std::fprintf(stderr, "particlebox sweep: interrupted: %d of %d runs finished; the tables cover those; "
                     "continue with the same command and --resume\n", c.complete, c.runs);
        return g_signal.load() == SIGTERM ? 143 : 130;
    }
    return failed ? 1 : 0;
}

}  // namespace

int sweep_command(const SweepOptions& o) {
    if (!o.collect.empty()) {
        if (!o.scene.empty() || !o.vary.empty() || !o.overrides.empty() || !o.tmax.empty() || !o.emit_jobs.empty() ||
            o.resume)
            throw SceneError("sweep --collect DIR: takes no SCENE, --vary, --set, --tmax, --emit-jobs or --resume "
                             "(the sweep is described by DIR/sweep.json)");
        const fs::path dir = o.collect;
        const Sweep sw = sweep_from_json(dir / "sweep.json");
        const Collected c = collect(sw, dir);
        if (!o.quiet) {
            std::printf("sweep %s: %d of %d runs finished\n", sw.scene_name.c_str(), c.complete, c.runs);
            print_collected(c, dir);
        }
        if (c.complete < c.runs)
            std::fprintf(stderr, "particlebox sweep --collect: %d of %d runs have no summary.json yet "
                         "(runs.csv marks them complete = 0)\n", c.runs - c.complete, c.runs);
        return 0;
    }
    const Sweep sw = build_sweep(o);
    if (!o.emit_jobs.empty()) return emit_jobs(o, sw);
    return run_sweep(o, sw);
}

}  // namespace pb
