// Wavefront OBJ meshes: one frame a file, sequences of frames sharing one topology, and a writer.
//
// Read: `v x y z` vertices (extra values such as w or colours ignored) and `f` faces in any of the
// forms `f 1 2 3`, `f 1/1 2/2 3/3`, `f 1//1 ...`, `f 1/1/1 ...`, with negative (relative) indices;
// polygons are split into triangle fans. Texture coordinates, normals, groups and materials are
// skipped. A sequence is a folder of .obj files or a glob of them ("takes/frame_*.obj"), in
// natural order (frame_2 before frame_10); faces come from the first file, the others give only
// positions and must have as many vertices.
//
// Example:
//   StatusOr<Sequence> seq = read_obj_sequence("takes/neutral_01", 25.0);   // 25 fps
//   seq->frames;             // T x 3n, in the units of the files
//   seq->topology.triangles; // F x 3, from the first file
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "base/sequence.h"
#include "base/status.h"

namespace exvis::formats {

// One OBJ file as a one-frame sequence (frames 1 x 3n) with its triangles; `frame_rate` is only
// stored. `name` stands for the file in messages.
StatusOr<Sequence> parse_obj(std::string_view text, const std::string& name,
                             double frame_rate = 30.0);
StatusOr<Sequence> read_obj(const std::filesystem::path& path, double frame_rate = 30.0);

// The .obj files of a folder, or the files matching a glob in the last path component (`*`, `?`,
// `[...]`), in natural order. Empty matches are an error naming the pattern.
StatusOr<std::vector<std::filesystem::path>> list_obj_frames(
    const std::filesystem::path& folder_or_glob);

// Reads the files of list_obj_frames (in parallel) into one sequence at `frame_rate` fps.
StatusOr<Sequence> read_obj_sequence(const std::filesystem::path& folder_or_glob,
                                     double frame_rate);
StatusOr<Sequence> read_obj_files(const std::vector<std::filesystem::path>& files,
                                  double frame_rate);

// Writes one frame (3n positions) with `topology`'s triangles (none: a point cloud), atomically.
Status write_obj(const std::filesystem::path& path,
                 const Eigen::Ref<const Eigen::VectorXf>& positions, const Topology& topology);
std::string format_obj(const Eigen::Ref<const Eigen::VectorXf>& positions,
                       const Topology& topology);

// Natural order of file names: runs of digits compare as numbers ("frame_2" < "frame_10").
bool natural_less(std::string_view a, std::string_view b);

}  // namespace exvis::formats
