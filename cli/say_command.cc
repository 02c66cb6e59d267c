// exvis say: neutral visual speech synthesized from text (espeak-ng) or timed phones, then made
// expressive by one or more expression bundles; writes .glb files, the voice as WAV and a viewer
// page.
//
//   exvis say "Kids are talking by the door" --expression happy -o out/kids.glb
//   exvis say --phones take.TextGrid --viseme-model neutral.visemes --expression sad.bundle -o x.glb
//
// Without --viseme-model the viseme model is trained from the built-in talking-face corpus (all
// built-in sentences, about a second); --save-viseme-model keeps it as a bundle. An --expression
// that is not a bundle folder but a built-in style (happy, sad, angry) is trained from the same
// corpus, so the two fit each other.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>

#include "base/file_util.h"
#include "cli/commands.h"
#include "formats/corpus.h"
#include "formats/gltf.h"
#include "models/bundle/apply.h"
#include "models/bundle/bundle.h"
#include "models/synthetic/corpus.h"
#include "models/viseme/text_to_phones.h"
#include "models/viseme/viseme_bundle.h"
#include "models/viseme/viseme_model.h"
#include "web/viewer.h"

namespace exvis::cli {
namespace {

namespace fs = std::filesystem;

struct SayFlags {
  std::string text;
  std::string phones;
  std::vector<std::string> expressions;
  std::string viseme_model;
  std::string save_viseme_model;
  std::string save_expressions;
  std::string out;
  double frame_rate = 30.0;
  std::string voice = "en-us";
  int rate = 160;
  double position_scale = 0.001;
  bool unknown_as_silence = false;
  bool no_page = false;
  bool force = false;
};

int fail(const Status& s) {
  std::cerr << "exvis say: " << s.message() << "\n";
  return kExitFailure;
}

bool is_builtin_style(const std::string& name) {
  return name == "happy" || name == "sad" || name == "angry";
}

fs::path sibling(const fs::path& out, const std::string& suffix, const std::string& ext) {
  return out.parent_path() / (out.stem().string() + suffix + ext);
}

int run_say(const SayFlags& flags) {
  const auto start = std::chrono::steady_clock::now();
  auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  if (flags.text.empty() == flags.phones.empty()) {
    return fail(invalid_input(flags.phones.empty()
                                  ? "nothing to say: give TEXT or --phones FILE"
                                  : "give either TEXT or --phones FILE, not both"));
  }
  const fs::path out(flags.out);
  if (out.extension() != ".glb") {
    return fail(invalid_input("-o '" + flags.out + "': expected a .glb file name"));
  }

  // The phones, and the voice when they come from text.
  Annotation phones;
  std::optional<viseme::SpokenText> spoken;
  if (!flags.phones.empty()) {
    StatusOr<Annotation> read = formats::read_annotation(flags.phones);
    if (!read.ok()) return fail(read.status());
    phones = *std::move(read);
  } else {
    viseme::SpeakOptions so;
    so.voice = flags.voice;
    so.rate = flags.rate;
    StatusOr<viseme::SpokenText> s = viseme::speak_text(flags.text, so);
    if (!s.ok()) return fail(s.status());
    spoken = *std::move(s);
    phones = spoken->phones;
  }

  // The built-in corpus, when a model has to be trained from it.
  bool need_corpus = flags.viseme_model.empty();
  for (const std::string& e : flags.expressions) {
    if (!fs::exists(e) && is_builtin_style(e)) need_corpus = true;
  }
  std::optional<synthetic::Corpus> corpus;
  if (need_corpus) {
    synthetic::CorpusOptions co;
    co.sentences = 14;  // every built-in sentence, with all three styles: the neutral takes (and
                        // so the viseme model) do not depend on which styles are asked for
    StatusOr<synthetic::Corpus> c = synthetic::make_corpus(co);
    if (!c.ok()) return fail(c.status());
    corpus = *std::move(c);
  }

  viseme::VisemeModel model;
  if (!flags.viseme_model.empty()) {
    StatusOr<viseme::VisemeModel> m = viseme::load_viseme_bundle(flags.viseme_model);
    if (!m.ok()) return fail(m.status());
    model = *std::move(m);
  } else {
    std::vector<viseme::TrainingTake> takes;
    for (const synthetic::Take& t : corpus->takes) {
      if (t.expression == "neutral") takes.push_back({&t.sequence, &t.annotation});
    }
    viseme::VisemeTrainOptions to;
    StatusOr<viseme::Grouping> backoff = viseme::default_backoff();
    if (!backoff.ok()) return fail(backoff.status());
    to.backoff = *backoff;
    StatusOr<viseme::VisemeModel> m = viseme::train_viseme_model(takes, to);
    if (!m.ok()) return fail(m.status());
    model = *std::move(m);
    std::cout << "viseme model trained on the built-in corpus (" << takes.size()
              << " neutral takes, " << seconds() << " s)\n";
  }
  if (!flags.save_viseme_model.empty()) {
    if (Status s = viseme::save_viseme_bundle(model, flags.save_viseme_model, flags.force); !s.ok()) {
      return fail(s);
    }
    std::cout << "  " << flags.save_viseme_model << "\n";
  }

  StatusOr<Sequence> neutral =
      viseme::synthesize(model, phones, flags.frame_rate,
                         flags.unknown_as_silence ? viseme::UnknownPhone::kSilence
                                                  : viseme::UnknownPhone::kError);
  if (!neutral.ok()) return fail(neutral.status());
  neutral->name = flags.text.empty() ? flags.phones : flags.text;

  // Each expression in turn, applied to the synthesized neutral face.
  std::vector<std::pair<std::string, Sequence>> results;
  for (const std::string& e : flags.expressions) {
    bundle::Bundle b;
    std::string label;
    if (!fs::exists(e) && is_builtin_style(e)) {
      std::vector<expression::TrainingPair> pairs;
      for (const synthetic::Take& n : corpus->takes) {
        if (n.expression != "neutral") continue;
        const synthetic::Take* x = corpus->find(n.sentence_id, e);
        if (x != nullptr) pairs.push_back({&n.sequence.frames, &x->sequence.frames, n.sentence_id});
      }
      StatusOr<expression::ExpressionModel> em = expression::train_expression_model(pairs, e, {});
      if (!em.ok()) return fail(em.status());
      b.model = *std::move(em);
      b.default_mode = expression::TransformMode::kLevel;
      b.topology = corpus->face.topology;
      label = e;
      if (!flags.save_expressions.empty()) {
        const fs::path folder = fs::path(flags.save_expressions) / (e + ".bundle");
        bundle::SaveOptions so;
        so.overwrite = flags.force;
        if (Status s = bundle::save_bundle(b, folder, so); !s.ok()) return fail(s);
        std::cout << "  " << folder.string() << "\n";
      }
    } else {
      StatusOr<bundle::Bundle> loaded = bundle::load_bundle(e);
      if (!loaded.ok()) {
        return fail(loaded.status().with_context(
            "--expression '" + e + "' (a bundle folder, or one of the built-in happy sad angry)"));
      }
      b = *std::move(loaded);
      label = b.model.expression;
    }
    bundle::ApplyOptions ao;
    ao.mode = b.default_mode;
    StatusOr<Sequence> x = bundle::apply_bundle(b, e, *neutral, ao);
    if (!x.ok()) return fail(x.status().with_context("--expression '" + e + "'"));
    results.emplace_back(label, *std::move(x));
  }

  if (Status s = prepare_output(out); !s.ok()) return fail(s);
  formats::GlbOptions glb;
  glb.position_scale = flags.position_scale;
  glb.normals = !neutral->topology.empty();
  auto write = [&](const fs::path& file, const Sequence& seq, const std::string& name) -> Status {
    glb.name = name;
    if (Status s = formats::write_glb_baked(file, seq.frames, seq.frame_rate, seq.topology, glb);
        !s.ok()) {
      return s;
    }
    std::cout << "  " << file.string() << "\n";
    return ok_status();
  };
  std::cout << phones.segments.size() << " phone segments, " << neutral->num_frames()
            << " frames at " << flags.frame_rate << " fps:\n";
  if (results.empty()) {
    if (Status s = write(out, *neutral, "neutral"); !s.ok()) return fail(s);
  } else {
    if (Status s = write(sibling(out, "_neutral", ".glb"), *neutral, "neutral"); !s.ok()) return fail(s);
    for (size_t i = 0; i < results.size(); ++i) {
      const fs::path file = i == 0 ? out : sibling(out, "_" + results[i].first, ".glb");
      if (Status s = write(file, results[i].second, results[i].first); !s.ok()) return fail(s);
    }
  }
  if (spoken) {
    const fs::path wav = sibling(out, "", ".wav");
    if (Status s = viseme::write_wav(wav, spoken->samples, spoken->sample_rate); !s.ok()) return fail(s);
    std::cout << "  " << wav.string() << " (the voice, " << spoken->samples.size() / spoken->sample_rate
              << "." << (spoken->samples.size() % spoken->sample_rate) * 10 / spoken->sample_rate
              << " s)\n";
  }
  if (!flags.no_page) {
    web::ViewerInput view;
    view.title = "exvis say: " + neutral->name;
    view.frame_rate = flags.frame_rate;
    view.topology = &neutral->topology;
    view.tracks.push_back({"neutral (synthesized)", &neutral->frames, ""});
    for (const auto& [label, seq] : results) view.tracks.push_back({label, &seq.frames, ""});
    if (view.tracks.size() > 4) view.tracks.resize(4);
    const fs::path page = sibling(out, "", ".html");
    if (Status s = web::write_viewer_page(page, view); !s.ok()) return fail(s);
    std::cout << "  " << page.string() << "   <- open this page in a browser\n";
  }
  std::cout << "done in " << seconds() << " s\n";
  return 0;
}

}  // namespace

void add_say_command(CLI::App& app, int& exit_code) {
  auto flags = std::make_shared<SayFlags>();
  CLI::App* cmd = app.add_subcommand(
      "say", "synthesize neutral visual speech from text or phones, then apply expressions");
  cmd->add_option("text", flags->text, "the text to say (English, through espeak-ng)");
  cmd->add_option("--phones", flags->phones, "timed phones instead of text: .TextGrid or HTK .lab")
      ->check(CLI::ExistingFile);
  cmd->add_option("--expression,-e", flags->expressions,
                  "an expression bundle, or a built-in style (happy, sad, angry); repeatable");
  cmd->add_option("--viseme-model", flags->viseme_model,
                  "a viseme bundle (default: trained from the built-in corpus)");
  cmd->add_option("--save-viseme-model", flags->save_viseme_model,
                  "save the viseme model used as a bundle folder");
  cmd->add_option("--save-expressions", flags->save_expressions,
                  "save the built-in expressions used as FOLDER/<name>.bundle");
  cmd->add_option("-o,--out", flags->out,
                  "output .glb; beside it: _neutral.glb, _<expression>.glb, .wav, .html")
      ->required();
  cmd->add_option("--frame-rate", flags->frame_rate, "frames per second")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--voice", flags->voice, "espeak-ng voice")->capture_default_str();
  cmd->add_option("--rate", flags->rate, "espeak-ng speaking rate, words per minute")
      ->check(CLI::Range(80, 450))
      ->capture_default_str();
  cmd->add_option("--position-scale", flags->position_scale,
                  "glTF units per unit of the frames (0.001: mm to m)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("--unknown-as-silence", flags->unknown_as_silence,
                "say phones the viseme model does not know as silence instead of failing");
  cmd->add_flag("--no-page", flags->no_page, "do not write the viewer page");
  cmd->add_flag("--force", flags->force, "replace existing --save-viseme-model / --save-expressions bundles");
  cmd->callback([=, &exit_code] { exit_code = run_say(*flags); });
}

}  // namespace exvis::cli
