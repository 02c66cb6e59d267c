// The synthetic face mesh: size option, triangle quality and winding, the inner-lip slit,
// regions, key points and the 68 iBUG landmarks.
#include "models/synthetic/face_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <map>
#include <set>
#include <utility>

#include "models/synthetic/pose.h"

namespace exvis::synthetic {
namespace {

using ::testing::HasSubstr;

const FaceModel& default_face() {
  static const FaceModel face = *make_face({});
  return face;
}

Eigen::Vector3d at(const Eigen::Ref<const Eigen::VectorXf>& positions, int v) {
  return positions.segment<3>(3 * v).cast<double>();
}

Eigen::Vector3d normal(const Eigen::Ref<const Eigen::VectorXf>& positions, const Topology& topology,
                       int t) {
  const Eigen::Vector3d a = at(positions, topology.triangles(t, 0));
  const Eigen::Vector3d b = at(positions, topology.triangles(t, 1));
  const Eigen::Vector3d c = at(positions, topology.triangles(t, 2));
  return (b - a).cross(c - a);  // length = twice the area
}

// One frame of the face with the given speech and expression parameters.
Eigen::VectorXf posed(const FaceModel& face, const Eigen::VectorXd& speech,
                      const Eigen::VectorXd& expression) {
  StatusOr<Frames> frames = pose(face, speech.transpose(), expression.transpose());
  EXPECT_TRUE(frames.ok()) << frames.status().to_string();
  return frames->row(0).transpose();
}

Eigen::VectorXd speech_params(double jaw, double closure = 0, double rounding = 0,
                              double spreading = 0, double labiodental = 0) {
  Eigen::VectorXd s(kNumSpeechParams);
  s << jaw, closure, rounding, spreading, labiodental;
  return s;
}

TEST(FaceModelTest, VertexCountFollowsTheOption) {
  double previous_spacing = 1e9;
  for (int target : {kMinFaceVertices, 1000, 3000, 10000, 40000}) {
    StatusOr<FaceModel> face = make_face({.vertices = target});
    ASSERT_TRUE(face.ok()) << face.status().to_string();
    EXPECT_NEAR(face->num_vertices(), target, 0.05 * target) << "target " << target;
    EXPECT_LT(face->spacing, previous_spacing);
    previous_spacing = face->spacing;
    // The same 150 mm face at every resolution: chin at -75, forehead at +75, about 140 wide.
    const Eigen::Map<const Eigen::Matrix<float, 3, Eigen::Dynamic>> xyz(face->rest.data(), 3,
                                                                        face->num_vertices());
    EXPECT_NEAR(xyz.row(1).minCoeff(), -75.0, 1.5 * face->spacing);
    EXPECT_NEAR(xyz.row(1).maxCoeff(), 75.0, 1.5 * face->spacing);
    EXPECT_NEAR(xyz.row(0).maxCoeff() - xyz.row(0).minCoeff(), 140.0, 3.0 * face->spacing);
  }
}

TEST(FaceModelTest, RejectsSizesOutOfRange) {
  for (int bad : {kMinFaceVertices - 1, kMaxFaceVertices + 1, 0}) {
    StatusOr<FaceModel> face = make_face({.vertices = bad});
    ASSERT_FALSE(face.ok());
    EXPECT_EQ(face.status().code(), ErrorCode::kInvalidInput);
    EXPECT_EQ(face.status().message(), "synthetic face: vertices = " + std::to_string(bad) +
                                           ", expected a count in [500, 250000]");
  }
}

TEST(FaceModelTest, TrianglesAreNonDegenerateAndFaceTheViewer) {
  const FaceModel& face = default_face();
  const Topology& topology = face.topology;
  ASSERT_GT(topology.triangles.rows(), face.num_vertices());  // about 2 per vertex
  std::vector<int> uses(face.num_vertices(), 0);
  for (Eigen::Index t = 0; t < topology.triangles.rows(); ++t) {
    const int a = topology.triangles(t, 0), b = topology.triangles(t, 1),
              c = topology.triangles(t, 2);
    ASSERT_TRUE(a >= 0 && b >= 0 && c >= 0 && a < face.num_vertices() && b < face.num_vertices() &&
                c < face.num_vertices())
        << "triangle " << t;
    ASSERT_TRUE(a != b && b != c && a != c) << "triangle " << t;
    ++uses[a], ++uses[b], ++uses[c];
    const Eigen::Vector3d n = normal(face.rest, topology, static_cast<int>(t));
    // Grid triangles cover half a grid cell in projection; the 3-D area can only be larger.
    EXPECT_GE(0.5 * n.norm(), 0.49 * face.spacing * face.spacing) << "triangle " << t;
    // Counter-clockwise seen from +z: every normal points towards the viewer.
    EXPECT_GT(n.z() / n.norm(), 0.1) << "triangle " << t;
  }
  EXPECT_GE(*std::min_element(uses.begin(), uses.end()), 1) << "every vertex belongs to a triangle";
}

TEST(FaceModelTest, WindingIsConsistentAndTheLipLineIsASlit) {
  const FaceModel& face = default_face();
  std::map<std::pair<int, int>, int> directed;
  for (Eigen::Index t = 0; t < face.topology.triangles.rows(); ++t) {
    for (int k = 0; k < 3; ++k) {
      ++directed[{face.topology.triangles(t, k), face.topology.triangles(t, (k + 1) % 3)}];
    }
  }
  for (const auto& [edge, count] : directed) {
    // A directed edge used twice would mean two neighbours wound against each other.
    ASSERT_EQ(count, 1) << "edge " << edge.first << "-" << edge.second;
  }
  // Along the inner-lip line the upper and lower copies are different vertices and the edges
  // between neighbours are boundary edges (one triangle each): the mouth can open.
  const auto& line = face.lip_line;
  ASSERT_GE(line.size(), 5u);
  EXPECT_EQ(line.front()[0], line.front()[1]);  // corners are shared
  EXPECT_EQ(line.back()[0], line.back()[1]);
  for (size_t k = 1; k + 1 < line.size(); ++k) EXPECT_NE(line[k][0], line[k][1]);
  for (size_t k = 0; k + 1 < line.size(); ++k) {
    for (int side = 0; side < 2; ++side) {
      const int a = line[k][side], b = line[k + 1][side];
      const int uses = static_cast<int>(directed.count({a, b}) + directed.count({b, a}));
      EXPECT_EQ(uses, 1) << "lip line edge " << k << " side " << side;
    }
  }
}

TEST(FaceModelTest, RestMeshIsMirrorSymmetric) {
  const FaceModel& face = default_face();
  std::map<std::tuple<long, long, long>, int> count;
  const auto key = [](double x, double y, double z) {
    return std::tuple<long, long, long>(std::lround(x * 100), std::lround(y * 100),
                                        std::lround(z * 100));
  };
  for (int v = 0; v < face.num_vertices(); ++v) {
    const Eigen::Vector3d p = at(face.rest, v);
    ++count[key(p.x(), p.y(), p.z())];
  }
  for (int v = 0; v < face.num_vertices(); ++v) {
    const Eigen::Vector3d p = at(face.rest, v);
    ASSERT_EQ(count.count(key(-p.x(), p.y(), p.z())), 1u)
        << "vertex " << v << " has no mirror image";
  }
}

TEST(FaceModelTest, LipLineIsClosedAtRestAndOpensWithTheJaw) {
  const FaceModel& face = default_face();
  const Eigen::VectorXd no_expression = Eigen::VectorXd::Zero(kNumExpressionParams);
  for (const auto& pair : face.lip_line) {
    EXPECT_EQ((at(face.rest, pair[0]) - at(face.rest, pair[1])).norm(), 0.0);
  }
  // Jaw 10 mm: the lower lip follows the jaw field (0, -1, -0.25) fully at the middle.
  const Eigen::VectorXf open = posed(face, speech_params(10.0), no_expression);
  const double mid = (at(open, face.key_points.inner_upper_lip_mid) -
                      at(open, face.key_points.inner_lower_lip_mid))
                         .norm();
  EXPECT_NEAR(mid, 10.0 * std::sqrt(1.0 + 0.25 * 0.25), 1e-3);
  for (size_t k = 1; k + 1 < face.lip_line.size(); ++k) {
    const Eigen::Vector3d upper = at(open, face.lip_line[k][0]),
                          lower = at(open, face.lip_line[k][1]);
    EXPECT_GT(upper.y() - lower.y(), 0.1) << "column " << k << " stays closed";
    EXPECT_LE((upper - lower).norm(), mid + 1e-4) << "the opening is widest at the middle";
  }
  // Full closure seals the whole line whatever the jaw does.
  const Eigen::VectorXf sealed = posed(face, speech_params(10.0, 1.0), no_expression);
  for (const auto& pair : face.lip_line) {
    EXPECT_LT((at(sealed, pair[0]) - at(sealed, pair[1])).norm(), 2e-3);
  }
  // Labiodental: the lower lip goes to the upper teeth, kLabiodentalGap from the upper lip.
  const Eigen::VectorXf tucked = posed(face, speech_params(3.0, 0.0, 0.0, 0.0, 1.0), no_expression);
  const Eigen::Vector3d gap = at(tucked, face.key_points.inner_lower_lip_mid) -
                              at(tucked, face.key_points.inner_upper_lip_mid);
  EXPECT_NEAR(gap.x(), kLabiodentalGap[0], 1e-3);
  EXPECT_NEAR(gap.y(), kLabiodentalGap[1], 1e-3);
  EXPECT_NEAR(gap.z(), kLabiodentalGap[2], 1e-3);
}

TEST(FaceModelTest, KeyPointsSitWhereTheirNamesSay) {
  const FaceModel& face = default_face();
  const KeyPoints& k = face.key_points;
  const auto p = [&](int v) { return at(face.rest, v); };
  const double h = face.spacing;
  EXPECT_NEAR(p(k.inner_upper_lip_mid).x(), 0.0, 1e-6);
  EXPECT_NEAR(p(k.inner_upper_lip_mid).y(), -40.0, 1e-4);
  EXPECT_NE(k.inner_upper_lip_mid, k.inner_lower_lip_mid);
  EXPECT_GT(p(k.outer_upper_lip_mid).y(), -40.0 + 4.0);
  EXPECT_LT(p(k.outer_lower_lip_mid).y(), -40.0 - 4.0);
  // The face's left is +x.
  for (auto [left, right] : {std::pair{k.lip_corner_left, k.lip_corner_right},
                             {k.brow_inner_left, k.brow_inner_right},
                             {k.brow_mid_left, k.brow_mid_right},
                             {k.brow_outer_left, k.brow_outer_right},
                             {k.upper_eyelid_left, k.upper_eyelid_right},
                             {k.lower_eyelid_left, k.lower_eyelid_right}}) {
    EXPECT_GT(p(left).x(), 0.0);
    EXPECT_NEAR(p(left).x(), -p(right).x(), 1e-4) << "mirror pair";
    EXPECT_NEAR(p(left).y(), p(right).y(), 1e-4);
  }
  EXPECT_NEAR(p(k.lip_corner_left).x(), 25.0, h);
  EXPECT_LT(std::abs(p(k.brow_inner_left).x()), std::abs(p(k.brow_mid_left).x()));
  EXPECT_LT(std::abs(p(k.brow_mid_left).x()), std::abs(p(k.brow_outer_left).x()));
  EXPECT_GT(p(k.upper_eyelid_left).y(), p(k.lower_eyelid_left).y() + 5.0);
  EXPECT_GT(p(k.brow_mid_left).y(), p(k.upper_eyelid_left).y() + 8.0);
  EXPECT_GT(p(k.lower_eyelid_left).y(), p(k.nose_tip).y() + 15.0);
  EXPECT_GT(p(k.nose_tip).y(), -40.0 + 15.0);
  EXPECT_LT(p(k.chin).y(), -75.0 + h);
  // The nose tip is the frontmost point of the face.
  double front = -1e9;
  for (int v = 0; v < face.num_vertices(); ++v) front = std::max(front, p(v).z());
  EXPECT_GT(p(k.nose_tip).z(), front - 1.0);
}

TEST(FaceModelTest, Landmarks68FollowTheIbugOrder) {
  const FaceModel& face = default_face();
  const auto& lm = face.landmarks68;
  const auto p = [&](int i) { return at(face.rest, lm[i]); };
  EXPECT_EQ(std::set<int>(lm.begin(), lm.end()).size(), 68u) << "68 distinct vertices";
  EXPECT_EQ(lm[62], face.key_points.inner_upper_lip_mid);
  EXPECT_EQ(lm[66], face.key_points.inner_lower_lip_mid);
  EXPECT_EQ(lm[60], face.key_points.lip_corner_right);
  EXPECT_EQ(lm[64], face.key_points.lip_corner_left);
  for (int v : lm)
    EXPECT_EQ(face.region(Region::kMouthCavity)[v], 0.0f) << "landmarks lie on the surface";
  // Jaw: from the face's right (x < 0) under the chin to its left; 8 is the bottom.
  // (0 and 16 sit above the widest point of the face, as in iBUG annotations.)
  for (int i = 1; i < 15; ++i) EXPECT_LE(p(i).x(), p(i + 1).x()) << "jaw " << i;
  EXPECT_LT(p(0).x(), -60.0);
  EXPECT_GT(p(16).x(), 60.0);
  for (int i = 0; i < 8; ++i) EXPECT_GT(p(i).y(), p(i + 1).y()) << "jaw " << i << " goes down";
  for (int i = 8; i < 16; ++i) EXPECT_LT(p(i).y(), p(i + 1).y()) << "jaw " << i << " goes up";
  EXPECT_GT(p(0).y(), -10.0);
  EXPECT_GT(p(16).y(), -10.0);
  // Brows and eyes left to right in image order, above the nose; the nose down to its tip.
  for (int i = 17; i < 21; ++i) EXPECT_LT(p(i).x(), p(i + 1).x());
  for (int i = 22; i < 26; ++i) EXPECT_LT(p(i).x(), p(i + 1).x());
  EXPECT_LT(p(21).x(), 0.0);
  EXPECT_GT(p(22).x(), 0.0);
  for (int i = 27; i < 30; ++i) EXPECT_GT(p(i).y(), p(i + 1).y());
  for (int i = 31; i < 35; ++i) EXPECT_LT(p(i).x(), p(i + 1).x());
  for (int eye : {36, 42}) {
    EXPECT_LT(p(eye).x(), p(eye + 3).x());            // corners
    EXPECT_GT(p(eye + 1).y(), p(eye + 5).y() + 4.0);  // upper lid above lower lid
    EXPECT_GT(p(eye + 2).y(), p(eye + 4).y() + 4.0);
    EXPECT_GT(p(eye).y(), p(30).y());      // eyes above the nose tip
    EXPECT_LT(p(eye + 1).y(), p(19).y());  // and below the brows
  }
  // Lips: outer contour around the inner one; 61-63 upper copies, 65-67 lower copies.
  EXPECT_LT(p(48).x(), p(60).x());
  EXPECT_GT(p(54).x(), p(64).x());
  for (int i = 49; i < 53; ++i) EXPECT_LT(p(i).x(), p(i + 1).x());
  for (int i = 55; i < 59; ++i) EXPECT_GT(p(i).x(), p(i + 1).x());
  for (int i = 49; i <= 53; ++i) EXPECT_GT(p(i).y(), -40.0 + 3.0);
  for (int i = 55; i <= 59; ++i) EXPECT_LT(p(i).y(), -40.0 - 3.0);
  std::set<int> upper, lower;
  for (const auto& pair : face.lip_line) upper.insert(pair[0]), lower.insert(pair[1]);
  for (int i : {61, 62, 63}) EXPECT_TRUE(upper.count(lm[i]) && !lower.count(lm[i])) << i;
  for (int i : {65, 66, 67}) EXPECT_TRUE(lower.count(lm[i]) && !upper.count(lm[i])) << i;
  EXPECT_LT(p(61).x(), p(63).x());
  EXPECT_GT(p(65).x(), p(67).x());
}

TEST(FaceModelTest, RegionsHaveTheirWeightsWhereExpected) {
  const FaceModel& face = default_face();
  const KeyPoints& k = face.key_points;
  EXPECT_EQ(face.regions.rows(), face.num_vertices());
  EXPECT_GE(face.regions.minCoeff(), 0.0f);
  EXPECT_LE(face.regions.maxCoeff(), 1.0f + 1e-6f);
  const auto w = [&](Region r, int v) { return face.region(r)[v]; };
  EXPECT_NEAR(w(Region::kUpperLip, k.inner_upper_lip_mid), 1.0, 1e-6);
  EXPECT_EQ(w(Region::kLowerLip, k.inner_upper_lip_mid), 0.0);
  EXPECT_NEAR(w(Region::kLowerLip, k.inner_lower_lip_mid), 1.0, 1e-6);
  EXPECT_EQ(w(Region::kUpperLip, k.inner_lower_lip_mid), 0.0);
  EXPECT_NEAR(w(Region::kJaw, k.inner_lower_lip_mid), 1.0, 1e-6);  // the lower lip rides on the jaw
  EXPECT_NEAR(w(Region::kJaw, k.inner_upper_lip_mid), 0.0, 1e-6);
  EXPECT_NEAR(w(Region::kJaw, k.chin), 1.0, 1e-6);
  EXPECT_EQ(w(Region::kJaw, face.landmarks68[27]), 0.0)
      << "the nose bridge does not move with the jaw";
  EXPECT_GT(w(Region::kChin, face.landmarks68[8]), 0.2);
  EXPECT_GT(w(Region::kBrows, k.brow_mid_left), 0.9);
  EXPECT_GT(w(Region::kUpperEyelids, k.upper_eyelid_right), 0.8);
  EXPECT_GT(w(Region::kLowerEyelids, k.lower_eyelid_left), 0.8);
  EXPECT_EQ(w(Region::kUpperEyelids, k.lower_eyelid_left), 0.0);
  EXPECT_GT(w(Region::kNose, k.nose_tip), 0.9);
  EXPECT_LT(w(Region::kNose, k.lip_corner_left), 0.05);
  EXPECT_LT(w(Region::kBrows, k.chin), 1e-6);
  // The mouth cavity: a patch behind the lips, hidden at rest.
  int cavity = 0;
  for (int v = 0; v < face.num_vertices(); ++v) {
    if (w(Region::kMouthCavity, v) != 1.0f) continue;
    ++cavity;
    EXPECT_LT(at(face.rest, v).z(), at(face.rest, k.inner_upper_lip_mid).z() - 10.0);
    EXPECT_LT(std::abs(at(face.rest, v).y() + 40.0), 20.0);
  }
  EXPECT_GT(cavity, 50);
}

TEST(FaceModelTest, SeedVariesProportionsDeterministically) {
  StatusOr<FaceModel> a = make_face({.vertices = 2000, .seed = 7});
  StatusOr<FaceModel> b = make_face({.vertices = 2000, .seed = 7});
  StatusOr<FaceModel> canonical = make_face({.vertices = 2000, .seed = 0});
  ASSERT_TRUE(a.ok() && b.ok() && canonical.ok());
  EXPECT_EQ(a->rest, b->rest);
  EXPECT_EQ(a->topology.triangles, b->topology.triangles);
  EXPECT_EQ(a->fields, b->fields);
  EXPECT_EQ(a->landmarks68, b->landmarks68);
  // Another face: the mouth corner (on the grid, so it moves in steps) or the lips differ.
  const Eigen::Vector3f corner = a->rest_vertex(a->key_points.lip_corner_left);
  const Eigen::Vector3f canonical_corner =
      canonical->rest_vertex(canonical->key_points.lip_corner_left);
  const Eigen::Vector3f tip = a->rest_vertex(a->key_points.nose_tip);
  const Eigen::Vector3f canonical_tip = canonical->rest_vertex(canonical->key_points.nose_tip);
  EXPECT_GT((corner - canonical_corner).norm() + (tip - canonical_tip).norm(), 0.5f);
  EXPECT_NEAR(a->num_vertices(), 2000, 100);
}

TEST(FaceModelTest, SelectPointsTakesTheirColumns) {
  Frames frames(2, 9);
  frames << 0, 1, 2, 3, 4, 5, 6, 7, 8, 10, 11, 12, 13, 14, 15, 16, 17, 18;
  Frames picked = select_points(frames, {2, 0});
  Frames expected(2, 6);
  expected << 6, 7, 8, 0, 1, 2, 16, 17, 18, 10, 11, 12;
  EXPECT_EQ(picked, expected);
}

TEST(FaceModelTest, RestSequenceIsOneFrameWithTheTopology) {
  const FaceModel& face = default_face();
  const Sequence rest = face.rest_sequence();
  EXPECT_EQ(rest.num_frames(), 1);
  EXPECT_EQ(rest.num_points(), face.num_vertices());
  EXPECT_EQ(rest.topology.triangles, face.topology.triangles);
  EXPECT_EQ(Eigen::VectorXf(rest.frames.row(0).transpose()), face.rest);
}

}  // namespace
}  // namespace exvis::synthetic
