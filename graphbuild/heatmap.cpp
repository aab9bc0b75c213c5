#include "heatmap.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace graphbuild {
namespace {

struct rgb {
    double r, g, b;
};

/// Viridis (perceptually uniform, colour-blind safe, dark to light), sampled at nine points.
constexpr std::array<rgb, 9> viridis_stops{{{68 / 255., 1 / 255., 84 / 255.},
                                            {71 / 255., 44 / 255., 122 / 255.},
                                            {59 / 255., 81 / 255., 139 / 255.},
                                            {44 / 255., 113 / 255., 142 / 255.},
                                            {33 / 255., 144 / 255., 141 / 255.},
                                            {39 / 255., 173 / 255., 129 / 255.},
                                            {92 / 255., 200 / 255., 99 / 255.},
                                            {170 / 255., 220 / 255., 50 / 255.},
                                            {253 / 255., 231 / 255., 37 / 255.}}};

rgb viridis(double t) {
    t = std::clamp(t, 0.0, 1.0) * (viridis_stops.size() - 1);
    const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(t), viridis_stops.size() - 2);
    const double f = t - static_cast<double>(k);
    const rgb &a = viridis_stops[k], &b = viridis_stops[k + 1];
    return {(1 - f) * a.r + f * b.r, (1 - f) * a.g + f * b.g, (1 - f) * a.b + f * b.b};
}

constexpr rgb black{0, 0, 0}, white{1, 1, 1}, grey{0.35, 0.35, 0.35};
constexpr rgb candidate_colour{0.2, 0.85, 1.0}, transition_colour{1.0, 0.18, 0.18};

std::string format_number(double v) {
    std::array<char, 32> buffer{};
    std::snprintf(buffer.data(), buffer.size(), "%.3g", v);
    return buffer.data();
}

/// A step of 1, 2 or 5 times a power of ten giving at most about `count` ticks over `span`.
double nice_step(double span, int count) {
    const double raw = span / count;
    const double decade = std::pow(10.0, std::floor(std::log10(raw)));
    for (const double m : {1.0, 2.0, 5.0})
        if (m * decade >= raw) return m * decade;
    return 10 * decade;
}

/// Values to positions on the ramp, [0, 1], and the colour bar's ticks.
class colour_map {
  public:
    colour_map(const Eigen::MatrixXf& values, colour_scale scale) {
        std::vector<float> finite;
        for (Eigen::Index k = 0; k < values.size(); ++k)
            if (std::isfinite(values.data()[k])) finite.push_back(values.data()[k]);
        if (finite.empty()) finite.push_back(0);
        std::sort(finite.begin(), finite.end());
        low_ = finite.front();
        high_ = finite.back();
        if (scale == colour_scale::log) {
            const auto positive = std::upper_bound(finite.begin(), finite.end(), 0.0f);
            const auto count = finite.end() - positive;
            if (count > 0) {
                const double p1 =
                    *(positive + static_cast<std::ptrdiff_t>(0.01 * static_cast<double>(count - 1)));
                if (high_ > p1) log_ = true, low_ = p1;
            }
        }
        if (!(high_ > low_)) high_ = low_ + 1;
    }

    double position(double v) const {
        if (!log_) return std::clamp((v - low_) / (high_ - low_), 0.0, 1.0);
        if (!(v > low_)) return 0;
        return std::clamp(std::log(v / low_) / std::log(high_ / low_), 0.0, 1.0);
    }
    bool log() const { return log_; }

    std::vector<double> ticks() const {
        std::vector<double> ticks;
        if (log_) {
            // 1-2-5 per decade; over less than a decade more, over many decades fewer.
            for (const auto& multiples : {std::vector<double>{1, 2, 5},
                                          std::vector<double>{1, 1.5, 2, 3, 5, 7}, std::vector<double>{1}}) {
                ticks.clear();
                for (int k = static_cast<int>(std::floor(std::log10(low_)));
                     k <= static_cast<int>(std::ceil(std::log10(high_))); ++k)
                    for (const double m : multiples) {
                        const double v = m * std::pow(10.0, k);
                        if (v >= low_ * (1 - 1e-9) && v <= high_ * (1 + 1e-9)) ticks.push_back(v);
                    }
                if (ticks.size() >= 3 && ticks.size() <= 9) break;
            }
            if (ticks.size() >= 2) return ticks;
            ticks.clear();
        }
        const double step = nice_step(high_ - low_, 5);
        for (double v = std::ceil(low_ / step) * step; v <= high_ + step * 1e-9; v += step)
            ticks.push_back(std::abs(v) < step * 1e-9 ? 0 : v);
        return ticks;
    }

  private:
    double low_ = 0, high_ = 1;
    bool log_ = false;
};

cairo_status_t write_to_stream(void* closure, const unsigned char* data, unsigned int length) {
    auto& out = *static_cast<std::ostream*>(closure);
    out.write(reinterpret_cast<const char*>(data), length);
    return out ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

/// Text through cairo's own font selection (fontconfig: DejaVu Sans on Debian).
class pen {
  public:
    explicit pen(cairo_t* cr) : cr_(cr) {}

    double width(const std::string& s, double size, bool bold = false) const {
        font(size, bold);
        cairo_text_extents_t e;
        cairo_text_extents(cr_, s.c_str(), &e);
        return e.x_advance;
    }

    /// Draws `s` with (x, y) at the fraction (ax, ay) of its box: 0 left/top, 0.5 centre, 1 right/bottom,
    /// turned by `angle` radians about that point.
    void text(const std::string& s, double x, double y, double ax, double ay, double size, rgb colour,
              bool bold = false, double angle = 0) const {
        font(size, bold);
        cairo_text_extents_t e;
        cairo_text_extents(cr_, s.c_str(), &e);
        cairo_save(cr_);
        cairo_translate(cr_, x, y);
        cairo_rotate(cr_, angle);
        // The box from the font's height (0.72 of the size for capitals), not the glyphs', so
        // that labels in a row share a baseline.
        const double height = 0.72 * size;
        cairo_move_to(cr_, -ax * e.x_advance, height * (1 - ay));
        cairo_set_source_rgb(cr_, colour.r, colour.g, colour.b);
        cairo_show_text(cr_, s.c_str());
        cairo_restore(cr_);
    }

  private:
    void font(double size, bool bold) const {
        cairo_select_font_face(cr_, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                               bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
        cairo_set_font_size(cr_, size);
    }
    cairo_t* cr_;
};

constexpr double tick_size = 12, label_size = 11, title_size = 13, heading_size = 14, tick_length = 5;

/// A tick of an axis: where along it (cells from its start, to the tick's centre) and its labels.
struct tick {
    double at;
    std::string label, second_label;
};

/// The ticks of an axis over `frames` frames drawn `per_cell` to a cell.
std::vector<tick> axis_ticks(const heatmap_axis& axis, int frames, int per_cell) {
    std::vector<tick> ticks;
    if (!axis.labels.empty()) {
        for (int k = 0; k < frames; ++k) ticks.push_back({k + 0.5, axis.labels[k], ""});
        return ticks;
    }
    // A round number of seconds between ticks where that is a whole number of frames (0.5 s at
    // 30 fps), else a round number of frames.
    int step = std::max(1, static_cast<int>(nice_step(std::max(frames, 1), 7)));
    if (axis.frame_time > 0) {
        const double seconds_step = nice_step(std::max(frames, 1) * axis.frame_time, 7) / axis.frame_time;
        if (seconds_step >= 1 && std::abs(seconds_step - std::round(seconds_step)) < 1e-6 * seconds_step)
            step = static_cast<int>(std::round(seconds_step));
    }
    const int first = axis.first_frame, last = axis.first_frame + frames - 1;
    for (int f = (first + step - 1) / step * step; f <= last; f += step) {
        std::array<char, 32> seconds{};
        std::snprintf(seconds.data(), seconds.size(), "%.3g s", f * axis.frame_time);
        ticks.push_back(
            {(f - first + 0.5) / per_cell, std::to_string(f), axis.frame_time > 0 ? seconds.data() : ""});
    }
    return ticks;
}

/// A row's label: the frame, and the seconds in brackets.
std::string row_label(const tick& t) {
    return t.second_label.empty() ? t.label : t.label + " (" + t.second_label + ")";
}

/// The figure's layout, in pixels.
struct layout {
    int cell = 1;
    /// Frames per cell (a long clip's map is drawn with each cell the least of a block of frames)
    /// and the frames along each axis.
    int per_cell = 1, row_frames = 0, column_frames = 0;
    double below = 0, bar_labels = 0;  ///< the column labels' height, the colour bar labels' width
    double left = 0, top = 0, plot_width = 0, plot_height = 0, bar_left = 0, bar_height = 0;
    double row_title_centre = 0;  ///< of the rows' title, which stands vertically left of the plot
    double legend_top = 0;
    int width = 0, height = 0;
};

struct legend_item {
    enum class kind { contour, candidate, transition, curve } shape;
    std::string text;
};

std::vector<legend_item> legend_items(const heatmap_figure& f) {
    std::vector<legend_item> items;
    if (f.threshold)
        items.push_back({legend_item::kind::contour, "threshold " + format_number(*f.threshold)});
    if (!f.candidates.empty())
        items.push_back({legend_item::kind::candidate,
                         f.candidates_name + " (" + std::to_string(f.candidates.size()) + ")"});
    if (!f.transitions.empty())
        items.push_back({legend_item::kind::transition,
                         "kept transitions (" + std::to_string(f.transitions.size()) + ")"});
    if (!f.curve.empty()) items.push_back({legend_item::kind::curve, "blending curve"});
    return items;
}

constexpr double legend_swatch = 22, legend_gap = 18;

/// `f` is the figure as drawn: per_cell frames to a cell, of row_frames x column_frames.
layout lay_out(const heatmap_figure& f, int per_cell, int row_frames, int column_frames, const pen& measure,
               const colour_map& colours) {
    layout l;
    l.per_cell = per_cell, l.row_frames = row_frames, l.column_frames = column_frames;
    const int rows = static_cast<int>(f.values.rows()), cols = static_cast<int>(f.values.cols());
    l.cell = std::clamp(static_cast<int>(std::lround(560.0 / std::max({rows, cols, 1}))), 1, 48);
    if (f.print_values) l.cell = std::max(l.cell, 40);
    l.plot_width = cols * l.cell;
    l.plot_height = rows * l.cell;

    double row_labels = 0;
    for (const auto& t : axis_ticks(f.rows, row_frames, per_cell))
        row_labels = std::max(row_labels, measure.width(row_label(t), tick_size));
    double column_labels = 0;
    for (const auto& t : axis_ticks(f.columns, column_frames, per_cell))
        column_labels = std::max(column_labels, measure.width(t.label, tick_size));
    l.left = 12 + title_size + 10 + row_labels + tick_length + 4;
    l.top = f.title.empty() ? 14 : 14 + heading_size + 14;
    // Column labels of a table stand at 45 degrees; a frame axis has two lines (frame, seconds).
    l.below = f.columns.labels.empty() ? tick_length + 4 + tick_size + 4 + label_size
                                       : tick_length + 4 + column_labels * std::sqrt(0.5) + tick_size;
    for (const double v : colours.ticks())
        l.bar_labels = std::max(l.bar_labels, measure.width(format_number(v), tick_size));
    l.bar_left = l.left + l.plot_width + 24;
    l.bar_height = std::max(l.plot_height, 200.0);
    const double right = 24 + 16 + tick_length + 4 + l.bar_labels + 10 + title_size + 12;

    const auto items = legend_items(f);
    double legend_width = 0;
    for (const auto& item : items)
        legend_width += legend_swatch + 6 + measure.width(item.text, tick_size) + legend_gap;
    const double axis_bottom = l.top + l.plot_height + l.below + 8 + title_size + 10;
    l.legend_top = axis_bottom;
    const double legend_height = items.empty() ? 0 : tick_size + 16;
    const double title_width = measure.width(f.title, heading_size, true);
    l.width = static_cast<int>(std::ceil(
        std::max({l.left + l.plot_width + right, l.left + legend_width + 12, l.left + title_width + 12})));
    // The rows' title stands beside the plot's middle, moved (and the figure made taller) where the
    // plot is shorter than the title: a run's few frames against a long walk.
    const double row_title = measure.width(f.rows.title, title_size);
    l.height = static_cast<int>(std::ceil(
        std::max({axis_bottom + legend_height, l.top + l.bar_height + 14, l.top + row_title + 14})));
    l.row_title_centre =
        std::clamp(l.top + l.plot_height / 2, l.top + row_title / 2, l.height - 14 - row_title / 2);
    return l;
}

void draw_cross(cairo_t* cr, double x, double y, double half) {
    cairo_move_to(cr, x - half, y - half);
    cairo_line_to(cr, x + half, y + half);
    cairo_move_to(cr, x - half, y + half);
    cairo_line_to(cr, x + half, y - half);
}

/// Strokes the current path twice, wide and dark under narrow and bright, so it shows on any colour.
void stroke_outlined(cairo_t* cr, rgb colour, double width) {
    cairo_set_source_rgb(cr, black.r, black.g, black.b);
    cairo_set_line_width(cr, width + 1.6);
    cairo_stroke_preserve(cr);
    cairo_set_source_rgb(cr, colour.r, colour.g, colour.b);
    cairo_set_line_width(cr, width);
    cairo_stroke(cr);
}

void draw_candidate(cairo_t* cr, double x, double y, double radius) {
    cairo_new_sub_path(cr);
    cairo_arc(cr, x, y, radius, 0, 2 * M_PI);
    cairo_set_source_rgb(cr, candidate_colour.r, candidate_colour.g, candidate_colour.b);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, black.r, black.g, black.b);
    cairo_set_line_width(cr, 0.8);
    cairo_stroke(cr);
}

void draw(cairo_t* cr, const heatmap_figure& f, const layout& l, const colour_map& colours) {
    const pen p(cr);
    const int rows = static_cast<int>(f.values.rows()), cols = static_cast<int>(f.values.cols());
    const double cell = l.cell;
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    if (!f.title.empty()) p.text(f.title, l.left, 14, 0, 0, heading_size, black, true);

    // The cells, as an image one pixel per pixel (scaling it would blur it in some SVG viewers).
    if (rows > 0 && cols > 0) {
        const int w = static_cast<int>(l.plot_width), h = static_cast<int>(l.plot_height);
        std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> image(
            cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h), &cairo_surface_destroy);
        if (cairo_surface_status(image.get()) != CAIRO_STATUS_SUCCESS)
            throw std::runtime_error(std::string("cairo could not make the map's ") + std::to_string(w) +
                                     " x " + std::to_string(h) +
                                     " image: " + cairo_status_to_string(cairo_surface_status(image.get())));
        cairo_surface_flush(image.get());
        unsigned char* data = cairo_image_surface_get_data(image.get());
        const int stride = cairo_image_surface_get_stride(image.get());
        for (int r = 0; r < rows; ++r)
            for (int c = 0; c < cols; ++c) {
                const float v = f.values(r, c);
                const rgb colour = std::isfinite(v) ? viridis(colours.position(v)) : rgb{0.5, 0.5, 0.5};
                const auto pixel = (0xffu << 24) |
                                   (static_cast<unsigned>(std::lround(colour.r * 255)) << 16) |
                                   (static_cast<unsigned>(std::lround(colour.g * 255)) << 8) |
                                   static_cast<unsigned>(std::lround(colour.b * 255));
                for (int y = r * l.cell; y < (r + 1) * l.cell; ++y) {
                    auto* line =
                        reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
                    std::fill(line + c * l.cell, line + (c + 1) * l.cell, pixel);
                }
            }
        cairo_surface_mark_dirty(image.get());
        cairo_set_source_surface(cr, image.get(), l.left, l.top);
        cairo_paint(cr);
    }
    if (f.print_values)
        for (int r = 0; r < rows; ++r)
            for (int c = 0; c < cols; ++c) {
                if (!std::isfinite(f.values(r, c))) continue;
                const double t = colours.position(f.values(r, c));
                p.text(format_number(f.values(r, c)), l.left + (c + 0.5) * cell, l.top + (r + 0.5) * cell,
                       0.5, 0.5, label_size, t < 0.6 ? white : black);
            }
    const auto centre_x = [&](double column) { return l.left + (column + 0.5) * cell; };
    const auto centre_y = [&](double row) { return l.top + (row + 0.5) * cell; };

    // The threshold's contour: the cell edges between a pair below it and one at or above it.
    if (f.threshold) {
        const auto below = [&](int r, int c) { return f.values(r, c) < *f.threshold; };
        for (int r = 0; r < rows; ++r)
            for (int c = 0; c < cols; ++c) {
                if (c + 1 < cols && below(r, c) != below(r, c + 1)) {
                    cairo_move_to(cr, l.left + (c + 1) * cell, l.top + r * cell);
                    cairo_rel_line_to(cr, 0, cell);
                }
                if (r + 1 < rows && below(r, c) != below(r + 1, c)) {
                    cairo_move_to(cr, l.left + c * cell, l.top + (r + 1) * cell);
                    cairo_rel_line_to(cr, cell, 0);
                }
            }
        cairo_set_source_rgb(cr, white.r, white.g, white.b);
        cairo_set_line_width(cr, std::clamp(cell * 0.2, 1.0, 2.5));
        cairo_set_line_cap(cr, CAIRO_LINE_CAP_SQUARE);
        cairo_stroke(cr);
        cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    }
    const double radius = std::clamp(cell * 0.35, 2.5, 8.0), half = std::clamp(cell * 0.45, 4.0, 10.0);
    for (const auto& [r, c] : f.candidates) draw_candidate(cr, centre_x(c), centre_y(r), radius);
    if (!f.curve.empty()) {
        for (std::size_t k = 0; k < f.curve.size(); ++k) {
            const auto [r, c] = f.curve[k];
            const bool step =
                k > 0 && std::abs(r - f.curve[k - 1].first) <= 1 && std::abs(c - f.curve[k - 1].second) <= 1;
            (step ? cairo_line_to : cairo_move_to)(cr, centre_x(c), centre_y(r));
        }
        cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
        stroke_outlined(cr, transition_colour, std::clamp(cell * 0.25, 1.5, 3.0));
    }
    for (const auto& [r, c] : f.transitions) draw_cross(cr, centre_x(c), centre_y(r), half);
    if (!f.transitions.empty()) stroke_outlined(cr, transition_colour, 2.2);

    // The frame.
    cairo_rectangle(cr, l.left - 0.5, l.top - 0.5, l.plot_width + 1, l.plot_height + 1);
    cairo_set_source_rgb(cr, black.r, black.g, black.b);
    cairo_set_line_width(cr, 1);
    cairo_stroke(cr);

    // The axes: ticks, labels and titles.
    const double bottom = l.top + l.plot_height;
    for (const auto& t : axis_ticks(f.columns, l.column_frames, l.per_cell)) {
        const double x = l.left + t.at * cell;
        cairo_move_to(cr, x, bottom + 0.5);
        cairo_rel_line_to(cr, 0, tick_length);
        if (f.columns.labels.empty()) {
            p.text(t.label, x, bottom + tick_length + 4, 0.5, 0, tick_size, black);
            p.text(t.second_label, x, bottom + tick_length + 4 + tick_size + 4, 0.5, 0, label_size, grey);
        } else {
            p.text(t.label, x, bottom + tick_length + 4, 1, 0.5, tick_size, black, false, -M_PI / 4);
        }
    }
    for (const auto& t : axis_ticks(f.rows, l.row_frames, l.per_cell)) {
        const double y = l.top + t.at * cell;
        cairo_move_to(cr, l.left - 0.5, y);
        cairo_rel_line_to(cr, -tick_length, 0);
        p.text(row_label(t), l.left - tick_length - 4, y, 1, 0.5, tick_size, black);
    }
    cairo_set_line_width(cr, 1);
    cairo_stroke(cr);
    p.text(f.columns.title, l.left + l.plot_width / 2, bottom + l.below + 8, 0.5, 0, title_size, black);
    p.text(f.rows.title, 12, l.row_title_centre, 0.5, 0, title_size, black, false, -M_PI / 2);

    // The colour bar, top the highest value, and its ticks.
    cairo_pattern_t* ramp = cairo_pattern_create_linear(0, l.top + l.bar_height, 0, l.top);
    for (std::size_t k = 0; k < viridis_stops.size(); ++k)
        cairo_pattern_add_color_stop_rgb(ramp, static_cast<double>(k) / (viridis_stops.size() - 1),
                                         viridis_stops[k].r, viridis_stops[k].g, viridis_stops[k].b);
    cairo_rectangle(cr, l.bar_left, l.top, 16, l.bar_height);
    cairo_set_source(cr, ramp);
    cairo_fill_preserve(cr);
    cairo_pattern_destroy(ramp);
    cairo_set_source_rgb(cr, black.r, black.g, black.b);
    cairo_stroke(cr);
    for (const double v : colours.ticks()) {
        const double y = l.top + (1 - colours.position(v)) * l.bar_height;
        cairo_move_to(cr, l.bar_left + 16, y);
        cairo_rel_line_to(cr, tick_length, 0);
        p.text(format_number(v), l.bar_left + 16 + tick_length + 4, y, 0, 0.5, tick_size, black);
    }
    cairo_stroke(cr);
    p.text(f.value_name + (colours.log() ? " (log scale)" : ""),
           l.bar_left + 16 + tick_length + 4 + l.bar_labels + 10, l.top + l.bar_height / 2, 0.5, 0,
           title_size, black, false, -M_PI / 2);

    // The legend, a row under the map.
    double x = l.left;
    const double y = l.legend_top + tick_size / 2 + 4;
    for (const auto& item : legend_items(f)) {
        const double mid = x + legend_swatch / 2;
        switch (item.shape) {
            case legend_item::kind::contour: {
                const rgb dark = viridis(0.1);
                cairo_rectangle(cr, x, y - 7, legend_swatch, 14);
                cairo_set_source_rgb(cr, dark.r, dark.g, dark.b);
                cairo_fill(cr);
                cairo_move_to(cr, x + 2, y);
                cairo_line_to(cr, x + legend_swatch - 2, y);
                cairo_set_source_rgb(cr, white.r, white.g, white.b);
                cairo_set_line_width(cr, 2);
                cairo_stroke(cr);
                break;
            }
            case legend_item::kind::candidate:
                draw_candidate(cr, mid, y, 4);
                break;
            case legend_item::kind::transition:
                draw_cross(cr, mid, y, 5);
                stroke_outlined(cr, transition_colour, 2.2);
                break;
            case legend_item::kind::curve:
                cairo_move_to(cr, x + 2, y);
                cairo_line_to(cr, x + legend_swatch - 2, y);
                stroke_outlined(cr, transition_colour, 2);
                break;
        }
        p.text(item.text, x + legend_swatch + 6, y, 0, 0.5, tick_size, black);
        x += legend_swatch + 6 + p.width(item.text, tick_size) + legend_gap;
    }
}

/// cairo names an SVG's images and surfaces by counters global to the process: numbered again in
/// the order they appear, so that the same figure gives the same bytes whatever was drawn before.
std::string renumber_svg_ids(const std::string& svg) {
    static const std::regex reference(R"((id="|#)(image|surface|pattern|clip|mask|source)(\d+))");
    std::map<std::string, int> numbers;
    std::string renumbered;
    auto last = svg.cbegin();
    for (auto m = std::sregex_iterator(svg.begin(), svg.end(), reference); m != std::sregex_iterator(); ++m) {
        const std::string name = (*m)[2].str() + (*m)[3].str();
        const auto [at, added] = numbers.try_emplace(name, static_cast<int>(numbers.size()) + 1);
        renumbered.append(last, (*m)[0].first);
        renumbered += (*m)[1].str() + (*m)[2].str() + std::to_string(at->second);
        last = (*m)[0].second;
    }
    renumbered.append(last, svg.cend());
    return renumbered;
}

/// A long clip's figure with `per_cell` frames to a cell: each cell the least of its block (so
/// that low scores, where transitions are, stay in sight), the marks moved with their cells.
heatmap_figure in_blocks(const heatmap_figure& f, int per_cell) {
    heatmap_figure shown = f;
    const auto cells = [&](Eigen::Index frames) { return (frames + per_cell - 1) / per_cell; };
    shown.values.setConstant(cells(f.values.rows()), cells(f.values.cols()),
                             std::numeric_limits<float>::quiet_NaN());
    for (Eigen::Index r = 0; r < f.values.rows(); ++r)
        for (Eigen::Index c = 0; c < f.values.cols(); ++c) {
            float& cell = shown.values(r / per_cell, c / per_cell);
            const float v = f.values(r, c);
            if (std::isfinite(v) && !(cell <= v)) cell = v;
        }
    for (auto* marks : {&shown.candidates, &shown.transitions, &shown.curve})
        for (auto& [r, c] : *marks) r /= per_cell, c /= per_cell;
    return shown;
}

/// The most cells along a side: a longer clip's frames are drawn several to a cell (cairo's
/// images stop at 32767 pixels a side, and a map much larger than a screen helps nobody).
constexpr int max_cells = 2048;

void write_heatmap_to(std::ostream& out, const heatmap_figure& original, figure_format format) {
    const int row_frames = static_cast<int>(original.values.rows());
    const int column_frames = static_cast<int>(original.values.cols());
    const bool frames = original.rows.labels.empty() && original.columns.labels.empty();
    const int per_cell =
        frames ? std::max(1, (std::max(row_frames, column_frames) + max_cells - 1) / max_cells) : 1;
    const heatmap_figure reduced = per_cell > 1 ? in_blocks(original, per_cell) : heatmap_figure{};
    const heatmap_figure& figure = per_cell > 1 ? reduced : original;
    const colour_map colours(figure.values, figure.scale);
    // Text is measured on a scratch surface, so that PNG and SVG get the same layout.
    std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> scratch(
        cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1), &cairo_surface_destroy);
    std::unique_ptr<cairo_t, decltype(&cairo_destroy)> measuring(cairo_create(scratch.get()), &cairo_destroy);
    const layout l = lay_out(figure, per_cell, row_frames, column_frames, pen(measuring.get()), colours);

    std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
        format == figure_format::svg
            ? cairo_svg_surface_create_for_stream(write_to_stream, &out, l.width, l.height)
            : cairo_image_surface_create(CAIRO_FORMAT_RGB24, l.width, l.height),
        &cairo_surface_destroy);
    if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
        throw std::runtime_error(std::string("cairo could not make a ") + std::to_string(l.width) + " x " +
                                 std::to_string(l.height) +
                                 " picture: " + cairo_status_to_string(cairo_surface_status(surface.get())));
    {
        std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr(cairo_create(surface.get()), &cairo_destroy);
        draw(cr.get(), figure, l, colours);
        if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS)
            throw std::runtime_error(std::string("cairo could not draw the heatmap: ") +
                                     cairo_status_to_string(cairo_status(cr.get())));
    }
    cairo_status_t status = CAIRO_STATUS_SUCCESS;
    if (format == figure_format::png)
        status = cairo_surface_write_to_png_stream(surface.get(), write_to_stream, &out);
    cairo_surface_finish(surface.get());
    if (status == CAIRO_STATUS_SUCCESS) status = cairo_surface_status(surface.get());
    // A stream that failed is the caller's to report, with its path (motion::output_files).
    if (status != CAIRO_STATUS_SUCCESS && out)
        throw std::runtime_error(std::string("cairo could not write the heatmap: ") +
                                 cairo_status_to_string(status));
}

}  // namespace

void write_heatmap(std::ostream& out, const heatmap_figure& figure, figure_format format) {
    if (format == figure_format::svg) {
        std::ostringstream svg;
        write_heatmap_to(svg, figure, format);
        out << renumber_svg_ids(svg.str());
    } else {
        write_heatmap_to(out, figure, format);
    }
}

void add_heatmap_outputs(motion::output_files& outputs, const std::string& png, const std::string& svg,
                         const heatmap_figure& figure) {
    if (!png.empty())
        outputs.add(png, [&figure](std::ostream& out) { write_heatmap(out, figure, figure_format::png); });
    if (!svg.empty())
        outputs.add(svg, [&figure](std::ostream& out) { write_heatmap(out, figure, figure_format::svg); });
}

}  // namespace graphbuild
