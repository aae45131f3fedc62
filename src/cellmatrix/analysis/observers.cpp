#include "cellmatrix/analysis/observers.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "cellmatrix/io/png_writer.hpp"
#include "cellmatrix/io/vti_writer.hpp"

namespace cellmatrix {
namespace {

std::vector<std::string> split_header(const std::string& header) {
  std::vector<std::string> columns;
  std::stringstream in(header);
  std::string column;
  while (std::getline(in, column, ',')) columns.push_back(column);
  return columns;
}

}  // namespace

std::string mcs_file_name(std::int64_t mcs, const std::string& extension) {
  return fmt::format("mcs_{:06d}.{}", mcs, extension);
}

void save_table_state(const CsvWriter& writer, CheckpointWriter& out) {
  out.write(writer.committed_bytes());
  out.write(static_cast<std::uint64_t>(writer.rows_written()));
}

void load_table_state(CsvWriter& writer, CheckpointReader& in) {
  const auto bytes = in.read<std::uint64_t>();
  const auto rows = in.read<std::uint64_t>();
  writer.resume_at(bytes, static_cast<std::size_t>(rows));
}

CellTableObserver::CellTableObserver(const std::filesystem::path& path, double seconds_per_mcs)
    : writer_(path, split_header(kCellTableHeader)), seconds_per_mcs_(seconds_per_mcs) {}

void CellTableObserver::observe(const Observation& observation) {
  const CellRegistry& cells = observation.state.cells();
  const double time_s = static_cast<double>(observation.mcs) * seconds_per_mcs_;
  for (CellId c = 1; c < cells.cell_count(); ++c) {
    const CellMoments& m = cells.moments(c);
    if (m.area == 0) continue;
    const CellShape s = cells.shape(c);
    const CsvValue time = seconds_per_mcs_ > 0 ? CsvValue(time_s) : CsvValue(std::string_view());
    writer_.row({observation.mcs, c, cells.kinds()[cells.kind(c)].name, m.area, m.perimeter,
                 s.centroid_x, s.centroid_y, s.length, s.eccentricity, s.orientation_deg, time});
  }
  writer_.flush();
}

void CellTableObserver::finish() {
  writer_.finalize();
}

FrameObserver::FrameObserver(std::filesystem::path directory, FrameStyle style, double spacing_um,
                             StrainOverlay overlay, FieldMap field_map)
    : directory_(std::move(directory)),
      style_(style),
      spacing_um_(spacing_um),
      overlay_(overlay),
      field_map_(field_map) {
  if (field_map_.field != nullptr && overlay_.background != FrameBackground::kNone) {
    throw std::invalid_argument("frames: a field map and a substrate background are exclusive");
  }
  std::filesystem::create_directories(directory_);
}

void FrameObserver::observe(const Observation& observation) {
  const Lattice& lattice = observation.state.lattice();
  const std::vector<CellId> cells = lattice.snapshot();
  const CellRegistry& registry = observation.state.cells();
  FrameInput input{lattice.width(), lattice.height(),
                   cells,           {registry.kind_table(), registry.cell_count()},
                   spacing_um_,     observation.mcs};
  std::vector<Rgb> background;
  if (overlay_.background != FrameBackground::kNone) {
    background = background_colours(lattice);
    input.medium_colour = background;
  }
  std::vector<Rgb> underlay;
  if (field_map_.field != nullptr) {
    const std::vector<double> values = field_map_.field->snapshot();
    const double top = field_map_.scale_max > 0 ? field_map_.scale_max : field_scale_max(values);
    underlay = field_colours(values, field_map_.colour_map, top);
    input.underlay = underlay;
    input.colour_bar = ColourBar{field_map_.colour_map, top};
  }
  const RgbImage image = render_frame(input, style_, [&](RgbImage& picture) {
    if (overlay_.strain != nullptr) draw_strain(picture, lattice);
    if (overlay_.nodal_force != nullptr) draw_traction(picture, lattice);
    if (overlay_.adhesion_size != nullptr) draw_adhesions(picture, lattice);
  });
  write_png_atomically(directory_ / mcs_file_name(observation.mcs, "png"), image);
}

namespace {

// White → blue → dark red, for t ∈ [0, 1].
Rgb colour_map(double t) {
  t = std::clamp(t, 0.0, 1.0);
  auto mix = [](Rgb a, Rgb b, double u) {
    auto channel = [u](int x, int y) { return static_cast<std::uint8_t>(x + (y - x) * u + 0.5); };
    return Rgb{channel(a.r, b.r), channel(a.g, b.g), channel(a.b, b.b)};
  };
  const Rgb white{250, 250, 250}, blue{70, 110, 200}, red{150, 20, 30};
  return t < 0.5 ? mix(white, blue, 2 * t) : mix(blue, red, 2 * t - 1);
}

}  // namespace

std::vector<Rgb> FrameObserver::background_colours(const Lattice& lattice) const {
  auto value = [&](int x, int y) {
    if (overlay_.background == FrameBackground::kPrincipalStrain) {
      return std::abs(overlay_.background_strain->at(x, y).first);
    }
    return overlay_.background_scalar->at(x, y);
  };
  double largest = 0.0;
  for (int y = 0; y < lattice.height(); ++y)
    for (int x = 0; x < lattice.width(); ++x) largest = std::max(largest, value(x, y));
  std::vector<Rgb> colours;
  colours.reserve(static_cast<std::size_t>(lattice.site_count()));
  for (int y = 0; y < lattice.height(); ++y) {
    for (int x = 0; x < lattice.width(); ++x) {
      colours.push_back(colour_map(largest > 0.0 ? value(x, y) / largest : 0.0));
    }
  }
  return colours;
}

void FrameObserver::draw_traction(RgbImage& image, const Lattice& lattice) const {
  const std::vector<Vec2>& force = *overlay_.nodal_force;
  const int every = std::max(1, overlay_.every);
  double largest = 0.0;
  for (const Vec2& f : force) largest = std::max(largest, std::hypot(f.x, f.y));
  if (largest <= 0.0) return;
  const double sites_per_force = every / largest;
  const int pps = style_.pixels_per_site;
  const int nodes_x = lattice.width() + 1;
  for (int j = 0; j <= lattice.height(); j += every) {
    for (int i = 0; i <= lattice.width(); i += every) {
      const Vec2& f = force[static_cast<std::size_t>(i + j * nodes_x)];
      if (std::hypot(f.x, f.y) * sites_per_force * pps < 1.0) continue;
      const PixelPoint a = site_to_pixel(i, j, lattice.height(), pps);
      const PixelPoint b = site_to_pixel(i + f.x * sites_per_force, j + f.y * sites_per_force,
                                         lattice.height(), pps);
      draw_line(image, a.x, a.y, b.x, b.y, Rgb{30, 60, 220});
    }
  }
}

void FrameObserver::draw_adhesions(RgbImage& image, const Lattice& lattice) const {
  const int pps = style_.pixels_per_site;
  const int dot = std::max(1, pps / 2);
  for (int y = 0; y < lattice.height(); ++y) {
    for (int x = 0; x < lattice.width(); ++x) {
      const double n = overlay_.adhesion_size->at(x, y);
      if (n <= 0.0 || lattice.at(x, y) == kMediumCell) continue;
      image.fill_rect(x * pps + (pps - dot) / 2, (lattice.height() - 1 - y) * pps + (pps - dot) / 2,
                      dot, dot, colour_map(n / overlay_.adhesion_max));
    }
  }
}

void FrameObserver::draw_strain(RgbImage& image, const Lattice& lattice) const {
  const SiteField<Principal>& strain = *overlay_.strain;
  const int every = std::max(1, overlay_.every);
  double largest = 0.0;
  for (int y = 0; y < lattice.height(); ++y)
    for (int x = 0; x < lattice.width(); ++x)
      largest = std::max(largest, std::abs(strain.at(x, y).first));
  if (largest <= 0.0) return;
  const double sites_per_strain = every / largest;
  const int pps = style_.pixels_per_site;
  for (int y = every / 2; y < lattice.height(); y += every) {
    for (int x = every / 2; x < lattice.width(); x += every) {
      const Principal& p = strain.at(x, y);
      const double half = 0.5 * std::abs(p.first) * sites_per_strain;
      if (half * pps < 0.5) continue;
      const double cx = x + 0.5, cy = y + 0.5;
      const PixelPoint a =
          site_to_pixel(cx - half * p.cos, cy - half * p.sin, lattice.height(), pps);
      const PixelPoint b =
          site_to_pixel(cx + half * p.cos, cy + half * p.sin, lattice.height(), pps);
      draw_line(image, a.x, a.y, b.x, b.y, p.first >= 0 ? Rgb{20, 20, 20} : Rgb{200, 30, 30});
    }
  }
}

LatticeVtiObserver::LatticeVtiObserver(std::filesystem::path directory, double spacing_um,
                                       const SiteField<double>* adhesion_size)
    : directory_(std::move(directory)), spacing_um_(spacing_um), adhesion_size_(adhesion_size) {
  std::filesystem::create_directories(directory_);
}

void LatticeVtiObserver::observe(const Observation& observation) {
  const Lattice& lattice = observation.state.lattice();
  const std::vector<CellId> cells = lattice.snapshot();
  std::vector<std::uint32_t> kinds(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i)
    kinds[i] = observation.state.cells().kind(cells[i]);
  std::vector<VtiField> fields = {VtiField{"cell_id", std::span<const std::uint32_t>(cells)},
                                  VtiField{"kind", std::span<const std::uint32_t>(kinds)}};
  std::vector<double> adhesion;
  if (adhesion_size_ != nullptr) {
    adhesion = adhesion_size_->snapshot();
    fields.push_back(VtiField{"adhesion_size", std::span<const double>(adhesion)});
  }
  write_vti_atomically(directory_ / mcs_file_name(observation.mcs, "vti"), lattice.width(),
                       lattice.height(), spacing_um_, fields, VtiEncoding::kBase64);
}

}  // namespace cellmatrix

namespace cellmatrix {

FieldVtiObserver::FieldVtiObserver(std::filesystem::path directory, double spacing_um,
                                   std::vector<NamedField> fields)
    : directory_(std::move(directory)), spacing_um_(spacing_um), fields_(std::move(fields)) {
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    const NamedField& f = fields_[i];
    if (f.field == nullptr || f.name.empty() || f.name == "cell_id") {
      throw std::invalid_argument("field_vti: bad field '" + f.name + "'");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (fields_[j].name == f.name) {
        throw std::invalid_argument("field_vti: field '" + f.name + "' given twice");
      }
    }
  }
  std::filesystem::create_directories(directory_);
}

void FieldVtiObserver::observe(const Observation& observation) {
  const Lattice& lattice = observation.state.lattice();
  const std::vector<CellId> cells = lattice.snapshot();
  std::vector<std::vector<double>> values;
  values.reserve(fields_.size());
  std::vector<VtiField> arrays = {VtiField{"cell_id", std::span<const std::uint32_t>(cells)}};
  for (const NamedField& f : fields_) {
    values.push_back(f.field->snapshot());
    arrays.push_back(VtiField{f.name, std::span<const double>(values.back())});
  }
  write_vti_atomically(directory_ / mcs_file_name(observation.mcs, "vti"), lattice.width(),
                       lattice.height(), spacing_um_, arrays, VtiEncoding::kBase64);
}

SubstrateVtiObserver::SubstrateVtiObserver(std::filesystem::path directory, double spacing_um,
                                           const FieldRegistry& fields,
                                           const std::vector<double>& displacement)
    : directory_(std::move(directory)),
      spacing_um_(spacing_um),
      fields_(fields),
      displacement_(displacement) {
  std::filesystem::create_directories(directory_);
}

void SubstrateVtiObserver::observe(const Observation& observation) {
  const Lattice& lattice = observation.state.lattice();
  const int w = lattice.width(), h = lattice.height();
  const auto n = static_cast<std::size_t>(w) * h;
  std::vector<double> strain(3 * n), principal(2 * n), stress(3 * n), hydrostatic(n), modulus(n),
      displacement(2 * n);
  const auto& strain_field = fields_.get<SymTensor2>("strain_tensor");
  const auto& principal_field = fields_.get<Principal>("strain");
  const auto& stress_field = fields_.get<SymTensor2>("stress");
  const auto& hydrostatic_field = fields_.get<double>("hydrostatic_stress");
  const auto& modulus_field = fields_.get<double>("youngs_modulus");
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t k = static_cast<std::size_t>(x + y * w);
      const SymTensor2& e = strain_field.at(x, y);
      const SymTensor2& s = stress_field.at(x, y);
      strain[3 * k] = e.xx, strain[3 * k + 1] = e.yy, strain[3 * k + 2] = e.xy;
      stress[3 * k] = s.xx, stress[3 * k + 1] = s.yy, stress[3 * k + 2] = s.xy;
      principal[2 * k] = principal_field.at(x, y).first;
      principal[2 * k + 1] = principal_field.at(x, y).second;
      hydrostatic[k] = hydrostatic_field.at(x, y);
      modulus[k] = modulus_field.at(x, y);
      // Mean of the four corner nodes (i + j·(w+1)), in µm.
      for (int c = 0; c < 2; ++c) {
        double sum = 0;
        for (auto [di, dj] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 1}}) {
          sum += displacement_[2 * static_cast<std::size_t>((x + di) + (y + dj) * (w + 1)) + c];
        }
        displacement[2 * k + c] = 0.25 * sum * kMicrometresPerMetre;
      }
    }
  }
  write_vti_atomically(directory_ / mcs_file_name(observation.mcs, "vti"), w, h, spacing_um_,
                       {VtiField{"strain_xx_yy_xy", std::span<const double>(strain), 3},
                        VtiField{"principal_strain", std::span<const double>(principal), 2},
                        VtiField{"stress_pa", std::span<const double>(stress), 3},
                        VtiField{"hydrostatic_stress_pa", std::span<const double>(hydrostatic)},
                        VtiField{"youngs_modulus_pa", std::span<const double>(modulus)},
                        VtiField{"displacement_um", std::span<const double>(displacement), 2}},
                       VtiEncoding::kBase64);
}

}  // namespace cellmatrix

namespace cellmatrix {

namespace {
constexpr int kAdhesionBins = 10;

std::vector<std::string> adhesion_header() {
  std::vector<std::string> h = {"mcs", "time_s", "cell", "sites", "mature_sites", "sum_n", "pool"};
  for (int b = 0; b < kAdhesionBins; ++b) h.push_back("hist_" + std::to_string(b));
  return h;
}
}  // namespace

AdhesionTableObserver::AdhesionTableObserver(const std::filesystem::path& path,
                                             const FocalAdhesionModel& model)
    : model_(model), writer_(path, adhesion_header()) {}

void AdhesionTableObserver::observe(const Observation& observation) {
  const double time_s = static_cast<double>(observation.mcs) * model_.params().fa_time_s;
  std::vector<CsvValue> row;
  for (const CellAdhesionSummary& c : model_.summarise(observation.state, kAdhesionBins)) {
    if (c.sites == 0) continue;
    row.assign({observation.mcs, time_s, c.cell, c.sites, c.mature_sites, c.total, c.pool});
    for (std::int64_t count : c.histogram) row.emplace_back(count);
    writer_.row(row);
  }
  writer_.flush();
}

void AdhesionTableObserver::finish() {
  writer_.finalize();
}

}  // namespace cellmatrix
