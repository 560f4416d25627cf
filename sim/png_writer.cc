#include <s4c/sim/image.h>

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <s4c/controller/common.h>
#include <s4c/controller/io/atomic_file.h>

namespace s4c::sim {

void WritePng(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<size_t>(image.width) * image.height * 3) {
    throw Error("WritePng '" + path + "': image is " + std::to_string(image.width) + "x" +
                std::to_string(image.height) + " but holds " + std::to_string(image.rgb.size()) +
                " bytes (expected 3 per pixel)");
  }
  AtomicFile file(path);
  // libpng's own error handler prints "libpng error: ..." before it jumps; the Error thrown
  // below says it instead, with the file and errno's reason.
  const png_error_ptr jump = [](png_structp p, png_const_charp) { png_longjmp(p, 1); };
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, jump, nullptr);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr) {
    png_destroy_write_struct(&png, &info);
    throw Error("WritePng '" + path + "': libpng could not allocate its write structures");
  }
  std::vector<png_bytep> rows(static_cast<size_t>(image.height));
  for (int r = 0; r < image.height; ++r) {
    rows[static_cast<size_t>(r)] = const_cast<png_bytep>(
        image.rgb.data() + static_cast<size_t>(r) * static_cast<size_t>(image.width) * 3);
  }
  // libpng reports errors by longjmp; no C++ objects with destructors are created after here.
  // Its write callback fails on a short fwrite, whose errno (e.g. ENOSPC) says why.
  errno = 0;
  if (setjmp(png_jmpbuf(png))) {
    const int error = errno;
    png_destroy_write_struct(&png, &info);
    throw Error(path + ": writing the PNG failed: " + (error ? std::strerror(error) : "libpng error") +
                " (the file was not written)");
  }
  png_init_io(png, file.stream());
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  file.Commit();
}

}  // namespace s4c::sim
