// The synthetic face: a parametric face mask mesh (seeded, deterministic) with named regions,
// key points, a 68-landmark subset and the deformation fields that animate it.
//
// Coordinates: millimetres, +y up, +z towards the viewer, +x to the viewer's right (the face's
// own left, as "left" is used below: lip_corner_left has x > 0). The face is 150 mm from chin
// (y = -75) to the top of the forehead (y = +75), about 140 mm wide; the mouth line is at
// y = -40, the nose tip at about (0, -12).
//
// The surface is a height field z(x, y) over a regular grid clipped to the face outline: every
// triangle is counter-clockwise seen from +z, so all normals point towards the viewer. The mouth
// is a slit: the inner-lip line between the corners has two vertices per grid column, an upper
// and a lower copy, at the same rest position (mouth closed at rest); the corners are shared.
// The eyes are not cut open (lids move over the eyeball bulge). Behind the lips a separate patch,
// the mouth cavity, faces the viewer so that an open mouth shows a back wall, not a hole.
//
// Animation is linear in the deformation fields: frame = rest + sum_k c_k fields_k, with the
// field coefficients c computed from speech and expression parameters in pose.h. Only the jaw
// and the lip-gap fields move the two copies of the lip line differently, always as
// profile(x) times one 3-vector, so setting the gap at the mid pair to zero closes the whole
// line (exact bilabial closure).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "base/npy.h"
#include "base/sequence.h"
#include "base/status.h"

namespace exvis::synthetic {

struct FaceOptions {
  int vertices = 3000;  // approximate vertex count, in [kMinFaceVertices, kMaxFaceVertices]
  uint64_t seed = 0;    // 0: canonical proportions; other seeds vary them by a few per cent
};
inline constexpr int kMinFaceVertices = 500;
inline constexpr int kMaxFaceVertices = 250000;

inline constexpr int kNumRegions = 10;
enum class Region : int {
  kUpperLip,
  kLowerLip,
  kJaw,
  kChin,
  kCheeks,
  kBrows,
  kUpperEyelids,
  kLowerEyelids,
  kNose,
  kMouthCavity,  // the patch behind the lips (render it dark); weight 1 there, 0 elsewhere
};
inline constexpr std::array<std::string_view, kNumRegions> kRegionNames = {
    "upper_lip", "lower_lip",     "jaw",           "chin", "cheeks",
    "brows",     "upper_eyelids", "lower_eyelids", "nose", "mouth_cavity"};

// Deformation fields, rows of FaceModel::fields (displacement in mm per unit coefficient).
inline constexpr int kNumFields = 15;
enum Field : int {
  kFieldJaw = 0,        // per mm of chin drop: lower face down and slightly back
  kFieldGapX = 1,       // lip gap (lower minus upper inner lip) along x, per mm
  kFieldGapY = 2,       //   along y
  kFieldGapZ = 3,       //   along z
  kFieldRounding = 4,   // per unit rounding: mouth narrower, lips forward
  kFieldSpreading = 5,  // per unit spreading: corners out and back
  kFieldCornerRaise = 6,
  kFieldCornerStretch = 7,
  kFieldLipPress = 8,
  kFieldCheekRaise = 9,
  kFieldBrowInnerRaise = 10,
  kFieldBrowLower = 11,
  kFieldBrowSqueeze = 12,
  kFieldUpperLid = 13,  // per mm: upper lids down
  kFieldLowerLid = 14,  // per mm: lower lids up
};
inline constexpr std::array<std::string_view, kNumFields> kFieldNames = {
    "jaw",          "gap_x",          "gap_y",     "gap_z",       "rounding",         "spreading",
    "corner_raise", "corner_stretch", "lip_press", "cheek_raise", "brow_inner_raise", "brow_lower",
    "brow_squeeze", "upper_lid",      "lower_lid"};

// Vertex indices of named points. Left/right are the face's own (left: x > 0).
struct KeyPoints {
  int inner_upper_lip_mid = -1;  // |inner_upper_lip_mid - inner_lower_lip_mid| = mouth opening
  int inner_lower_lip_mid = -1;
  int outer_upper_lip_mid = -1;
  int outer_lower_lip_mid = -1;
  int lip_corner_left = -1, lip_corner_right = -1;
  int brow_inner_left = -1, brow_inner_right = -1;
  int brow_mid_left = -1, brow_mid_right = -1;
  int brow_outer_left = -1, brow_outer_right = -1;
  int upper_eyelid_left = -1, upper_eyelid_right = -1;  // lid midpoints
  int lower_eyelid_left = -1, lower_eyelid_right = -1;
  int nose_tip = -1;
  int chin = -1;
};

inline constexpr int kNumLandmarks = 68;

struct FaceModel {
  Eigen::VectorXf rest;     // 3n, (x0, y0, z0, x1, ...) in mm, mouth closed
  Topology topology;        // F x 3, counter-clockwise seen from +z
  Eigen::MatrixXf regions;  // n x kNumRegions, weights in [0, 1], column = Region
  RowMatrixXf fields;       // kNumFields x 3n, row = Field
  KeyPoints key_points;
  // 68 vertices in the iBUG / OpenFace order: jaw 0-16, brows 17-26, nose 27-35, eyes 36-47,
  // outer lips 48-59, inner lips 60-67; 62 and 66 are the inner-lip mid pair of key_points,
  // 60 and 64 the mouth corners. Point 0 is on the face's right (x < 0), as in image order.
  std::array<int, kNumLandmarks> landmarks68{};
  // The inner-lip line from the right corner to the left: (upper copy, lower copy) per column,
  // the corners included as (corner, corner).
  std::vector<std::array<int, 2>> lip_line;
  double spacing = 0.0;  // mm, grid step of the mesh

  int num_vertices() const { return static_cast<int>(rest.size() / 3); }
  Eigen::Vector3f rest_vertex(int i) const { return rest.segment<3>(3 * i); }
  Eigen::Ref<const Eigen::VectorXf> region(Region r) const {
    return regions.col(static_cast<int>(r));
  }
  // The rest pose as a one-frame sequence with the topology.
  Sequence rest_sequence() const;
};

// Builds the face; fails on a vertex count outside [kMinFaceVertices, kMaxFaceVertices].
StatusOr<FaceModel> make_face(const FaceOptions& options = {});

// The columns (x, y, z of each point) of `indices` from T x 3n frames: T x 3 indices.size().
Frames select_points(const Eigen::Ref<const Frames>& frames, const std::vector<int>& indices);

}  // namespace exvis::synthetic
