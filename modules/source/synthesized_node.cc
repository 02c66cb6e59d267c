// source.synthesized: a neutral talking face synthesized by a viseme model from timed phones, or
// from text through espeak-ng.
#include <filesystem>
#include <optional>
#include <string>
#include <system_error>

#include "base/file_util.h"
#include "base/sequence.h"
#include "base/status.h"
#include "models/viseme/text_to_phones.h"
#include "models/viseme/viseme_bundle.h"
#include "models/viseme/viseme_model.h"
#include "pipeline/contract.h"
#include "pipeline/node.h"
#include "pipeline/registry.h"

namespace exvis::source {

// Example config:
//   - id: neutral
//     type: source.synthesized
//     inputs: {phones: phones.phones}        # or, instead, params.text (espeak-ng)
//     params: {bundle: neutral.visemes, frame_rate: 30, unknown: error}
//
// `bundle` is a viseme bundle (exvis say --save-viseme-model writes one). With `text` the phones
// come from espeak-ng's synthesis and `wav` (optional) receives the voice; the phones are also an
// output, so a graph can save or inspect them. Unknown phones fail naming the segment, unless
// `unknown: silence` says them as silence.
class SynthesizedNode final : public pipeline::Node {
 public:
  static constexpr pipeline::OptionalInput<Annotation> kPhonesIn{"phones"};
  static constexpr pipeline::Output<Sequence> kSequence{"sequence"};
  static constexpr pipeline::Output<Annotation> kPhonesOut{"spoken"};
  static constexpr pipeline::Param<std::filesystem::path> kBundle{"bundle"};
  static constexpr pipeline::Param<double> kFrameRate{"frame_rate"};
  static constexpr pipeline::Param<std::string> kText{"text"};
  static constexpr pipeline::Param<std::string> kVoice{"voice"};
  static constexpr pipeline::Param<std::filesystem::path> kWav{"wav"};
  static constexpr pipeline::Param<std::string> kUnknown{"unknown"};

  static pipeline::Contract contract() {
    pipeline::Contract c("synthesizes a neutral face from timed phones or text with a viseme model");
    c.input(kPhonesIn, "timed phone segments (s); leave unconnected to use params.text");
    c.output(kSequence, "T x 3n neutral frames at frame_rate, with the model's topology");
    c.output(kPhonesOut, "the phones said (the input's, or espeak-ng's for text)");
    c.param(kBundle, "a viseme bundle folder").required();
    c.param(kFrameRate, "frames per second").greater_than(0).default_value(30.0);
    c.param(kText, "text to say through espeak-ng, when no phones are connected");
    c.param(kVoice, "espeak-ng voice").default_value("en-us");
    c.param(kWav, "write espeak-ng's voice here (text only)");
    c.param(kUnknown, "a phone the model does not know: error, or say it as silence")
        .one_of({"error", "silence"})
        .default_value("error");
    return c;
  }

  Status configure(const pipeline::Params& params) override {
    bundle_path_ = params.get(kBundle);
    frame_rate_ = params.get(kFrameRate);
    text_ = params.find(kText);
    voice_ = params.get(kVoice);
    wav_ = params.find(kWav);
    unknown_ = params.get(kUnknown) == "silence" ? viseme::UnknownPhone::kSilence
                                                 : viseme::UnknownPhone::kError;
    if (text_ && text_->find_first_not_of(" \t\r\n") == std::string::npos) {
      return invalid_input("params.text: nothing to say: the text is empty");
    }
    StatusOr<viseme::VisemeModel> model = viseme::load_viseme_bundle(bundle_path_);
    if (!model.ok()) return model.status();
    model_ = *std::move(model);
    return ok_status();
  }

  Status run(pipeline::Context& ctx) override {
    if (ctx.has(kSequence)) return ok_status();  // preset by the caller
    const Annotation* connected = ctx.get(kPhonesIn);
    Annotation phones;
    if (connected != nullptr) {
      phones = *connected;
    } else if (text_) {
      viseme::SpeakOptions so;
      so.voice = voice_;
      StatusOr<viseme::SpokenText> spoken = viseme::speak_text(*text_, so);
      if (!spoken.ok()) return spoken.status();
      if (wav_) {
        if (Status s = prepare_output(*wav_); !s.ok()) return s;
        if (Status s = viseme::write_wav(*wav_, spoken->samples, spoken->sample_rate); !s.ok()) {
          return s;
        }
      }
      phones = std::move(spoken->phones);
    } else {
      return invalid_input("nothing to say: connect inputs.phones or set params.text");
    }
    StatusOr<Sequence> face = viseme::synthesize(model_, phones, frame_rate_, unknown_);
    if (!face.ok()) return face.status();
    face->name = text_ && connected == nullptr ? *text_ : phones.name;
    ctx.set(kSequence, *std::move(face));
    ctx.set(kPhonesOut, std::move(phones));
    return ok_status();
  }

 private:
  std::filesystem::path bundle_path_;
  double frame_rate_ = 30.0;
  std::optional<std::string> text_;
  std::string voice_ = "en-us";
  std::optional<std::filesystem::path> wav_;
  viseme::UnknownPhone unknown_ = viseme::UnknownPhone::kError;
  viseme::VisemeModel model_;
};

EXVIS_REGISTER_NODE(SynthesizedNode, "source.synthesized");

}  // namespace exvis::source
