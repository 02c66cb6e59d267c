// Face sequences as .npy arrays.
#include "formats/npy_sequence.h"

#include "formats/text_scan.h"

namespace exvis::formats {

StatusOr<Frames> npy_frames(const npy::Array& array, const std::string& name) {
  npy::Array flat = array;
  if (array.shape.size() == 3) {
    if (array.shape[2] != 3) {
      return invalid_input(name + ": array of shape " + array.shape_string() +
                           ", expected T x n x 3 (or T x 3n)");
    }
    // C order: T x n x 3 holds the same bytes as T x 3n.
    flat.shape = {array.shape[0], array.shape[1] * 3};
  } else if (array.shape.size() != 2) {
    return invalid_input(name + ": array of shape " + array.shape_string() +
                         ", expected T x 3n or T x n x 3");
  } else if (array.shape[1] % 3 != 0) {
    return invalid_input(name + ": array of shape " + array.shape_string() + ": " +
                         std::to_string(array.shape[1]) +
                         " values per frame is not a multiple of 3 (x, y, z per point)");
  }
  if (flat.shape[0] == 0 || flat.shape[1] == 0) {
    return invalid_input(name + ": array of shape " + array.shape_string() +
                         " has no frames or no points");
  }
  StatusOr<RowMatrixXf> frames = npy::to_matrix_f(flat, name);
  if (!frames.ok()) return frames.status();
  for (Eigen::Index t = 0; t < frames->rows(); ++t) {
    if (!frames->row(t).allFinite()) {
      return invalid_input(name + ": frame " + std::to_string(t) +
                           " has values that are not finite");
    }
  }
  return std::move(*frames);
}

StatusOr<Sequence> read_npy_sequence(const std::filesystem::path& path, double frame_rate,
                                     const Topology& topology) {
  if (!(frame_rate > 0.0)) {
    return invalid_input(path.string() + ": frame rate must be positive, got " +
                         format_number(frame_rate));
  }
  StatusOr<npy::Array> array = npy::read(path);
  if (!array.ok()) return array.status();
  StatusOr<Frames> frames = npy_frames(*array, path.string());
  if (!frames.ok()) return frames.status();
  if (topology.triangles.size() > 0 && topology.triangles.maxCoeff() >= frames->cols() / 3) {
    return invalid_input(path.string() + ": topology refers to vertex " +
                         std::to_string(topology.triangles.maxCoeff()) + ", the frames have " +
                         std::to_string(frames->cols() / 3) + " points");
  }
  Sequence seq;
  seq.frames = std::move(*frames);
  seq.frame_rate = frame_rate;
  seq.topology = topology;
  seq.name = path.string();
  return seq;
}

Status write_npy_sequence(const std::filesystem::path& path, const Eigen::Ref<const Frames>& frames,
                          NpyLayout layout) {
  if (frames.cols() % 3 != 0) {
    return invalid_input(path.string() + ": frames have " + std::to_string(frames.cols()) +
                         " values, expected 3 per point");
  }
  npy::Array array = npy::from_matrix(frames);
  if (layout == NpyLayout::kPoints) array.shape = {frames.rows(), frames.cols() / 3, 3};
  return npy::write(path, array);
}

}  // namespace exvis::formats
