// The data that flows through exvis for one utterance: a face sequence and its phone annotation.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "base/npy.h"

namespace exvis {

// Shared mesh topology: triangles index vertices (0-based). Empty for landmark-only data.
struct Topology {
  Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor> triangles;  // F x 3
  bool empty() const { return triangles.rows() == 0; }
};

// A face talking: T frames of n 3-D points, in metres or millimetres as the source gives them
// (OpenFace: mm, camera coordinates), at frame_rate frames per second.
struct Sequence {
  Frames frames;              // T x 3n, row t = (x0, y0, z0, x1, ...)
  double frame_rate = 30.0;   // frames per second
  Topology topology;          // shared by every frame; empty for landmarks
  std::string name;           // where it came from (file or id), for messages

  int num_frames() const { return static_cast<int>(frames.rows()); }
  int num_points() const { return static_cast<int>(frames.cols() / 3); }
};

// One phone (or word, or viseme) interval in seconds, start < end.
struct Segment {
  std::string label;
  double start = 0.0;  // s
  double end = 0.0;    // s
};

// Phonetic annotation of one utterance: contiguous or gapped, non-overlapping, in time order.
struct Annotation {
  std::vector<Segment> segments;
  std::string name;  // where it came from (file), for messages
};

}  // namespace exvis
