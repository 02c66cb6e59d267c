// The viewer page: takes of one utterance played side by side in sync (play / pause, frame
// slider, speed), with the paper's figures: energy and amplitude of each independent component
// for neutral and expressive (fig. 1) and the IC trajectories (fig. 2).
//
// Example:
//   web::ViewerInput in;
//   in.title = "s08 happy";
//   in.frame_rate = 30;
//   in.topology = &face.topology;               // nullptr: landmarks drawn as points
//   in.tracks = {{"neutral", &neutral}, {"transformed", &happy}, {"real expressive", &real}};
//   in.model = &model;                          // optional: adds figs. 1 and 2
//   Status s = web::write_viewer_page("out/s08_happy.html", in);
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "base/sequence.h"
#include "base/status.h"
#include "models/expression/expression_model.h"

namespace exvis::web {

struct ViewerTrack {
  std::string label;                 // "neutral", "transformed", "real expressive", ...
  const Frames* frames = nullptr;    // T x 3n; all tracks are played on one time line
  // The track's role in figs. 1 and 2: "neutral", "expressive" or "transformed"; empty = none.
  std::string role;
  // The same frames in the model's space (e.g. rigidly aligned to a bundle's reference) for the
  // IC trajectories of fig. 2; nullptr: `frames` are used.
  const Frames* model_frames = nullptr;
};

struct ViewerInput {
  std::string title;
  double frame_rate = 30.0;
  const Topology* topology = nullptr;  // triangles; nullptr or empty: points (landmarks)
  // OpenFace-style axes (y down, z away from the camera): turned to y up for display.
  bool camera_coordinates = false;
  std::vector<ViewerTrack> tracks;     // 1-4 tracks; shorter ones hold their last frame
  const expression::ExpressionModel* model = nullptr;  // adds figs. 1 and 2 when set
  int max_frames = 3000;               // longer takes fail with a clear error (page size)
};

// Writes the page atomically. Errors: no tracks, null frames, mismatched widths, no finite
// frames, more than max_frames frames, library assets not installed (asset_dir).
Status write_viewer_page(const std::filesystem::path& file, const ViewerInput& input);

}  // namespace exvis::web
