// frames/mcs_NNNNNN.png: cells coloured by kind, boundaries, scale bar, and the substrate's or
// a chemical field's layers.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cellmatrix/analysis/observer.hpp"
#include "cellmatrix/analysis/observer_files.hpp"
#include "cellmatrix/core/tensor.hpp"
#include "cellmatrix/io/frame_renderer.hpp"
#include "cellmatrix/io/text_renderer.hpp"
#include "cellmatrix/lattice/site_field.hpp"

namespace cellmatrix {

// Optional substrate overlays of frames (thesis figures):
//  * principal-strain line pieces: on every `every`-th site, a segment along the first
//    principal direction with length ∝ |ε₁| (the 95th percentile of the sampled |ε₁| spans
//    `every` sites, longer lines are clipped at 1.5 × `every`), black for stretch, red for
//    compression, about 2/3 of a site thick; where the
//    strain is uniform (a stretched substrate away from cells) only every third piece in each
//    direction is drawn, so a uniform stretch shows as sparse lines instead of hatching;
//  * a colour map under the cells (medium sites): |ε₁| or the hydrostatic stress scaled from 0
//    to the frame's maximum, E from the frame's minimum to its maximum (white → blue → dark
//    red; logarithmic where E spans more than a decade); a uniform E is drawn in the middle
//    colour (blue);
//  * traction arrows: on every `every`-th node, the nodal force, the largest spanning `every`
//    sites, blue.
enum class FrameBackground { kNone, kPrincipalStrain, kHydrostaticStress, kYoungsModulus };

struct StrainOverlay {
  const SiteField<Principal>* strain = nullptr;  // line pieces (nullptr: none)
  int every = 3;
  FrameBackground background = FrameBackground::kNone;
  const SiteField<Principal>* background_strain = nullptr;
  const SiteField<double>* background_scalar = nullptr;  // stress or modulus
  const std::vector<Vec2>* nodal_force = nullptr;        // traction arrows (nullptr: none)
  // Focal-adhesion size per cell site, drawn as a dot coloured by N/N_max (nullptr: none).
  const SiteField<double>* adhesion_size = nullptr;
  double adhesion_max = 1.0;
};

// A chemical field drawn under the cells of frames (thesis fig. 6.2A: the inhibitor with the
// tissue on top): every site takes the map's colour of c / scale_max, cells are blended over
// it semi-transparently with their boundaries on top (FrameStyle::cell_opacity), and a colour
// bar at the top right gives the scale.
struct FieldMap {
  const SiteField<double>* field = nullptr;  // nullptr: none
  FieldColourMap colour_map = FieldColourMap::kGrey;
  // Concentration at the dark (grey) or yellow (colour) end. 0: the frame's own maximum; a
  // fixed value makes the frames of a movie comparable.
  double scale_max = 0;
  std::string name = {};  // the field's name and unit, for the legend
  std::string unit = {};
};

// A strip below the frame that explains it (drawn with io/text_renderer): the MCS and the
// physical time; a swatch and the name of every cell kind; the colour bar of the background
// or field map with its name, range and unit; the strain lines' colours and the strain of the
// longest line; the adhesion dots and traction arrows when drawn.
struct FrameLegend {
  bool enabled = false;
  double seconds_per_mcs = 0.0;  // > 0: the time beside the MCS
};

class FrameObserver final : public Observer {
 public:
  // A field map and a substrate background (overlay.background) are exclusive: one map under
  // the cells (std::invalid_argument otherwise).
  FrameObserver(std::filesystem::path directory, FrameStyle style, double spacing_um,
                StrainOverlay overlay = {}, FieldMap field_map = {}, FrameLegend legend = {});
  ~FrameObserver() override;
  std::string_view name() const override { return "frames"; }
  void observe(const Observation& observation) override;
  void finish() override {}

 private:
  // What a legend needs to draw the scale of the lines or arrows that were drawn.
  struct LineScale {
    double largest = 0.0;          // the largest |ε₁| or nodal force (N/m of thickness); 0: none
    double pixels_per_unit = 0.0;  // length in pixels of a line of |ε₁| = 1 or a force of 1 N
    int thickness = 1;
    double clipped_at = 1e300;  // lines of a larger value are drawn at this value's length
  };
  LineScale draw_strain(RgbImage& image, const Lattice& lattice) const;
  LineScale draw_traction(RgbImage& image, const Lattice& lattice) const;
  // The colours and the values at the bottom and the top of the map.
  std::vector<Rgb> background_colours(const Lattice& lattice, double& bottom, double& top) const;
  struct LegendValues {
    double background_bottom = 0.0;
    double background_top = 0.0;
    double field_top = 0.0;
    LineScale strain;
    LineScale traction;
  };
  RgbImage with_legend(const RgbImage& frame, const Observation& observation,
                       const LegendValues& values) const;
  void draw_adhesions(RgbImage& image, const Lattice& lattice) const;

  std::filesystem::path directory_;
  FrameStyle style_;
  double spacing_um_;
  StrainOverlay overlay_;
  FieldMap field_map_;
  FrameLegend legend_;
  // The legend's font, made at the first frame (its size follows the frame's width).
  mutable std::unique_ptr<TextRenderer> text_;
};

}  // namespace cellmatrix
