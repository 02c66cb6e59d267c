// Face sequences as NumPy .npy arrays: T x 3n (row = frame (x0, y0, z0, x1, ...)) or T x n x 3.
//
// float32 and float64 arrays (and the integer types base/npy.h reads) are accepted; frames are
// held as float. The frame rate and topology are not in the file: the caller gives them.
//
// Example:
//   StatusOr<Sequence> seq = read_npy_sequence("neutral_01.npy", 29.97);
//   write_npy_sequence("out.npy", seq->frames, NpyLayout::kPoints);   // T x n x 3 float32
#pragma once

#include <filesystem>
#include <string>

#include "base/npy.h"
#include "base/sequence.h"
#include "base/status.h"

namespace exvis::formats {

enum class NpyLayout {
  kFlat,    // T x 3n
  kPoints,  // T x n x 3
};

// A T x 3n or T x n x 3 array as frames; `name` stands for the file in messages.
StatusOr<Frames> npy_frames(const npy::Array& array, const std::string& name);

StatusOr<Sequence> read_npy_sequence(const std::filesystem::path& path, double frame_rate,
                                     const Topology& topology = {});

// Writes frames (T x 3n) as float32 in `layout`, atomically.
Status write_npy_sequence(const std::filesystem::path& path, const Eigen::Ref<const Frames>& frames,
                          NpyLayout layout = NpyLayout::kFlat);

}  // namespace exvis::formats
