#include "vtk_writer.hpp"

#include "output_files.hpp"

#include "core/scene_file.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <numeric>

namespace pb {

std::string vtp_text(const State& s, bool with_groups) {
    std::vector<std::size_t> order(s.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.id[a] < s.id[b]; });

    std::string out;
    out.reserve(s.size() * 200 + 1024);
    out += "<?xml version=\"1.0\"?>\n";
    out += "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
    out += "  <PolyData>\n";
    out += format("    <Piece NumberOfPoints=\"%zu\" NumberOfVerts=\"0\" NumberOfLines=\"0\" "
                  "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n",
                  s.size());
    out += "      <Points>\n";
    out += "        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (std::size_t i : order)
        out += format("          %.17g %.17g 0\n", s.position[i].x(), s.position[i].y());
    out += "        </DataArray>\n";
    out += "      </Points>\n";
    out += "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
    auto scalar = [&](const char* name, const char* type, auto value) {
        out += format("        <DataArray type=\"%s\" Name=\"%s\" format=\"ascii\">\n", type, name);
        for (std::size_t i : order) out += "          " + value(i) + "\n";
        out += "        </DataArray>\n";
    };
    scalar("radius", "Float64", [&](std::size_t i) { return format("%.17g", s.radius[i]); });
    scalar("mass", "Float64", [&](std::size_t i) { return format("%.17g", s.mass[i]); });
    out += "        <DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (std::size_t i : order)
        out += format("          %.17g %.17g 0\n", s.velocity[i].x(), s.velocity[i].y());
    out += "        </DataArray>\n";
    scalar("omega", "Float64", [&](std::size_t i) { return format("%.17g", s.omega[i]); });
    scalar("angle", "Float64", [&](std::size_t i) { return format("%.17g", angle_at(s, i)); });
    scalar("id", "Int32", [&](std::size_t i) { return format("%d", s.id[i]); });
    if (with_groups)
        scalar("group", "Int32", [&](std::size_t i) { return format("%d", i < s.group.size() ? s.group[i] : 0); });
    out += "      </PointData>\n";
    out += "    </Piece>\n";
    out += "  </PolyData>\n";
    out += "</VTKFile>\n";
    return out;
}

namespace {

// The numbers of the DataArray named `name` (empty when there is none).
std::vector<double> data_array(const std::string& text, const std::string& name, const std::string& source) {
    const std::size_t at = text.find("Name=\"" + name + "\"");
    if (at == std::string::npos) return {};
    const std::size_t open = text.find('>', at), close = text.find("</DataArray>", at);
    if (open == std::string::npos || close == std::string::npos || close < open)
        throw SceneError(source + ": the array " + name + " is not closed (not a particlebox .vtp?)");
    std::vector<double> values;
    const char* p = text.c_str() + open + 1;
    const char* end = text.c_str() + close;
    while (p < end) {
        char* next = nullptr;
        const double v = std::strtod(p, &next);
        if (next == p) {
            if (std::isspace(static_cast<unsigned char>(*p))) { ++p; continue; }
            throw SceneError(source + ": the array " + name + " holds something that is not a number");
        }
        values.push_back(v);
        p = next;
    }
    return values;
}

}  // namespace

VtpParticles read_vtp_particles(const std::string& text, const std::string& source) {
    if (text.find("<VTKFile type=\"PolyData\"") == std::string::npos)
        throw SceneError(source + ": not a VTK PolyData file");
    VtpParticles p;
    const std::vector<double> points = data_array(text, "Points", source);
    const std::vector<double> velocity = data_array(text, "velocity", source);
    const std::size_t n = points.size() / 3;
    if (points.size() % 3 != 0 || velocity.size() != points.size())
        throw SceneError(source + ": Points and velocity do not hold 3 numbers per particle each");
    for (std::size_t i = 0; i < n; ++i) {
        p.x.push_back(points[3 * i]);
        p.y.push_back(points[3 * i + 1]);
        p.vx.push_back(velocity[3 * i]);
        p.vy.push_back(velocity[3 * i + 1]);
    }
    p.radius = data_array(text, "radius", source);
    p.mass = data_array(text, "mass", source);
    p.omega = data_array(text, "omega", source);
    p.angle = data_array(text, "angle", source);
    p.id = data_array(text, "id", source);
    p.group = data_array(text, "group", source);
    for (const auto* a : {&p.radius, &p.omega, &p.angle, &p.id})
        if (a->size() != n) throw SceneError(source + ": an array (radius, omega, angle, id) does not hold one number per particle");
    for (const auto* a : {&p.mass, &p.group})
        if (!a->empty() && a->size() != n) throw SceneError(source + ": mass or group does not hold one number per particle");
    return p;
}

std::vector<std::pair<double, std::string>> read_pvd_particles(const std::string& text, const std::string& source) {
    std::vector<std::pair<double, std::string>> entries;
    std::size_t at = 0;
    while ((at = text.find("<DataSet ", at)) != std::string::npos) {
        const std::size_t end = text.find("/>", at);
        if (end == std::string::npos) throw SceneError(source + ": a DataSet is not closed");
        const std::string entry = text.substr(at, end - at);
        at = end;
        auto attribute = [&](const char* key) -> std::string {
            const std::size_t k = entry.find(std::string(key) + "=\"");
            if (k == std::string::npos) return "";
            const std::size_t v = k + std::strlen(key) + 2;
            return entry.substr(v, entry.find('"', v) - v);
        };
        if (attribute("part") != "0") continue;
        const std::string t = attribute("timestep"), file = attribute("file");
        char* stop = nullptr;
        const double time = std::strtod(t.c_str(), &stop);
        if (t.empty() || *stop != '\0' || file.empty() || file.find('/') != std::string::npos)
            throw SceneError(source + ": a DataSet without a time or a plain file name");
        entries.emplace_back(time, file);
    }
    return entries;
}

std::string pvd_text(const std::vector<std::pair<double, std::string>>& entries) {
    std::string out = "<?xml version=\"1.0\"?>\n";
    out += "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
    out += "  <Collection>\n";
    for (const auto& [t, file] : entries)
        out += format("    <DataSet timestep=\"%.17g\" group=\"\" part=\"0\" file=\"%s\"/>\n", t, file.c_str());
    out += "  </Collection>\n";
    out += "</VTKFile>\n";
    return out;
}

// ---- walls ------------------------------------------------------------------------

std::string walls_vtp_text(const Scene& scene, double t) {
    struct Chain {
        std::vector<Vec2> points;
        int kind;
        double thickness;
    };
    std::vector<Chain> chains;
    const BoxParams& box = scene.box;
    const double W = box.width, H = box.height;
    // a side moves along its inward normal by side_displacement
    auto side = [&](const SideParams& sp, Vec2 a, Vec2 b, Vec2 inward) {
        if (sp.kind != SideKind::Wall || box.boundary == Boundary::Periodic) return;
        const Vec2 d = inward * side_displacement(sp, t);
        chains.push_back({{a + d, b + d}, 0, 0.0});
    };
    side(box.left, {0, 0}, {0, H}, {1, 0});
    side(box.right, {W, 0}, {W, H}, {-1, 0});
    side(box.floor, {0, 0}, {W, 0}, {0, 1});
    side(box.ceiling, {0, H}, {W, H}, {0, -1});
    for (const WallParams& w : scene.walls) {
        const Vec2 d = wall_displacement(w, t);
        Chain c{{}, 1, w.thickness};
        const std::size_t n = w.kind == WallShape::Segment ? std::min<std::size_t>(w.points.size(), 2) : w.points.size();
        for (std::size_t i = 0; i < n; ++i) c.points.push_back(w.points[i] + d);
        if (w.kind == WallShape::Polygon && n >= 3) c.points.push_back(w.points[0] + d);
        if (!c.points.empty()) chains.push_back(std::move(c));
    }
    for (const OutletParams& o : scene.outlets) chains.push_back({{o.a, o.b}, 2, 0.0});

    std::size_t n_points = 0;
    for (const Chain& c : chains) n_points += c.points.size();
    std::string out = "<?xml version=\"1.0\"?>\n";
    out += "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
    out += "  <PolyData>\n";
    out += format("    <Piece NumberOfPoints=\"%zu\" NumberOfVerts=\"0\" NumberOfLines=\"%zu\" "
                  "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n",
                  n_points, chains.size());
    out += "      <CellData Scalars=\"kind\">\n";
    out += "        <DataArray type=\"Int32\" Name=\"kind\" format=\"ascii\">\n";
    for (const Chain& c : chains) out += format("          %d\n", c.kind);
    out += "        </DataArray>\n";
    out += "        <DataArray type=\"Float64\" Name=\"thickness\" format=\"ascii\">\n";
    for (const Chain& c : chains) out += format("          %.17g\n", c.thickness);
    out += "        </DataArray>\n";
    out += "      </CellData>\n";
    out += "      <Points>\n";
    out += "        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (const Chain& c : chains)
        for (const Vec2& p : c.points) out += format("          %.17g %.17g 0\n", p.x(), p.y());
    out += "        </DataArray>\n";
    out += "      </Points>\n";
    out += "      <Lines>\n";
    out += "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    std::size_t next = 0;
    for (const Chain& c : chains) {
        out += "         ";
        for (std::size_t i = 0; i < c.points.size(); ++i) out += format(" %zu", next++);
        out += "\n";
    }
    out += "        </DataArray>\n";
    out += "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    next = 0;
    for (const Chain& c : chains) out += format("          %zu\n", next += c.points.size());
    out += "        </DataArray>\n";
    out += "      </Lines>\n";
    out += "    </Piece>\n";
    out += "  </PolyData>\n";
    out += "</VTKFile>\n";
    return out;
}

std::string pvd_text(const std::vector<std::pair<double, std::string>>& particles,
                     const std::vector<std::pair<double, std::string>>& walls) {
    std::string out = "<?xml version=\"1.0\"?>\n";
    out += "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
    out += "  <Collection>\n";
    for (int part = 0; part < 2; ++part)
        for (const auto& [t, file] : part == 0 ? particles : walls)
            out += format("    <DataSet timestep=\"%.17g\" group=\"\" part=\"%d\" file=\"%s\"/>\n", t, part,
                          file.c_str());
    out += "  </Collection>\n";
    out += "</VTKFile>\n";
    return out;
}

}  // namespace pb
