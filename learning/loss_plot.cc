// write_loss_plot: a small raster plotter (lines, axes, ticks, legend, a 5 x 7 bitmap font drawn
// at twice its size) so that `dvr train` needs no plotting tool; encoded by geometry/png.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "geometry/png.h"
#include "learning/training.h"

namespace dvr::learning {

namespace {

struct Rgb {
  std::uint8_t r, g, b;
};

// Rows top to bottom, 5 bits each (bit 4 = leftmost column).
const std::map<char, std::array<std::uint8_t, 7>>& font() {
  static const std::map<char, std::array<std::uint8_t, 7>> glyphs = {
      {'0', {0b01110, 0b10001, 0b10011, 0b10101, 0b11001, 0b10001, 0b01110}},
      {'1', {0b00100, 0b01100, 0b00100, 0b00100, 0b00100, 0b00100, 0b01110}},
      {'2', {0b01110, 0b10001, 0b00001, 0b00010, 0b00100, 0b01000, 0b11111}},
      {'3', {0b11111, 0b00010, 0b00100, 0b00010, 0b00001, 0b10001, 0b01110}},
      {'4', {0b00010, 0b00110, 0b01010, 0b10010, 0b11111, 0b00010, 0b00010}},
      {'5', {0b11111, 0b10000, 0b11110, 0b00001, 0b00001, 0b10001, 0b01110}},
      {'6', {0b00110, 0b01000, 0b10000, 0b11110, 0b10001, 0b10001, 0b01110}},
      {'7', {0b11111, 0b00001, 0b00010, 0b00100, 0b01000, 0b01000, 0b01000}},
      {'8', {0b01110, 0b10001, 0b10001, 0b01110, 0b10001, 0b10001, 0b01110}},
      {'9', {0b01110, 0b10001, 0b10001, 0b01111, 0b00001, 0b00010, 0b01100}},
      {'.', {0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b01100, 0b01100}},
      {'-', {0b00000, 0b00000, 0b00000, 0b11111, 0b00000, 0b00000, 0b00000}},
      {'+', {0b00000, 0b00100, 0b00100, 0b11111, 0b00100, 0b00100, 0b00000}},
      {':', {0b00000, 0b01100, 0b01100, 0b00000, 0b01100, 0b01100, 0b00000}},
      {'(', {0b00010, 0b00100, 0b01000, 0b01000, 0b01000, 0b00100, 0b00010}},
      {')', {0b01000, 0b00100, 0b00010, 0b00010, 0b00010, 0b00100, 0b01000}},
      {'/', {0b00001, 0b00010, 0b00010, 0b00100, 0b01000, 0b01000, 0b10000}},
      {' ', {0, 0, 0, 0, 0, 0, 0}},
      {'A', {0b01110, 0b10001, 0b10001, 0b11111, 0b10001, 0b10001, 0b10001}},
      {'B', {0b11110, 0b10001, 0b10001, 0b11110, 0b10001, 0b10001, 0b11110}},
      {'C', {0b01110, 0b10001, 0b10000, 0b10000, 0b10000, 0b10001, 0b01110}},
      {'D', {0b11100, 0b10010, 0b10001, 0b10001, 0b10001, 0b10010, 0b11100}},
      {'E', {0b11111, 0b10000, 0b10000, 0b11110, 0b10000, 0b10000, 0b11111}},
      {'F', {0b11111, 0b10000, 0b10000, 0b11110, 0b10000, 0b10000, 0b10000}},
      {'G', {0b01110, 0b10001, 0b10000, 0b10111, 0b10001, 0b10001, 0b01111}},
      {'H', {0b10001, 0b10001, 0b10001, 0b11111, 0b10001, 0b10001, 0b10001}},
      {'I', {0b01110, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b01110}},
      {'J', {0b00111, 0b00010, 0b00010, 0b00010, 0b00010, 0b10010, 0b01100}},
      {'K', {0b10001, 0b10010, 0b10100, 0b11000, 0b10100, 0b10010, 0b10001}},
      {'L', {0b10000, 0b10000, 0b10000, 0b10000, 0b10000, 0b10000, 0b11111}},
      {'M', {0b10001, 0b11011, 0b10101, 0b10101, 0b10001, 0b10001, 0b10001}},
      {'N', {0b10001, 0b10001, 0b11001, 0b10101, 0b10011, 0b10001, 0b10001}},
      {'O', {0b01110, 0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b01110}},
      {'P', {0b11110, 0b10001, 0b10001, 0b11110, 0b10000, 0b10000, 0b10000}},
      {'Q', {0b01110, 0b10001, 0b10001, 0b10001, 0b10101, 0b10010, 0b01101}},
      {'R', {0b11110, 0b10001, 0b10001, 0b11110, 0b10100, 0b10010, 0b10001}},
      {'S', {0b01111, 0b10000, 0b10000, 0b01110, 0b00001, 0b00001, 0b11110}},
      {'T', {0b11111, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100}},
      {'U', {0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b01110}},
      {'V', {0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b01010, 0b00100}},
      {'W', {0b10001, 0b10001, 0b10001, 0b10101, 0b10101, 0b10101, 0b01010}},
      {'X', {0b10001, 0b10001, 0b01010, 0b00100, 0b01010, 0b10001, 0b10001}},
      {'Y', {0b10001, 0b10001, 0b10001, 0b01010, 0b00100, 0b00100, 0b00100}},
      {'Z', {0b11111, 0b00001, 0b00010, 0b00100, 0b01000, 0b10000, 0b11111}},
  };
  return glyphs;
}

constexpr int kScale = 2;                        // font pixels per glyph pixel
constexpr int kCharWidth = 6 * kScale;           // 5 columns + 1 spacing
constexpr int kCharHeight = 7 * kScale;

class Canvas {
 public:
  Canvas(int w, int h) : w_(w), h_(h), px_(static_cast<std::size_t>(w) * h * 3, 255) {}

  void set(int x, int y, Rgb c) {
    if (x < 0 || y < 0 || x >= w_ || y >= h_) return;
    std::uint8_t* p = &px_[(static_cast<std::size_t>(y) * w_ + x) * 3];
    p[0] = c.r;
    p[1] = c.g;
    p[2] = c.b;
  }
  void rect(int x0, int y0, int x1, int y1, Rgb c) {
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) set(x, y, c);
    }
  }
  // A line `thickness` pixels wide (Bresenham with a square pen); dashed draws 6 on, 4 off.
  void line(int x0, int y0, int x1, int y1, Rgb c, int thickness = 1, bool dashed = false) {
    const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
    const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
    int err = dx + dy, step = 0;
    for (;;) {
      if (!dashed || step % 10 < 6) rect(x0, y0, x0 + thickness - 1, y0 + thickness - 1, c);
      ++step;
      if (x0 == x1 && y0 == y1) break;
      const int e2 = 2 * err;
      if (e2 >= dy) {
        err += dy;
        x0 += sx;
      }
      if (e2 <= dx) {
        err += dx;
        y0 += sy;
      }
    }
  }
  void text(int x, int y, const std::string& s, Rgb c) {
    for (char ch : s) {
      const char u = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      auto it = font().find(u);
      if (it != font().end()) {
        for (int row = 0; row < 7; ++row) {
          for (int col = 0; col < 5; ++col) {
            if (it->second[row] & (1 << (4 - col))) {
              rect(x + col * kScale, y + row * kScale, x + col * kScale + kScale - 1, y + row * kScale + kScale - 1, c);
            }
          }
        }
      }
      x += kCharWidth;
    }
  }
  int width() const { return w_; }
  int height() const { return h_; }
  const std::vector<std::uint8_t>& pixels() const { return px_; }

 private:
  int w_, h_;
  std::vector<std::uint8_t> px_;
};

std::string number(double v) {
  char buf[32];
  if (v != 0 && (std::fabs(v) < 1e-3 || std::fabs(v) >= 1e5)) {
    std::snprintf(buf, sizeof buf, "%.1e", v);
  } else {
    std::snprintf(buf, sizeof buf, "%.4g", v);
  }
  return buf;
}

// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `ticks` intervals.
double nice_step(double range, int ticks) {
  const double raw = range / ticks;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * mag;
}

struct Series {
  std::string label;
  Rgb color;
  std::vector<double> y;  // per epoch, NaN = missing
  bool dashed = false;
};

// One panel: axes box [x0, x1] x [y0, y1] in pixels, epochs on x, values on y.
void panel(Canvas& c, int x0, int y0, int x1, int y1, const std::string& title, const std::vector<int>& epochs,
           const std::vector<Series>& series, double lo, double hi) {
  const Rgb black{0, 0, 0}, grid{225, 225, 225};
  if (!(hi > lo)) hi = lo + 1;
  const double e_lo = epochs.size() > 1 ? epochs.front() : epochs.front() - 0.5;
  const double e_hi = epochs.size() > 1 ? epochs.back() : epochs.front() + 0.5;
  auto px = [&](double e) { return x0 + static_cast<int>(std::lround((e - e_lo) / (e_hi - e_lo) * (x1 - x0))); };
  auto py = [&](double v) { return y1 - static_cast<int>(std::lround((v - lo) / (hi - lo) * (y1 - y0))); };
  // Grid and y ticks.
  const double ystep = nice_step(hi - lo, 5);
  for (double v = std::ceil(lo / ystep) * ystep; v <= hi + 1e-9 * ystep; v += ystep) {
    const int y = py(v);
    c.line(x0, y, x1, y, grid);
    c.line(x0 - 5, y, x0, y, black);
    const std::string t = number(std::fabs(v) < 1e-12 * ystep ? 0.0 : v);
    c.text(x0 - 8 - kCharWidth * static_cast<int>(t.size()), y - kCharHeight / 2, t, black);
  }
  // x ticks at integer epochs.
  const double xstep = std::max(1.0, nice_step(std::max(1.0, e_hi - e_lo), 8));
  for (double e = std::ceil(e_lo / xstep) * xstep; e <= e_hi + 1e-9; e += xstep) {
    const int x = px(e);
    c.line(x, y1, x, y1 + 5, black);
    const std::string t = number(e);
    c.text(x - kCharWidth * static_cast<int>(t.size()) / 2, y1 + 10, t, black);
  }
  c.line(x0, y0, x0, y1, black, 2);
  c.line(x0, y1, x1, y1, black, 2);
  c.text(x0, y0 - kCharHeight - 8, title, black);
  // Curves with point markers (a single epoch still shows).
  for (const Series& s : series) {
    int last_x = 0, last_y = 0;
    bool have_last = false;
    for (std::size_t i = 0; i < epochs.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.y[i])) {
        have_last = false;
        continue;
      }
      const int x = px(epochs[i]), y = py(std::clamp(s.y[i], lo, hi));
      if (have_last) c.line(last_x, last_y, x, y, s.color, 2, s.dashed);
      c.rect(x - 3, y - 3, x + 3, y + 3, s.color);
      last_x = x;
      last_y = y;
      have_last = true;
    }
  }
  // Legend to the right of the panel, so that it never hides a curve.
  const int rows = static_cast<int>(series.size());
  const int lx = x1 + 24, lx1 = c.width() - 10;
  const int ly0 = y0, ly1 = y0 + rows * (kCharHeight + 8) + 8;
  c.line(lx, ly0, lx1, ly0, black);
  c.line(lx, ly1, lx1, ly1, black);
  c.line(lx, ly0, lx, ly1, black);
  c.line(lx1, ly0, lx1, ly1, black);
  int ly = ly0 + 8;
  for (const Series& s : series) {
    c.line(lx + 8, ly + kCharHeight / 2, lx + 36, ly + kCharHeight / 2, s.color, 3, s.dashed);
    c.text(lx + 44, ly, s.label, black);
    ly += kCharHeight + 8;
  }
}

}  // namespace

void write_loss_plot(const std::string& path, const std::vector<EpochMetrics>& history) {
  DVR_DEMAND(!history.empty(), "write_loss_plot: no epochs");
  Canvas c(1000, 760);
  std::vector<int> epochs;
  Series train{"train loss", {31, 119, 180}, {}}, val{"validation loss", {214, 39, 40}, {}, true};
  Series acc{"accuracy", {44, 160, 44}, {}}, prec{"precision", {148, 103, 189}, {}}, rec{"recall", {255, 127, 14}, {}},
      auc{"ROC AUC", {23, 190, 207}, {}, true};
  double hi = 0;
  for (const auto& e : history) {
    epochs.push_back(e.epoch);
    train.y.push_back(e.train_loss);
    val.y.push_back(e.validation_loss);
    acc.y.push_back(e.validation.accuracy);
    prec.y.push_back(e.validation.precision);
    rec.y.push_back(e.validation.recall);
    auc.y.push_back(e.validation.auc);
    for (double v : {e.train_loss, e.validation_loss}) {
      if (std::isfinite(v)) hi = std::max(hi, v);
    }
  }
  const int left = 110, right = c.width() - 290;
  panel(c, left, 50, right, 330, "loss per epoch", epochs, {train, val}, 0, hi > 0 ? hi * 1.05 : 1);
  panel(c, left, 420, right, 700, "validation metrics (feasible class)", epochs, {acc, prec, rec, auc}, 0, 1.0);
  c.text((left + right) / 2 - kCharWidth * 2, c.height() - 28, "epoch", Rgb{0, 0, 0});
  core::write_file_atomically(path, geometry::encode_png_rgb8(c.width(), c.height(), c.pixels()), true);
}

}  // namespace dvr::learning
