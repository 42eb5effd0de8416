#include "vtk_writer.hpp"

#include "output_files.hpp"

#include <algorithm>
#include <numeric>

namespace pb {

std::string vtp_text(const State& s) {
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
    out += "        <DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (std::size_t i : order)
        out += format("          %.17g %.17g 0\n", s.velocity[i].x(), s.velocity[i].y());
    out += "        </DataArray>\n";
    scalar("omega", "Float64", [&](std::size_t i) { return format("%.17g", s.omega[i]); });
    scalar("angle", "Float64", [&](std::size_t i) { return format("%.17g", angle_at(s, i)); });
    scalar("id", "Int32", [&](std::size_t i) { return format("%d", s.id[i]); });
    out += "      </PointData>\n";
    out += "    </Piece>\n";
    out += "  </PolyData>\n";
    out += "</VTKFile>\n";
    return out;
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

}  // namespace pb
