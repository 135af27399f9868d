#include "scenes/textures.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "core/random.hpp"

namespace rgbdlab::scenes {
namespace {

using Color = Eigen::Vector3f;

// a float RGB image whose drawing wraps around the edges, so every texture tiles seamlessly
class Canvas {
 public:
  explicit Canvas(int size, const Color& fill)
      : size_(size), pixels_(static_cast<size_t>(size) * size, fill) {}

  int size() const { return size_; }
  Color& at(int x, int y) { return pixels_[Index(x, y)]; }

  void Blend(int x, int y, const Color& c, float alpha) {
    Color& p = pixels_[Index(x, y)];
    p = (1.0f - alpha) * p + alpha * c;
  }

  void FillRect(double x0, double y0, double w, double h, const Color& c, float alpha = 1.0f) {
    const int xa = static_cast<int>(std::lround(x0)), ya = static_cast<int>(std::lround(y0));
    const int xb = static_cast<int>(std::lround(x0 + w)),
              yb = static_cast<int>(std::lround(y0 + h));
    for (int y = ya; y < yb; ++y) {
      for (int x = xa; x < xb; ++x) Blend(x, y, c, alpha);
    }
  }

  void FillEllipse(double cx, double cy, double rx, double ry, const Color& c, float alpha = 1.0f) {
    for (int y = static_cast<int>(cy - ry); y <= static_cast<int>(cy + ry); ++y) {
      for (int x = static_cast<int>(cx - rx); x <= static_cast<int>(cx + rx); ++x) {
        const double dx = (x - cx) / std::max(rx, 0.5), dy = (y - cy) / std::max(ry, 0.5);
        if (dx * dx + dy * dy <= 1.0) Blend(x, y, c, alpha);
      }
    }
  }

  void Line(double x0, double y0, double x1, double y1, double width, const Color& c, float alpha) {
    const double length = std::hypot(x1 - x0, y1 - y0);
    const int steps = std::max(1, static_cast<int>(length * 2.0));
    for (int i = 0; i <= steps; ++i) {
      const double t = static_cast<double>(i) / steps;
      FillEllipse(x0 + t * (x1 - x0), y0 + t * (y1 - y0), 0.5 * width, 0.5 * width, c, alpha);
    }
  }

  RgbImage ToImage() const {
    RgbImage image;
    image.width = image.height = size_;
    image.rgb.resize(pixels_.size() * 3);
    for (size_t i = 0; i < pixels_.size(); ++i) {
      for (int k = 0; k < 3; ++k) {
        const float v = std::clamp(pixels_[i][k], 0.0f, 1.0f);
        image.rgb[3 * i + k] = static_cast<std::uint8_t>(std::lround(v * 255.0f));
      }
    }
    return image;
  }

 private:
  size_t Index(int x, int y) const {
    if (x < 0 || x >= size_) x = ((x % size_) + size_) % size_;
    if (y < 0 || y >= size_) y = ((y % size_) + size_) % size_;
    return static_cast<size_t>(y) * size_ + x;
  }

  int size_;
  std::vector<Color> pixels_;
};

// a hash of integer lattice coordinates to [0, 1)
double Hash(std::uint64_t seed, int x, int y, int salt = 0) {
  const std::uint64_t a = static_cast<std::uint32_t>(x) | (static_cast<std::uint64_t>(salt) << 32);
  return static_cast<double>(DeriveSeed(seed, a, static_cast<std::uint32_t>(y)) >> 11) * 0x1.0p-53;
}

// fractal value noise over the unit square, periodic in both directions: octave o has
// base_period * 2^o lattice cells per side, with its lattice values tabulated once
class Fbm {
 public:
  Fbm(std::uint64_t seed, int base_period, int octaves = 5) {
    int period = std::max(1, base_period);
    double amplitude = 1.0;
    for (int o = 0; o < octaves; ++o) {
      Octave octave{period, amplitude, std::vector<double>(static_cast<size_t>(period) * period)};
      for (int y = 0; y < period; ++y) {
        for (int x = 0; x < period; ++x) octave.lattice[y * period + x] = Hash(seed, x, y, o + 1);
      }
      total_ += amplitude;
      octaves_.push_back(std::move(octave));
      amplitude *= 0.5;
      period *= 2;
    }
  }

  /// Noise in [0, 1] at texture coordinates (u, v).
  double operator()(double u, double v) const {
    double sum = 0.0;
    for (const Octave& o : octaves_) sum += o.amplitude * Sample(o, u, v);
    return sum / total_;
  }

 private:
  struct Octave {
    int period;
    double amplitude;
    std::vector<double> lattice;
  };

  static double Sample(const Octave& o, double u, double v) {
    const int p = o.period;
    const double x = u * p, y = v * p;
    const double fx0 = std::floor(x), fy0 = std::floor(y);
    const double fx = x - fx0, fy = y - fy0;
    // u, v are in [0, 1] for pixels, so one wrap step suffices; others take the slow path
    int xa = static_cast<int>(fx0), ya = static_cast<int>(fy0);
    if (xa < 0 || xa >= p) xa = ((xa % p) + p) % p;
    if (ya < 0 || ya >= p) ya = ((ya % p) + p) % p;
    const int xb = xa + 1 == p ? 0 : xa + 1;
    const int yb = ya + 1 == p ? 0 : ya + 1;
    const double sx = fx * fx * (3.0 - 2.0 * fx), sy = fy * fy * (3.0 - 2.0 * fy);
    const double* row_a = o.lattice.data() + static_cast<size_t>(ya) * p;
    const double* row_b = o.lattice.data() + static_cast<size_t>(yb) * p;
    return (row_a[xa] * (1 - sx) + row_a[xb] * sx) * (1 - sy) +
           (row_b[xa] * (1 - sx) + row_b[xb] * sx) * sy;
  }

  std::vector<Octave> octaves_;
  double total_ = 0.0;
};

Color Pick(const Eigen::Vector3d& given, const Color& fallback) {
  return given.x() < 0.0 ? fallback : Color(given.cast<float>());
}

Color Mix(const Color& a, const Color& b, double t) {
  return (1.0f - static_cast<float>(t)) * a + static_cast<float>(t) * b;
}

Color RandomColor(Rng* rng, double min_value, double max_value) {
  return Color(static_cast<float>(rng->Uniform(min_value, max_value)),
               static_cast<float>(rng->Uniform(min_value, max_value)),
               static_cast<float>(rng->Uniform(min_value, max_value)));
}

RgbImage Checkerboard(const TextureSpec& s, std::uint64_t) {
  const Color a = Pick(s.color_a, Color(0.92f, 0.92f, 0.90f));
  const Color b = Pick(s.color_b, Color(0.10f, 0.10f, 0.12f));
  Canvas canvas(s.size_px, a);
  for (int y = 0; y < s.size_px; ++y) {
    for (int x = 0; x < s.size_px; ++x) {
      const int cx = x * s.cells / s.size_px, cy = y * s.cells / s.size_px;
      if ((cx + cy) % 2 == 1) canvas.at(x, y) = b;
    }
  }
  return canvas.ToImage();
}

RgbImage Tiles(const TextureSpec& s, std::uint64_t seed) {
  const Color a = Pick(s.color_a, Color(0.78f, 0.76f, 0.72f));
  const Color b = Pick(s.color_b, Color(0.35f, 0.33f, 0.30f));
  const int n = s.size_px;
  Canvas canvas(n, a);
  const double tile_px = static_cast<double>(n) / s.cells;
  const double grout_px = std::max(1.5, tile_px / 24.0);
  const Fbm clouds(seed + 7, s.cells * 2, 4);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const int tx = static_cast<int>(x / tile_px), ty = static_cast<int>(y / tile_px);
      const double fx = x - tx * tile_px, fy = y - ty * tile_px;
      if (fx < grout_px || fy < grout_px) {
        canvas.at(x, y) = b;
        continue;
      }
      // per-tile shade, cloudy marbling inside the tile and a fine speckle
      const double shade = 1.0 + s.contrast * 0.5 * (Hash(seed, tx, ty) - 0.5);
      const double cloud = clouds(static_cast<double>(x) / n, static_cast<double>(y) / n);
      const double grain = Hash(seed + 13, x, y);
      const double f = shade * (1.0 + s.contrast * (0.35 * (cloud - 0.5) + 0.12 * (grain - 0.5)));
      canvas.at(x, y) = a * static_cast<float>(f);
    }
  }
  return canvas.ToImage();
}

RgbImage Noise(const TextureSpec& s, std::uint64_t seed) {
  const Color a = Pick(s.color_a, Color(0.85f, 0.83f, 0.78f));
  const Color b = Pick(s.color_b, Color(0.40f, 0.37f, 0.33f));
  const int n = s.size_px;
  Canvas canvas(n, a);
  const Fbm noise(seed, s.cells);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const double t = noise(static_cast<double>(x) / n, static_cast<double>(y) / n);
      canvas.at(x, y) = Mix(a, b, std::clamp(0.5 + (t - 0.5) * 4.0 * s.contrast, 0.0, 1.0));
    }
  }
  return canvas.ToImage();
}

RgbImage Speckle(const TextureSpec& s, std::uint64_t seed) {
  const Color a = Pick(s.color_a, Color(0.86f, 0.85f, 0.80f));
  const Color b = Pick(s.color_b, Color(0.25f, 0.25f, 0.28f));
  const int n = s.size_px;
  Canvas canvas(n, a);
  // faint plaster cloudiness
  const Fbm plaster(seed, 4);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const double t = plaster(static_cast<double>(x) / n, static_cast<double>(y) / n);
      canvas.at(x, y) = a * static_cast<float>(1.0 + 0.25 * s.contrast * (t - 0.5));
    }
  }
  // marks: dots, short strokes and soft scuffs
  Rng rng(seed);
  const double scale = n / 512.0;
  for (int i = 0; i < s.cells * 10; ++i) {
    const double x = rng.Uniform(0, n), y = rng.Uniform(0, n);
    const auto alpha = static_cast<float>(rng.Uniform(0.4, 1.0) * std::min(1.0, 2.0 * s.contrast));
    const Color c = Mix(b, a, rng.Uniform(0.0, 0.5));
    const double kind = rng.Uniform();
    if (kind < 0.5) {
      const double r = rng.Uniform(1.0, 4.0) * scale;
      canvas.FillEllipse(x, y, r, r, c, alpha);
    } else if (kind < 0.85) {
      const double length = rng.Uniform(6.0, 30.0) * scale;
      const double angle = rng.Uniform(0.0, std::numbers::pi);
      canvas.Line(x,
                  y,
                  x + length * std::cos(angle),
                  y + length * std::sin(angle),
                  rng.Uniform(1.0, 2.5) * scale,
                  c,
                  alpha);
    } else {
      canvas.FillEllipse(
          x, y, rng.Uniform(6, 20) * scale, rng.Uniform(3, 10) * scale, c, 0.35f * alpha);
    }
  }
  return canvas.ToImage();
}

RgbImage Poster(const TextureSpec& s, std::uint64_t seed) {
  const int n = s.size_px;
  Rng rng(seed);
  const Color background = Pick(s.color_a, RandomColor(&rng, 0.6, 0.98));
  const Color ink = Pick(s.color_b, RandomColor(&rng, 0.0, 0.25));
  Canvas canvas(n, background);
  // shapes: rectangles and blobs in saturated colours
  for (int i = 0; i < s.cells; ++i) {
    const Color c = RandomColor(&rng, 0.05, 0.95);
    const double w = rng.Uniform(0.08, 0.4) * n, h = rng.Uniform(0.08, 0.4) * n;
    const double x = rng.Uniform(0.05, 0.95) * n - 0.5 * w, y = rng.Uniform(0.1, 0.9) * n - 0.5 * h;
    if (rng.Uniform() < 0.5) {
      canvas.FillRect(x, y, w, h, c);
    } else {
      canvas.FillEllipse(x + 0.5 * w, y + 0.5 * h, 0.5 * w, 0.5 * h, c);
    }
  }
  // a title bar of thick dashes and blocks of text-like lines
  double y = rng.Uniform(0.05, 0.12) * n;
  const double margin = 0.08 * n;
  for (double x = margin; x < n - margin;) {
    const double w = rng.Uniform(0.04, 0.12) * n;
    canvas.FillRect(x, y, std::min(w, n - margin - x), 0.045 * n, ink);
    x += w + 0.025 * n;
  }
  const int blocks = 1 + static_cast<int>(rng.Uniform(1.0, 3.0));
  for (int block = 0; block < blocks; ++block) {
    double line_y = rng.Uniform(0.45, 0.8) * n;
    const double x0 = rng.Uniform(0.05, 0.5) * n, x1 = x0 + rng.Uniform(0.25, 0.45) * n;
    const double line_h = rng.Uniform(0.008, 0.016) * n;
    const int lines = 3 + static_cast<int>(rng.Uniform(0.0, 6.0));
    for (int l = 0; l < lines; ++l, line_y += 2.4 * line_h) {
      for (double x = x0; x < x1;) {
        const double w = rng.Uniform(0.01, 0.06) * n;
        canvas.FillRect(x, line_y, std::min(w, x1 - x), line_h, ink);
        x += w + 0.6 * line_h;
      }
    }
  }
  // frame
  const double border = 0.025 * n;
  canvas.FillRect(0, 0, n, border, ink);
  canvas.FillRect(0, n - border, n, border, ink);
  canvas.FillRect(0, 0, border, n, ink);
  canvas.FillRect(n - border, 0, border, n, ink);
  return canvas.ToImage();
}

RgbImage Wood(const TextureSpec& s, std::uint64_t seed) {
  const Color a = Pick(s.color_a, Color(0.72f, 0.52f, 0.32f));
  const Color b = Pick(s.color_b, Color(0.42f, 0.27f, 0.14f));
  const int n = s.size_px;
  Canvas canvas(n, a);
  const double plank_px = static_cast<double>(n) / s.cells;
  std::vector<Fbm> warps;
  for (int plank = 0; plank <= s.cells; ++plank) warps.emplace_back(seed + 3 + plank, 4, 4);
  for (int y = 0; y < n; ++y) {
    const int plank = std::min(static_cast<int>(y / plank_px), s.cells);
    const double phase = Hash(seed, plank, 0) * 2.0 * std::numbers::pi;
    const int rings = 3 + static_cast<int>(Hash(seed, plank, 1) * 5.0);
    for (int x = 0; x < n; ++x) {
      const double u = static_cast<double>(x) / n, v = static_cast<double>(y) / n;
      // grain lines along u (the plank's length), warped by noise
      const double across = (y - plank * plank_px) / plank_px;
      const double warp = warps[plank](u, v);
      const double g =
          0.5 + 0.5 * std::sin(2.0 * std::numbers::pi * rings * across + phase + 8.0 * warp +
                               2.0 * std::sin(2.0 * std::numbers::pi * u));
      double t = std::pow(g, 4.0) * s.contrast * 1.6;
      t += 0.15 * (Hash(seed + 5, x, y) - 0.5);
      if (y - plank * plank_px < std::max(1.0, n / 256.0)) t = 1.0;  // gap between planks
      canvas.at(x, y) = Mix(a, b, std::clamp(t, 0.0, 1.0));
    }
  }
  return canvas.ToImage();
}

RgbImage Brick(const TextureSpec& s, std::uint64_t seed) {
  const Color a = Pick(s.color_a, Color(0.62f, 0.30f, 0.22f));
  const Color b = Pick(s.color_b, Color(0.78f, 0.76f, 0.72f));
  const int n = s.size_px;
  Canvas canvas(n, b);
  const int per_row = std::max(1, s.cells / 2);
  const double course_px = static_cast<double>(n) / s.cells;
  const double brick_px = static_cast<double>(n) / per_row;
  const double mortar_px = std::max(1.5, course_px / 8.0);
  for (int y = 0; y < n; ++y) {
    const int row = static_cast<int>(y / course_px);
    const double fy = y - row * course_px;
    const double offset = (row % 2) * 0.5 * brick_px;
    for (int x = 0; x < n; ++x) {
      const double xs = std::fmod(x + offset, static_cast<double>(n));
      const int col = static_cast<int>(xs / brick_px);
      const double fx = xs - col * brick_px;
      if (fy < mortar_px || fx < mortar_px) continue;
      const double shade = 1.0 + s.contrast * 0.5 * (Hash(seed, col, row) - 0.5);
      const double grain = Hash(seed + 1, x, y) - 0.5;
      canvas.at(x, y) = a * static_cast<float>(shade * (1.0 + 0.2 * s.contrast * grain));
    }
  }
  return canvas.ToImage();
}

RgbImage Door(const TextureSpec& s, std::uint64_t seed) {
  const Color a = Pick(s.color_a, Color(0.55f, 0.38f, 0.24f));
  const Color b = Pick(s.color_b, Color(0.22f, 0.15f, 0.09f));
  const int n = s.size_px;
  Canvas canvas(n, a);
  // faint vertical grain
  const Fbm grain(seed, 8, 4);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const double t = grain(static_cast<double>(x) / n, static_cast<double>(y) / n * 0.125);
      canvas.at(x, y) = a * static_cast<float>(1.0 + 0.3 * s.contrast * (t - 0.5));
    }
  }
  // panels in two columns, outlined by bevel lines
  const int rows = std::max(1, (s.cells + 1) / 2);
  const int cols = s.cells >= 2 ? 2 : 1;
  const double margin = 0.12 * n, gap = 0.06 * n;
  const double pw = (n - 2 * margin - (cols - 1) * gap) / cols;
  const double ph = (n - 2 * margin - (rows - 1) * gap) / rows;
  const double line = std::max(2.0, n / 128.0);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const double x = margin + c * (pw + gap), y = margin + r * (ph + gap);
      canvas.FillRect(x, y, pw, line, b);
      canvas.FillRect(x, y, line, ph, b);
      canvas.FillRect(x, y + ph - line, pw, line, Mix(a, Color::Ones(), 0.3), 0.8f);
      canvas.FillRect(x + pw - line, y, line, ph, Mix(a, Color::Ones(), 0.3), 0.8f);
    }
  }
  // handle and lock plate on the right at handle height (v up: image row 0 is the top)
  canvas.FillRect(0.84 * n, 0.46 * n, 0.05 * n, 0.14 * n, Color(0.55f, 0.55f, 0.58f));
  canvas.FillRect(0.78 * n, 0.49 * n, 0.12 * n, 0.025 * n, Color(0.75f, 0.75f, 0.78f));
  canvas.FillEllipse(0.865 * n, 0.57 * n, 0.01 * n, 0.01 * n, Color(0.1f, 0.1f, 0.1f));
  return canvas.ToImage();
}

RgbImage Carpet(const TextureSpec& s, std::uint64_t seed) {
  const Color a = Pick(s.color_a, Color(0.30f, 0.32f, 0.42f));
  const Color b = Pick(s.color_b, Color(0.16f, 0.17f, 0.24f));
  const int n = s.size_px;
  Canvas canvas(n, a);
  const Fbm clouds(seed, s.cells);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const double cloud = clouds(static_cast<double>(x) / n, static_cast<double>(y) / n);
      const double fibre = Hash(seed + 1, x, y);
      const double t = std::clamp(0.5 * cloud + 0.5 * fibre * (0.5 + s.contrast), 0.0, 1.0);
      canvas.at(x, y) = Mix(a, b, t);
    }
  }
  return canvas.ToImage();
}

using Generator = RgbImage (*)(const TextureSpec&, std::uint64_t);

struct NamedGenerator {
  const char* name;
  Generator generate;
};

constexpr NamedGenerator kGenerators[] = {
    {"checkerboard", Checkerboard},
    {"tiles", Tiles},
    {"noise", Noise},
    {"speckle", Speckle},
    {"poster", Poster},
    {"wood", Wood},
    {"brick", Brick},
    {"door", Door},
    {"carpet", Carpet},
};

bool IsColor(const Eigen::Vector3d& c) {
  return (c.array() == -1.0).all() || ((c.array() >= 0.0).all() && (c.array() <= 1.0).all());
}

}  // namespace

std::optional<std::string> TextureSpec::Validate() const {
  if (generator.empty() == file.empty()) {
    return "TextureSpec: give exactly one of 'generator' and 'file'";
  }
  if (!generator.empty()) {
    const auto& names = TextureGeneratorNames();
    if (std::find(names.begin(), names.end(), generator) == names.end()) {
      std::string known;
      for (const auto& name : names) known += (known.empty() ? "" : ", ") + name;
      return "TextureSpec::generator '" + generator + "' is unknown (known: " + known + ")";
    }
  }
  if (size_px < 16 || size_px > 4096) return "TextureSpec::size_px must be in 16..4096";
  if (cells < 1 || cells > size_px / 2) return "TextureSpec::cells must be in 1..size_px/2";
  if (seed < -1) return "TextureSpec::seed must be >= 0 (or -1 for the object id)";
  if (!IsColor(color_a)) return "TextureSpec::color_a must be RGB in [0, 1]";
  if (!IsColor(color_b)) return "TextureSpec::color_b must be RGB in [0, 1]";
  if (!(contrast >= 0.0 && contrast <= 1.0)) return "TextureSpec::contrast must be in [0, 1]";
  return std::nullopt;
}

const std::vector<std::string>& TextureGeneratorNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& g : kGenerators) out.emplace_back(g.name);
    return out;
  }();
  return names;
}

RgbImage GenerateTexture(const TextureSpec& spec) {
  if (const auto error = spec.Validate()) throw std::invalid_argument(*error);
  const std::uint64_t seed = DeriveSeed(static_cast<std::uint64_t>(std::max(spec.seed, 0)), 0x7e47);
  for (const auto& g : kGenerators) {
    if (spec.generator == g.name) return g.generate(spec, seed);
  }
  throw std::invalid_argument("TextureSpec::generator '" + spec.generator + "' is unknown");
}

RgbImage LoadTextureImage(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) {
    throw std::runtime_error(path + ": texture image not found");
  }
  const cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
  if (bgr.empty() || bgr.depth() != CV_8U || bgr.channels() != 3) {
    throw std::runtime_error(path + ": not a readable 8-bit image");
  }
  RgbImage image;
  image.width = bgr.cols;
  image.height = bgr.rows;
  image.rgb.resize(static_cast<size_t>(bgr.cols) * bgr.rows * 3);
  for (int y = 0; y < bgr.rows; ++y) {
    const std::uint8_t* row = bgr.ptr<std::uint8_t>(y);
    std::uint8_t* out = image.rgb.data() + static_cast<size_t>(y) * bgr.cols * 3;
    for (int x = 0; x < bgr.cols; ++x) {
      out[3 * x + 0] = row[3 * x + 2];
      out[3 * x + 1] = row[3 * x + 1];
      out[3 * x + 2] = row[3 * x + 0];
    }
  }
  return image;
}

}  // namespace rgbdlab::scenes
