// Progress on long work: a bar that redraws itself on a terminal, one line per step otherwise.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace exvis::cli {

class Progress {
 public:
  Progress(std::string label, int total, std::FILE* out = stderr);
  ~Progress();
  void update(int done, const std::string& item = "");
  void finish();

 private:
  std::string label_;
  int total_;
  std::FILE* out_;
  bool terminal_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace exvis::cli
