// Status and StatusOr<T>: how exvis library code reports errors across node and loader boundaries.
//
// Messages are lower-case, name the offending file, key, component or frame, and say what was
// expected: "take_03.csv:118: 204 landmark columns expected, found 201". Context is added on the
// way up with `with_context` ("bundles/happy/bundle.yaml: " + inner message).
#pragma once

#include <cassert>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace exvis {

enum class ErrorCode {
  kOk = 0,
  kInvalidInput,    // malformed or out-of-range input: a file, a parameter, a shape
  kNotFound,        // a file, key, node or component that does not exist
  kIo,              // the operating system refused a read or a write
  kNumerical,       // NaN, singular matrix, zero-energy component
  kNotConverged,    // an iterative method stopped at its limit
  kUnsupported,     // valid input that this build cannot handle
  kInternal,        // a broken invariant inside exvis
};

std::string_view error_code_name(ErrorCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;  // ok
  Status(ErrorCode code, std::string message) : code_(code), message_(std::move(message)) {}

  bool ok() const { return code_ == ErrorCode::kOk; }
  ErrorCode code() const { return code_; }
  const std::string& message() const { return message_; }

  // Prefixes the message with `context` and ": " (no-op on ok).
  Status with_context(std::string_view context) const&;
  Status with_context(std::string_view context) &&;

  std::string to_string() const;

 private:
  ErrorCode code_ = ErrorCode::kOk;
  std::string message_;
};

inline Status ok_status() { return Status(); }
inline Status invalid_input(std::string message) {
  return Status(ErrorCode::kInvalidInput, std::move(message));
}
inline Status not_found(std::string message) {
  return Status(ErrorCode::kNotFound, std::move(message));
}
inline Status io_error(std::string message) { return Status(ErrorCode::kIo, std::move(message)); }
inline Status numerical_error(std::string message) {
  return Status(ErrorCode::kNumerical, std::move(message));
}
inline Status not_converged(std::string message) {
  return Status(ErrorCode::kNotConverged, std::move(message));
}
inline Status unsupported(std::string message) {
  return Status(ErrorCode::kUnsupported, std::move(message));
}
inline Status internal_error(std::string message) {
  return Status(ErrorCode::kInternal, std::move(message));
}

// A value or the error that prevented it. Construct from a T or from a non-ok Status.
template <typename T>
class [[nodiscard]] StatusOr {
 public:
  StatusOr(T value) : data_(std::move(value)) {}  // NOLINT: implicit by design
  StatusOr(Status status) : data_(std::move(status)) {  // NOLINT: implicit by design
    assert(!std::get<Status>(data_).ok() && "StatusOr built from an ok Status");
    if (std::get<Status>(data_).ok()) {
      data_ = Status(ErrorCode::kInternal, "StatusOr built from an ok status");
    }
  }

  bool ok() const { return std::holds_alternative<T>(data_); }
  const Status& status() const {
    static const Status kOk;
    return ok() ? kOk : std::get<Status>(data_);
  }

  T& value() & { return std::get<T>(data_); }
  const T& value() const& { return std::get<T>(data_); }
  T&& value() && { return std::get<T>(std::move(data_)); }

  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T&& operator*() && { return std::move(*this).value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

 private:
  std::variant<Status, T> data_;
};

}  // namespace exvis
