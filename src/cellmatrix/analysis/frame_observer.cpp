#include "cellmatrix/analysis/frame_observer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cellmatrix/io/png_writer.hpp"

namespace cellmatrix {

FrameObserver::FrameObserver(std::filesystem::path directory, FrameStyle style, double spacing_um,
                             StrainOverlay overlay, FieldMap field_map, FrameLegend legend)
    : directory_(std::move(directory)),
      style_(style),
      spacing_um_(spacing_um),
      overlay_(overlay),
      field_map_(std::move(field_map)),
      legend_(legend) {
  if (field_map_.field != nullptr && overlay_.background != FrameBackground::kNone) {
    throw std::invalid_argument("frames: a field map and a substrate background are exclusive");
  }
  std::filesystem::create_directories(directory_);
}

FrameObserver::~FrameObserver() = default;

void FrameObserver::observe(const Observation& observation) {
  const Lattice& lattice = observation.state.lattice();
  const std::vector<CellId> cells = lattice.snapshot();
  const CellRegistry& registry = observation.state.cells();
  FrameInput input{lattice.width(), lattice.height(),
                   cells,           {registry.kind_table(), registry.cell_count()},
                   spacing_um_,     observation.mcs};
  LegendValues values;
  std::vector<Rgb> background;
  if (overlay_.background != FrameBackground::kNone) {
    background = background_colours(lattice, values.background_top);
    input.medium_colour = background;
  }
  std::vector<Rgb> underlay;
  if (field_map_.field != nullptr) {
    const std::vector<double> field = field_map_.field->snapshot();
    const double top = field_map_.scale_max > 0 ? field_map_.scale_max : field_scale_max(field);
    underlay = field_colours(field, field_map_.colour_map, top);
    input.underlay = underlay;
    input.colour_bar = ColourBar{field_map_.colour_map, top};
    values.field_top = top;
  }
  const RgbImage image = render_frame(input, style_, [&](RgbImage& picture) {
    if (overlay_.strain != nullptr) values.longest_strain = draw_strain(picture, lattice);
    if (overlay_.nodal_force != nullptr) draw_traction(picture, lattice);
    if (overlay_.adhesion_size != nullptr) draw_adhesions(picture, lattice);
  });
  const std::filesystem::path path = directory_ / mcs_file_name(observation.mcs, "png");
  write_png_atomically(path, legend_.enabled ? with_legend(image, observation, values) : image);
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

std::vector<Rgb> FrameObserver::background_colours(const Lattice& lattice, double& top) const {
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
  top = largest;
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

double FrameObserver::draw_strain(RgbImage& image, const Lattice& lattice) const {
  const SiteField<Principal>& strain = *overlay_.strain;
  const int every = std::max(1, overlay_.every);
  double largest = 0.0;
  for (int y = 0; y < lattice.height(); ++y)
    for (int x = 0; x < lattice.width(); ++x)
      largest = std::max(largest, std::abs(strain.at(x, y).first));
  if (largest <= 0.0) return 0.0;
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
  return largest;
}

namespace {

std::string number_text(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}

// A physical time in the unit that reads best.
std::string time_text(double seconds) {
  if (seconds < 120) return number_text(seconds) + " s";
  if (seconds < 7200) return number_text(seconds / 60) + " min";
  return number_text(seconds / 3600) + " h";
}

// Draws one legend line left to right; `x` advances past each item.
struct LegendPen {
  RgbImage& image;
  const TextRenderer& text;
  int x;
  int y;
  int line;  // line height

  void words(const std::string& t, Rgb colour = {0, 0, 0}) {
    x = text.draw(image, x, y, t, colour) + line / 2;
  }
  void swatch(Rgb colour) {
    const int size = line * 2 / 3;
    image.fill_rect(x, y + (line - size) / 2, size, size, {60, 60, 60});
    image.fill_rect(x + 1, y + (line - size) / 2 + 1, size - 2, size - 2, colour);
    x += size + line / 4;
  }
  void stroke(Rgb colour) {
    const int mid = y + line / 2;
    draw_line(image, x, mid, x + line, mid, colour, std::max(1, line / 8));
    x += line + line / 4;
  }
  template <typename Map>
  void gradient(Map map) {
    const int width = 5 * line, height = line * 2 / 3, top = y + (line - height) / 2;
    for (int i = 0; i < width; ++i) image.fill_rect(x + i, top, 1, height, map(i / (width - 1.0)));
    x += width + line / 4;
  }
};

}  // namespace

RgbImage FrameObserver::with_legend(const RgbImage& frame, const Observation& observation,
                                    const LegendValues& values) const {
  const int size = std::clamp(frame.width / 60, 11, 20);
  if (!text_) text_ = std::make_unique<TextRenderer>(size);
  const int line = text_->line_height();
  const bool map_line = overlay_.background != FrameBackground::kNone || field_map_.field;
  const bool marks_line =
      overlay_.strain != nullptr || overlay_.adhesion_size != nullptr || overlay_.nodal_force;
  const int lines = 1 + (map_line ? 1 : 0) + (marks_line ? 1 : 0);
  RgbImage out(frame.width, frame.height + lines * line + line / 2, {255, 255, 255});
  std::copy(frame.rgb.begin(), frame.rgb.end(), out.rgb.begin());
  int y = frame.height + line / 4;
  // MCS, time and the kinds.
  LegendPen pen{out, *text_, line / 3, y, line};
  std::string when = "MCS " + std::to_string(observation.mcs);
  if (legend_.seconds_per_mcs > 0) {
    when += " · t = " + time_text(observation.mcs * legend_.seconds_per_mcs);
  }
  pen.words(when);
  const auto& kinds = observation.state.cells().kinds();
  for (std::size_t k = 1; k < kinds.size(); ++k) {
    pen.swatch(kind_colour(static_cast<KindId>(k)));
    pen.words(kinds[k].name);
  }
  y += line;
  if (map_line) {
    LegendPen map{out, *text_, line / 3, y, line};
    if (field_map_.field != nullptr) {
      map.gradient([&](double t) { return field_colour(t, field_map_.colour_map); });
      map.words("0 – " + number_text(values.field_top) + "  " + field_map_.name);
    } else {
      map.gradient(colour_map);
      const bool strain = overlay_.background == FrameBackground::kPrincipalStrain;
      const std::string name = strain ? "|ε₁| principal strain"
                               : overlay_.background == FrameBackground::kHydrostaticStress
                                   ? "hydrostatic stress"
                                   : "Young's modulus E";
      map.words("0 – " +
                (strain ? number_text(100 * values.background_top) + " %"
                        : number_text(values.background_top) + " Pa") +
                "  " + name + " (medium sites)");
    }
    y += line;
  }
  if (marks_line) {
    LegendPen marks{out, *text_, line / 3, y, line};
    if (overlay_.strain != nullptr && values.longest_strain > 0) {
      marks.stroke({20, 20, 20});
      marks.words("stretch");
      marks.stroke({200, 30, 30});
      marks.words("compression: strain lines, the longest |ε₁| = " +
                  number_text(100 * values.longest_strain) + " %");
    }
    if (overlay_.adhesion_size != nullptr) {
      marks.gradient(colour_map);
      marks.words("focal adhesion N / N_max");
    }
    if (overlay_.nodal_force != nullptr) {
      marks.stroke({30, 60, 220});
      marks.words("traction");
    }
  }
  return out;
}

}  // namespace cellmatrix
