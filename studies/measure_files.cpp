#include "studies/measure_files.hpp"

#include "core/format.hpp"

namespace pb::studies {

namespace fs = std::filesystem;

namespace {
struct Column {
    const char* name;
    const std::vector<double> FieldFrame::*values;
};
const Column kScalars[] = {{"number_density", &FieldFrame::number_density},
                           {"area_fraction", &FieldFrame::area_fraction},
                           {"kT", &FieldFrame::kT},
                           {"p_xx", &FieldFrame::p_xx},
                           {"p_xy", &FieldFrame::p_xy},
                           {"p_yy", &FieldFrame::p_yy}};
}  // namespace

std::string fields_vti_text(const FieldFrame& f) {
    std::string out = "<?xml version=\"1.0\"?>\n";
    out += "<VTKFile type=\"ImageData\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
    // points are the cell corners: nx + 1 by ny + 1 of them, the data on the cells
    out += format("  <ImageData WholeExtent=\"0 %d 0 %d 0 0\" Origin=\"0 0 0\" Spacing=\"%.17g %.17g 1\">\n", f.nx, f.ny,
                  f.cell_width, f.cell_height);
    out += format("    <Piece Extent=\"0 %d 0 %d 0 0\">\n", f.nx, f.ny);
    out += "      <CellData Scalars=\"number_density\" Vectors=\"velocity\">\n";
    for (const Column& c : kScalars) {
        out += format("        <DataArray type=\"Float64\" Name=\"%s\" format=\"ascii\">\n", c.name);
        for (double v : f.*c.values) out += format("%.9g\n", v);
        out += "        </DataArray>\n";
    }
    out += "        <DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (std::size_t k = 0; k < f.cells(); ++k) out += format("%.9g %.9g 0\n", f.vx[k], f.vy[k]);
    out += "        </DataArray>\n";
    out += "      </CellData>\n    </Piece>\n  </ImageData>\n</VTKFile>\n";
    return out;
}

const char* const kFieldsCsvHeader =
    "frame,t_start,t_end,i,j,x,y,number_density,area_fraction,vx,vy,kT,p_xx,p_xy,p_yy\n";

std::string fields_csv_rows(const FieldFrame& f, int frame) {
    std::string out;
    for (int j = 0; j < f.ny; ++j)
        for (int i = 0; i < f.nx; ++i) {
            const std::size_t c = std::size_t(j) * f.nx + i;
            out += format("%d,%.9g,%.9g,%d,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", frame, f.t_start,
                          f.t_end, i, j, (i + 0.5) * f.cell_width, (j + 0.5) * f.cell_height, f.number_density[c],
                          f.area_fraction[c], f.vx[c], f.vy[c], f.kT[c], f.p_xx[c], f.p_xy[c], f.p_yy[c]);
        }
    return out;
}

std::string speed_histogram_csv(const SpeedHistogram& h) {
    std::string out = "v_lower,v_upper,v,count,density,maxwell_boltzmann\n";
    for (std::size_t k = 0; k < h.count.size(); ++k)
        out += format("%.9g,%.9g,%.9g,%lld,%.9g,%.9g\n", h.lower[k], h.upper[k], h.centre[k], h.count[k], h.density[k],
                      h.maxwell_boltzmann[k]);
    return out;
}

FieldWriter::FieldWriter(const Scene& scene, const fs::path& dir)
    : dir_(dir / "fields"),
      accumulator_(int(scene.measure.fields.x()), int(scene.measure.fields.y()), scene.box.width, scene.box.height),
      interval_(scene.measure.field_interval) {
    fs::create_directories(dir_);
    csv_ = std::make_unique<AtomicFile>((dir_ / "fields.csv").string());
    csv_->write(kFieldsCsvHeader);
}

void FieldWriter::add(const State& s, const ImpulseTally& impulses, double span) {
    if (!started_) {
        frame_start_ = s.time;
        started_ = true;
    }
    accumulator_.add(s, impulses, span);
    if (s.time >= frame_start_ + interval_ * (1.0 - 1e-9)) {
        write_frame(s.time);
        frame_start_ = s.time;
    }
}

void FieldWriter::write_frame(double t_end) {
    const FieldFrame frame = accumulator_.take_frame(t_end);
    const std::string name = format("fields_%05d.vti", frames_);
    write_file_atomic((dir_ / name).string(), fields_vti_text(frame));
    csv_->write(fields_csv_rows(frame, frames_));
    // the frame's time: the middle of its window
    series_.push_back({0.5 * (frame.t_start + frame.t_end), name});
    std::string pvd = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n";
    for (const auto& [t, file] : series_)
        pvd += format("    <DataSet timestep=\"%.9g\" group=\"\" part=\"0\" file=\"%s\"/>\n", t, file.c_str());
    pvd += "  </Collection>\n</VTKFile>\n";
    write_file_atomic((dir_ / "fields.pvd").string(), pvd);
    ++frames_;
}

void FieldWriter::finish(double t_end) {
    if (!accumulator_.empty()) write_frame(t_end);
    csv_->commit();
}

}  // namespace pb::studies
