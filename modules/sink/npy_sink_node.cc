// sink.npy: writes a face sequence's frames as a NumPy .npy array (float32), atomically.
#include <filesystem>
#include <string>

#include "base/file_util.h"
#include "base/sequence.h"
#include "base/status.h"
#include "formats/npy_sequence.h"
#include "pipeline/contract.h"
#include "pipeline/node.h"
#include "pipeline/registry.h"

namespace exvis::sink {

// Example config:
//   - id: save
//     type: sink.npy
//     inputs: {sequence: happy.sequence}
//     params: {path: out/happy.npy, layout: points}   # T x n x 3
//
// NumPy opens the file with np.load; the frame rate and topology are not stored.
class NpySinkNode final : public pipeline::Node {
 public:
  static constexpr pipeline::Input<Sequence> kSequence{"sequence"};
  static constexpr pipeline::Output<std::filesystem::path> kFile{"file"};
  static constexpr pipeline::Param<std::filesystem::path> kPath{"path"};
  static constexpr pipeline::Param<std::string> kLayout{"layout"};

  static pipeline::Contract contract() {
    pipeline::Contract c("writes a face sequence's frames as a NumPy .npy array (float32)");
    c.input(kSequence, "the frames to write").output(kFile, "the .npy file written");
    c.param(kPath, "the .npy file to write (its folder is created)").required();
    c.param(kLayout, "flat: T x 3n (row = frame); points: T x n x 3")
        .one_of({"flat", "points"})
        .default_value("flat");
    return c;
  }

  Status configure(const pipeline::Params& params) override {
    path_ = params.get(kPath);
    layout_ = params.get(kLayout) == "points" ? formats::NpyLayout::kPoints
                                              : formats::NpyLayout::kFlat;
    return ok_status();
  }

  Status run(pipeline::Context& ctx) override {
    if (ctx.has(kFile)) return ok_status();  // written before (e.g. by a resumed batch)
    const Sequence& sequence = ctx.get(kSequence);
    if (Status s = prepare_output(path_); !s.ok()) return s;
    if (Status s = formats::write_npy_sequence(path_, sequence.frames, layout_); !s.ok()) return s;
    ctx.set(kFile, path_);
    return ok_status();
  }

 private:
  std::filesystem::path path_;
  formats::NpyLayout layout_ = formats::NpyLayout::kFlat;
};

EXVIS_REGISTER_NODE(NpySinkNode, "sink.npy");

}  // namespace exvis::sink
