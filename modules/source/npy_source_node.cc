// source.npy: a NumPy .npy array of frames (T x 3n or T x n x 3) as a face sequence.
#include <filesystem>
#include <optional>
#include <string>

#include "base/sequence.h"
#include "base/status.h"
#include "formats/npy_sequence.h"
#include "formats/obj.h"
#include "pipeline/contract.h"
#include "pipeline/node.h"
#include "pipeline/registry.h"

namespace exvis::source {

// Example config:
//   - id: neutral
//     type: source.npy
//     params: {path: takes/neutral_01.npy, frame_rate: 29.97, topology: face.obj}
//
// Any numeric dtype is read and held as float. The file has no timing and no triangles: the
// frame rate is a parameter, and `topology` optionally names an OBJ file whose faces (and vertex
// count, which must match) the frames share.
class NpySourceNode final : public pipeline::Node {
 public:
  static constexpr pipeline::Output<Sequence> kSequence{"sequence"};
  static constexpr pipeline::Param<std::filesystem::path> kPath{"path"};
  static constexpr pipeline::Param<double> kFrameRate{"frame_rate"};
  static constexpr pipeline::Param<std::filesystem::path> kTopology{"topology"};

  static pipeline::Contract contract() {
    pipeline::Contract c("reads face frames from a NumPy .npy array (T x 3n or T x n x 3)");
    c.output(kSequence, "T x 3n frames as float, in the file's units");
    c.param(kPath, "the .npy file").required();
    c.param(kFrameRate, "frames per second (.npy files carry no timing)").greater_than(0).required();
    c.param(kTopology, "an OBJ file whose triangles the frames share (same vertex count)");
    return c;
  }

  Status configure(const pipeline::Params& params) override {
    path_ = params.get(kPath);
    frame_rate_ = params.get(kFrameRate);
    topology_path_ = params.find(kTopology);
    return ok_status();
  }

  Status run(pipeline::Context& ctx) override {
    if (ctx.has(kSequence)) return ok_status();  // preset by the caller
    Topology topology;
    int topology_points = 0;
    if (topology_path_) {
      StatusOr<Sequence> mesh = formats::read_obj(*topology_path_);
      if (!mesh.ok()) return mesh.status();
      topology = std::move(mesh->topology);
      topology_points = mesh->num_points();
    }
    StatusOr<Sequence> sequence = formats::read_npy_sequence(path_, frame_rate_, topology);
    if (!sequence.ok()) return sequence.status();
    if (topology_path_ && sequence->num_points() != topology_points) {
      return invalid_input(path_.string() + ": frames have " +
                           std::to_string(sequence->num_points()) + " points, the topology '" +
                           topology_path_->string() + "' has " +
                           std::to_string(topology_points) + " vertices");
    }
    if (sequence->name.empty()) sequence->name = path_.string();
    ctx.set(kSequence, *std::move(sequence));
    return ok_status();
  }

 private:
  std::filesystem::path path_;
  double frame_rate_ = 30.0;
  std::optional<std::filesystem::path> topology_path_;
};

EXVIS_REGISTER_NODE(NpySourceNode, "source.npy");

}  // namespace exvis::source
