// The command line's heatmaps (graphbuild/heatmap.hpp), read back as pixels with cairo: the marks
// in their colours, the log scale, the formats.

#include "heatmap.hpp"

#include <cairo.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

namespace {

struct rgb8 {
    int r, g, b;
};

struct picture {
    int width = 0, height = 0;
    std::vector<rgb8> pixels;

    /// Pixels within `tolerance` of `colour` in every channel.
    int count(rgb8 colour, int tolerance = 2) const {
        int n = 0;
        for (const auto& p : pixels)
            n += std::abs(p.r - colour.r) <= tolerance && std::abs(p.g - colour.g) <= tolerance &&
                 std::abs(p.b - colour.b) <= tolerance;
        return n;
    }
};

picture decode_png(const std::string& bytes) {
    std::istringstream in(bytes);
    std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
        cairo_image_surface_create_from_png_stream(
            [](void* closure, unsigned char* data, unsigned int length) {
                auto& stream = *static_cast<std::istringstream*>(closure);
                stream.read(reinterpret_cast<char*>(data), length);
                return stream.gcount() == static_cast<std::streamsize>(length) ? CAIRO_STATUS_SUCCESS
                                                                               : CAIRO_STATUS_READ_ERROR;
            },
            &in),
        &cairo_surface_destroy);
    REQUIRE(cairo_surface_status(surface.get()) == CAIRO_STATUS_SUCCESS);
    picture p;
    p.width = cairo_image_surface_get_width(surface.get());
    p.height = cairo_image_surface_get_height(surface.get());
    const unsigned char* data = cairo_image_surface_get_data(surface.get());
    const int stride = cairo_image_surface_get_stride(surface.get());
    for (int y = 0; y < p.height; ++y)
        for (int x = 0; x < p.width; ++x) {
            const auto pixel = *reinterpret_cast<const std::uint32_t*>(data + y * stride + 4 * x);
            p.pixels.push_back({static_cast<int>(pixel >> 16 & 255), static_cast<int>(pixel >> 8 & 255),
                                static_cast<int>(pixel & 255)});
        }
    return p;
}

std::string drawn(const graphbuild::heatmap_figure& f,
                  graphbuild::figure_format format = graphbuild::figure_format::png) {
    std::ostringstream out;
    graphbuild::write_heatmap(out, f, format);
    return out.str();
}

/// A 40 x 60 map of scores over four decades, 0.01 to 100, rising to the right.
graphbuild::heatmap_figure decades() {
    graphbuild::heatmap_figure f;
    f.values.resize(40, 60);
    for (int r = 0; r < 40; ++r)
        for (int c = 0; c < 60; ++c) f.values(r, c) = static_cast<float>(std::pow(10.0, -2 + 4.0 * c / 59));
    f.rows = graphbuild::frame_axis("A walk: frame, seconds", 1 / 30.0);
    f.columns = graphbuild::frame_axis("B run: frame, seconds", 1 / 30.0);
    return f;
}

constexpr rgb8 transition_red{255, 46, 46}, candidate_cyan{51, 217, 255}, white{255, 255, 255};
constexpr rgb8 viridis_middle{33, 144, 141};  // the ramp's middle stop
constexpr rgb8 viridis_bottom{68, 1, 84}, grey_cell{128, 128, 128};

}  // namespace

TEST_CASE("heatmaps draw kept transitions red, candidates cyan and the threshold as a white contour",
          "[heatmap]") {
    graphbuild::heatmap_figure plain = decades();
    const picture before = decode_png(drawn(plain));
    CHECK(before.count(transition_red, 40) == 0);
    CHECK(before.count(candidate_cyan, 40) == 0);

    graphbuild::heatmap_figure marked = plain;
    marked.transitions = {{10, 10}, {30, 50}};
    marked.candidates = {{5, 5}, {20, 20}, {35, 40}};
    marked.threshold = 1.0;  // the contour: a vertical line at the middle column, the map's height
    const picture after = decode_png(drawn(marked));
    // Each mark a few pixels wide: a cross of two 2-pixel strokes some 9 pixels long, a dot some
    // 6 pixels across (the cells here are 9 pixels).
    CHECK(after.count(transition_red, 40) >= 2 * 20);
    CHECK(after.count(candidate_cyan, 40) >= 3 * 15);
    // The contour: about the map's 360 pixels of height, white. Against the same figure with a
    // threshold under every score (no contour; the same legend but for its number).
    graphbuild::heatmap_figure below_all = marked;
    below_all.threshold = 1e-6;
    const picture no_contour = decode_png(drawn(below_all));
    REQUIRE(no_contour.pixels.size() == after.pixels.size());
    CHECK(after.count(white, 60) - no_contour.count(white, 60) >= 300);
}

TEST_CASE("the log colour scale gives the middle decade the middle of the ramp, the linear one the bottom",
          "[heatmap]") {
    graphbuild::heatmap_figure f = decades();
    const picture log = decode_png(drawn(f));
    f.scale = graphbuild::colour_scale::linear;
    const picture linear = decode_png(drawn(f));
    // On the log scale 1.0 (two decades up of four) sits at the ramp's middle: whole cells of it;
    // on the linear scale 1.0 of 100 is at 1 % of the ramp, and only the colour bar has the middle.
    CHECK(log.count(viridis_middle, 6) > 4 * linear.count(viridis_middle, 6));
    CHECK(log.count(viridis_middle, 6) >= 40 * 9 * 9);
}

TEST_CASE("heatmaps are the same bytes for the same figure, as PNG or SVG", "[heatmap]") {
    graphbuild::heatmap_figure f = decades();
    f.curve = {{0, 0}, {1, 1}, {2, 1}, {39, 59}};
    CHECK(drawn(f) == drawn(f));
    const std::string svg = drawn(f, graphbuild::figure_format::svg);
    CHECK(svg.rfind("<?xml", 0) == 0);
    CHECK(svg.find("<svg") != std::string::npos);
    CHECK(svg == drawn(f, graphbuild::figure_format::svg));
}

TEST_CASE("tables print their values, missing ones are grey, and one cell or a long clip draws too",
          "[heatmap]") {
    // A table: labels instead of frames, a linear scale: 0 off the diagonal (dark), 1 on it.
    graphbuild::heatmap_figure table;
    table.values = Eigen::MatrixXf::Identity(3, 3);
    table.values(0, 2) = std::numeric_limits<float>::quiet_NaN();
    table.rows = table.columns = {"clip", 0, 0, {"walk", "run", "hop"}};
    table.scale = graphbuild::colour_scale::linear;
    const picture quiet = decode_png(drawn(table));
    table.print_values = true;
    const picture printed = decode_png(drawn(table));
    CHECK(printed.width > 3 * 40);
    CHECK(printed.count(grey_cell, 0) >= 40 * 40);  // the missing pair, nothing written in it
    // The values written in: the same picture but for some hundreds of pixels of text.
    REQUIRE(printed.pixels.size() == quiet.pixels.size());
    int differ = 0;
    for (std::size_t k = 0; k < printed.pixels.size(); ++k)
        differ += printed.pixels[k].r != quiet.pixels[k].r || printed.pixels[k].b != quiet.pixels[k].b;
    CHECK(differ > 8 * 30);

    graphbuild::heatmap_figure one;
    one.values = Eigen::MatrixXf::Constant(1, 1, 2.5f);
    one.rows = one.columns = {"clip", 0, 0, {"walk"}};
    one.print_values = true;
    CHECK(decode_png(drawn(one)).width > 40);

    // 6000 frames against 100: three frames to a cell (at most 2048 cells a side), the least of
    // each block drawn, so the one low pair still shows, and the mark on it.
    graphbuild::heatmap_figure tall;
    tall.values = Eigen::MatrixXf::Constant(6000, 100, 10.0f);
    tall.values(4500, 50) = 0.01f;
    tall.transitions = {{4500, 50}};
    tall.rows = graphbuild::frame_axis("A", 1 / 30.0);
    tall.columns = graphbuild::frame_axis("B", 1 / 30.0);
    const picture p = decode_png(drawn(tall));
    CHECK(p.height < 2048 + 300);
    CHECK(p.count(viridis_bottom, 2) >= 1);  // the low pair's cell, the ramp's darkest colour
    CHECK(p.count(transition_red, 40) >= 20);
}
