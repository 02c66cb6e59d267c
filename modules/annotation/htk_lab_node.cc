// annotation.htk_lab: an HTK / HTS label file (.lab) as the utterance's phone segments.
#include <filesystem>

#include "base/sequence.h"
#include "base/status.h"
#include "formats/htk_lab.h"
#include "pipeline/contract.h"
#include "pipeline/node.h"
#include "pipeline/registry.h"

namespace exvis::annotation {

// Example config:
//   - id: phones
//     type: annotation.htk_lab
//     params: {path: takes/s01r01.lab}
//
// One "start end label" line per segment, times in HTK's 100 ns units. Segments must have
// start < end and must not overlap (gaps are allowed); master label files are refused.
class HtkLabNode final : public pipeline::Node {
 public:
  static constexpr pipeline::Output<Annotation> kPhones{"phones"};
  static constexpr pipeline::Param<std::filesystem::path> kPath{"path"};

  static pipeline::Contract contract() {
    pipeline::Contract c("reads an HTK/HTS label file (.lab) as phone segments");
    c.output(kPhones, "the segments in time order (s)");
    c.param(kPath, "the .lab file (times in 100 ns units)").required();
    return c;
  }

  Status configure(const pipeline::Params& params) override {
    path_ = params.get(kPath);
    return ok_status();
  }

  Status run(pipeline::Context& ctx) override {
    if (ctx.has(kPhones)) return ok_status();  // preset by the caller
    StatusOr<Annotation> phones = formats::read_htk_lab(path_);
    if (!phones.ok()) return phones.status();
    ctx.set(kPhones, *std::move(phones));
    return ok_status();
  }

 private:
  std::filesystem::path path_;
};

EXVIS_REGISTER_NODE(HtkLabNode, "annotation.htk_lab");

}  // namespace exvis::annotation
