// annotation.textgrid: one interval tier of a Praat TextGrid as the utterance's phone segments.
#include <filesystem>
#include <string>

#include "base/sequence.h"
#include "base/status.h"
#include "formats/textgrid.h"
#include "pipeline/contract.h"
#include "pipeline/node.h"
#include "pipeline/registry.h"

namespace exvis::annotation {

// Example config:
//   - id: phones
//     type: annotation.textgrid
//     params: {path: takes/s01r01.TextGrid, tier: phones, keep_silence: true}
//
// Reads either text form (long or short), UTF-8 or UTF-16, as Praat and Montreal Forced Aligner
// write them. The tier is found by name ("phones" also matches a unique "<speaker> - phones").
// Intervals must not overlap and must have start < end; the message names the file line.
class TextGridNode final : public pipeline::Node {
 public:
  static constexpr pipeline::Output<Annotation> kPhones{"phones"};
  static constexpr pipeline::Param<std::filesystem::path> kPath{"path"};
  static constexpr pipeline::Param<std::string> kTier{"tier"};
  static constexpr pipeline::Param<bool> kKeepSilence{"keep_silence"};

  static pipeline::Contract contract() {
    pipeline::Contract c("reads one interval tier of a Praat TextGrid as phone segments");
    c.output(kPhones, "the tier's intervals in time order (s)");
    c.param(kPath, "the .TextGrid file").required();
    c.param(kTier, "tier name; also matches a unique '<speaker> - <tier>'").default_value("phones");
    c.param(kKeepSilence, "keep intervals with empty text (as silence with an empty label)")
        .default_value(true);
    return c;
  }

  Status configure(const pipeline::Params& params) override {
    path_ = params.get(kPath);
    options_.tier = params.get(kTier);
    options_.keep_silence = params.get(kKeepSilence);
    if (options_.tier.empty()) return invalid_input("params.tier: expected a tier name, got ''");
    return ok_status();
  }

  Status run(pipeline::Context& ctx) override {
    if (ctx.has(kPhones)) return ok_status();  // preset by the caller
    StatusOr<Annotation> phones = formats::read_textgrid(path_, options_);
    if (!phones.ok()) return phones.status();
    ctx.set(kPhones, *std::move(phones));
    return ok_status();
  }

 private:
  std::filesystem::path path_;
  formats::TextGridOptions options_;
};

EXVIS_REGISTER_NODE(TextGridNode, "annotation.textgrid");

}  // namespace exvis::annotation
