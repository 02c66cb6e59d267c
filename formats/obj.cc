// Wavefront OBJ reading (single frames and sequences) and writing.
#include "formats/obj.h"

#include <fnmatch.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <system_error>

#include "base/file_util.h"
#include "formats/text_scan.h"

namespace exvis::formats {
namespace {

std::string_view next_word(std::string_view line, size_t& pos) {
  while (pos < line.size() && is_blank(line[pos])) ++pos;
  const size_t start = pos;
  while (pos < line.size() && !is_blank(line[pos])) ++pos;
  return line.substr(start, pos - start);
}

// Parses the vertices (handing each to `add_vertex(x, y, z)`) and, when `triangles` is given,
// the faces as triangle fans (0-based indices, F x 3 flattened). Returns the vertex count.
template <typename AddVertex>
StatusOr<int> parse_obj_text(std::string_view text, const std::string& name, AddVertex add_vertex,
                             std::vector<int>* triangles) {
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  LineScanner lines(text);
  std::string_view line;
  int vertices = 0;
  int largest_index = 0;  // largest positive face index (1-based), checked at the end
  int largest_index_line = 0;
  std::vector<int> face;  // reused for every face: no allocation once it has grown
  while (lines.next(line)) {
    size_t pos = 0;
    const std::string_view keyword = next_word(line, pos);
    if (keyword == "v") {
      float xyz[3];
      for (float& value : xyz) {
        const std::string_view word = next_word(line, pos);
        if (word.empty()) {
          return invalid_input(name + ":" + std::to_string(lines.line_number()) +
                               ": a vertex needs 3 coordinates (v x y z), got " +
                               quote_value(trim(line)));
        }
        if (!parse_number(word, value) || !std::isfinite(value)) {
          return invalid_input(name + ":" + std::to_string(lines.line_number()) +
                               ": cannot read vertex coordinate " + quote_value(word));
        }
      }
      add_vertex(xyz[0], xyz[1], xyz[2]);
      ++vertices;
    } else if (keyword == "f" && triangles != nullptr) {
      face.clear();
      for (std::string_view word = next_word(line, pos); !word.empty();
           word = next_word(line, pos)) {
        const std::string_view index_text = word.substr(0, word.find('/'));  // v of v/vt/vn
        int index = 0;
        if (!parse_number(index_text, index) || index == 0) {
          return invalid_input(
              name + ":" + std::to_string(lines.line_number()) + ": cannot read face vertex " +
              quote_value(word) +
              " (expected a non-zero vertex index, as in 'f 1 2 3' or 'f 1/1/1 ...')");
        }
        if (index < 0) {  // relative to the vertices read so far: -1 is the last one
          if (-index > vertices) {
            return invalid_input(name + ":" + std::to_string(lines.line_number()) +
                                 ": face vertex " + std::to_string(index) +
                                 " points before the first vertex (" + std::to_string(vertices) +
                                 " read so far)");
          }
          index = vertices + index + 1;
        } else if (index > largest_index) {
          largest_index = index;
          largest_index_line = lines.line_number();
        }
        face.push_back(index - 1);
      }
      if (face.size() < 3) {
        return invalid_input(name + ":" + std::to_string(lines.line_number()) +
                             ": a face needs at " + "least 3 vertices, got " +
                             std::to_string(face.size()));
      }
      for (size_t k = 1; k + 1 < face.size(); ++k) {
        triangles->insert(triangles->end(), {face[0], face[k], face[k + 1]});
      }
    }
  }
  if (largest_index > vertices) {
    return invalid_input(name + ":" + std::to_string(largest_index_line) + ": face vertex " +
                         std::to_string(largest_index) + " is out of range (the file has " +
                         std::to_string(vertices) + " vertices)");
  }
  if (vertices == 0) return invalid_input(name + ": no vertices ('v x y z' lines)");
  return vertices;
}

bool has_glob_characters(const std::string& s) {
  return s.find_first_of("*?[") != std::string::npos;
}

bool is_obj_file(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".obj";
}

}  // namespace

bool natural_less(std::string_view a, std::string_view b) {
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  size_t i = 0;
  size_t j = 0;
  while (i < a.size() && j < b.size()) {
    if (digit(a[i]) && digit(b[j])) {
      size_t ie = i;
      size_t je = j;
      while (ie < a.size() && digit(a[ie])) ++ie;
      while (je < b.size() && digit(b[je])) ++je;
      std::string_view x = a.substr(i, ie - i);
      std::string_view y = b.substr(j, je - j);
      const size_t xs = x.find_first_not_of('0');
      const size_t ys = y.find_first_not_of('0');
      std::string_view xv = xs == std::string_view::npos ? std::string_view() : x.substr(xs);
      std::string_view yv = ys == std::string_view::npos ? std::string_view() : y.substr(ys);
      if (xv.size() != yv.size()) return xv.size() < yv.size();
      if (xv != yv) return xv < yv;
      if (x.size() != y.size()) return x.size() < y.size();  // "01" after "1": fewer zeros first
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

StatusOr<Sequence> parse_obj(std::string_view text, const std::string& name, double frame_rate) {
  std::vector<float> positions;
  std::vector<int> triangles;
  StatusOr<int> n = parse_obj_text(
      text, name,
      [&](float x, float y, float z) {
        positions.insert(positions.end(), {x, y, z});
      },
      &triangles);
  if (!n.ok()) return n.status();
  Sequence seq;
  seq.name = name;
  seq.frame_rate = frame_rate;
  seq.frames =
      Eigen::Map<const Frames>(positions.data(), 1, static_cast<Eigen::Index>(positions.size()));
  seq.topology.triangles.resize(static_cast<Eigen::Index>(triangles.size() / 3), 3);
  std::copy(triangles.begin(), triangles.end(), seq.topology.triangles.data());
  return seq;
}

StatusOr<Sequence> read_obj(const std::filesystem::path& path, double frame_rate) {
  StatusOr<std::string> text = read_file(path);
  if (!text.ok()) return text.status();
  return parse_obj(*text, path.string(), frame_rate);
}

StatusOr<std::vector<std::filesystem::path>> list_obj_frames(
    const std::filesystem::path& folder_or_glob) {
  std::error_code ec;
  std::vector<std::filesystem::path> files;
  std::filesystem::path folder = folder_or_glob;
  std::string pattern;
  if (!std::filesystem::is_directory(folder_or_glob, ec)) {
    pattern = folder_or_glob.filename().string();
    if (!has_glob_characters(pattern)) {
      if (std::filesystem::is_regular_file(folder_or_glob, ec)) return std::vector{folder_or_glob};
      return not_found("no such file or folder '" + folder_or_glob.string() + "'");
    }
    folder = folder_or_glob.parent_path();
    if (folder.empty()) folder = ".";
    if (!std::filesystem::is_directory(folder, ec)) {
      return not_found("no such folder '" + folder.string() + "' (for '" + folder_or_glob.string() +
                       "')");
    }
  }
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    if (!entry.is_regular_file(ec)) continue;
    const std::string file = entry.path().filename().string();
    const bool match = pattern.empty() ? is_obj_file(entry.path())
                                       : ::fnmatch(pattern.c_str(), file.c_str(), 0) == 0;
    if (match) files.push_back(entry.path());
  }
  if (ec) return io_error("cannot list '" + folder.string() + "': " + ec.message());
  if (files.empty()) {
    return not_found(pattern.empty() ? "no .obj files in '" + folder.string() + "'"
                                     : "no files match '" + folder_or_glob.string() + "'");
  }
  std::sort(files.begin(), files.end(), [](const auto& a, const auto& b) {
    const std::string fa = a.filename().string();
    const std::string fb = b.filename().string();
    if (fa != fb) return natural_less(fa, fb);
    return a < b;
  });
  return files;
}

StatusOr<Sequence> read_obj_sequence(const std::filesystem::path& folder_or_glob,
                                     double frame_rate) {
  StatusOr<std::vector<std::filesystem::path>> files = list_obj_frames(folder_or_glob);
  if (!files.ok()) return files.status();
  StatusOr<Sequence> seq = read_obj_files(*files, frame_rate);
  if (seq.ok()) seq->name = folder_or_glob.string();
  return seq;
}

StatusOr<Sequence> read_obj_files(const std::vector<std::filesystem::path>& files,
                                  double frame_rate) {
  if (files.empty()) return invalid_input("no OBJ files to read");
  if (!(frame_rate > 0.0)) {
    return invalid_input("OBJ sequence: frame rate must be positive, got " +
                         format_number(frame_rate));
  }
  StatusOr<Sequence> first = read_obj(files[0], frame_rate);
  if (!first.ok()) return first.status();
  const Eigen::Index values = first->frames.cols();
  const int n = static_cast<int>(values / 3);
  Sequence seq;
  seq.name = files[0].string();
  seq.frame_rate = frame_rate;
  seq.topology = std::move(first->topology);
  seq.frames.resize(static_cast<Eigen::Index>(files.size()), values);
  seq.frames.row(0) = first->frames.row(0);

  std::vector<Status> errors(files.size());
  tbb::parallel_for(size_t{1}, files.size(), [&](size_t t) {
    const std::string name = files[t].string();
    StatusOr<std::string> text = read_file(files[t]);
    if (!text.ok()) {
      errors[t] = text.status();
      return;
    }
    float* row = seq.frames.row(static_cast<Eigen::Index>(t)).data();
    int count = 0;
    StatusOr<int> read = parse_obj_text(
        *text, name,
        [&](float x, float y, float z) {
          if (count < n) {
            row[3 * count] = x;
            row[3 * count + 1] = y;
            row[3 * count + 2] = z;
          }
          ++count;
        },
        nullptr);
    if (!read.ok()) {
      errors[t] = read.status();
    } else if (*read != n) {
      errors[t] = invalid_input(name + ": " + std::to_string(*read) + " vertices, expected " +
                                std::to_string(n) + " as in " + files[0].string());
    }
  });
  for (Status& s : errors) {
    if (!s.ok()) return s;
  }
  return seq;
}

std::string format_obj(const Eigen::Ref<const Eigen::VectorXf>& positions,
                       const Topology& topology) {
  const Eigen::Index n = positions.size() / 3;
  std::string out = "# exvis: " + std::to_string(n) + " vertices, " +
                    std::to_string(topology.triangles.rows()) + " triangles\n";
  out.reserve(out.size() + static_cast<size_t>(n) * 36 +
              static_cast<size_t>(topology.triangles.rows()) * 20);
  for (Eigen::Index i = 0; i < n; ++i) {
    out += "v";
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      append_number(out, positions[3 * i + k]);
    }
    out += '\n';
  }
  for (Eigen::Index f = 0; f < topology.triangles.rows(); ++f) {
    out += "f";
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      out += std::to_string(topology.triangles(f, k) + 1);
    }
    out += '\n';
  }
  return out;
}

Status write_obj(const std::filesystem::path& path,
                 const Eigen::Ref<const Eigen::VectorXf>& positions, const Topology& topology) {
  if (positions.size() % 3 != 0 || positions.size() == 0) {
    return invalid_input(path.string() + ": " + std::to_string(positions.size()) +
                         " position values, expected 3 per vertex");
  }
  if (!positions.allFinite())
    return invalid_input(path.string() + ": positions are not all finite");
  const int n = static_cast<int>(positions.size() / 3);
  if (topology.triangles.size() > 0 &&
      (topology.triangles.minCoeff() < 0 || topology.triangles.maxCoeff() >= n)) {
    return invalid_input(path.string() + ": triangle indices must be in [0, " + std::to_string(n) +
                         "), found " + std::to_string(topology.triangles.minCoeff()) + " to " +
                         std::to_string(topology.triangles.maxCoeff()));
  }
  return write_file_atomically(path, format_obj(positions, topology));
}

}  // namespace exvis::formats
