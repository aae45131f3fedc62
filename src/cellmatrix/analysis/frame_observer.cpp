#include "cellmatrix/analysis/frame_observer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include "cellmatrix/io/png_writer.hpp"

namespace cellmatrix {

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

}  // namespace cellmatrix
