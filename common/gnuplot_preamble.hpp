#pragma once
// The first lines of every gnuplot script gbmlab writes: the picture goes to '<picture>'.suffix,
// so reports::run_gnuplot can render to a temporary name and rename into place only on success,
// while a user re-running the script by hand gets the picture itself.
#include <string>
#include <string_view>

#include <fmt/format.h>

namespace gbmlab {

inline std::string gnuplot_preamble(std::string_view picture, int width, int height, int font_pt = 11) {
  return fmt::format("if (!exists(\"suffix\")) suffix = ''\nset terminal pngcairo size {},{} font 'Sans,{}'\nset output '{}'.suffix\n",
                     width, height, font_pt, picture);
}

}  // namespace gbmlab
