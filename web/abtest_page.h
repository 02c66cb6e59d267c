// The forced-choice test page (paper sec. 6): per pair, a real expressive take and a transformed
// neutral take of the same sentence play side by side in step, without audio (front view of the
// landmarks or vertices, drawn with Chart.js); the viewer says which one is real. Left/right and
// the order of the pairs are randomised per viewer from the test's seed and the viewer's name
// (the same name and seed always give the same test). At the end the viewer downloads the
// answers as JSON for `exvis abtest score`:
//   {"exvis_abtest": 1, "title", "expression", "seed", "viewer",
//    "trials": [{"order", "pair", "name", "real_side": "left"|"right", "choice", "correct"}]}
// Open the page as file:///.../test.html, or file:///.../test.html#viewer=NAME to start at once.
//
// Example:
//   web::AbTestInput in;
//   in.title = "happy or not?";
//   in.pairs = {{"s01", &real_aligned, &transformed}, ...};
//   Status s = web::write_abtest_page("test/happy.html", in);
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "base/sequence.h"
#include "base/status.h"

namespace exvis::web {

struct AbTestPair {
  std::string name;
  const Frames* real = nullptr;         // T x 3n, the real expressive take on the common time line
  const Frames* transformed = nullptr;  // T x 3n (the shorter one holds its last frame)
};

struct AbTestInput {
  std::string title;
  std::string expression;
  double frame_rate = 30.0;
  uint64_t seed = 1;
  bool y_down = false;         // y grows downwards (camera coordinates): drawn flipped
  int max_points = 800;        // every point up to this, then every m-th
  int max_frames = 3000;       // per take; longer ones fail (page size)
  std::vector<AbTestPair> pairs;
};

// Errors: no pairs, null or empty takes, takes of different widths, non-finite frames, more
// than max_frames frames, Chart.js not installed. Written atomically.
Status write_abtest_page(const std::filesystem::path& file, const AbTestInput& input);

// The side the real take of trial `pair` is shown on for `viewer`, as the page computes it:
// "left" or "right". For checking answers files against the test that made them.
std::string real_side(uint64_t seed, const std::string& viewer, int pair);

}  // namespace exvis::web
