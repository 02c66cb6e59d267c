// Status formatting.
#include "base/status.h"

namespace exvis {

std::string_view error_code_name(ErrorCode code) {
  switch (code) {
    case ErrorCode::kOk: return "ok";
    case ErrorCode::kInvalidInput: return "invalid input";
    case ErrorCode::kNotFound: return "not found";
    case ErrorCode::kIo: return "i/o error";
    case ErrorCode::kNumerical: return "numerical error";
    case ErrorCode::kNotConverged: return "not converged";
    case ErrorCode::kUnsupported: return "unsupported";
    case ErrorCode::kInternal: return "internal error";
  }
  return "unknown error";
}

Status Status::with_context(std::string_view context) const& {
  Status copy = *this;
  return std::move(copy).with_context(context);
}

Status Status::with_context(std::string_view context) && {
  if (!ok() && !context.empty()) {
    message_ = std::string(context) + ": " + message_;
  }
  return std::move(*this);
}

std::string Status::to_string() const { return ok() ? std::string("ok") : message_; }

}  // namespace exvis
