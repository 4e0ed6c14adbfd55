#pragma once
// Pictures of ensembles: one configuration as a static SVG, or a sequence of configurations (the same
// cubes, one frame per move) as an animated SVG (SMIL, discrete steps, looping). Every cube shows its
// index; the target's outline can be drawn where it overlaps the (last) configuration best. 3D
// ensembles are drawn in isometric projection (cubes as shaded hexagons, viewed from +x +y +z with y
// up), an animation as one picture per frame shown in turn.
#include <optional>
#include <string>
#include <vector>

#include "graph/cell.hpp"

namespace cubeswarm::env {

struct RenderOptions {
  double cell_pixels = 36;
  double seconds_per_frame = 0.6;
  std::optional<std::vector<graph::Cell>> target;  // outline, placed at the best overlap of the last frame
  std::string title;                               // drawn above the picture when not empty
  bool isometric = false;  // 3D picture even if every cell lies at z = 0 (a pivot3d ensemble); automatic otherwise
};

/// Static picture of one configuration.
std::string render_svg(const std::vector<graph::Cell>& cells, const RenderOptions& options = {});
/// Animation over `frames` (each with the same number of cubes; cube i is the same cube in every frame).
/// A single frame gives the static picture. Throws std::invalid_argument for no frames or unequal sizes.
std::string render_animation_svg(const std::vector<std::vector<graph::Cell>>& frames, const RenderOptions& options = {});

}  // namespace cubeswarm::env
