// align.dtw: warps one take (the query) onto another's time line (the reference) by DTW.
#include <string>
#include <utility>

#include <Eigen/Core>

#include "base/sequence.h"
#include "base/status.h"
#include "models/dtw/dtw.h"
#include "modules/align/warping_path.h"
#include "pipeline/contract.h"
#include "pipeline/node.h"
#include "pipeline/registry.h"

namespace exvis::align {
namespace {

// The features DTW compares: the frames as doubles (T x 3n), optionally minus the take's own
// mean frame, so that a static offset between the takes (head position, an expression's
// constant part) does not drive the alignment; only the movement does.
Eigen::MatrixXd features(const Frames& frames, bool centred) {
  Eigen::MatrixXd f = frames.cast<double>();
  if (centred) f.rowwise() -= f.colwise().mean();
  return f;
}

}  // namespace

// Example config:
//   - id: align
//     type: align.dtw
//     inputs: {reference: neutral.sequence, query: expressive.sequence}
//     params: {band: 0.1, features: centred}   # Sakoe-Chiba band, fraction of the longer take
//
// The output sequence has one frame per reference frame (the mean of the query frames matched
// to it), the reference's frame rate and the query's topology: the query, re-timed. The local
// cost is the squared Euclidean distance between frames (all 3n values), so both takes must be
// in one coordinate frame: align them rigidly first (source.openface_csv: align: true).
class DtwAlignNode final : public pipeline::Node {
 public:
  static constexpr pipeline::Input<Sequence> kReference{"reference"};
  static constexpr pipeline::Input<Sequence> kQuery{"query"};
  static constexpr pipeline::Output<Sequence> kAligned{"sequence"};
  static constexpr pipeline::Output<WarpingPath> kPath{"path"};
  static constexpr pipeline::Param<double> kBand{"band"};
  static constexpr pipeline::Param<std::string> kFeatures{"features"};

  static pipeline::Contract contract() {
    pipeline::Contract c("warps the query take onto the reference take's time line by DTW");
    c.input(kReference, "the take whose time line is kept")
        .input(kQuery, "the take to warp; same number of points as the reference")
        .output(kAligned, "the query with one frame per reference frame, at its frame rate")
        .output(kPath, "(reference frame, query frame) pairs of the warping path");
    c.param(kBand, "Sakoe-Chiba band half-width, fraction of the longer take (0 = no band)")
        .at_least(0)
        .at_most(1)
        .default_value(0.0);
    c.param(kFeatures,
            "what DTW compares: the frames as they are, or each take minus its mean frame")
        .one_of({"frames", "centred"})
        .default_value("centred");
    return c;
  }

  Status configure(const pipeline::Params& params) override {
    options_.band = params.get(kBand);
    centred_ = params.get(kFeatures) == "centred";
    return ok_status();
  }

  Status run(pipeline::Context& ctx) override {
    if (ctx.has(kAligned) && ctx.has(kPath)) return ok_status();  // preset by the caller
    const Sequence& reference = ctx.get(kReference);
    const Sequence& query = ctx.get(kQuery);
    if (reference.frames.cols() != query.frames.cols()) {
      return invalid_input("reference '" + reference.name + "' has " +
                           std::to_string(reference.num_points()) + " points a frame, query '" +
                           query.name + "' has " + std::to_string(query.num_points()));
    }
    if (reference.num_frames() == 0 || query.num_frames() == 0) {
      return invalid_input("reference '" + reference.name + "' has " +
                           std::to_string(reference.num_frames()) + " frames, query '" +
                           query.name + "' has " + std::to_string(query.num_frames()) +
                           ", expected at least 1 each");
    }
    StatusOr<dtw::DtwResult> result =
        dtw::dtw(features(reference.frames, centred_), features(query.frames, centred_), options_);
    if (!result.ok()) return result.status();

    Sequence aligned;
    aligned.frames = dtw::warp_to_reference(result->path, query.frames, reference.num_frames());
    aligned.frame_rate = reference.frame_rate;
    aligned.topology = query.topology;
    aligned.name = query.name + " (aligned to " + reference.name + ")";

    WarpingPath path;
    path.reference_frames = reference.num_frames();
    path.query_frames = query.num_frames();
    path.cost = result->cost;
    path.pairs = std::move(result->path);
    ctx.set(kAligned, std::move(aligned));
    ctx.set(kPath, std::move(path));
    return ok_status();
  }

 private:
  dtw::DtwOptions options_;
  bool centred_ = true;
};

EXVIS_REGISTER_NODE(DtwAlignNode, "align.dtw");

}  // namespace exvis::align
