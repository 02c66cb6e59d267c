// Posing the synthetic face: speech and expression parameters -> field coefficients -> frames,
// with the non-linear ways expression bends speech.
//
// Interaction (per frame; smile = clamp(corner_stretch / kFullSmileStretch, 0, 1)):
//   jaw        = speech jaw * (1 + jaw_gain)                    emotion scales the opening
//   rounding   = speech rounding * (1 - 0.6 smile)              stretched lips round less
//   spreading  = speech spreading * (1 - 0.5 smile)             and spread no further
//   closure    = speech closure ^ (1 + 1.5 smile)               a smile delays lip contact,
//                                                               yet closure 1 stays 1
//   lip gap    g = (1 - closure) ((1 - labiodental) (1 - 0.35 lip_press) g_jaw
//                                 + labiodental kLabiodentalGap)
// where g_jaw is the gap (inner lower minus inner upper lip, 3-D, mm) the other fields open at
// the middle of the mouth; the gap fields are set to turn it into g. So the mouth opening
// |g| is 0 whenever closure is 1, for any jaw, expression or labiodental value.
#pragma once

#include <Eigen/Core>
#include <array>

#include "base/npy.h"
#include "base/status.h"
#include "models/synthetic/expression.h"
#include "models/synthetic/face_model.h"
#include "models/synthetic/phones.h"

namespace exvis::synthetic {

inline constexpr double kFullSmileStretch =
    5.0;  // mm of corner stretch that counts as a full smile
inline constexpr double kSmileRoundingLoss = 0.6;
inline constexpr double kSmileSpreadingLoss = 0.5;
inline constexpr double kSmileClosureDelay = 1.5;
inline constexpr double kPressOpeningLoss = 0.35;
// Lower lip under the upper teeth (f, v): 1.5 mm below and 4 mm behind the upper lip's edge.
inline constexpr std::array<double, 3> kLabiodentalGap = {0.0, -1.5, -4.0};  // x, y, z

// speech: T x kNumSpeechParams, expression: T x kNumExpressionParams (rows = frames) ->
// T x kNumFields coefficients of FaceModel::fields. Fails on other shapes or non-finite values.
StatusOr<Eigen::MatrixXd> field_coefficients(const FaceModel& face,
                                             const Eigen::Ref<const Eigen::MatrixXd>& speech,
                                             const Eigen::Ref<const Eigen::MatrixXd>& expression);

// Frames (T x 3n, mm) from field coefficients (T x kNumFields): rest + coefficients * fields.
Frames frames_from_coefficients(const FaceModel& face,
                                const Eigen::Ref<const Eigen::MatrixXd>& coefficients);

// Both steps: T x 3n frames of the face saying `speech` with `expression`.
StatusOr<Frames> pose(const FaceModel& face, const Eigen::Ref<const Eigen::MatrixXd>& speech,
                      const Eigen::Ref<const Eigen::MatrixXd>& expression);

// Distance between points a and b in every frame (T x 3n): T values, in the frames' units.
Eigen::VectorXd point_distance(const Eigen::Ref<const Frames>& frames, int a, int b);
// The mouth opening of full-mesh frames: |inner upper lip mid - inner lower lip mid|, mm.
Eigen::VectorXd mouth_opening(const FaceModel& face, const Eigen::Ref<const Frames>& frames);

}  // namespace exvis::synthetic
