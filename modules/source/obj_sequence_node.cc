// source.obj_sequence: a folder (or glob) of Wavefront OBJ files, one a frame, as a face sequence.
#include <filesystem>

#include "base/sequence.h"
#include "base/status.h"
#include "formats/obj.h"
#include "pipeline/contract.h"
#include "pipeline/node.h"
#include "pipeline/registry.h"

namespace exvis::source {

// Example config:
//   - id: neutral
//     type: source.obj_sequence
//     params: {path: "takes/neutral_01/frame_*.obj", frame_rate: 25}
//
// Files are taken in natural order (frame_2 before frame_10). The triangles come from the first
// file; every other file must have as many vertices. Positions stay in the files' units.
class ObjSequenceNode final : public pipeline::Node {
 public:
  static constexpr pipeline::Output<Sequence> kSequence{"sequence"};
  static constexpr pipeline::Param<std::filesystem::path> kPath{"path"};
  static constexpr pipeline::Param<double> kFrameRate{"frame_rate"};

  static pipeline::Contract contract() {
    pipeline::Contract c("reads a sequence of OBJ meshes, one file a frame, sharing one topology");
    c.output(kSequence, "T x 3n frames in the files' units, with the first file's triangles");
    c.param(kPath, "a folder of .obj files, or a glob in the last component (frame_*.obj)")
        .required();
    c.param(kFrameRate, "frames per second (OBJ files carry no timing)").greater_than(0).required();
    return c;
  }

  Status configure(const pipeline::Params& params) override {
    path_ = params.get(kPath);
    frame_rate_ = params.get(kFrameRate);
    return ok_status();
  }

  Status run(pipeline::Context& ctx) override {
    if (ctx.has(kSequence)) return ok_status();  // preset by the caller
    StatusOr<Sequence> sequence = formats::read_obj_sequence(path_, frame_rate_);
    if (!sequence.ok()) return sequence.status();
    if (sequence->name.empty()) sequence->name = path_.string();
    ctx.set(kSequence, *std::move(sequence));
    return ok_status();
  }

 private:
  std::filesystem::path path_;
  double frame_rate_ = 30.0;
};

EXVIS_REGISTER_NODE(ObjSequenceNode, "source.obj_sequence");

}  // namespace exvis::source
