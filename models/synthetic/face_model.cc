// The parametric face mask: outline, depth, triangulation with the mouth slit, regions, fields
// and named points (face_model.h). All shapes are smooth closed-form functions of the rest
// position (x, y) in mm, so the mesh is the same for every vertex count, only sampled finer.
#include "models/synthetic/face_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <unordered_map>

#include "models/synthetic/random.h"

namespace exvis::synthetic {
namespace {

// 6 x^5 - 15 x^4 + 10 x^3, clamped to [0, 1].
double smootherstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (x * (6.0 * x - 15.0) + 10.0);
}
double sq(double x) { return x * x; }
double gauss2(double dx, double sx, double dy, double sy) {
  return std::exp(-(sq(dx / sx) + sq(dy / sy)));
}

// Proportions of the face in mm (canonical values; a seed varies them by a few per cent).
struct Proportions {
  double top = 75.0, bottom = -75.0;  // forehead top and chin bottom
  double half_width = 70.0;           // at cheek level and above
  double jaw_narrowing = 22.0;        // how much narrower the outline gets towards the chin
  double mouth_y = -40.0;
  double mouth_half_width = 25.0;                         // snapped to the grid in Layout::corner_x
  double upper_lip_height = 8.0, lower_lip_height = 9.0;  // vermilion, at the middle
  double nose_bridge_y = 28.0, nose_tip_y = -12.0, subnasale_y = -21.0, nose_height = 22.0;
  double eye_x = 32.0, eye_y = 20.0, eye_half_width = 14.0, eye_half_height = 5.0;
  double brow_y = 38.0;  // highest point of the brow arch
  double cheek_x = 38.0, cheek_y = -6.0;
  double chin_y = -64.0;  // centre of the chin prominence
};

Proportions proportions_for_seed(uint64_t seed) {
  Proportions p;
  if (seed == 0) return p;
  Random random(derive_seed(seed, 0xFACE));
  const auto scale = [&](double spread) { return 1.0 + spread * random.uniform(-1.0, 1.0); };
  p.half_width *= scale(0.04);
  p.jaw_narrowing *= scale(0.15);
  p.mouth_y += 2.0 * random.uniform(-1.0, 1.0);
  p.mouth_half_width *= scale(0.06);
  p.upper_lip_height *= scale(0.12);
  p.lower_lip_height *= scale(0.12);
  p.nose_height *= scale(0.10);
  p.nose_tip_y += 1.5 * random.uniform(-1.0, 1.0);
  p.eye_x *= scale(0.04);
  p.eye_y += 1.5 * random.uniform(-1.0, 1.0);
  p.brow_y += 2.0 * random.uniform(-1.0, 1.0);
  p.cheek_x *= scale(0.05);
  p.chin_y += 2.0 * random.uniform(-1.0, 1.0);
  return p;
}

// The shape functions, given the proportions and the grid-snapped mouth corner x.
class Shape {
 public:
  Shape(const Proportions& p, double corner_x) : p_(p), xc_(corner_x) {}

  bool inside(double x, double y) const {
    const double centre = 0.5 * (p_.top + p_.bottom), half_height = 0.5 * (p_.top - p_.bottom);
    const double v = (y - centre) / half_height;
    const double a = p_.half_width - (v < 0.0 ? p_.jaw_narrowing * v * v : 0.0);
    return sq(x / a) + v * v <= 1.0;
  }

  // Rest depth z(x, y): an ellipsoid front plus nose, eyes, brows, cheeks, lips and chin.
  double depth(double x, double y) const {
    const double ax = std::abs(x);
    const double my = p_.mouth_y;
    double z = 95.0 * (std::sqrt(std::max(0.04, 1.0 - sq(x / 82.0) - sq((y + 5.0) / 115.0))) - 1.0);
    // Nose: a ridge rising from the bridge to the tip, dropping to the subnasale.
    const double along = smootherstep((p_.nose_bridge_y - y) / (p_.nose_bridge_y - p_.nose_tip_y));
    const double height =
        y >= p_.nose_tip_y
            ? p_.nose_height * along
            : p_.nose_height *
                  (1.0 - smootherstep((p_.nose_tip_y - y) / (p_.nose_tip_y - p_.subnasale_y)));
    const double width = 5.0 + 5.0 * along;
    z += height * std::exp(-sq(x / width));
    z += 5.0 * gauss2(ax - 11.0, 5.0, y - (p_.nose_tip_y - 4.0), 4.5);  // alae
    // Eye sockets with the eyeball bulging inside them.
    z += -7.0 * gauss2(ax - p_.eye_x, 16.0, y - p_.eye_y, 11.0);
    z += 5.0 * gauss2(ax - p_.eye_x, 12.0, y - p_.eye_y, 6.5);
    z += 4.0 * std::exp(-sq((y - (p_.brow_y - 2.0)) / 7.0)) *
         std::exp(-std::pow((ax - 30.0) / 30.0, 4));
    z += 6.0 * gauss2(ax - 40.0, 16.0, y + 2.0, 14.0);  // cheekbones
    // Mouth: the teeth arch pushes the lips forward, the lips bulge, the chin below.
    z += 7.0 * gauss2(x, 30.0, y - (my + 3.0), 20.0);
    z += 3.5 * std::exp(-std::pow(x / (xc_ - 2.0), 4)) * std::exp(-sq((y - (my + 4.0)) / 4.0));
    z += 4.0 * std::exp(-std::pow(x / (xc_ - 4.0), 4)) * std::exp(-sq((y - (my - 4.5)) / 4.0));
    z += -2.5 * gauss2(x, 16.0, y - (my - 12.0), 3.5);  // groove under the lower lip
    z += 6.0 * gauss2(x, 15.0, y - p_.chin_y, 9.0);
    return z;
  }

  // Gap profile along the mouth: 1 at the middle, 0 at and beyond the corners.
  double mouth_profile(double x) const {
    const double u = 1.0 - sq(x / xc_);
    return u > 0.0 ? std::pow(u, 0.7) : 0.0;
  }
  double upper_lip_top(double x) const {
    const double u = std::max(0.0, 1.0 - sq(x / xc_));
    return p_.mouth_y + p_.upper_lip_height * std::pow(u, 0.6) - 1.0 * std::exp(-sq(x / 3.5));
  }
  double lower_lip_bottom(double x) const {
    const double u = std::max(0.0, 1.0 - sq(x / xc_));
    return p_.mouth_y - p_.lower_lip_height * std::pow(u, 0.6);
  }
  double brow_line(double x) const { return p_.brow_y - 3.0 * sq((std::abs(x) - 34.0) / 18.0); }

  // Region weights; `upper` says on which side of the mouth line the vertex lies (the copies
  // of the inner-lip line differ only in it).
  double upper_lip(double x, double y, bool upper) const {
    if (!upper || std::abs(x) >= xc_) return 0.0;
    return 1.0 - smootherstep((y - upper_lip_top(x)) / 2.0 + 0.5);
  }
  double lower_lip(double x, double y, bool upper) const {
    if (upper || std::abs(x) >= xc_) return 0.0;
    return 1.0 - smootherstep((lower_lip_bottom(x) - y) / 2.0 + 0.5);
  }
  // The jaw carries the chin and the lower face; the lower lip follows it fully at the middle of
  // the mouth, the upper lip not at all: their difference on the line is mouth_profile(x).
  double jaw(double x, double y, bool upper) const {
    const double my = p_.mouth_y;
    const double top =
        my + 12.0 - 6.0 * std::exp(-sq((std::abs(x) - xc_) / 10.0)) + 28.0 * sq(x / 60.0);
    const double face = smootherstep((top - y) / 24.0);
    const double g = mouth_profile(x);
    if (upper) return face * (1.0 - g * smootherstep((my + 12.0 - y) / 12.0));
    return face + (1.0 - face) * g * smootherstep((y - (my - 14.0)) / 14.0);
  }
  // Lip-gap fields: the part of the gap the lower (or upper) lip takes up, on the line exactly
  // mouth_profile(x), fading into the lips.
  double lower_gap(double x, double y, bool upper) const {
    return upper ? 0.0 : mouth_profile(x) * smootherstep((y - (p_.mouth_y - 10.0)) / 10.0);
  }
  double upper_gap(double x, double y, bool upper) const {
    return upper ? mouth_profile(x) * smootherstep((p_.mouth_y + 9.0 - y) / 9.0) : 0.0;
  }
  double mouth_ring(double x, double y) const {
    return std::exp(-(std::pow(x / (xc_ + 6.0), 4) + std::pow((y - p_.mouth_y) / 15.0, 4)));
  }
  double lips_front(double x, double y) const {
    return std::exp(-(std::pow(x / (xc_ + 2.0), 4) + sq((y - p_.mouth_y) / 10.0)));
  }
  double corners(double x, double y) const {
    return gauss2(std::abs(x) - xc_, 11.0, y - p_.mouth_y, 10.0);
  }
  // Lip press: zero on the line, largest at the vermilion border.
  double press(double x, double y, bool upper) const {
    const double g = mouth_profile(x);
    if (g <= 0.0) return 0.0;
    const double border = upper ? upper_lip_top(x) : lower_lip_bottom(x);
    const double r = (y - p_.mouth_y) / (border - p_.mouth_y);
    if (r < 0.0) return 0.0;  // the other lip
    const double shape = r <= 1.0 ? smootherstep(r) : std::exp(-sq((y - border) / 4.0));
    return std::sqrt(g) * shape;
  }
  double cheeks(double x, double y) const {
    return gauss2(std::abs(x) - p_.cheek_x, 17.0, y - p_.cheek_y, 15.0);
  }
  double brows(double x, double y) const {
    return std::exp(-sq((y - brow_line(x)) / 6.0)) *
           std::exp(-std::pow((std::abs(x) - 34.0) / 26.0, 4));
  }
  double brow_innerness(double x) const { return 1.0 - smootherstep((std::abs(x) - 14.0) / 32.0); }
  double eyelid(double x, double y, bool upper_lid) const {
    const double dx = std::abs(x) - p_.eye_x;
    const double across = std::exp(-std::pow(dx / (0.95 * p_.eye_half_width), 4));
    const double arc = std::max(0.5, p_.eye_half_height * (1.0 - sq(dx / p_.eye_half_width)));
    const double d = upper_lid ? y - p_.eye_y : p_.eye_y - y;  // towards the lid
    if (d <= 0.0) return 0.0;
    const double along =
        d <= arc ? smootherstep(d / arc) : std::exp(-sq((d - arc) / (upper_lid ? 4.0 : 3.0)));
    return across * along;
  }
  double nose(double x, double y) const {
    const double along = smootherstep((p_.nose_bridge_y - y) / (p_.nose_bridge_y - p_.nose_tip_y));
    const double window = smootherstep((p_.nose_bridge_y + 4.0 - y) / 6.0) *
                          smootherstep((y - (p_.subnasale_y - 3.0)) / 4.0);
    return window * std::exp(-sq(x / (9.0 + 8.0 * along)));
  }
  double chin(double x, double y) const { return gauss2(x, 16.0, y - p_.chin_y, 10.0); }

  const Proportions& proportions() const { return p_; }
  double corner_x() const { return xc_; }

 private:
  Proportions p_;
  double xc_;
};

// The grid: x = i h, y = mouth_y + j h; row j = 0 is the mouth line.
struct Grid {
  double h = 0.0;
  int i_min = 0, i_max = 0, j_min = 0, j_max = 0;
  int corner = 0;  // mouth corners at i = -corner, +corner on row 0
  double x(int i) const { return i * h; }
  int width() const { return i_max - i_min + 1; }
  int height() const { return j_max - j_min + 1; }
  int cell(int i, int j) const { return (j - j_min) * width() + (i - i_min); }
};

Grid make_grid(const Proportions& p, double h) {
  Grid grid;
  grid.h = h;
  grid.i_max = static_cast<int>(std::ceil(p.half_width / h)) + 1;
  grid.i_min = -grid.i_max;
  grid.j_min = static_cast<int>(std::floor((p.bottom - p.mouth_y) / h)) - 1;
  grid.j_max = static_cast<int>(std::ceil((p.top - p.mouth_y) / h)) + 1;
  grid.corner = std::max(2, static_cast<int>(std::lround(p.mouth_half_width / h)));
  return grid;
}

// Grid points inside the outline, and which of them belong to a cell with at least 3 corners
// inside (a cell with 3 becomes one triangle, which halves the outline's staircase).
struct Occupancy {
  std::vector<char> inside, used;
  int used_count = 0;
};

Occupancy occupancy(const Grid& grid, const Shape& shape, double mouth_y) {
  Occupancy o;
  const int count = grid.width() * grid.height();
  o.inside.assign(count, 0);
  o.used.assign(count, 0);
  for (int j = grid.j_min; j <= grid.j_max; ++j) {
    for (int i = grid.i_min; i <= grid.i_max; ++i) {
      o.inside[grid.cell(i, j)] = shape.inside(grid.x(i), mouth_y + j * grid.h);
    }
  }
  for (int j = grid.j_min; j < grid.j_max; ++j) {
    for (int i = grid.i_min; i < grid.i_max; ++i) {
      const std::array<int, 4> corners = {grid.cell(i, j), grid.cell(i + 1, j),
                                          grid.cell(i + 1, j + 1), grid.cell(i, j + 1)};
      int inside = 0;
      for (int c : corners) inside += o.inside[c];
      if (inside < 3) continue;
      for (int c : corners) o.used[c] |= o.inside[c];
    }
  }
  for (char u : o.used) o.used_count += u;
  return o;
}

bool on_slit(const Grid& grid, int i, int j) { return j == 0 && std::abs(i) < grid.corner; }

// The mouth cavity: a patch behind the lips, from kCavityBelow mm below the mouth line to
// kCavityAbove above it, so an open mouth shows its inside rather than a hole.
constexpr double kCavityBelow = 16.0, kCavityAbove = 6.0, kCavityDepth = 13.0;
int cavity_row_min(double h) { return -static_cast<int>(std::ceil(kCavityBelow / h)); }
int cavity_row_max(double h) { return static_cast<int>(std::ceil(kCavityAbove / h)); }
int cavity_rows(double h) { return cavity_row_max(h) - cavity_row_min(h) + 1; }

// The nearest vertex to (x, y) in the frontal plane among the candidates not yet taken.
int nearest(const std::vector<Eigen::Vector2d>& xy, const std::vector<int>& candidates,
            std::vector<char>& taken, double x, double y) {
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int v : candidates) {
    if (taken[v]) continue;
    const double d = sq(xy[v].x() - x) + sq(xy[v].y() - y);
    if (d < best_distance) {
      best_distance = d;
      best = v;
    }
  }
  if (best >= 0) taken[best] = 1;
  return best;
}

}  // namespace

Sequence FaceModel::rest_sequence() const {
  Sequence s;
  s.frames = rest.transpose();
  s.topology = topology;
  s.name = "synthetic face (rest)";
  return s;
}

StatusOr<FaceModel> make_face(const FaceOptions& options) {
  if (options.vertices < kMinFaceVertices || options.vertices > kMaxFaceVertices) {
    return invalid_input("synthetic face: vertices = " + std::to_string(options.vertices) +
                         ", expected a count in [" + std::to_string(kMinFaceVertices) + ", " +
                         std::to_string(kMaxFaceVertices) + "]");
  }
  const Proportions p = proportions_for_seed(options.seed);

  // Grid step for the requested count: start from the outline's area, then correct twice by the
  // count actually used (cells on the outline are dropped), which lands within a few per cent.
  double area = 0.0;
  {
    const Shape probe(p, p.mouth_half_width);
    for (double y = p.bottom; y <= p.top; y += 1.0) {
      for (double x = -p.half_width; x <= p.half_width; x += 1.0)
        area += probe.inside(x, y) ? 1.0 : 0.0;
    }
  }
  double h = std::sqrt(area / options.vertices);
  Grid grid;
  Occupancy occ;
  for (int pass = 0;; ++pass) {
    grid = make_grid(p, h);
    occ = occupancy(grid, Shape(p, grid.corner * h), p.mouth_y);
    if (pass == 2) break;
    const int slit = 2 * grid.corner - 1;  // second copies of the inner-lip line
    const int cavity = (2 * grid.corner + 3) * cavity_rows(h);
    h *= std::sqrt(static_cast<double>(occ.used_count + slit + cavity) / options.vertices);
  }
  const Shape shape(p, grid.corner * grid.h);
  const double my = p.mouth_y;

  // Vertex indices: row by row; slit points get an upper copy, then a lower copy.
  std::vector<int> index(grid.width() * grid.height(), -1),
      lower_index(grid.width() * grid.height(), -1);
  std::vector<Eigen::Vector2d> xy;
  std::vector<char> upper_side;
  for (int j = grid.j_min; j <= grid.j_max; ++j) {
    for (int i = grid.i_min; i <= grid.i_max; ++i) {
      const int c = grid.cell(i, j);
      if (!occ.used[c]) continue;
      const Eigen::Vector2d point(grid.x(i), my + j * grid.h);
      index[c] = static_cast<int>(xy.size());
      xy.push_back(point);
      upper_side.push_back(j >= 0);
      if (on_slit(grid, i, j)) {
        lower_index[c] = static_cast<int>(xy.size());
        xy.push_back(point);
        upper_side.push_back(0);
      }
    }
  }
  const int surface_count = static_cast<int>(xy.size());
  // Cavity vertices: one column beyond each corner (a smile widens the mouth), rows around the
  // mouth line.
  const int cavity_first = surface_count;
  const int cavity_i0 = -grid.corner - 1, cavity_i1 = grid.corner + 1;
  const int cavity_j0 = cavity_row_min(grid.h), cavity_j1 = cavity_row_max(grid.h);
  const int cavity_width = cavity_i1 - cavity_i0 + 1;
  for (int j = cavity_j0; j <= cavity_j1; ++j) {
    for (int i = cavity_i0; i <= cavity_i1; ++i) {
      xy.emplace_back(grid.x(i), my + j * grid.h);
      upper_side.push_back(j >= 0);
    }
  }
  const int n = static_cast<int>(xy.size());

  // Triangles, counter-clockwise in the xy-plane; the diagonal mirrors at x = 0 so the mesh is
  // left-right symmetric. Cells above the slit use its upper copies, cells below the lower ones.
  std::vector<std::array<int, 3>> triangles;
  for (int j = grid.j_min; j < grid.j_max; ++j) {
    for (int i = grid.i_min; i < grid.i_max; ++i) {
      const int ca = grid.cell(i, j), cb = grid.cell(i + 1, j);
      const int cc = grid.cell(i + 1, j + 1), cd = grid.cell(i, j + 1);
      const int inside = occ.inside[ca] + occ.inside[cb] + occ.inside[cc] + occ.inside[cd];
      if (inside < 3) continue;
      const auto vertex = [&](int ii, int jj, int c) {
        return (jj == 0 && j == -1 && on_slit(grid, ii, jj)) ? lower_index[c] : index[c];
      };
      const int a = vertex(i, j, ca), b = vertex(i + 1, j, cb);
      const int c = vertex(i + 1, j + 1, cc), d = vertex(i, j + 1, cd);
      if (inside == 3) {
        // The three inside corners in the quad's counter-clockwise order.
        std::array<int, 3> t{};
        int k = 0;
        for (const auto& [corner, v] :
             {std::pair{ca, a}, std::pair{cb, b}, std::pair{cc, c}, std::pair{cd, d}}) {
          if (occ.inside[corner]) t[k++] = v;
        }
        triangles.push_back(t);
      } else if (i >= 0) {
        triangles.push_back({a, b, c});
        triangles.push_back({a, c, d});
      } else {
        triangles.push_back({a, b, d});
        triangles.push_back({b, c, d});
      }
    }
  }

  for (int j = cavity_j0; j < cavity_j1; ++j) {
    for (int i = 0; i + 1 < cavity_width; ++i) {
      const int a = cavity_first + (j - cavity_j0) * cavity_width + i;
      const int b = a + 1, c = a + 1 + cavity_width, d = a + cavity_width;
      triangles.push_back({a, b, c});
      triangles.push_back({a, c, d});
    }
  }

  FaceModel face;
  face.spacing = grid.h;
  face.rest.resize(3 * n);
  face.regions.resize(n, kNumRegions);
  face.fields = RowMatrixXf::Zero(kNumFields, 3 * n);
  face.topology.triangles.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (size_t t = 0; t < triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k)
      face.topology.triangles(static_cast<Eigen::Index>(t), k) = triangles[t][k];
  }

  // Lip-gap split between the lips per axis: the lower lip does most of the vertical and nearly
  // all of the front-back work (it rides on the jaw); sideways they share.
  constexpr std::array<double, 3> kLowerShare = {0.5, 0.6, 0.85};
  const double xc = shape.corner_x();
  for (int v = 0; v < n; ++v) {
    const double x = xy[v].x(), y = xy[v].y();
    const bool upper = upper_side[v];
    if (v >= cavity_first) {
      // A bowl, so it stays behind the cheeks when the corners move; its lower part is carried by
      // the jaw so it stays behind the lips.
      const double z = shape.depth(0.0, my) - kCavityDepth - 0.03 * x * x - 0.03 * sq(y - my);
      face.rest.segment<3>(3 * v) =
          Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
      const double jaw = smootherstep((my + 2.0 - y) / 8.0);
      face.regions.row(v).setZero();
      face.regions(v, static_cast<int>(Region::kJaw)) = static_cast<float>(jaw);
      face.regions(v, static_cast<int>(Region::kMouthCavity)) = 1.0f;
      face.fields(kFieldJaw, 3 * v + 1) = static_cast<float>(-jaw);
      face.fields(kFieldJaw, 3 * v + 2) = static_cast<float>(-0.25 * jaw);
      // It follows the mouth corners, so a wide, narrow, smiling or sad mouth stays backed.
      const double ring = shape.mouth_ring(x, my), corner = shape.corners(x, my);
      face.fields(kFieldRounding, 3 * v) = static_cast<float>(-0.32 * x * ring);
      face.fields(kFieldSpreading, 3 * v) = static_cast<float>(0.16 * x * ring);
      face.fields(kFieldCornerStretch, 3 * v) = static_cast<float>(std::tanh(x / 3.0) * corner);
      face.fields(kFieldCornerRaise, 3 * v + 1) = static_cast<float>(corner);
      continue;
    }
    face.rest.segment<3>(3 * v) = Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y),
                                                  static_cast<float>(shape.depth(x, y)));
    const double jaw = shape.jaw(x, y, upper);
    const double upper_lip = shape.upper_lip(x, y, upper), lower_lip = shape.lower_lip(x, y, upper);
    const double cheeks = shape.cheeks(x, y), brows = shape.brows(x, y);
    const double upper_lid = shape.eyelid(x, y, true), lower_lid = shape.eyelid(x, y, false);
    face.regions.row(v) << upper_lip, lower_lip, jaw, shape.chin(x, y), cheeks, brows, upper_lid,
        lower_lid, shape.nose(x, y), 0.0f;

    const auto set = [&](Field field, double dx, double dy, double dz) {
      face.fields(field, 3 * v) = static_cast<float>(dx);
      face.fields(field, 3 * v + 1) = static_cast<float>(dy);
      face.fields(field, 3 * v + 2) = static_cast<float>(dz);
    };
    set(kFieldJaw, 0.0, -jaw, -0.25 * jaw);
    const double lower_gap = shape.lower_gap(x, y, upper), upper_gap = shape.upper_gap(x, y, upper);
    const std::array<Field, 3> gap_fields = {kFieldGapX, kFieldGapY, kFieldGapZ};
    for (int axis = 0; axis < 3; ++axis) {
      // Coefficient k moves the lower lip by share k and the upper by -(1 - share) k: the gap
      // (lower - upper) changes by exactly k at the middle of the mouth.
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d[axis] = kLowerShare[axis] * lower_gap - (1.0 - kLowerShare[axis]) * upper_gap;
      set(gap_fields[axis], d.x(), d.y(), d.z());
    }
    const double ring = shape.mouth_ring(x, y);
    set(kFieldRounding, -0.32 * x * ring, 0.0, 5.0 * shape.lips_front(x, y));
    set(kFieldSpreading, 0.16 * x * ring, 0.0, -1.5 * ring * std::min(1.0, sq(x / xc)));
    const double corner = shape.corners(x, y);
    set(kFieldCornerRaise, 0.0, corner, -0.2 * corner);
    set(kFieldCornerStretch, std::tanh(x / 3.0) * corner, 0.0, -0.35 * corner);
    const double press = shape.press(x, y, upper);
    set(kFieldLipPress, 0.0, (upper ? -2.0 : 2.0) * press, -1.0 * press);
    set(kFieldCheekRaise, 0.0, cheeks, 0.4 * cheeks);
    const double inner = shape.brow_innerness(x);
    set(kFieldBrowInnerRaise, 0.0, brows * inner, 0.1 * brows * inner);
    set(kFieldBrowLower, 0.0, -brows * (0.7 + 0.3 * inner), -0.25 * brows);
    set(kFieldBrowSqueeze, -std::tanh(x / 4.0) * brows * (0.4 + 0.6 * inner), 0.0, 0.1 * brows);
    set(kFieldUpperLid, 0.0, -upper_lid, 0.0);
    set(kFieldLowerLid, 0.0, lower_lid, 0.0);
  }

  // The inner-lip line and the mouth key points.
  const int right_corner = index[grid.cell(-grid.corner, 0)];
  const int left_corner = index[grid.cell(grid.corner, 0)];
  face.lip_line.push_back({right_corner, right_corner});
  for (int i = -grid.corner + 1; i < grid.corner; ++i) {
    face.lip_line.push_back({index[grid.cell(i, 0)], lower_index[grid.cell(i, 0)]});
  }
  face.lip_line.push_back({left_corner, left_corner});
  KeyPoints& key = face.key_points;
  key.inner_upper_lip_mid = index[grid.cell(0, 0)];
  key.inner_lower_lip_mid = lower_index[grid.cell(0, 0)];
  key.lip_corner_left = left_corner;
  key.lip_corner_right = right_corner;

  // Every other named point: the nearest vertex in the frontal plane, each vertex used once.
  std::vector<int> surface, upper_line, lower_line;
  for (int v = 0; v < surface_count; ++v) surface.push_back(v);
  for (size_t k = 1; k + 1 < face.lip_line.size(); ++k) {
    upper_line.push_back(face.lip_line[k][0]);
    lower_line.push_back(face.lip_line[k][1]);
  }
  std::vector<char> taken(n, 0);
  for (int v : {key.inner_upper_lip_mid, key.inner_lower_lip_mid, left_corner, right_corner})
    taken[v] = 1;
  const auto pick = [&](double x, double y) { return nearest(xy, surface, taken, x, y); };
  // Landmarks first (they need distinct vertices); key points may share them.
  std::array<int, kNumLandmarks>& lm = face.landmarks68;
  // Jaw 0-16: the outline, from the face's right (x < 0) under the chin to its left, on rays
  // from (0, 5) between 174 and 366 degrees.
  for (int k = 0; k <= 16; ++k) {
    const double angle = (174.0 + 192.0 * k / 16.0) * std::numbers::pi / 180.0;
    const double dx = std::cos(angle), dy = std::sin(angle);
    double lo = 0.0, hi = 200.0;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (shape.inside(mid * dx, 5.0 + mid * dy) ? lo : hi) = mid;
    }
    lm[k] = pick(lo * dx, 5.0 + lo * dy);
  }
  // Brows 17-21 (right, outer to inner) and 22-26 (left, inner to outer).
  const std::array<double, 5> brow_x = {52.0, 43.0, 34.0, 25.0, 16.0};
  for (int k = 0; k < 5; ++k) lm[17 + k] = pick(-brow_x[k], shape.brow_line(brow_x[k]));
  for (int k = 0; k < 5; ++k) lm[22 + k] = pick(brow_x[4 - k], shape.brow_line(brow_x[4 - k]));
  // Nose 27-30 down the bridge to the tip, 31-35 along the nostril base.
  for (int k = 0; k < 4; ++k)
    lm[27 + k] =
        pick(0.0, p.nose_bridge_y - 2.0 - (p.nose_bridge_y - 2.0 - p.nose_tip_y) * k / 3.0);
  const std::array<double, 5> nostril_x = {-11.0, -6.0, 0.0, 6.0, 11.0};
  const std::array<double, 5> nostril_dy = {1.5, 0.0, -0.5, 0.0, 1.5};
  for (int k = 0; k < 5; ++k) lm[31 + k] = pick(nostril_x[k], p.subnasale_y + nostril_dy[k]);
  // Eyes 36-41 (right: outer corner, upper lid, inner corner, lower lid) and 42-47 (left).
  const double ex = p.eye_x, ey = p.eye_y, ew = p.eye_half_width, eh = p.eye_half_height;
  const auto lid = [&](double dx) { return eh * (1.0 - sq(dx / ew)); };
  const std::array<double, 6> eye_dx = {-ew, -0.35 * ew, 0.35 * ew, ew, 0.35 * ew, -0.35 * ew};
  const std::array<double, 6> eye_side = {0.0, 1.0, 1.0, 0.0, -1.0, -1.0};
  for (int k = 0; k < 6; ++k) lm[36 + k] = pick(-ex + eye_dx[k], ey + eye_side[k] * lid(eye_dx[k]));
  // Left eye in image order too: inner corner, upper lid, outer corner, lower lid.
  for (int k = 0; k < 6; ++k) lm[42 + k] = pick(ex + eye_dx[k], ey + eye_side[k] * lid(eye_dx[k]));
  // Outer lips 48-59: right corner, upper lip border to the left corner, lower border back.
  const double step = grid.h;
  lm[48] = pick(-xc - step, my);
  const std::array<double, 5> upper_x = {-0.68 * xc, -0.32 * xc, 0.0, 0.32 * xc, 0.68 * xc};
  for (int k = 0; k < 5; ++k) lm[49 + k] = pick(upper_x[k], shape.upper_lip_top(upper_x[k]));
  lm[54] = pick(xc + step, my);
  for (int k = 0; k < 5; ++k) lm[55 + k] = pick(-upper_x[k], shape.lower_lip_bottom(upper_x[k]));
  // Inner lips 60-67 on the lip line: corners, the upper copies, the lower copies.
  lm[60] = right_corner;
  lm[61] = nearest(xy, upper_line, taken, -0.5 * xc, my);
  lm[62] = key.inner_upper_lip_mid;
  lm[63] = nearest(xy, upper_line, taken, 0.5 * xc, my);
  lm[64] = left_corner;
  lm[65] = nearest(xy, lower_line, taken, 0.5 * xc, my);
  lm[66] = key.inner_lower_lip_mid;
  lm[67] = nearest(xy, lower_line, taken, -0.5 * xc, my);
  for (int v : lm) {
    if (v < 0) {
      return internal_error("synthetic face: too few vertices (" + std::to_string(n) +
                            ") to place 68 distinct landmarks");
    }
  }

  key.outer_upper_lip_mid = lm[51];
  key.outer_lower_lip_mid = lm[57];
  key.brow_outer_right = lm[17];
  key.brow_mid_right = lm[19];
  key.brow_inner_right = lm[21];
  key.brow_inner_left = lm[22];
  key.brow_mid_left = lm[24];
  key.brow_outer_left = lm[26];
  key.nose_tip = lm[30];
  key.chin = lm[8];
  std::fill(taken.begin(), taken.end(), 0);
  key.upper_eyelid_right = pick(-ex, ey + eh);
  key.lower_eyelid_right = pick(-ex, ey - eh);
  key.upper_eyelid_left = pick(ex, ey + eh);
  key.lower_eyelid_left = pick(ex, ey - eh);
  return face;
}

Frames select_points(const Eigen::Ref<const Frames>& frames, const std::vector<int>& indices) {
  Frames out(frames.rows(), 3 * static_cast<Eigen::Index>(indices.size()));
  for (size_t k = 0; k < indices.size(); ++k) {
    out.middleCols<3>(3 * static_cast<Eigen::Index>(k)) = frames.middleCols<3>(3 * indices[k]);
  }
  return out;
}

}  // namespace exvis::synthetic
