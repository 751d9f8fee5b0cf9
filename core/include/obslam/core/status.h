#ifndef OBSLAM_CORE_STATUS_H_
#define OBSLAM_CORE_STATUS_H_

// Status and StatusOr<T>: the error channel for input and numerical failures.
//
// Library code never exits the process on bad input: readers, loaders and
// analyses return a Status whose message names the file, line and field
// ("scenario.yaml:12:5: imu.rate_hz: must be positive, got -3"). Exceptions
// are caught at the library boundary and turned into a Status.

#include <optional>
#include <string>
#include <utility>

#include <glog/logging.h>

namespace obslam {

class Status {
 public:
  Status() = default;  // OK.
  static Status Ok() { return Status(); }
  static Status Error(std::string message) { return Status(std::move(message)); }

  bool ok() const { return !message_.has_value(); }
  // The error message; empty for an OK status.
  const std::string& message() const {
    static const std::string kEmpty;
    return message_ ? *message_ : kEmpty;
  }

 private:
  explicit Status(std::string message) : message_(std::move(message)) {}
  std::optional<std::string> message_;
};

// A value or the Status that explains why there is none.
template <typename T>
class StatusOr {
 public:
  StatusOr(T value) : value_(std::move(value)) {}  // NOLINT: implicit by design.
  StatusOr(Status status) : status_(std::move(status)) {  // NOLINT
    CHECK(!status_.ok()) << "StatusOr constructed from an OK status without a value";
  }

  bool ok() const { return value_.has_value(); }
  const Status& status() const { return status_; }
  const T& value() const& {
    CHECK(ok()) << status_.message();
    return *value_;
  }
  T& value() & {
    CHECK(ok()) << status_.message();
    return *value_;
  }
  T&& value() && {
    CHECK(ok()) << status_.message();
    return std::move(*value_);
  }

 private:
  Status status_;
  std::optional<T> value_;
};

}  // namespace obslam

#endif  // OBSLAM_CORE_STATUS_H_
