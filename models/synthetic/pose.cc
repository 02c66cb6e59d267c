// The speech-expression interaction and the linear field blend (pose.h).
#include "models/synthetic/pose.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace exvis::synthetic {
namespace {

Status check_parameters(const Eigen::Ref<const Eigen::MatrixXd>& m, int columns, const char* what) {
  if (m.cols() != columns) {
    return invalid_input(std::string("pose: ") + what + " parameters have " +
                         std::to_string(m.cols()) + " columns, expected " +
                         std::to_string(columns));
  }
  for (Eigen::Index t = 0; t < m.rows(); ++t) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      if (!std::isfinite(m(t, c))) {
        return numerical_error(std::string("pose: ") + what + " parameter " + std::to_string(c) +
                               " is not finite at frame " + std::to_string(t));
      }
    }
  }
  return ok_status();
}

}  // namespace

StatusOr<Eigen::MatrixXd> field_coefficients(const FaceModel& face,
                                             const Eigen::Ref<const Eigen::MatrixXd>& speech,
                                             const Eigen::Ref<const Eigen::MatrixXd>& expression) {
  if (Status s = check_parameters(speech, kNumSpeechParams, "speech"); !s.ok()) return s;
  if (Status s = check_parameters(expression, kNumExpressionParams, "expression"); !s.ok())
    return s;
  if (speech.rows() != expression.rows()) {
    return invalid_input("pose: " + std::to_string(speech.rows()) + " frames of speech but " +
                         std::to_string(expression.rows()) + " of expression parameters");
  }
  // How each field opens the mouth at its middle (lower minus upper inner lip, per unit).
  const int upper = face.key_points.inner_upper_lip_mid,
            lower = face.key_points.inner_lower_lip_mid;
  std::array<Eigen::Vector3d, kNumFields> opens;
  for (int k = 0; k < kNumFields; ++k) {
    opens[k] = (face.fields.block<1, 3>(k, 3 * lower) - face.fields.block<1, 3>(k, 3 * upper))
                   .transpose()
                   .cast<double>();
  }
  const Eigen::Vector3d labiodental_gap(kLabiodentalGap[0], kLabiodentalGap[1], kLabiodentalGap[2]);
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(speech.rows(), kNumFields);
  for (Eigen::Index t = 0; t < speech.rows(); ++t) {
    const double smile = std::clamp(expression(t, kCornerStretch) / kFullSmileStretch, 0.0, 1.0);
    const double closure =
        std::pow(std::clamp(speech(t, kLipClosure), 0.0, 1.0), 1.0 + kSmileClosureDelay * smile);
    const double labiodental = std::clamp(speech(t, kLabiodental), 0.0, 1.0);
    const double press = std::clamp(expression(t, kLipPress), 0.0, 1.0);
    c(t, kFieldJaw) = std::max(0.0, speech(t, kJaw)) * std::max(0.0, 1.0 + expression(t, kJawGain));
    c(t, kFieldRounding) =
        std::clamp(speech(t, kRounding), 0.0, 1.0) * (1.0 - kSmileRoundingLoss * smile);
    c(t, kFieldSpreading) =
        std::clamp(speech(t, kSpreading), 0.0, 1.0) * (1.0 - kSmileSpreadingLoss * smile);
    c(t, kFieldCornerRaise) = expression(t, kCornerRaise);
    c(t, kFieldCornerStretch) = expression(t, kCornerStretch);
    c(t, kFieldLipPress) = press;
    c(t, kFieldCheekRaise) = expression(t, kCheekRaise);
    c(t, kFieldBrowInnerRaise) = expression(t, kBrowInnerRaise);
    c(t, kFieldBrowLower) = expression(t, kBrowLower);
    c(t, kFieldBrowSqueeze) = expression(t, kBrowSqueeze);
    c(t, kFieldUpperLid) = 0.65 * expression(t, kLidNarrow);
    c(t, kFieldLowerLid) = 0.35 * expression(t, kLidNarrow);
    Eigen::Vector3d opened = Eigen::Vector3d::Zero();
    for (int k = 0; k < kNumFields; ++k) {
      if (k != kFieldGapX && k != kFieldGapY && k != kFieldGapZ) opened += c(t, k) * opens[k];
    }
    const Eigen::Vector3d gap =
        (1.0 - closure) * ((1.0 - labiodental) * (1.0 - kPressOpeningLoss * press) * opened +
                           labiodental * labiodental_gap);
    // The gap fields change the mid gap by exactly their coefficient (face_model.h).
    c(t, kFieldGapX) = gap.x() - opened.x();
    c(t, kFieldGapY) = gap.y() - opened.y();
    c(t, kFieldGapZ) = gap.z() - opened.z();
  }
  return c;
}

Frames frames_from_coefficients(const FaceModel& face,
                                const Eigen::Ref<const Eigen::MatrixXd>& coefficients) {
  Frames frames = coefficients.cast<float>() * face.fields;
  frames.rowwise() += face.rest.transpose();
  return frames;
}

StatusOr<Frames> pose(const FaceModel& face, const Eigen::Ref<const Eigen::MatrixXd>& speech,
                      const Eigen::Ref<const Eigen::MatrixXd>& expression) {
  StatusOr<Eigen::MatrixXd> c = field_coefficients(face, speech, expression);
  if (!c.ok()) return c.status();
  return frames_from_coefficients(face, *c);
}

Eigen::VectorXd point_distance(const Eigen::Ref<const Frames>& frames, int a, int b) {
  Eigen::VectorXd d(frames.rows());
  for (Eigen::Index t = 0; t < frames.rows(); ++t) {
    d[t] = (frames.block<1, 3>(t, 3 * a) - frames.block<1, 3>(t, 3 * b)).cast<double>().norm();
  }
  return d;
}

Eigen::VectorXd mouth_opening(const FaceModel& face, const Eigen::Ref<const Frames>& frames) {
  return point_distance(frames, face.key_points.inner_upper_lip_mid,
                        face.key_points.inner_lower_lip_mid);
}

}  // namespace exvis::synthetic
