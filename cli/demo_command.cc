// exvis demo: the whole job on built-in data, with nothing to download.
//
// Generates the synthetic talking-face corpus (neutral and expressive takes of a few sentences,
// with different tempo), runs leave-one-out for one expression, trains on all sentences but the
// last, transforms the last neutral sentence and writes neutral / transformed / real expressive
// (DTW-aligned to the neutral) as .glb files.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "formats/gltf.h"
#include "models/dtw/dtw.h"
#include "models/expression/evaluation.h"
#include "models/synthetic/corpus.h"
#include "web/viewer.h"

namespace exvis::cli {
namespace {

namespace fs = std::filesystem;

struct DemoFlags {
  std::string out = "demo/out";
  std::string expression = "happy";
  int sentences = 8;
  int vertices = 3000;
  uint64_t seed = 1;
};

int fail(const Status& s) {
  std::cerr << "exvis demo: " << s.message() << "\n";
  return kExitFailure;
}

int run_demo(const DemoFlags& flags) {
  const auto start = std::chrono::steady_clock::now();
  auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  synthetic::CorpusOptions corpus_options;
  corpus_options.sentences = flags.sentences;
  corpus_options.vertices = flags.vertices;
  corpus_options.seed = flags.seed;
  corpus_options.expressions = {flags.expression};
  StatusOr<synthetic::Corpus> corpus = synthetic::make_corpus(corpus_options);
  if (!corpus.ok()) return fail(corpus.status());
  std::cout << "built-in corpus: " << flags.sentences << " sentences, neutral and '" << flags.expression
            << "' takes of a " << corpus->face.rest.size() / 3 << "-vertex face (" << seconds()
            << " s)\n";

  std::vector<const synthetic::Take*> neutral, expressive;
  for (const synthetic::Take& t : corpus->takes) {
    if (t.expression == "neutral") neutral.push_back(&t);
    if (t.expression == flags.expression) expressive.push_back(&t);
  }
  std::vector<expression::TrainingPair> pairs;
  for (size_t i = 0; i < neutral.size() && i < expressive.size(); ++i) {
    pairs.push_back({&neutral[i]->sequence.frames, &expressive[i]->sequence.frames,
                     neutral[i]->sentence_id + " \"" + neutral[i]->text + "\""});
  }
  if (pairs.size() < 3) return fail(invalid_input("the demo needs at least 3 sentences"));

  expression::EvaluationOptions eval;
  const synthetic::KeyPoints& kp = corpus->face.key_points;
  eval.mouth_points = std::make_pair(kp.inner_upper_lip_mid, kp.inner_lower_lip_mid);
  eval.lip_corner_points = std::make_pair(kp.lip_corner_left, kp.lip_corner_right);
  StatusOr<expression::Evaluation> loo = expression::leave_one_out(pairs, flags.expression, eval);
  if (!loo.ok()) return fail(loo.status());
  std::cout << "\n" << expression::format_evaluation(*loo) << "\n";

  // Train on all sentences but the last and transform the last one.
  std::vector<expression::TrainingPair> train(pairs.begin(), pairs.end() - 1);
  StatusOr<expression::ExpressionModel> model =
      expression::train_expression_model(train, flags.expression, eval.training);
  if (!model.ok()) return fail(model.status());
  const synthetic::Take& held_neutral = *neutral[pairs.size() - 1];
  const synthetic::Take& held_expressive = *expressive[pairs.size() - 1];
  StatusOr<Frames> transformed = expression::transform_frames(
      *model, held_neutral.sequence.frames, expression::TransformMode::kLevel);
  if (!transformed.ok()) return fail(transformed.status());
  // The real expressive take on the neutral's time line, for side-by-side viewing.
  const Eigen::MatrixXd bn = model->shape.project(held_neutral.sequence.frames);
  const Eigen::MatrixXd be = model->shape.project(held_expressive.sequence.frames);
  StatusOr<dtw::DtwResult> path =
      dtw::dtw(bn.rowwise() - bn.colwise().mean(), be.rowwise() - be.colwise().mean());
  if (!path.ok()) return fail(path.status());
  const Frames aligned = dtw::warp_to_reference(path->path, held_expressive.sequence.frames,
                                                static_cast<int>(bn.rows()));

  std::error_code ec;
  fs::create_directories(flags.out, ec);
  if (ec) return fail(io_error("cannot create '" + flags.out + "': " + ec.message()));
  formats::GlbOptions glb;
  glb.position_scale = 0.001;  // mm -> m
  glb.normals = true;
  const double fps = held_neutral.sequence.frame_rate;
  const Topology& topology = corpus->face.topology;
  const std::string id = held_neutral.sentence_id;
  const std::vector<std::pair<std::string, const Frames*>> outputs = {
      {id + "_neutral.glb", &held_neutral.sequence.frames},
      {id + "_" + flags.expression + "_transformed.glb", &*transformed},
      {id + "_" + flags.expression + "_real_aligned.glb", &aligned}};
  std::cout << "held-out sentence " << id << " \"" << held_neutral.text << "\", transformed to '"
            << flags.expression << "' (mode level):\n";
  for (const auto& [name, frames] : outputs) {
    glb.name = name.substr(0, name.size() - 4);
    const fs::path file = fs::path(flags.out) / name;
    if (Status s = formats::write_glb_baked(file, *frames, fps, topology, glb); !s.ok()) return fail(s);
    std::cout << "  " << file.string() << "\n";
  }
  web::ViewerInput view;
  view.title = id + " \"" + held_neutral.text + "\": neutral, transformed to " + flags.expression +
               ", real " + flags.expression + " (aligned)";
  view.frame_rate = fps;
  view.topology = &topology;
  view.tracks = {{"neutral", &held_neutral.sequence.frames, "neutral"},
                 {flags.expression + " (exvis, mode level)", &*transformed, "transformed"},
                 {"real " + flags.expression + " (DTW-aligned)", &aligned, "expressive"}};
  view.model = &*model;
  const fs::path page = fs::path(flags.out) / (id + "_" + flags.expression + ".html");
  if (Status s = web::write_viewer_page(page, view); !s.ok()) return fail(s);
  std::cout << "  " << page.string() << "   <- open this page in a browser\n";
  std::cout << "done in " << seconds() << " s. The .glb files open in any glTF viewer.\n";
  return 0;
}

}  // namespace

void add_demo_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "demo", "generate the built-in corpus, evaluate, train and transform one sentence");
  auto flags = std::make_shared<DemoFlags>();
  cmd->add_option("--out", flags->out, "output folder")->capture_default_str();
  cmd->add_option("--expression,-e", flags->expression, "expression to demonstrate")
      ->check(CLI::IsMember({"happy", "sad", "angry"}))
      ->capture_default_str();
  cmd->add_option("--sentences", flags->sentences, "sentences in the generated corpus")
      ->check(CLI::Range(3, 40))
      ->capture_default_str();
  cmd->add_option("--vertices", flags->vertices, "approximate vertices of the generated face")
      ->capture_default_str();
  cmd->add_option("--seed", flags->seed, "seed of the generated corpus")->capture_default_str();
  cmd->callback([=, &exit_code] { exit_code = run_demo(*flags); });
}

}  // namespace exvis::cli
