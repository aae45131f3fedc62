#include "cellmatrix/analysis/frame_observer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cellmatrix/io/png_writer.hpp"

namespace cellmatrix {
namespace {

constexpr Rgb kStretchColour{20, 20, 20};
constexpr Rgb kCompressionColour{200, 30, 30};
constexpr Rgb kTractionColour{30, 60, 220};

}  // namespace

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
  // With a legend, the MCS and the colour bar are in the strip below, not drawn over cells.
  FrameInput input{lattice.width(), lattice.height(),
                   cells,           {registry.kind_table(), registry.cell_count()},
                   spacing_um_,     legend_.enabled ? -1 : observation.mcs};
  LegendValues values;
  std::vector<Rgb> background;
  if (overlay_.background != FrameBackground::kNone) {
    background = background_colours(lattice, values.background_bottom, values.background_top);
    input.medium_colour = background;
  }
  std::vector<Rgb> underlay;
  if (field_map_.field != nullptr) {
    const std::vector<double> field = field_map_.field->snapshot();
    const double top = field_map_.scale_max > 0 ? field_map_.scale_max : field_scale_max(field);
    underlay = field_colours(field, field_map_.colour_map, top);
    input.underlay = underlay;
    if (!legend_.enabled) input.colour_bar = ColourBar{field_map_.colour_map, top};
    values.field_top = top;
  }
  const RgbImage image = render_frame(input, style_, [&](RgbImage& picture) {
    if (overlay_.strain != nullptr) values.strain = draw_strain(picture, lattice);
    if (overlay_.nodal_force != nullptr) values.traction = draw_traction(picture, lattice);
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

// A map whose values all agree to 1e-12 (relative) has no differences to show.
bool uniform_map(double bottom, double top) {
  return !(top - bottom > 1e-12 * std::abs(top));
}

// A positive map spanning more than a decade (a remodelled matrix: 100 Pa free, 300 kPa under
// cells) is drawn on a log scale; linearly, everything below a tenth of the top would be white.
bool logarithmic_map(double bottom, double top) {
  return bottom > 0.0 && top > 10.0 * bottom;
}

// Where `v` lies on the map from `bottom` to `top` (0 to 1; linear or logarithmic).
double map_position(double v, double bottom, double top) {
  if (logarithmic_map(bottom, top)) return std::log(v / bottom) / std::log(top / bottom);
  return (v - bottom) / (top - bottom);
}

}  // namespace

std::vector<Rgb> FrameObserver::background_colours(const Lattice& lattice, double& bottom,
                                                   double& top) const {
  auto value = [&](int x, int y) {
    if (overlay_.background == FrameBackground::kPrincipalStrain) {
      return std::abs(overlay_.background_strain->at(x, y).first);
    }
    return overlay_.background_scalar->at(x, y);
  };
  double lowest = std::numeric_limits<double>::infinity();
  double largest = 0.0;
  for (int y = 0; y < lattice.height(); ++y) {
    for (int x = 0; x < lattice.width(); ++x) {
      lowest = std::min(lowest, value(x, y));
      largest = std::max(largest, value(x, y));
    }
  }
  // Strain and stress from 0 (none) to the largest; E, positive everywhere, from its lowest to
  // its largest value, since its differences are what a frame must show (a gradient, a
  // remodelled matrix), on a log scale if that spans more than a decade. A uniform E takes the
  // middle colour, not the top one.
  bottom = overlay_.background == FrameBackground::kYoungsModulus ? lowest : 0.0;
  top = largest;
  const bool uniform = uniform_map(bottom, top);
  std::vector<Rgb> colours;
  colours.reserve(static_cast<std::size_t>(lattice.site_count()));
  for (int y = 0; y < lattice.height(); ++y) {
    for (int x = 0; x < lattice.width(); ++x) {
      const double t =
          uniform ? (bottom > 0.0 ? 0.5 : 0.0) : map_position(value(x, y), bottom, top);
      colours.push_back(colour_map(t));
    }
  }
  return colours;
}

// Lines of overlays are about 2/3 of a site thick: visible at 3 pixels per site (2 pixels),
// still thinner than the spacing between them.
int overlay_line_thickness(int pixels_per_site) {
  return std::max(1, (2 * pixels_per_site + 1) / 3);
}

FrameObserver::LineScale FrameObserver::draw_traction(RgbImage& image,
                                                      const Lattice& lattice) const {
  const std::vector<Vec2>& force = *overlay_.nodal_force;
  const int every = std::max(1, overlay_.every);
  double largest = 0.0;
  for (const Vec2& f : force) largest = std::max(largest, std::hypot(f.x, f.y));
  if (largest <= 0.0) return {};
  const double sites_per_force = every / largest;
  const int pps = style_.pixels_per_site;
  const int thickness = overlay_line_thickness(pps);
  const int nodes_x = lattice.width() + 1;
  for (int j = 0; j <= lattice.height(); j += every) {
    for (int i = 0; i <= lattice.width(); i += every) {
      const Vec2& f = force[static_cast<std::size_t>(i + j * nodes_x)];
      if (std::hypot(f.x, f.y) * sites_per_force * pps < 1.0) continue;
      const PixelPoint a = site_to_pixel(i, j, lattice.height(), pps);
      const PixelPoint b = site_to_pixel(i + f.x * sites_per_force, j + f.y * sites_per_force,
                                         lattice.height(), pps);
      draw_line(image, a.x, a.y, b.x, b.y, kTractionColour, thickness);
    }
  }
  return {largest, sites_per_force * pps, thickness};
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

namespace {

SymTensor2 tensor_of(const Principal& p) {
  const double cc = p.cos * p.cos, ss = p.sin * p.sin, cs = p.cos * p.sin;
  return {p.first * cc + p.second * ss, p.first * ss + p.second * cc, (p.first - p.second) * cs};
}

// Where the strain tensor differs from that of the next sample point on each side by less
// than this fraction of the lines' reference strain (the one that spans a line spacing), the
// field counts as uniform there. 5 % is
// well below a line-length difference the eye sees and above the solver's noise.
constexpr double kUniformTolerance = 0.05;
// In uniform parts, one line in kUniformThinning² is drawn.
constexpr int kUniformThinning = 3;
// The 95th percentile of the sampled |ε₁| spans the line spacing; lines stop at 1.5 spacings
// (two neighbours then overlap by at most half a spacing).
constexpr double kScalePercentile = 0.95;
constexpr double kLongestLine = 1.5;

bool locally_uniform(const SiteField<Principal>& strain, int x, int y, int every, int width,
                     int height, double tolerance) {
  const SymTensor2 here = tensor_of(strain.at(x, y));
  const int dx[] = {every, -every, 0, 0};
  const int dy[] = {0, 0, every, -every};
  for (int k = 0; k < 4; ++k) {
    const int nx = x + dx[k], ny = y + dy[k];
    if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
    const SymTensor2 there = tensor_of(strain.at(nx, ny));
    const double difference = std::max(
        {std::abs(here.xx - there.xx), std::abs(here.yy - there.yy), std::abs(here.xy - there.xy)});
    if (difference > tolerance) return false;
  }
  return true;
}

}  // namespace

FrameObserver::LineScale FrameObserver::draw_strain(RgbImage& image, const Lattice& lattice) const {
  const SiteField<Principal>& strain = *overlay_.strain;
  const int every = std::max(1, overlay_.every);
  const int w = lattice.width(), h = lattice.height();
  std::vector<double> sampled;
  for (int y = every / 2; y < h; y += every)
    for (int x = every / 2; x < w; x += every) sampled.push_back(std::abs(strain.at(x, y).first));
  if (sampled.empty()) return {};
  const double largest = *std::max_element(sampled.begin(), sampled.end());
  if (largest <= 0.0) return {};
  // The strain that spans `every` sites: a high percentile rather than the maximum, so that a
  // few peaks at cell edges do not shrink every other line to a speck; longer lines are
  // clipped at kLongestLine × `every`.
  auto at = sampled.begin() + static_cast<std::ptrdiff_t>(kScalePercentile * (sampled.size() - 1));
  std::nth_element(sampled.begin(), at, sampled.end());
  const double reference = *at > 0.0 ? *at : largest;
  const double sites_per_strain = every / reference;
  const int pps = style_.pixels_per_site;
  const int thickness = overlay_line_thickness(pps);
  for (int y = every / 2, row = 0; y < h; y += every, ++row) {
    for (int x = every / 2, column = 0; x < w; x += every, ++column) {
      const bool thinned_out =
          (row % kUniformThinning != 1 || column % kUniformThinning != 1) &&
          locally_uniform(strain, x, y, every, w, h, kUniformTolerance * reference);
      if (thinned_out) continue;
      const Principal& p = strain.at(x, y);
      const double half =
          0.5 * std::min(std::abs(p.first) * sites_per_strain, kLongestLine * every);
      if (half * pps < 0.5) continue;
      const double cx = x + 0.5, cy = y + 0.5;
      const PixelPoint a =
          site_to_pixel(cx - half * p.cos, cy - half * p.sin, lattice.height(), pps);
      const PixelPoint b =
          site_to_pixel(cx + half * p.cos, cy + half * p.sin, lattice.height(), pps);
      draw_line(image, a.x, a.y, b.x, b.y, p.first >= 0 ? kStretchColour : kCompressionColour,
                thickness);
    }
  }
  return {largest, sites_per_strain * pps, thickness, reference * kLongestLine};
}

namespace {

std::string number_text(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}

// A stress or modulus in Pa, kPa or MPa, whichever reads best.
std::string pressure_text(double pascal) {
  if (std::abs(pascal) >= 1e6) return number_text(pascal / 1e6) + " MPa";
  if (std::abs(pascal) >= 1e3) return number_text(pascal / 1e3) + " kPa";
  return number_text(pascal) + " Pa";
}

// A physical time in the unit that reads best.
std::string time_text(double seconds) {
  if (seconds < 120) return number_text(seconds) + " s";
  if (seconds < 7200) return number_text(seconds / 60) + " min";
  return number_text(seconds / 3600) + " h";
}

// Draws legend items left to right, starting a new line where the next item would run past
// the right edge; an item (a swatch and its name, a scale stroke and its label) stays on one
// line. `bottom` is the lowest pixel row drawn so far.
struct LegendPen {
  RgbImage& image;
  const TextRenderer& text;
  int left;
  int right;
  int y;
  int line;  // line height
  int x = left;
  int bottom = y + line;

  void new_line() {
    x = left;
    y += line;
    bottom = y + line;
  }
  // Makes room for an item `width` pixels wide.
  void fit(int width) {
    if (x > left && x + width > right) new_line();
  }
  int words_width(const std::string& t) const { return text.width(t) + line / 2; }
  int swatch_width() const { return line * 2 / 3 + line / 4; }
  int stroke_width(int length) const { return (length > 0 ? length : line) + line / 4; }
  int gradient_width() const { return 5 * line + line / 4; }

  void words(const std::string& t, Rgb colour = {0, 0, 0}) {
    x = text.draw(image, x, y, t, colour) + line / 2;
  }
  void swatch(Rgb colour) {
    const int size = line * 2 / 3;
    image.fill_rect(x, y + (line - size) / 2, size, size, {60, 60, 60});
    image.fill_rect(x + 1, y + (line - size) / 2 + 1, size - 2, size - 2, colour);
    x += swatch_width();
  }
  void stroke(Rgb colour, int length = 0, int thickness = 0) {
    if (length <= 0) length = line;
    if (thickness <= 0) thickness = std::max(1, line / 8);
    const int mid = y + line / 2;
    draw_line(image, x, mid, x + length, mid, colour, thickness);
    x += stroke_width(length);
  }
  template <typename Map>
  void gradient(Map map) {
    const int width = 5 * line, height = line * 2 / 3, top = y + (line - height) / 2;
    for (int i = 0; i < width; ++i) image.fill_rect(x + i, top, 1, height, map(i / (width - 1.0)));
    x += gradient_width();
  }
  // Composite items, kept on one line.
  void named_swatch(Rgb colour, const std::string& name) {
    fit(swatch_width() + words_width(name));
    swatch(colour);
    words(name);
  }
  void labelled_stroke(Rgb colour, int length, int thickness, const std::string& label) {
    fit(stroke_width(length) + words_width(label));
    stroke(colour, length, thickness);
    words(label);
  }
  template <typename Map>
  void labelled_gradient(Map map, const std::string& label) {
    fit(gradient_width() + words_width(label));
    gradient(map);
    words(label);
  }
};

}  // namespace

RgbImage FrameObserver::with_legend(const RgbImage& frame, const Observation& observation,
                                    const LegendValues& values) const {
  const int size = std::clamp(frame.width / 60, 11, 20);
  if (!text_) text_ = std::make_unique<TextRenderer>(size);
  const int line = text_->line_height();
  // Drawn on a canvas with room for more lines than a legend takes, then cut to its height.
  RgbImage canvas(frame.width, frame.height + 12 * line, {255, 255, 255});
  std::copy(frame.rgb.begin(), frame.rgb.end(), canvas.rgb.begin());
  LegendPen pen{canvas, *text_, line / 3, frame.width - line / 3, frame.height + line / 4, line};
  // MCS, time and the kinds.
  std::string when = "MCS " + std::to_string(observation.mcs);
  if (legend_.seconds_per_mcs > 0) {
    when += " · t = " + time_text(observation.mcs * legend_.seconds_per_mcs);
  }
  pen.words(when);
  const auto& kinds = observation.state.cells().kinds();
  for (std::size_t k = 1; k < kinds.size(); ++k) {
    pen.named_swatch(kind_colour(static_cast<KindId>(k)), kinds[k].name);
  }
  if (field_map_.field != nullptr) {
    pen.new_line();
    pen.labelled_gradient([&](double t) { return field_colour(t, field_map_.colour_map); },
                          "0 – " + number_text(values.field_top) +
                              (field_map_.unit.empty() ? "" : " " + field_map_.unit) + "  " +
                              field_map_.name + " (chemical field)");
  } else if (overlay_.background != FrameBackground::kNone) {
    pen.new_line();
    const bool strain = overlay_.background == FrameBackground::kPrincipalStrain;
    const std::string name = strain ? "|ε₁| principal strain"
                             : overlay_.background == FrameBackground::kHydrostaticStress
                                 ? "hydrostatic stress"
                                 : "Young's modulus E";
    auto text = [strain](double v) {
      return strain ? number_text(100 * v) + " %" : pressure_text(v);
    };
    const std::string range =
        values.background_bottom > 0.0 &&
                uniform_map(values.background_bottom, values.background_top)
            ? "uniform " + text(values.background_top)
            : (values.background_bottom > 0.0 ? text(values.background_bottom) : "0") + " – " +
                  text(values.background_top) +
                  (logarithmic_map(values.background_bottom, values.background_top) ? " (log)"
                                                                                    : "");
    pen.labelled_gradient(colour_map, range + "  " + name + " (medium sites)");
  }
  if (overlay_.strain != nullptr || overlay_.adhesion_size != nullptr || overlay_.nodal_force) {
    pen.new_line();
  }
  if (const LineScale& s = values.strain; overlay_.strain != nullptr && s.largest > 0) {
    // The scale: a line of a round strain, drawn as long and thick as in the frame.
    const double round = round_value_at_most(std::min(s.largest, s.clipped_at));
    pen.labelled_stroke(kStretchColour, static_cast<int>(std::lround(round * s.pixels_per_unit)),
                        s.thickness, "= " + number_text(100 * round) + " % stretch,");
    pen.labelled_stroke(kCompressionColour, 0, s.thickness,
                        "compression (largest " + number_text(100 * s.largest) + " %" +
                            (s.largest > s.clipped_at
                                 ? ", lines clipped at " + number_text(100 * s.clipped_at) + " %)"
                                 : ")"));
  }
  if (overlay_.adhesion_size != nullptr) {
    pen.labelled_gradient(colour_map, "focal adhesion N / N_max");
  }
  if (const LineScale& s = values.traction; overlay_.nodal_force != nullptr && s.largest > 0) {
    const double round = round_value_at_most(s.largest);
    // Nodal forces are per metre of substrate thickness (traction/fma_traction.hpp).
    pen.labelled_stroke(kTractionColour, static_cast<int>(std::lround(round * s.pixels_per_unit)),
                        s.thickness, "= " + number_text(1e3 * round) + " nN/µm traction");
  }
  const int height = std::min(canvas.height, pen.bottom + line / 4);
  RgbImage out(frame.width, height, {255, 255, 255});
  std::copy(canvas.rgb.begin(),
            canvas.rgb.begin() + static_cast<std::ptrdiff_t>(3) * frame.width * height,
            out.rgb.begin());
  return out;
}

}  // namespace cellmatrix
