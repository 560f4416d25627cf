#pragma once
// An RGB image and its PNG writer, apart from the OSMesa renderer (offscreen_renderer.h) so that
// a program with a window of its own (the viewer, s4c-view) writes screenshots without linking
// OSMesa (libpng and the file helpers only).

#include <string>
#include <vector>

namespace s4c::sim {

/// An 8-bit RGB image: row-major, top row first, 3 bytes per pixel (size = 3 * width * height).
struct Image {
  int width = 0;
  int height = 0;
  std::vector<unsigned char> rgb;
};

/// Writes `image` to `path` as an 8-bit RGB PNG. Throws s4c::Error naming the path if the file
/// cannot be opened or written, or if the image's size and pixel count disagree. Not real-time
/// safe.
void WritePng(const std::string& path, const Image& image);

}  // namespace s4c::sim
