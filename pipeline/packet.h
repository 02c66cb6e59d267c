// Packets: the immutable, type-erased values that travel between nodes, shared, never deep-copied.
#pragma once

#include <concepts>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <typeinfo>
#include <utility>
#include <vector>

#include "base/sequence.h"

namespace exvis::pipeline {

// The name a C++ type carries on ports and in messages ("sequence", "annotation").
// A type becomes a port type by specialising this template with a `kName` member, e.g. in a
// plugin header:
//   template <> struct exvis::pipeline::PortType<my::Bundle> {
//     static constexpr std::string_view kName = "my.bundle";
//   };
// The registry refuses two different C++ types that claim one name.
template <typename T>
struct PortType;

template <typename T>
concept PortValue = requires {
  { PortType<T>::kName } -> std::convertible_to<std::string_view>;
};

// The port types exvis itself defines.
template <> struct PortType<Sequence> { static constexpr std::string_view kName = "sequence"; };
template <> struct PortType<Annotation> { static constexpr std::string_view kName = "annotation"; };
template <> struct PortType<std::filesystem::path> {
  static constexpr std::string_view kName = "path";
};
template <> struct PortType<std::string> { static constexpr std::string_view kName = "string"; };
template <> struct PortType<double> { static constexpr std::string_view kName = "double"; };
template <> struct PortType<std::int64_t> { static constexpr std::string_view kName = "int"; };
template <> struct PortType<bool> { static constexpr std::string_view kName = "bool"; };
template <> struct PortType<std::vector<std::string>> {
  static constexpr std::string_view kName = "strings";
};

// A port type at run time: its registered name and its C++ identity. Names are what users see
// and what graph validation compares; `info` guards every typed read.
struct TypeTag {
  std::string_view name;
  const std::type_info* info = nullptr;

  template <PortValue T>
  static TypeTag of() {
    return TypeTag{PortType<T>::kName, &typeid(T)};
  }
  bool is(const std::type_info& other) const { return info != nullptr && *info == other; }
};

// One immutable value of a port type, shared between producer, consumers and the run's outputs.
// Copying a Packet copies a pointer, never the value.
class Packet {
 public:
  Packet() = default;  // empty: no value

  template <PortValue T>
  static Packet of(T value) {
    return Packet(std::shared_ptr<const T>(std::make_shared<T>(std::move(value))));
  }
  template <PortValue T>
  explicit Packet(std::shared_ptr<const T> value)
      : data_(std::move(value)), type_(TypeTag::of<T>()) {
    if (data_ == nullptr) type_ = TypeTag{};
  }

  bool empty() const { return data_ == nullptr; }
  const TypeTag& type() const { return type_; }
  std::string_view type_name() const { return type_.name; }

  template <PortValue T>
  bool holds() const {
    return data_ != nullptr && type_.is(typeid(T));
  }
  // The value, or nullptr when the packet is empty or holds another type.
  template <PortValue T>
  const T* get_if() const {
    return holds<T>() ? static_cast<const T*>(data_.get()) : nullptr;
  }
  // Shares ownership of the value (nullptr when empty or of another type).
  template <PortValue T>
  std::shared_ptr<const T> share() const {
    return holds<T>() ? std::static_pointer_cast<const T>(data_) : nullptr;
  }

 private:
  std::shared_ptr<const void> data_;
  TypeTag type_;
};

}  // namespace exvis::pipeline
