// Praat TextGrid reading (both text forms) and writing.
#include "formats/textgrid.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "base/file_util.h"
#include "formats/text_scan.h"

namespace exvis::formats {
namespace {

// Tolerance for interval boundaries that should meet (s): TextGrids written with few digits.
constexpr double kTimeEpsilon = 1e-9;

// The pieces of data in a TextGrid text file; everything between them is a comment.
struct Token {
  enum class Kind { kNumber, kString, kFlag };
  Kind kind = Kind::kNumber;
  double number = 0.0;
  std::string text;  // unescaped string, or the flag without its angle brackets
  int line = 0;
};

bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}
bool is_word_start(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' ||
         static_cast<unsigned char>(c) >= 0x80;
}

Status tokenize(std::string_view s, const std::string& name, std::vector<Token>& tokens) {
  int line = 1;
  size_t i = 0;
  const size_t n = s.size();
  while (i < n) {
    const char c = s[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (is_space(c)) {
      ++i;
    } else if (c == '!') {  // comment to the end of the line
      while (i < n && s[i] != '\n') ++i;
    } else if (c == '[') {  // "item [1]:" - the little numbers in brackets are comments
      while (i < n && s[i] != ']' && s[i] != '\n') ++i;
      if (i < n && s[i] == ']') ++i;
    } else if (c == '"') {
      Token t;
      t.kind = Token::Kind::kString;
      t.line = line;
      ++i;
      bool closed = false;
      while (i < n) {
        if (s[i] == '"') {
          if (i + 1 < n && s[i + 1] == '"') {  // "" stands for one quote
            t.text += '"';
            i += 2;
            continue;
          }
          ++i;
          closed = true;
          break;
        }
        if (s[i] == '\n') ++line;
        t.text += s[i++];
      }
      if (!closed) {
        return invalid_input(
            name + ":" + std::to_string(t.line) +
            ": string is not closed (a '\"' is missing before the end of the file)");
      }
      tokens.push_back(std::move(t));
    } else if (c == '<') {
      Token t;
      t.kind = Token::Kind::kFlag;
      t.line = line;
      const size_t close = s.find('>', i);
      if (close == std::string_view::npos ||
          s.substr(i, close - i).find('\n') != std::string_view::npos) {
        return invalid_input(name + ":" + std::to_string(line) + ": flag is not closed (no '>')");
      }
      t.text = std::string(s.substr(i + 1, close - i - 1));
      i = close + 1;
      tokens.push_back(std::move(t));
    } else if (is_digit(c) ||
               ((c == '-' || c == '+' || c == '.') && i + 1 < n &&
                (is_digit(s[i + 1]) || (s[i + 1] == '.' && i + 2 < n && is_digit(s[i + 2]))))) {
      size_t end = i;
      while (end < n && !is_space(s[end]) && s[end] != '"' && s[end] != '<' && s[end] != '!') ++end;
      std::string_view word = s.substr(i, end - i);
      if (word.front() == '+') word.remove_prefix(1);
      Token t;
      t.kind = Token::Kind::kNumber;
      t.line = line;
      // Praat reads the number at the start of the word and ignores what follows ("0.5s").
      auto [ptr, ec] = std::from_chars(word.data(), word.data() + word.size(), t.number);
      if (ec != std::errc() || ptr == word.data()) {
        return invalid_input(name + ":" + std::to_string(line) + ": cannot read the number " +
                             quote_value(word));
      }
      i = end;
      tokens.push_back(std::move(t));
    } else if (is_word_start(c)) {  // labels such as "xmin", "intervals:", "tiers?"
      while (i < n && (is_word_start(s[i]) || is_digit(s[i]) || s[i] == '?')) ++i;
    } else {  // "=", ":" and other punctuation of the labels
      ++i;
    }
  }
  return ok_status();
}

class TokenReader {
 public:
  TokenReader(const std::vector<Token>& tokens, const std::string& name, int last_line)
      : tokens_(tokens), name_(name), last_line_(last_line) {}

  Status number(double& value, const std::string& what) {
    const Token* t = nullptr;
    if (Status s = take(Token::Kind::kNumber, what, t); !s.ok()) return s;
    value = t->number;
    return ok_status();
  }
  Status count(int& value, const std::string& what) {
    double d = 0.0;
    const int line = next_line();
    if (Status s = number(d, what); !s.ok()) return s;
    if (d < 0 || d != std::floor(d) || d > 1e8) {
      return invalid_input(name_ + ":" + std::to_string(line) + ": expected " + what +
                           " (a whole number), found " + format_number(d));
    }
    value = static_cast<int>(d);
    return ok_status();
  }
  Status string(std::string& value, const std::string& what) {
    const Token* t = nullptr;
    if (Status s = take(Token::Kind::kString, what, t); !s.ok()) return s;
    value = t->text;
    return ok_status();
  }
  Status flag(std::string& value, const std::string& what) {
    const Token* t = nullptr;
    if (Status s = take(Token::Kind::kFlag, what, t); !s.ok()) return s;
    value = t->text;
    return ok_status();
  }
  int next_line() const { return pos_ < tokens_.size() ? tokens_[pos_].line : last_line_; }

 private:
  static std::string describe(const Token& t) {
    switch (t.kind) {
      case Token::Kind::kNumber:
        return "the number " + format_number(t.number);
      case Token::Kind::kString:
        return "the string \"" + t.text.substr(0, 40) + "\"";
      case Token::Kind::kFlag:
        return "the flag <" + t.text + ">";
    }
    return "?";
  }
  Status take(Token::Kind kind, const std::string& what, const Token*& out) {
    if (pos_ >= tokens_.size()) {
      return invalid_input(name_ + ":" + std::to_string(last_line_) +
                           ": file ends early, expected " + what);
    }
    const Token& t = tokens_[pos_];
    if (t.kind != kind) {
      return invalid_input(name_ + ":" + std::to_string(t.line) + ": expected " + what +
                           ", found " + describe(t));
    }
    ++pos_;
    out = &t;
    return ok_status();
  }

  const std::vector<Token>& tokens_;
  const std::string& name_;
  int last_line_;
  size_t pos_ = 0;
};

std::string seconds(double t) { return format_number(t) + " s"; }

std::string tier_list(const TextGrid& grid) {
  std::string s;
  for (size_t i = 0; i < grid.tiers.size(); ++i) {
    if (i > 0) s += ", ";
    s += "'" + grid.tiers[i].name + "'";
  }
  return s.empty() ? "none" : s;
}

}  // namespace

StatusOr<TextGrid> parse_textgrid(std::string_view bytes, const std::string& name) {
  if (bytes.size() >= 12 && bytes.substr(0, 12) == "ooBinaryFile") {
    return unsupported(name +
                       ": binary TextGrid files are not supported; save it from Praat as a "
                       "text file");
  }
  StatusOr<std::string> text = decode_text(bytes, name);
  if (!text.ok()) return text.status();
  if (text->find_first_not_of(" \t\r\n") == std::string::npos) {
    return invalid_input(name + ": empty file, expected a TextGrid");
  }
  std::vector<Token> tokens;
  if (Status s = tokenize(*text, name, tokens); !s.ok()) return s;
  const int last_line = 1 + static_cast<int>(std::count(text->begin(), text->end(), '\n'));
  TokenReader in(tokens, name, last_line);

  std::string file_type;
  std::string object_class;
  if (Status s = in.string(file_type, "the file type \"ooTextFile\""); !s.ok()) return s;
  if (file_type != "ooTextFile" && file_type != "ooTextFile short") {
    return invalid_input(name + ":1: file type '" + file_type + "', expected 'ooTextFile'");
  }
  const int class_line = in.next_line();
  if (Status s = in.string(object_class, "the object class \"TextGrid\""); !s.ok()) return s;
  if (object_class != "TextGrid") {
    return invalid_input(name + ":" + std::to_string(class_line) + ": object class '" +
                         object_class + "', expected 'TextGrid'");
  }
  TextGrid grid;
  grid.name = name;
  std::string exists;
  if (Status s = in.number(grid.xmin, "the start time (xmin) of the TextGrid"); !s.ok()) return s;
  if (Status s = in.number(grid.xmax, "the end time (xmax) of the TextGrid"); !s.ok()) return s;
  if (Status s = in.flag(exists, "<exists> or <absent>"); !s.ok()) return s;
  if (exists == "absent") return grid;
  int num_tiers = 0;
  if (Status s = in.count(num_tiers, "the number of tiers"); !s.ok()) return s;
  grid.tiers.resize(static_cast<size_t>(num_tiers));
  for (int k = 0; k < num_tiers; ++k) {
    TextGridTier& tier = grid.tiers[static_cast<size_t>(k)];
    const std::string which = "tier " + std::to_string(k + 1);
    std::string tier_class;
    tier.line = in.next_line();
    if (Status s = in.string(tier_class, "the class of " + which); !s.ok()) return s;
    if (tier_class != "IntervalTier" && tier_class != "TextTier") {
      return invalid_input(name + ":" + std::to_string(tier.line) + ": " + which + " has class '" +
                           tier_class + "', expected 'IntervalTier' or 'TextTier'");
    }
    tier.is_interval = tier_class == "IntervalTier";
    if (Status s = in.string(tier.name, "the name of " + which); !s.ok()) return s;
    const std::string label = "tier '" + tier.name + "'";
    if (Status s = in.number(tier.xmin, "the start time of " + label); !s.ok()) return s;
    if (Status s = in.number(tier.xmax, "the end time of " + label); !s.ok()) return s;
    int size = 0;
    if (Status s = in.count(size, std::string("the number of ") +
                                      (tier.is_interval ? "intervals" : "points") + " of " + label);
        !s.ok()) {
      return s;
    }
    if (tier.is_interval) {
      tier.intervals.resize(static_cast<size_t>(size));
      for (int i = 0; i < size; ++i) {
        TextGridInterval& interval = tier.intervals[static_cast<size_t>(i)];
        const std::string of = " of interval " + std::to_string(i + 1) + " of " + label;
        interval.line = in.next_line();
        if (Status s = in.number(interval.start, "the start time" + of); !s.ok()) return s;
        if (Status s = in.number(interval.end, "the end time" + of); !s.ok()) return s;
        if (Status s = in.string(interval.text, "the text" + of); !s.ok()) return s;
      }
    } else {
      tier.points.resize(static_cast<size_t>(size));
      for (int i = 0; i < size; ++i) {
        TextGridPoint& point = tier.points[static_cast<size_t>(i)];
        const std::string of = " of point " + std::to_string(i + 1) + " of " + label;
        point.line = in.next_line();
        if (Status s = in.number(point.time, "the time" + of); !s.ok()) return s;
        if (Status s = in.string(point.mark, "the mark" + of); !s.ok()) return s;
      }
    }
  }
  return grid;
}

StatusOr<TextGrid> read_textgrid_file(const std::filesystem::path& path) {
  StatusOr<std::string> bytes = read_file(path);
  if (!bytes.ok()) return bytes.status();
  return parse_textgrid(*bytes, path.string());
}

StatusOr<Annotation> textgrid_annotation(const TextGrid& grid, const TextGridOptions& options) {
  const std::string& name = grid.name;
  const TextGridTier* tier = nullptr;
  if (options.tier_number > 0) {
    if (options.tier_number > static_cast<int>(grid.tiers.size())) {
      return not_found(name + ": tier number " + std::to_string(options.tier_number) +
                       " requested, the file has " + std::to_string(grid.tiers.size()) +
                       (grid.tiers.size() == 1 ? " tier" : " tiers"));
    }
    tier = &grid.tiers[static_cast<size_t>(options.tier_number - 1)];
  } else {
    for (const TextGridTier& t : grid.tiers) {
      if (t.name == options.tier) tier = &t;
    }
    if (tier == nullptr) {
      // MFA names tiers "<speaker> - phones" when it aligns several speakers.
      const std::string suffix = " - " + options.tier;
      std::vector<const TextGridTier*> matches;
      for (const TextGridTier& t : grid.tiers) {
        if (t.name.size() > suffix.size() &&
            t.name.compare(t.name.size() - suffix.size(), suffix.size(), suffix) == 0) {
          matches.push_back(&t);
        }
      }
      if (matches.size() > 1) {
        std::string list;
        for (const TextGridTier* t : matches) list += (list.empty() ? "'" : ", '") + t->name + "'";
        return invalid_input(name + ": " + std::to_string(matches.size()) + " tiers match '" +
                             options.tier + "': " + list + "; give the full tier name");
      }
      if (matches.empty()) {
        return not_found(name + ": no tier named '" + options.tier +
                         "' (tiers: " + tier_list(grid) + ")");
      }
      tier = matches.front();
    }
  }
  const std::string label = "tier '" + tier->name + "'";
  if (!tier->is_interval) {
    return invalid_input(name + ":" + std::to_string(tier->line) + ": " + label +
                         " is a point tier (TextTier), expected an interval tier");
  }

  Annotation annotation;
  annotation.name = name;
  const TextGridInterval* previous = nullptr;
  for (size_t i = 0; i < tier->intervals.size(); ++i) {
    const TextGridInterval& interval = tier->intervals[i];
    const std::string where = name + ":" + std::to_string(interval.line) + ": interval " +
                              std::to_string(i + 1) + " of " + label;
    if (!std::isfinite(interval.start) || !std::isfinite(interval.end)) {
      return invalid_input(where + " has a time that is not finite");
    }
    if (!(interval.end > interval.start)) {
      return invalid_input(where + " ends at " + seconds(interval.end) + ", not after its start " +
                           seconds(interval.start));
    }
    if (previous != nullptr && interval.start < previous->start) {
      return invalid_input(where + " (" + format_number(interval.start) + "-" +
                           format_number(interval.end) +
                           " s) is out of order: it starts before interval " +
                           std::to_string(i) + " (" + format_number(previous->start) + "-" +
                           format_number(previous->end) + " s)");
    }
    if (previous != nullptr && interval.start < previous->end - kTimeEpsilon) {
      return invalid_input(where + " starts at " + seconds(interval.start) + ", before interval " +
                           std::to_string(i) + " ends (" + seconds(previous->end) + ")");
    }
    if (interval.start < tier->xmin - kTimeEpsilon) {
      return invalid_input(where + " starts at " + seconds(interval.start) +
                           ", before the tier's start " + seconds(tier->xmin));
    }
    if (interval.end > tier->xmax + kTimeEpsilon) {
      return invalid_input(where + " ends at " + seconds(interval.end) + ", after the tier's end " +
                           seconds(tier->xmax));
    }
    previous = &interval;
    const std::string_view text = trim(interval.text);
    if (text.empty() && !options.keep_silence) continue;
    annotation.segments.push_back(
        {text.empty() ? options.silence_label : std::string(text), interval.start, interval.end});
  }
  return annotation;
}

StatusOr<Annotation> read_textgrid(const std::filesystem::path& path,
                                   const TextGridOptions& options) {
  StatusOr<TextGrid> grid = read_textgrid_file(path);
  if (!grid.ok()) return grid.status();
  return textgrid_annotation(*grid, options);
}

namespace {

std::string praat_string(std::string_view text) {
  std::string s = "\"";
  for (char c : text) {
    if (c == '"') s += '"';
    s += c;
  }
  s += '"';
  return s;
}

// Checks a tier's segments and fills the gaps with empty intervals over [xmin, xmax].
StatusOr<std::vector<Segment>> contiguous(const AnnotationTier& tier, double xmin, double xmax) {
  std::vector<Segment> out;
  double at = xmin;
  const std::vector<Segment>& segments = tier.annotation.segments;
  for (size_t i = 0; i < segments.size(); ++i) {
    const Segment& s = segments[i];
    const std::string where =
        "tier '" + tier.name + "': segment " + std::to_string(i + 1) + " ('" + s.label + "')";
    if (!std::isfinite(s.start) || !std::isfinite(s.end)) {
      return invalid_input(where + " has a time that is not finite");
    }
    if (!(s.end > s.start)) {
      return invalid_input(where + " ends at " + seconds(s.end) + ", not after its start " +
                           seconds(s.start));
    }
    if (s.start < at - kTimeEpsilon) {
      return invalid_input(
          where + " starts at " + seconds(s.start) +
          (i == 0 ? ", before the TextGrid's start " + seconds(xmin)
                  : ", before segment " + std::to_string(i) + " ends (" + seconds(at) + ")"));
    }
    if (s.end > xmax + kTimeEpsilon) {
      return invalid_input(where + " ends at " + seconds(s.end) + ", after the TextGrid's end " +
                           seconds(xmax));
    }
    if (s.start > at + kTimeEpsilon) out.push_back({"", at, s.start});
    out.push_back({s.label, std::max(s.start, at), s.end});
    at = s.end;
  }
  if (at < xmax - kTimeEpsilon || out.empty()) out.push_back({"", at, xmax});
  return out;
}

}  // namespace

StatusOr<std::string> format_textgrid(const std::vector<AnnotationTier>& tiers,
                                      const TextGridWriteOptions& options) {
  double xmin = 0.0;
  double xmax = 0.0;
  for (const AnnotationTier& tier : tiers) {
    for (const Segment& s : tier.annotation.segments) {
      xmin = std::min(xmin, s.start);
      xmax = std::max(xmax, s.end);
    }
  }
  if (options.xmin) xmin = *options.xmin;
  if (options.xmax) xmax = *options.xmax;
  if (!(xmax > xmin)) {
    return invalid_input("TextGrid: end time " + seconds(xmax) + " is not after the start time " +
                         seconds(xmin) + " (no segments and no xmax given?)");
  }
  std::vector<std::vector<Segment>> filled;
  for (const AnnotationTier& tier : tiers) {
    StatusOr<std::vector<Segment>> c = contiguous(tier, xmin, xmax);
    if (!c.ok()) return c.status();
    filled.push_back(std::move(*c));
  }

  std::string out = "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\n";
  const std::string t0 = format_number(xmin);
  const std::string t1 = format_number(xmax);
  const std::string count = std::to_string(tiers.size());
  if (options.short_form) {
    out += t0 + "\n" + t1 + "\n" + (tiers.empty() ? "<absent>\n" : "<exists>\n" + count + "\n");
  } else {
    out += "xmin = " + t0 + " \nxmax = " + t1 + " \ntiers? " +
           (tiers.empty() ? "<absent> \n" : "<exists> \nsize = " + count + " \nitem []: \n");
  }
  for (size_t k = 0; k < tiers.size(); ++k) {
    const std::vector<Segment>& intervals = filled[k];
    const std::string size = std::to_string(intervals.size());
    if (options.short_form) {
      out += "\"IntervalTier\"\n" + praat_string(tiers[k].name) + "\n" + t0 + "\n" + t1 + "\n" +
             size + "\n";
      for (const Segment& s : intervals) {
        out += format_number(s.start) + "\n" + format_number(s.end) + "\n" + praat_string(s.label) +
               "\n";
      }
    } else {
      out += "    item [" + std::to_string(k + 1) + "]:\n        class = \"IntervalTier\" \n" +
             "        name = " + praat_string(tiers[k].name) + " \n        xmin = " + t0 +
             " \n        xmax = " + t1 + " \n        intervals: size = " + size + " \n";
      for (size_t i = 0; i < intervals.size(); ++i) {
        const Segment& s = intervals[i];
        out += "        intervals [" + std::to_string(i + 1) +
               "]:\n            xmin = " + format_number(s.start) +
               " \n            xmax = " + format_number(s.end) +
               " \n            text = " + praat_string(s.label) + " \n";
      }
    }
  }
  return encode_text(out, options.encoding);
}

Status write_textgrid(const std::filesystem::path& path, const std::vector<AnnotationTier>& tiers,
                      const TextGridWriteOptions& options) {
  StatusOr<std::string> text = format_textgrid(tiers, options);
  if (!text.ok()) return text.status().with_context(path.string());
  return write_file_atomically(path, *text);
}

}  // namespace exvis::formats
