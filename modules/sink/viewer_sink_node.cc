// sink.viewer: writes the exvis viewer page (web/viewer.h) for a pipeline's result, atomically.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "base/file_util.h"
#include "base/sequence.h"
#include "base/status.h"
#include "models/bundle/apply.h"
#include "models/bundle/bundle.h"
#include "modules/transform/bundle_port.h"
#include "pipeline/contract.h"
#include "pipeline/node.h"
#include "pipeline/registry.h"
#include "web/viewer.h"

namespace exvis::sink {

// Example config:
//   - id: page
//     type: sink.viewer
//     inputs: {sequence: happy.sequence, neutral: neutral.sequence, model: happy.bundle}
//     params: {path: out/happy.html, axes: camera}
//
// The page plays the sequence beside the optional neutral and expressive takes, in sync (play /
// pause, frame slider, speed). With `model` (the bundle transform.expression used, from its
// `bundle` output) it also shows the bundle's energy and amplitude
// bars (paper fig. 1) and the IC trajectories of every take shown (fig. 2), measured in the
// bundle's space: takes are fitted to the bundle's reference pose first, as
// transform.expression does. `axes: camera` turns OpenFace-style coordinates (y down, z away
// from the camera) to y up for display.
class ViewerSinkNode final : public pipeline::Node {
 public:
  static constexpr pipeline::Input<Sequence> kSequence{"sequence"};
  static constexpr pipeline::OptionalInput<Sequence> kNeutral{"neutral"};
  static constexpr pipeline::OptionalInput<Sequence> kExpressive{"expressive"};
  static constexpr pipeline::OptionalInput<bundle::Bundle> kModel{"model"};
  static constexpr pipeline::Output<std::filesystem::path> kFile{"file"};
  static constexpr pipeline::Param<std::filesystem::path> kPath{"path"};
  static constexpr pipeline::Param<std::string> kTitle{"title"};
  static constexpr pipeline::Param<std::string> kAxes{"axes"};

  static pipeline::Contract contract() {
    pipeline::Contract c("writes a self-contained HTML page that plays the takes side by side");
    c.input(kSequence, "the result to show (e.g. the transformed take)")
        .input(kNeutral, "the neutral take, shown first")
        .input(kExpressive, "a real expressive take, shown last")
        .input(kModel, "the expression bundle (transform.expression's bundle): adds figs. 1 and 2")
        .output(kFile, "the .html file written");
    c.param(kPath, "the .html file to write (its folder is created)").required();
    c.param(kTitle, "the page title (default: the sequence's name)");
    c.param(kAxes, "y-up: as given; camera: y down, z away (OpenFace), turned for display")
        .one_of({"y-up", "camera"})
        .default_value("y-up");
    return c;
  }

  Status configure(const pipeline::Params& params) override {
    path_ = params.get(kPath);
    camera_ = params.get(kAxes) == "camera";
    if (params.has(kTitle.name)) title_ = params.get(kTitle);
    return ok_status();
  }

  Status run(pipeline::Context& ctx) override {
    if (ctx.has(kFile)) return ok_status();  // written before (e.g. by a resumed batch)
    const Sequence& sequence = ctx.get(kSequence);
    const Sequence* neutral = ctx.get(kNeutral);
    const Sequence* expressive = ctx.get(kExpressive);
    const std::shared_ptr<const bundle::Bundle> model = ctx.share(kModel);
    std::vector<std::pair<const Sequence*, std::string>> shown;
    if (neutral != nullptr) shown.emplace_back(neutral, "neutral");
    shown.emplace_back(&sequence, neutral != nullptr ? "transformed" : "");
    if (expressive != nullptr) shown.emplace_back(expressive, "expressive");
    // A view's label: what the take is, then where it came from.
    auto label = [&](const Sequence& s, const std::string& role) {
      std::string what = role == "transformed" && model ? model->model.expression + " (exvis)"
                         : role == "expressive"           ? "real expressive"
                                                          : role;
      const std::string from = std::filesystem::path(s.name).filename().string();
      if (what.empty()) return from;
      return from.empty() ? what : what + ": " + from;
    };

    // Frames in the bundle's space for fig. 2.
    std::vector<Frames> model_frames(shown.size());
    if (model) {
      for (size_t i = 0; i < shown.size(); ++i) {
        if (Status s = bundle::check_compatible(*model, "the model input", *shown[i].first); !s.ok()) {
          return s;
        }
        if (model->alignment.empty()) continue;
        StatusOr<Frames> aligned = bundle::frames_in_bundle_pose(*model, *shown[i].first);
        if (!aligned.ok()) return aligned.status();
        model_frames[i] = *std::move(aligned);
      }
    }

    web::ViewerInput in;
    in.title = title_.empty() ? sequence.name : title_;
    in.frame_rate = sequence.frame_rate;
    in.camera_coordinates = camera_;
    for (size_t i = 0; i < shown.size(); ++i) {
      const Sequence& s = *shown[i].first;
      if (in.topology == nullptr && !s.topology.empty()) in.topology = &s.topology;
      in.tracks.push_back({label(s, shown[i].second), &s.frames,
                           model ? shown[i].second : std::string(),
                           model_frames[i].size() > 0 ? &model_frames[i] : nullptr});
    }
    if (in.topology == nullptr && model && !model->topology.empty()) {
      in.topology = &model->topology;
    }
    if (model) in.model = &model->model;
    if (Status s = prepare_output(path_); !s.ok()) return s;
    if (Status s = web::write_viewer_page(path_, in); !s.ok()) return s;
    ctx.set(kFile, path_);
    return ok_status();
  }

 private:
  std::filesystem::path path_;
  std::string title_;
  bool camera_ = false;
};

EXVIS_REGISTER_NODE(ViewerSinkNode, "sink.viewer");

}  // namespace exvis::sink
