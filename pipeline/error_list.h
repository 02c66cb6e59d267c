// ErrorList: collects every error of one validation pass into a single Status (internal).
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "base/status.h"

namespace exvis::pipeline {

class ErrorList {
 public:
  // Enough for a user to fix a file in one pass without burying the first error.
  static constexpr std::size_t kMaxShown = 20;

  void add(std::string message) { messages_.push_back(std::move(message)); }
  bool empty() const { return messages_.empty(); }

  // invalid_input with one error a line, in the order found.
  Status status() const {
    std::string text;
    for (std::size_t i = 0; i < messages_.size() && i < kMaxShown; ++i) {
      if (i > 0) text += "\n";
      text += messages_[i];
    }
    if (messages_.size() > kMaxShown) {
      text += "\n... and " + std::to_string(messages_.size() - kMaxShown) + " more errors";
    }
    return invalid_input(std::move(text));
  }

 private:
  std::vector<std::string> messages_;
};

}  // namespace exvis::pipeline
