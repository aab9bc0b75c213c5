#include "heatmap.hpp"

#include <png.h>

#include <array>
#include <cstdio>
#include <motion/files.hpp>
#include <motion/input_error.hpp>
#include <ostream>
#include <string>

namespace graphbuild {
namespace {

using rgb = std::array<std::uint8_t, 3>;

/// Viridis (perceptually uniform, colour-blind safe), sampled at nine points.
rgb viridis(double t) {
    static constexpr std::array<rgb, 9> ramp{{{68, 1, 84},
                                              {71, 44, 122},
                                              {59, 81, 139},
                                              {44, 113, 142},
                                              {33, 144, 141},
                                              {39, 173, 129},
                                              {92, 200, 99},
                                              {170, 220, 50},
                                              {253, 231, 37}}};
    t = std::clamp(t, 0.0, 1.0) * (ramp.size() - 1);
    const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(t), ramp.size() - 2);
    const double f = t - static_cast<double>(k);
    rgb out{};
    for (int c = 0; c < 3; ++c)
        out[c] = static_cast<std::uint8_t>(std::lround((1 - f) * ramp[k][c] + f * ramp[k + 1][c]));
    return out;
}

/// A 3 x 5 pixel font for the legend's numbers; each glyph is five rows of three bits.
std::array<std::uint8_t, 5> glyph(char c) {
    switch (c) {
        case '0':
            return {7, 5, 5, 5, 7};
        case '1':
            return {2, 6, 2, 2, 7};
        case '2':
            return {7, 1, 7, 4, 7};
        case '3':
            return {7, 1, 7, 1, 7};
        case '4':
            return {5, 5, 7, 1, 1};
        case '5':
            return {7, 4, 7, 1, 7};
        case '6':
            return {7, 4, 7, 5, 7};
        case '7':
            return {7, 1, 1, 1, 1};
        case '8':
            return {7, 5, 7, 5, 7};
        case '9':
            return {7, 5, 7, 1, 7};
        case '.':
            return {0, 0, 0, 0, 2};
        case '-':
            return {0, 0, 7, 0, 0};
        case '+':
            return {0, 2, 7, 2, 0};
        case 'e':
            return {0, 7, 7, 4, 7};
        default:
            return {0, 0, 0, 0, 0};
    }
}

class image {
  public:
    image(int width, int height)
        : width_(width),
          height_(height),
          pixels_(static_cast<std::size_t>(width) * height, {255, 255, 255}) {}
    void set(int x, int y, rgb colour) {
        if (x >= 0 && y >= 0 && x < width_ && y < height_)
            pixels_[static_cast<std::size_t>(y) * width_ + x] = colour;
    }
    void text(int x, int y, const std::string& s, int scale) {
        for (const char c : s) {
            const auto g = glyph(c);
            for (int row = 0; row < 5; ++row)
                for (int col = 0; col < 3; ++col)
                    if (g[row] & (4 >> col))
                        for (int dy = 0; dy < scale; ++dy)
                            for (int dx = 0; dx < scale; ++dx)
                                set(x + col * scale + dx, y + row * scale + dy, {0, 0, 0});
            x += 4 * scale;
        }
    }
    void write_png(std::ostream& out) const {
        png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
        png_infop info = png ? png_create_info_struct(png) : nullptr;
        if (!png || !info || setjmp(png_jmpbuf(png))) {
            png_destroy_write_struct(&png, &info);
            throw std::runtime_error("libpng could not encode the heatmap");
        }
        png_set_write_fn(
            png, &out,
            [](png_structp p, png_bytep data, png_size_t length) {
                static_cast<std::ostream*>(png_get_io_ptr(p))
                    ->write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(length));
            },
            nullptr);
        png_set_IHDR(png, info, width_, height_, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                     PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
        png_write_info(png, info);
        for (int y = 0; y < height_; ++y)
            png_write_row(png, reinterpret_cast<png_const_bytep>(pixels_.data() +
                                                                 static_cast<std::size_t>(y) * width_));
        png_write_end(png, nullptr);
        png_destroy_write_struct(&png, &info);
    }

  private:
    int width_, height_;
    std::vector<rgb> pixels_;
};

std::string format_value(double v) {
    std::array<char, 32> buffer{};
    std::snprintf(buffer.data(), buffer.size(), "%.3g", v);
    return buffer.data();
}

}  // namespace

void write_heatmap_png(std::ostream& out, const Eigen::MatrixXf& scores, const heatmap_marks& marks,
                       int scale) {
    scale = std::max(1, scale);
    const int rows = static_cast<int>(scores.rows()) * scale;
    const int cols = static_cast<int>(scores.cols()) * scale;
    const double low = scores.size() ? scores.minCoeff() : 0;
    const double high = scores.size() ? scores.maxCoeff() : 1;
    const double span = high > low ? high - low : 1;
    constexpr int legend_width = 90, bar_width = 12, margin = 6, text_scale = 2;
    const int legend_height = std::max(rows, 60);
    image img(cols + legend_width, legend_height);
    for (int y = 0; y < rows; ++y)
        for (int x = 0; x < cols; ++x) img.set(x, y, viridis((scores(y / scale, x / scale) - low) / span));
    // Marks sit at the centre of their pair's pixels.
    const auto at = [&](int frame) { return frame * scale + scale / 2; };
    for (const auto& [i, j] : marks.curve)
        for (int d = -(scale / 4); d <= scale / 4; ++d)
            for (int e = -(scale / 4); e <= scale / 4; ++e) img.set(at(j) + e, at(i) + d, {230, 30, 30});
    for (const auto& [i, j] : marks.minima) {
        img.set(at(j), at(i), {255, 255, 255});
        for (const auto& [di, dj] : {std::pair{0, 1}, {1, 0}, {0, -1}, {-1, 0}})
            img.set(at(j) + dj, at(i) + di, {255, 255, 255});
    }
    for (const auto& [i, j] : marks.transitions)
        for (int d = -3; d <= 3; ++d) {
            img.set(at(j) + d, at(i) + d, {230, 30, 30});
            img.set(at(j) + d, at(i) - d, {230, 30, 30});
        }
    // The legend: a bar from the highest score (top) to the lowest (bottom), the range beside it.
    const int bar_x = cols + margin;
    const int bar_top = margin, bar_bottom = legend_height - margin;
    for (int y = bar_top; y < bar_bottom; ++y)
        for (int x = bar_x; x < bar_x + bar_width; ++x)
            img.set(x, y,
                    viridis(1.0 - static_cast<double>(y - bar_top) / std::max(1, bar_bottom - bar_top - 1)));
    img.text(bar_x + bar_width + 3, bar_top, format_value(high), text_scale);
    img.text(bar_x + bar_width + 3, bar_bottom - 5 * text_scale, format_value(low), text_scale);
    img.write_png(out);
}

}  // namespace graphbuild
