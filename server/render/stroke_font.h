// A tiny vector font (digits, '.', '-', '+', 'e' for exponents, and the lowercase letters our
// labels use) drawn as line segments, so images need no font files. Glyphs live on a 4 x 6 grid
// (baseline 0, x-height 4, cap height 6, descenders to -2), advance 6.
#pragma once

#include <string>
#include <vector>

#include "swarm/geometry.h"

namespace swarm::render {

// Appends the segments (pairs of points, in pixels, y down) of `text` with its baseline starting
// at `origin`, `cap_px` tall. Unknown characters advance like a space.
void text_segments(const std::string& text, Vec2 origin, double cap_px, std::vector<Vec2>& out);
// Width in pixels of `text` at `cap_px`.
double text_width(const std::string& text, double cap_px);

}  // namespace swarm::render
