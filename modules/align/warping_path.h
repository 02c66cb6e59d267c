// WarpingPath: the DTW path between two takes as a port value ("warping_path").
#pragma once

#include <string_view>

#include "models/dtw/dtw.h"
#include "pipeline/packet.h"

namespace exvis::align {

// Which query frame goes with which reference frame: (reference index, query index) pairs from
// (0, 0) to (reference_frames - 1, query_frames - 1), each step (1, 1), (1, 0) or (0, 1)
// (dtw::check_path holds).
struct WarpingPath {
  dtw::Path pairs;
  int reference_frames = 0;
  int query_frames = 0;
  // Accumulated squared Euclidean distance along the path, in the units of the features the
  // path was found on (squared data units); cost / pairs.size() is a per-step mean.
  double cost = 0.0;
};

}  // namespace exvis::align

template <>
struct exvis::pipeline::PortType<exvis::align::WarpingPath> {
  static constexpr std::string_view kName = "warping_path";
};
